"""Monte Carlo fault campaigns: dispersed runs, detection statistics, ROC, resumable.

Pipeline (one module per step)::

    testbed.config.load_campaign   campaign YAML -> Campaign (base scenario + dispersions, root
                                   seed); Campaign.draw: run i of a group -> RunDraw
                                   (SeedSequence(root).spawn) -> Scenario
    setup.worker_setup      per worker process: the base residual bank, built once
    calibration             dispersed fault-free flights -> one Calibration for the campaign
    rows.run_one            fly, evaluate, detect, isolate one run -> Row (+ critical multipliers)
    execute                 local process pool (all cores) or a Dask cluster
    store.CampaignFolder    runs/<run-id>.json written atomically; resume; rows.parquet
    stats.campaign_summary  P_D (Wilson), false alarms per hour (Poisson), delays, isolation, ROC
    report.write_report     roc.png, delay_ecdf.png, detection_vs_magnitude.png, confusion.png,
                            report.md
    runner.run_campaign     all of the above -> CampaignResult
"""

from testbed.config.campaign import (
    Campaign,
    Choice,
    ExecutorConfig,
    FaultFamily,
    Fixed,
    RunDraw,
    Uniform,
    campaign_from_text,
    load_campaign,
)
from testbed.errors import CampaignError

from .rows import Row
from .runner import CampaignResult, rebuild, run_campaign
from .stats import campaign_summary, format_summary

__all__ = [
    "Campaign",
    "CampaignError",
    "CampaignResult",
    "Choice",
    "ExecutorConfig",
    "FaultFamily",
    "Fixed",
    "Row",
    "RunDraw",
    "Uniform",
    "campaign_from_text",
    "campaign_summary",
    "format_summary",
    "load_campaign",
    "rebuild",
    "run_campaign",
]
