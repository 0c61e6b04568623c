"""Readers of recorded logs: ALFA excerpts (tests/data/alfa), CSV, Parquet and PX4 ULog."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from testbed.errors import ScenarioError
from testbed.signals.alfa import _qmul, euler_ned, scalar_part
from testbed.signals.readers import read_log

DATA = Path(__file__).resolve().parents[2] / "data" / "alfa"
ENGINE = "carbonZ_2018-07-18-15-53-31_1_engine_failure"
DUPLICATED = "carbonZ_2018-07-18-16-37-39_1_no_failure"


def test_topics20hz_blank_leading_rows_and_holds_are_no_samples() -> None:
    raw = read_log(DATA / "topics20hz" / f"{ENGINE}.csv", "t", "alfa", "%time", "utc")
    assert raw.rows == 200 and raw.utc
    frame = pd.read_csv(DATA / "topics20hz" / f"{ENGINE}.csv")
    q = raw.streams["field.orientation.x"]
    # the attitude is blank on the first two rows: its first sample is the third row
    assert frame["field.orientation.x"].isna().sum() == 2
    assert q.time[0] == pytest.approx(0.1)
    # carried-forward rows are holds: the IMU topic publishes at about 2.5 Hz, not 20 Hz
    rate = (len(q.time) - 1) / (q.time[-1] - q.time[0])
    assert 2.0 < rate < 3.0
    distinct = frame["field.orientation.x"].dropna()
    assert len(q.time) == int((distinct.diff() != 0).sum())
    # the other topics keep their own clocks
    assert len(raw.streams["field.alt_error"].time) > 3 * len(q.time)


def test_quaternion_scalar_part_matches_the_full_quaternion_of_the_same_flight() -> None:
    """The vfr_hud export of the same flight carries the whole quaternion: the rotation
    reconstructed from the vector part (and the gyro) is the same rotation."""
    raw = read_log(DATA / "topics20hz" / f"{ENGINE}.csv", "t", "alfa", "%time", "utc")
    vfr = pd.read_csv(DATA / "vfr_hud" / f"{ENGINE}.csv")
    qv = vfr[["orientation_x", "orientation_y", "orientation_z", "orientation_w"]].to_numpy()
    tv = (pd.to_datetime(vfr["time"]) - pd.Timestamp(raw.start_ns, unit="ns")).dt.total_seconds().to_numpy()
    t = raw.streams["field.orientation.w"].time
    q = np.column_stack([raw.streams[f"field.orientation.{a}"].values for a in "xyzw"])
    k = np.searchsorted(tv, t)
    ok = k < len(tv)
    near = np.abs(tv[k[ok]] - t[ok]) < 0.03  # a vfr row within 30 ms of the IMU sample
    dots = np.abs(np.sum(q[ok][near] * qv[k[ok]][near], axis=1))
    assert near.sum() >= 10
    assert np.median(dots) > 0.999  # q and -q are one rotation; the other root is not
    # and the other root would be wrong
    wrong = q.copy()
    wrong[:, 3] *= -1
    assert np.median(np.abs(np.sum(wrong[ok][near] * qv[k[ok]][near], axis=1))) < 0.99


def test_scalar_part_follows_the_gyro_through_a_sign_change() -> None:
    """A yaw rotation at 1 rad/s through 180 degrees: the vector part's z passes 1 and the
    true scalar part changes sign; the gyro decides the root."""
    t = np.arange(0.0, 6.0, 0.4)
    angle = 1.0 * t + 1.0  # passes pi at t = 2.14 s
    q = np.column_stack([np.zeros_like(t), np.zeros_like(t), np.sin(angle / 2), np.cos(angle / 2)])
    gyro = np.column_stack([np.zeros_like(t), np.zeros_like(t), np.ones_like(t)])
    w = scalar_part(q[:, :3], gyro, t)
    np.testing.assert_allclose(w, q[:, 3], atol=1e-12)
    assert (w < 0).any() and (w > 0).any()
    # the same path with the gyro reversed is the other root
    w2 = scalar_part(q[:, :3], -gyro, t)
    np.testing.assert_allclose(w2, -q[:, 3], atol=1e-12)


def test_euler_angles_are_ned_frd() -> None:
    """ENU/FLU identity is the aircraft pointing east, level: yaw 90 degrees in NED."""
    rpy = euler_ned(np.array([[0.0, 0.0, 0.0, 1.0]]))
    np.testing.assert_allclose(rpy[0], [0.0, 0.0, np.pi / 2], atol=1e-12)
    # nose up 10 degrees about FLU y (negative rotation about y in FLU is nose up)
    a = np.radians(10.0)
    q = _qmul(np.array([0.0, 0.0, 0.0, 1.0]), np.array([0.0, -np.sin(a / 2), 0.0, np.cos(a / 2)]))
    rpy = euler_ned(q[None, :])
    np.testing.assert_allclose(rpy[0], [0.0, a, np.pi / 2], atol=1e-12)


def test_duplicated_columns_are_merged() -> None:
    raw = read_log(DATA / "topics20hz" / f"{DUPLICATED}.csv", "t", "alfa", "%time", "utc")
    assert any("merged" in n for n in raw.notes)
    assert "field.orientation.x_imu_data" not in raw.streams
    assert "field.orientation.x" in raw.streams and "attitude.roll" in raw.streams
    # a column that only shares a prefix is kept (it is not a copy)
    assert "delta_roll_airspeed" in raw.streams and "delta_roll" in raw.streams


def test_vfr_hud_shape() -> None:
    raw = read_log(DATA / "vfr_hud" / f"{ENGINE}.csv", "v", "alfa", "time", "utc")
    assert set(np.unique(raw.streams["label"].values)) <= {0.0, 1.0}
    assert {"airspeed", "throttle", "attitude.yaw"} <= set(raw.streams)
    dead = read_log(
        DATA / "vfr_hud" / "carbonZ_2018-09-11-14-22-07_1_engine_failure.csv", "v", "alfa", "time", "utc"
    )
    assert np.all(dead.streams["airspeed"].values == 0.0)


def test_csv_blank_cells_are_no_samples(tmp_path: Path) -> None:
    p = tmp_path / "log.csv"
    p.write_text("t,a,b\n0.0,1.0,\n0.5,,7.0\n1.0,2.0,\n1.5,,8.0\n")
    raw = read_log(p, "f", "csv", "t", "s")
    np.testing.assert_array_equal(raw.streams["a"].time, [0.0, 1.0])
    np.testing.assert_array_equal(raw.streams["b"].values, [7.0, 8.0])


def test_parquet_index_is_the_time_column(tmp_path: Path) -> None:
    p = tmp_path / "log.parquet"
    pd.DataFrame({"x": [1.0, 2.0, 3.0]}, index=pd.Index([0.0, 0.01, 0.02], name="t")).to_parquet(p)
    raw = read_log(p, "f", "parquet", "t", "s")
    np.testing.assert_allclose(raw.streams["x"].time, [0.0, 0.01, 0.02])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "empty"),
        ("t,a\n", "empty"),
        ("t,a\n0.0,1\n0.2,2\n0.1,3\n", "not strictly increasing at row 3"),
        ("time,a\n0.0,1\n", "no time column 't'"),
    ],
)
def test_bad_tables(tmp_path: Path, text: str, message: str) -> None:
    p = tmp_path / "log.csv"
    p.write_text(text)
    with pytest.raises(ScenarioError, match=message):
        read_log(p, "f", "csv", "t", "s")


# --------------------------------------------------------------------------- PX4 ULog


def _ulog(path: Path, topics: dict[str, tuple[np.ndarray, dict[str, np.ndarray]]]) -> None:
    """A minimal ULog file (format version 1): header, flags, formats, subscriptions, data."""

    def msg(kind: bytes, payload: bytes) -> bytes:
        return struct.pack("<HB", len(payload), kind[0]) + payload

    out = bytearray(b"ULog\x01\x12\x35" + b"\x01" + struct.pack("<Q", 0))
    out += msg(b"B", bytes(8) + bytes(8) + struct.pack("<3Q", 0, 0, 0))
    for name, (_, fields) in topics.items():
        fmt = f"{name}:uint64_t timestamp;" + "".join(f"float {f};" for f in fields)
        out += msg(b"F", fmt.encode())
    for k, name in enumerate(topics):
        out += msg(b"A", struct.pack("<BH", 0, k) + name.encode())
    rows = []
    for k, (_, (stamps, fields)) in enumerate(topics.items()):
        for i, ts in enumerate(stamps):
            rows.append((int(ts), k, [float(v[i]) for v in fields.values()]))
    for ts, k, values in sorted(rows):
        out += msg(b"D", struct.pack("<HQ", k, ts) + struct.pack(f"<{len(values)}f", *values))
    path.write_bytes(bytes(out))


def test_ulog_topics_keep_their_own_clocks(tmp_path: Path) -> None:
    pytest.importorskip("pyulog")
    p = tmp_path / "flight.ulg"
    fast = np.arange(0, 1_000_000, 4_000) + 1_000_000  # 250 Hz from t = 1 s, in microseconds
    slow = np.arange(0, 1_000_000, 100_000) + 1_002_000  # 10 Hz
    _ulog(
        p,
        {
            "sensor_gyro": (fast, {"x": np.sin(fast / 1e6), "y": np.zeros(len(fast))}),
            "airspeed": (slow, {"true_airspeed_m_s": 15.0 + slow / 1e6}),
        },
    )
    raw = read_log(p, "u", "ulog", "timestamp", "us")
    g, a = raw.streams["sensor_gyro.x"], raw.streams["airspeed.true_airspeed_m_s"]
    assert len(g.time) == len(fast) and len(a.time) == len(slow)
    assert g.time[0] == 0.0 and a.time[0] == pytest.approx(0.002)
    np.testing.assert_allclose(g.values, np.sin(fast / 1e6).astype(np.float32), rtol=1e-6)
    assert a.period == pytest.approx(0.1)
