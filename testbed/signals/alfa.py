"""The ALFA dataset's processed CSV files, as real flight logs.

Two shapes (Keipour, Mousaei & Scherer, "ALFA: A dataset for UAV fault and anomaly
detection", IJRR 2021; the files as re-exported, one merged CSV per flight):

* ``topics20hz``: a ``%time`` column (UTC text) and the ROS topics on a 20 Hz clock, each
  topic's last value carried forward, blank until the topic first publishes. One flight
  carries every column twice, the copy with a topic suffix (``field.orientation.x_imu_data``);
  the copies are checked equal and merged. A row that repeats its topic's previous values is
  a hold, not a sample: each topic's stream keeps only the rows where it changed (the topics
  publish at 2.5 to 10 Hz). The attitude is the vector part of a quaternion (ROS: ENU world,
  FLU body); its scalar part ``w = +-sqrt(1 - x^2 - y^2 - z^2)`` is chosen sample by sample so
  that the rotation between consecutive samples agrees with the gyro of the same IMU message
  (the two roots are rotations that differ, and a continuous path through the logged vector
  parts exists for both; the first sign is the one that agrees better over the first
  :data:`FIRST_TRANSITIONS` samples).
* ``vfr_hud``: a ``time`` column (UTC text) and the topics interpolated onto a common clock by
  the exporter (so each value may lead its real sample by up to one topic period: the export's
  look-ahead, which a reader cannot undo); ``label`` (``True`` from the failure onset) becomes
  a numeric column.

Added columns (radians, NED world and FRD body, aerospace convention): ``attitude.roll``,
``attitude.pitch``, ``attitude.yaw`` and, for ``topics20hz``, the reconstructed
``field.orientation.w``. The other columns keep their ROS frames; the binding's log map
converts them (a sign, a swap of axes: ``scale: -1``).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from testbed.errors import ScenarioError

from .streams import RawLog, Stream, time_seconds

#: Transitions over which the first sign of the quaternion's scalar part is decided.
FIRST_TRANSITIONS = 10

_TOPICS20 = "%time"
_QUAT = ("field.orientation.x", "field.orientation.y", "field.orientation.z")
_GYRO = ("field.angular_velocity.x", "field.angular_velocity.y", "field.angular_velocity.z")
#: topic of a topics20hz column, by name prefix (a row is a new sample of a topic when any of
#: the topic's columns changes)
_GROUPS = (
    ("imu", ("field.orientation.", "field.angular_velocity.", "field.linear_acceleration.")),
    ("velocity", ("field.twist.linear.",)),
    ("angular_velocity_local", ("field.twist.angular.",)),
    ("nav_errors", ("field.alt_error", "field.aspd_error", "field.xtrack_error")),
    ("failure_status", ("field.data",)),
)


def shape(columns: tuple[str, ...]) -> str | None:
    """``topics20hz``, ``vfr_hud`` or None, from a file's header."""
    if _TOPICS20 in columns and all(c in columns for c in _QUAT):
        return "topics20hz"
    if "time" in columns and {"airspeed", "throttle", "orientation_w"} <= set(columns):
        return "vfr_hud"
    return None


def _topic(column: str) -> str:
    for name, prefixes in _GROUPS:
        if any(column.startswith(p) for p in prefixes):
            return name
    return column


# --------------------------------------------------------------------------- quaternions (x, y, z, w)


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def _rotvec(q: np.ndarray) -> np.ndarray:
    """Rotation vector of unit quaternions (the shorter way round)."""
    q = np.where(q[..., 3:4] < 0, -q, q)
    v = q[..., :3]
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2(n, q[..., 3:4])
    with np.errstate(invalid="ignore", divide="ignore"):
        k = np.where(n > 1e-12, angle / n, 2.0)
    return v * k


