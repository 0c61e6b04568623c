"""The exported bank + calibrated detector, compiled and fed a scenario flight, raises exactly
the pipeline's alarms."""

from __future__ import annotations

import subprocess
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fdi.numeric.export import export_c
from fdi.testing.cdriver import build, compiler, driver_source, write_log
from testbed.config import Cusum, load_scenario
from testbed.run.export import export_detector
from testbed.run.pipeline import run_scenario

ROOT = Path(__file__).resolve().parents[3]
pytestmark = pytest.mark.skipif(compiler() is None, reason="no C compiler")

DRIVER = driver_source(
    r"""
  Bank *b = malloc(bank_size());
  Detector *d = malloc(detector_size());
  bank_init(b, rb_initial_state);
  detector_init(d);
  double r[RB_NRESIDUALS];
  unsigned char fl[RB_NRESIDUALS], alarm[RD_NRESIDUALS];
  FILE *o = fopen(argv[2], "wb");
  for (int k = 0; k < n; k++) {
    bank_step(b, t[k], U + (size_t)k * RB_NINPUTS, rb_parameter_values, r, fl);
    detector_step(d, t[k], r, alarm);
    fwrite(alarm, 1, RD_NRESIDUALS, o);
  }
  fclose(o);
  return detector_buffer_overflow(d);""",
    headers=("residual_bank.h", "residual_detector.h"),
)


def _policy_variant(scenario, variant: str):
    if variant == "persistence":
        return scenario
    pol = replace(
        scenario.fdi.thresholds, calibration_flights=4, lowpass=1.0, filter=Cusum(drift=1.0, h=0.25)
    )
    return replace(scenario, fdi=replace(scenario.fdi, thresholds=pol))


@pytest.mark.parametrize("variant", ["persistence", "cusum+lowpass"])
def test_exported_detector_raises_the_pipelines_alarms(tmp_path: Path, variant: str) -> None:
    scenario = _policy_variant(load_scenario(ROOT / "scenarios" / "prop_blade.yaml"), variant)
    result = run_scenario(scenario)
    fdi, log = result.fdi, result.log
    export_c(fdi.bank, tmp_path)
    det = export_detector(
        tuple(fdi.names),
        fdi.angle_residuals,
        result.calibration,
        scenario.fdi.thresholds,
        scenario.truth.log_rate,
        tmp_path,
    )
    (tmp_path / "driver.c").write_text(DRIVER, encoding="utf-8")
    exe = tmp_path / "driver"
    proc = build(exe, [tmp_path / "driver.c", tmp_path / "residual_bank.c", det.source])
    assert proc.returncode == 0, proc.stderr
    sig = fdi.binding.signals_from(log, fdi.bank.program.inputs)
    t = np.asarray(log.time, dtype=float)
    write_log(tmp_path / "in.bin", t, np.array([sig[k] for k in fdi.bank.program.inputs]).T)
    run = subprocess.run([str(exe), str(tmp_path / "in.bin"), str(tmp_path / "out.bin")])
    assert run.returncode == 0  # and the pre-detection buffer was large enough
    alarms = np.frombuffer((tmp_path / "out.bin").read_bytes(), dtype=np.uint8).reshape(len(t), -1).T
    fired = 0
    for i, name in enumerate(fdi.names):
        np.testing.assert_array_equal(alarms[i].astype(bool), result.alarms[name], err_msg=name)
        fired += bool(result.alarms[name].any())
    assert fired >= 1 and result.detection.detected  # the comparison covers real alarms
