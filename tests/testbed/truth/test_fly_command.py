"""`testbed fly SCENARIO [--seed N] [--plot FILE] [--out DIR]`."""

from __future__ import annotations

import json
import textwrap

import pandas as pd
import pyarrow.parquet as pq

from testbed.cli import main

SHORT = """\
name: short
seed: 4
aircraft: skywalker2013
flight:
  duration: 20
  warmup: 5
  turbulence: light
  mission:
    commands: [{time: 5, altitude: 110}]
faults:
  - {kind: propeller_damage, start: 10, magnitude: 0.2}
"""


def test_fly_writes_plot_and_log(tmp_path, capsys) -> None:
    f = tmp_path / "s.yaml"
    f.write_text(SHORT)
    rc = main(
        ["fly", str(f), "--plot", str(tmp_path / "p.png"), "--out", str(tmp_path / "out"), "--seed", "9"]
    )
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "tracking after settling" in out and "seed 9" in out
    assert (tmp_path / "p.png").stat().st_size > 10_000
    df = pd.read_parquet(tmp_path / "out" / "flight.parquet")
    assert len(df) == 2001 and "a_m_x" in df and "f0_active" in df
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["seed"] == 9 and summary["divergence"] is None
    units = {
        f.name: (f.metadata or {}).get(b"unit", b"").decode()
        for f in pq.read_schema(tmp_path / "out" / "flight.parquet")
    }
    assert all(units.values()) and units["time_s"] == "s" and units["V_a"] == "m/s"
    assert main(["fly", str(f), "--seed", "9", "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert {**again, "timings": None} == {**summary, "timings": None}  # the same flight, other wall times


def test_fly_bad_scenario_exits_2_with_a_located_message(tmp_path, capsys) -> None:
    f = tmp_path / "bad.yaml"
    f.write_text(textwrap.dedent("flight:\n  duration: 10\nsensor:\n  gps: {}\n"))
    assert main(["fly", str(f)]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml:3: sensor: unknown key 'sensor' (did you mean 'sensors'?)" in err


def test_fly_diverged_flight_exits_1(tmp_path, capsys) -> None:
    f = tmp_path / "crash.yaml"
    f.write_text(
        "flight:\n  duration: 30\n  warmup: 5\n  initial: {altitude: 30}\n"
        "faults:\n  - {kind: surface_stuck, target: elevator, start: 2, magnitude: -0.25}\n"
    )
    assert main(["fly", str(f)]) == 1
    assert "diverged at t =" in capsys.readouterr().out