def scalar_part(vec: np.ndarray, gyro: np.ndarray, time: np.ndarray) -> np.ndarray:
    """The scalar part of unit quaternions given by their vector part, one sample after the
    other: the root whose rotation from the previous sample best matches the mean gyro of the
    two samples (body rates; see the module docstring).

    ``vec`` (N, 3) and ``gyro`` (N, 3) are the IMU messages (new samples only), ``time`` (N,).
    """
    w0 = np.sqrt(np.clip(1.0 - np.sum(vec**2, axis=1), 0.0, 1.0))
    n = len(vec)
    if n < 2:
        return w0

    def cost(prev: np.ndarray, k: int, sign: float) -> float:
        cand = np.append(vec[k], sign * w0[k])
        conj = prev * np.array([-1.0, -1.0, -1.0, 1.0])
        rate = _rotvec(_qmul(conj, cand)) / (time[k] - time[k - 1])
        return float(np.sum((rate - 0.5 * (gyro[k - 1] + gyro[k])) ** 2))

    def track(first: float, upto: int) -> tuple[np.ndarray, float]:
        signs = np.empty(upto)
        signs[0] = first
        total = 0.0
        for k in range(1, upto):
            prev = np.append(vec[k - 1], signs[k - 1] * w0[k - 1])
            plus, minus = cost(prev, k, 1.0), cost(prev, k, -1.0)
            signs[k] = 1.0 if plus <= minus else -1.0
            total += min(plus, minus)
        return signs, total

    head = min(n, FIRST_TRANSITIONS + 1)
    first = min((1.0, -1.0), key=lambda s: track(s, head)[1])
    signs, _ = track(first, n)
    return signs * w0


_ENU_TO_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
_FLU_TO_FRD = np.diag([1.0, -1.0, -1.0])


