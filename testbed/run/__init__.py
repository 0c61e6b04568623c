"""Scenario runs and replays: the FDI unit, calibration, detection, isolation, scoring, results.

The layout is the pipeline (each step a package; a layer imports only those below it)::

    unit.FdiUnit            model, checked binding, residual bank, parameter values
    flights                 a simulated flight bound to a unit (truth model, validity monitor)
    detect/                 bands (tare, low-pass, filters), compensation and sequential CUSUM,
                            validity alarms
    calibrate/              calibration (bands, sequential), extremes, identification,
                            numerical fault sensitivity
    isolate/                structural isolation, isolation by fault estimation
    pipeline                the conductor: calibrate_unit, score_flight, run_scenario -> RunResult
    results                 results/<scenario>/<run-id>/ (summary.json, time series, plot)
    online, export          the unit stepped in the loop; the calibrated detector as C
"""

from .pipeline import RunResult, run_scenario
from .results import human_summary, summary, write_results

__all__ = ["RunResult", "human_summary", "run_scenario", "summary", "write_results"]