def euler_ned(quat_enu_flu: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) [rad] in NED/FRD of ENU/FLU quaternions (x, y, z, w), ZYX convention."""
    from scipy.spatial.transform import Rotation

    r = Rotation.from_quat(quat_enu_flu).as_matrix()
    m = _ENU_TO_NED @ r @ _FLU_TO_FRD
    ypr = Rotation.from_matrix(m).as_euler("ZYX")
    return ypr[:, ::-1]


# --------------------------------------------------------------------------- readers


def _copies(columns: list[str]) -> dict[str, str]:
    """Suffixed copy -> original (``a_topic`` or pandas' ``a.1`` of a column ``a``)."""
    out = {}
    names = set(columns)
    for c in columns:
        m = re.fullmatch(r"(.+)\.(\d+)", c)
        if m and m.group(1) in names:
            out[c] = m.group(1)
            continue
        for base in names:
            if c != base and c.startswith(base + "_") and re.fullmatch(r"[A-Za-z0-9_]+", c[len(base) + 1 :]):
                if base not in out or len(base) > len(out[c]):
                    out[c] = base
    return out


def _merge_copies(path: Path, df) -> tuple[object, list[str]]:
    notes = []
    cols = [str(c) for c in df.columns]
    for copy, base in sorted(_copies(cols).items()):
        if copy not in df.columns or base not in df.columns:
            continue
        a = df[base].to_numpy(dtype=float)
        b = df[copy].to_numpy(dtype=float)
        both = np.isfinite(a) & np.isfinite(b)
        if both.any() and not np.array_equal(a[both], b[both]):
            continue  # a different column that happens to share a prefix (delta_roll_airspeed)
        df[base] = np.where(np.isfinite(a), a, b)
        df = df.drop(columns=[copy])
        notes.append(copy)
    return df, notes


def _new_samples(block: np.ndarray) -> np.ndarray:
    """Rows of a topic's columns that hold a new sample: published (finite) and different from
    the previous row (a carried-forward value is a hold)."""
    finite = np.isfinite(block).all(axis=1)
    changed = np.ones(len(block), dtype=bool)
    changed[1:] = np.any(block[1:] != block[:-1], axis=1)
    return finite & changed


def _topics20(path: Path, df, fmt_name: str, time_column: str, unit: str) -> RawLog:
    df, merged = _merge_copies(path, df)
    t, start = time_seconds(path, df[time_column].to_numpy(), unit, time_column)
    groups: dict[str, list[str]] = {}
    text: dict[str, tuple[int, str]] = {}
    for c in df.columns:
        if c == time_column:
            continue
        try:
            df[c] = df[c].astype(float)
        except (ValueError, TypeError):
            text[str(c)] = _first_text(df[c].to_numpy())
            continue
        groups.setdefault(_topic(str(c)), []).append(str(c))
    streams: dict[str, Stream] = {}
    for topic, cols in groups.items():
        block = df[cols].to_numpy(dtype=float)
        rows = _new_samples(block)
        for j, c in enumerate(cols):
            streams[c] = Stream(c, t[rows], block[rows, j], topic)
    imu = streams[_QUAT[0]]
    if len(imu.time) == 0:
        raise ScenarioError(f"{path}: the attitude ({_QUAT[0]}) is never published")
    vec = np.column_stack([streams[c].values for c in _QUAT])
    gyro = np.column_stack([streams[c].values for c in _GYRO])
    w = scalar_part(vec, gyro, imu.time)
    streams["field.orientation.w"] = Stream("field.orientation.w", imu.time, w, "imu")
    _add_attitude(streams, imu.time, np.column_stack([vec, w]), "imu")
    notes = [f"merged {len(merged)} duplicated columns (topic-suffixed copies)"] if merged else []
    return RawLog(path, fmt_name, start, streams, len(t), t, True, tuple(notes), text=text)


def _first_text(col: np.ndarray) -> tuple[int, str]:
    """(row, cell) of a column's first cell that is not a number (row 1: the first data row)."""
    for k, cell in enumerate(col):
        try:
            float(cell)
        except (ValueError, TypeError):
            return k + 1, str(cell)[:40]
    return 0, ""


def _add_attitude(streams: dict[str, Stream], time: np.ndarray, quat: np.ndarray, topic: str) -> None:
    rpy = euler_ned(quat)
    for k, name in enumerate(("attitude.roll", "attitude.pitch", "attitude.yaw")):
        streams[name] = Stream(name, time, rpy[:, k], topic)


def _vfr_hud(path: Path, df, fmt_name: str, time_column: str, unit: str) -> RawLog:
    t, start = time_seconds(path, df[time_column].to_numpy(), unit, time_column)
    streams: dict[str, Stream] = {}
    for c in df.columns:
        if c == time_column:
            continue
        col = df[c]
        if col.dtype == bool or col.dtype == object:
            text = col.astype(str).str.strip().str.lower()
            if set(text.unique()) <= {"true", "false", "nan"}:
                x = np.where(text == "true", 1.0, np.where(text == "false", 0.0, np.nan))
            else:
                continue
        else:
            x = col.to_numpy(dtype=float)
        keep = np.isfinite(x)
        streams[str(c)] = Stream(str(c), t[keep], x[keep], "vfr_hud")
    q = np.column_stack([df[f"orientation_{a}"].to_numpy(dtype=float) for a in "xyzw"])
    ok = np.isfinite(q).all(axis=1)
    if ok.any():
        _add_attitude(streams, t[ok], q[ok] / np.linalg.norm(q[ok], axis=1, keepdims=True), "vfr_hud")
    return RawLog(path, fmt_name, start, streams, len(t), t, True)


def read_alfa(path: Path, fmt_name: str, time_column: str, unit: str) -> RawLog:
    """Read an ALFA CSV of either shape (module docstring).

    Raises
    ------
    ScenarioError
        An empty file, a file of neither shape, bad time stamps.
    """
    import pandas as pd

    try:
        df = pd.read_csv(path, low_memory=False)
    except pd.errors.EmptyDataError:
        raise ScenarioError(f"{path}: the log is empty") from None
    except (pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{path}: not a readable CSV file: {str(exc).splitlines()[0]}") from None
    if len(df) == 0:
        raise ScenarioError(f"{path}: the log is empty (no rows)")
    kind = shape(tuple(str(c) for c in df.columns))
    if kind is None:
        raise ScenarioError(
            f"{path}: not an ALFA CSV (expected '%time' with the imu/data orientation, or 'time' with "
            "the vfr_hud airspeed, throttle and orientation)"
        )
    if time_column not in df.columns:
        raise ScenarioError(f"{path}: no time column '{time_column}' (log format '{fmt_name}')")
    if kind == "topics20hz":
        return _topics20(path, df, fmt_name, time_column, unit)
    return _vfr_hud(path, df, fmt_name, time_column, unit)
