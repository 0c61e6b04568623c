"""Sequential detection on bias-compensated residuals: the FDI unit estimates each flight's
sensor turn-on biases online and tests what they cannot explain.

Why. With the model parameters right, most of what a residual wanders on a manoeuvring
flight comes from the sensors' turn-on biases: a 0.4 A current-sensor bias is a power error
that grows with the throttle, so taring removes it at one operating point and a climb brings
it back. Each bias is a constant of the flight, and its effect on every residual can be
computed: run the bank with the signal shifted by the bias's datasheet 1-sigma (the binding's
``sensors.<channel>.bias_std``) and take the difference. So the residuals are, per frame,

    r_i(k) = c_i + sum_j s_ij(k) b_j + v_i(k)

with ``c_i`` a constant offset (what the tare used to remove), ``b_j`` the biases, ``s_ij``
their computed sensitivities and ``v_i`` noise. A Kalman filter over ``(c, b)`` with the
datasheet prior (a slowly wandering bias, ``bias_tau``, as a Gauss-Markov process) tracks
them from the start of the flight; its normalised innovations ``z_i = e_i / sqrt(S_ii)`` are
what a fault shows in, and a two-sided CUSUM on ``z_i`` (drift ``nu``) detects a change:

    g+ = max(0, g+ + z - nu),   g- = max(0, g- - z - nu),   alarm while max(g+, g-) > h_i.

A residual whose normalised innovation exceeds ``gate`` does not update the filter (a fault
must not be explained away as a bias while it builds up), and at the first alarm the filter
freezes.

Conditions. Turbulence raises every residual's noise. The measurement noise of residual ``i``
is its calibrated variance ``R_i`` scaled by the square of its current high-frequency level
over the calibrated one (the running median over ``noise_window`` seconds of its within-frame
spread, which a step fault barely moves), so a calm flight is not judged by a band sized for
moderate turbulence and the false-alarm rate holds in each.

Frames. Residuals and sensitivities are averaged over frames of ``1 / rate`` seconds (a frame
is known at its last sample); angles are wrapped and averaged circularly.

Thresholds are set for a false-alarm rate per flight hour (:mod:`testbed.run.calibrate.extremes`).

References
----------
M. Basseville and I. V. Nikiforov, *Detection of Abrupt Changes: Theory and Application*,
Prentice Hall, 1993 (CUSUM on the innovations of a Kalman filter, ch. 2 and 7).
F. Gustafsson, *Adaptive Filtering and Change Detection*, Wiley, 2000 (whitening by a
Kalman filter, the normalised innovation, change detection on it).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from fdi.noise import ARModel, fit_ar

from ..unit import BiasState, FdiUnit


@dataclass(frozen=True)
class Frames:
    """A flight reduced to detection frames (see the module docstring)."""

    time: np.ndarray  #: time of each frame's last sample [s]
    residuals: dict[str, np.ndarray]  #: raw residual per frame (angles circularly averaged)
    spread: dict[str, np.ndarray]  #: within-frame standard deviation of each residual
    sensitivity: dict[str, dict[str, np.ndarray]]  #: residual -> bias variable -> per frame
    samples: int  #: log samples per frame


def _frame(x: np.ndarray, k: int, angle: bool) -> tuple[np.ndarray, np.ndarray]:
    n = len(x) // k
    blocks = x[: n * k].reshape(n, k)
    with np.errstate(all="ignore"):
        if angle:
            z = np.exp(1j * blocks)
            finite = np.isfinite(blocks)
            zm = np.where(finite, z, 0).sum(1) / np.maximum(finite.sum(1), 1)
            mean = np.where(finite.any(1), np.angle(zm), np.nan)
            dev = np.angle(z * np.exp(-1j * mean[:, None]))
        else:
            mean = np.nanmean(blocks, axis=1) if np.isnan(blocks).any() else blocks.mean(1)
            dev = blocks - mean[:, None]
        spread = np.sqrt(np.nanmean(dev**2, axis=1)) if np.isnan(dev).any() else np.sqrt((dev**2).mean(1))
    return mean, spread


def frames(
    unit: FdiUnit,
    time: np.ndarray,
    signals: Mapping[str, np.ndarray],
    rate: float,
    *,
    initial_fit: float = 0.0,
) -> Frames:
    """The frames of one flight: the bank's raw residuals and their bias sensitivities.

    One bank run for the residuals and one per bias (its signal shifted by the bias's 1-sigma).
    With ``initial_fit`` [s] every run starts from the initial states fitted to the flight's
    first seconds (:func:`fdi.numeric.initial.fit_initial_states`).
    """
    t = np.asarray(time, dtype=float)
    dt = float(t[1] - t[0]) if len(t) > 1 else 1.0
    k = max(1, round(1.0 / (rate * dt)))
    angles = unit.angle_residuals
    bank = unit.bank
    if initial_fit > 0 and bank.state_order and len(t) > 1:
        from fdi.numeric.initial import fit_initial_states

        # the flight is evaluated from the states fitted to its first seconds (fitting the
        # sensor biases there as well was measured worse: 22 biases are not told apart in a
        # few seconds of straight flight; the filter estimates them)
        fit = fit_initial_states(bank, t, signals, until=float(t[0]) + initial_fit, angles=angles)
        bank = fit.bank(bank)
    base = bank.run(t, signals).residuals
    res: dict[str, np.ndarray] = {}
    spread: dict[str, np.ndarray] = {}
    for n in unit.names:
        x = np.asarray(base[n], dtype=float)
        if n in angles:
            x = np.angle(np.exp(1j * x))
        res[n], spread[n] = _frame(x, k, n in angles)
    sens: dict[str, dict[str, np.ndarray]] = {n: {} for n in unit.names}
    for b in unit.biases:
        shifted = bank.run(t, {**signals, b.variable: np.asarray(signals[b.variable]) + b.std}).residuals
        for n in unit.names:
            d = np.asarray(shifted[n], dtype=float) - np.asarray(base[n], dtype=float)
            if n in angles:
                d = np.angle(np.exp(1j * d))
            d = d / b.std
            if not np.any(np.abs(d[np.isfinite(d)]) > 0):
                continue
            sens[n][b.variable], _ = _frame(d, k, False)
    n_frames = len(t) // k
    ft = t[k - 1 :: k][:n_frames]
    return Frames(time=ft, residuals=res, spread=spread, sensitivity=sens, samples=k)


@dataclass(frozen=True)
class TrackerCalibration:
    """What the filter needs from fault-free flights: each residual's noise variance and
    high-frequency level, and the offset prior."""

    residuals: tuple[str, ...]  #: residuals used as measurements
    noise_var: dict[str, float]  #: R_i per frame, at the calibrated high-frequency level
    spread: dict[str, float]  #: calibrated within-frame spread (median)
    offset_std: dict[str, float]  #: prior std of each residual's constant offset
    ar: dict[str, ARModel] = field(default_factory=dict)  #: noise model of each normalised innovation


@dataclass
class TrackerRun:
    """The filter over one flight: normalised innovations and the CUSUM statistics."""

    time: np.ndarray
    z: dict[str, np.ndarray]  #: normalised innovation per frame (NaN when not a measurement)
    w: dict[str, np.ndarray]  #: ``z`` whitened by its AR model (what the CUSUM tests)
    innovation: dict[str, np.ndarray]
    g: dict[str, np.ndarray]  #: max(g+, g-) per frame (0 before detection starts)
    biases: dict[str, np.ndarray]  #: bias estimate per frame, by variable
    frozen_at: float | None = None  #: time the filter froze (first alarm)
    alarms: dict[str, np.ndarray] = field(default_factory=dict)  #: per frame, when thresholds given


def track(
    fr: Frames,
    cal: TrackerCalibration,
    biases: Sequence[BiasState],
    *,
    settling: float,
    live_from: float,
    drift: float,
    thresholds: Mapping[str, float] | None = None,
    noise_window: float = 10.0,
    adapt: bool = True,
    gate: float = 3.0,
) -> TrackerRun:
    """Run the bias filter and the CUSUM tests over one flight's frames.

    With ``thresholds`` (residual -> h) the filter freezes at the first alarm and
    ``alarms`` holds each residual's alarm per frame; without, it never freezes (calibration).
    """
    names = [n for n in cal.residuals if n in fr.residuals]
    bnames = [b.variable for b in biases]
    nr, nb = len(names), len(bnames)
    ns = nr + nb
    nf = len(fr.time)
    x = np.zeros(ns)
    P = np.diag([cal.offset_std[n] ** 2 for n in names] + [b.std**2 for b in biases])
    dtf = float(fr.time[1] - fr.time[0]) if nf > 1 else 1.0
    q = np.zeros(ns)
    for j, b in enumerate(biases):
        if b.tau:
            q[nr + j] = b.std**2 * (1.0 - math.exp(-2.0 * dtf / b.tau))
    R0 = np.array([cal.noise_var[n] for n in names])
    hf0 = np.array([cal.spread[n] for n in names])
    y_all = np.array([fr.residuals[n] for n in names]) if nr else np.zeros((0, nf))
    sp_all = np.array([fr.spread[n] for n in names]) if nr else np.zeros((0, nf))
    H_all = np.zeros((nf, nr, ns))
    for i, n in enumerate(names):
        H_all[:, i, i] = 1.0
        for j, v in enumerate(bnames):
            s = fr.sensitivity.get(n, {}).get(v)
            if s is not None:
                H_all[:, i, nr + j] = np.nan_to_num(s)
    w = max(1, round(noise_window / dtf))
    z_out = np.full((nr, nf), np.nan)
    w_out = np.full((nr, nf), np.nan)
    p_max = max((cal.ar[n].order for n in names if n in cal.ar), default=0)
    ar_a = np.zeros((nr, p_max))
    ar_mean = np.zeros(nr)
    ar_sigma = np.ones(nr)
    for i, n in enumerate(names):
        if n in cal.ar:
            m = cal.ar[n]
            ar_a[i, : m.order] = m.coefficients
            ar_mean[i], ar_sigma[i] = m.mean, m.sigma
    ar_hist = np.zeros((nr, p_max))  # past demeaned z, most recent first (0: no history)
    e_out = np.full((nr, nf), np.nan)
    g_out = np.zeros((nr, nf))
    b_out = np.zeros((nb, nf))
    alarm_out = np.zeros((nr, nf), dtype=bool)
    gp = np.zeros(nr)
    gm = np.zeros(nr)
    frozen = False
    frozen_at: float | None = None
    h = np.array([thresholds.get(n, math.inf) for n in names]) if thresholds is not None else None
    history: list[np.ndarray] = []
    for k in range(nf):
        t = float(fr.time[k])
        if t < settling:
            continue
        P = P + np.diag(q)
        y = y_all[:, k]
        Hk = H_all[k]
        history.append(sp_all[:, k])
        if len(history) > w:
            history.pop(0)
        if adapt:
            level = np.nanmedian(np.array(history), axis=0)
            scale = np.where(
                np.isfinite(level) & (hf0 > 0),
                np.maximum(1.0, (level / np.where(hf0 > 0, hf0, 1.0)) ** 2),
                1.0,
            )
        else:
            scale = np.ones(nr)
        Rk = R0 * scale
        ok = np.isfinite(y)
        if not ok.any():
            continue
        Ho = Hk[ok]
        e = y[ok] - Ho @ x
        S = Ho @ P @ Ho.T + np.diag(Rk[ok])
        sd = np.sqrt(np.diag(S))
        z = e / sd
        idx = np.flatnonzero(ok)
        z_out[idx, k] = z
        e_out[idx, k] = e
        zd = np.full(nr, np.nan)
        zd[idx] = z - ar_mean[idx]
        wk = (zd - (ar_a * ar_hist).sum(1)) / ar_sigma
        if p_max:
            ar_hist = np.roll(ar_hist, 1, axis=1)
            ar_hist[:, 0] = zd
            ar_hist[~np.isfinite(zd)] = 0.0  # a gap restarts the recursion
        w_out[idx, k] = wk[idx]
        if t >= live_from:
            zz = np.zeros(nr)
            zz[idx] = wk[idx]
            gp = np.maximum(0.0, gp + zz - drift)
            gm = np.maximum(0.0, gm - zz - drift)
            g_out[:, k] = np.maximum(gp, gm)
            if h is not None:
                alarm_out[:, k] = g_out[:, k] > h
                if not frozen and alarm_out[:, k].any():
                    frozen, frozen_at = True, t
        use = np.abs(z) <= gate  # a residual far outside its prediction may be a fault: it does not update
        if not frozen and use.any():
            # Kalman update with the gated rows (Joseph form keeps P symmetric and positive)
            Hu, eu, Ru = Ho[use], e[use], np.diag(Rk[ok][use])
            Su = Hu @ P @ Hu.T + Ru
            K = np.linalg.solve(Su, Hu @ P).T
            x = x + K @ eu
            A = np.eye(ns) - K @ Hu
            P = A @ P @ A.T + K @ Ru @ K.T
        b_out[:, k] = x[nr:]
    return TrackerRun(
        time=fr.time,
        z={n: z_out[i] for i, n in enumerate(names)},
        w={n: w_out[i] for i, n in enumerate(names)},
        innovation={n: e_out[i] for i, n in enumerate(names)},
        g={n: g_out[i] for i, n in enumerate(names)},
        biases={v: b_out[j] for j, v in enumerate(bnames)},
        frozen_at=frozen_at,
        alarms={n: alarm_out[i] for i, n in enumerate(names)} if h is not None else {},
    )


def _robust_var(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    if len(x) < 4:
        return math.nan
    mad = float(np.median(np.abs(x - np.median(x))))
    return (1.4826 * mad) ** 2 if mad > 0 else float(np.var(x))


def calibrate_tracker(
    flights: Sequence[Frames],
    biases: Sequence[BiasState],
    *,
    settling: float,
    live_from: float,
    exclude: Sequence[str] = (),
    passes: int = 2,
) -> TrackerCalibration:
    """Each residual's frame noise, high-frequency level and offset prior, from fault-free
    flights: the noise is first the variance of the frame-to-frame changes, then, ``passes``
    times, what the filter's innovations leave after its own uncertainty."""
    names = [n for n in flights[0].residuals if n not in set(exclude)]
    usable = []
    noise: dict[str, float] = {}
    spread: dict[str, float] = {}
    offset: dict[str, float] = {}
    for n in names:
        ys = [f.residuals[n][f.time >= settling] for f in flights]
        y = np.concatenate(ys) if ys else np.zeros(0)
        if len(y) < 8 or np.isfinite(y).mean() < 0.99:
            continue
        d = np.concatenate([np.diff(v) for v in ys])
        r0 = _robust_var(d) / 2.0
        sp = float(np.nanmedian(np.concatenate([f.spread[n][f.time >= settling] for f in flights])))
        if not (math.isfinite(r0) and r0 > 0):
            continue
        usable.append(n)
        noise[n] = r0
        spread[n] = sp if math.isfinite(sp) and sp > 0 else 0.0
        offset[n] = 10.0 * math.sqrt(max(_robust_var(y), r0))
    cal = TrackerCalibration(tuple(usable), noise, spread, offset)
    for _ in range(passes):
        inns: dict[str, list[np.ndarray]] = {n: [] for n in usable}
        for f in flights:
            run = track(f, cal, biases, settling=settling, live_from=live_from, drift=0.0, adapt=False)
            for n in usable:
                inns[n].append(run.innovation[n][f.time >= live_from])
        new = {}
        for n in usable:
            v = _robust_var(np.concatenate(inns[n]))
            new[n] = v if math.isfinite(v) and v > 0 else noise[n]
        cal = TrackerCalibration(tuple(usable), new, spread, offset)
    return cal


def whiten_tracker(
    flights: Sequence[Frames],
    cal: TrackerCalibration,
    biases: Sequence[BiasState],
    *,
    settling: float,
    live_from: float,
    max_order: int,
    noise_window: float = 10.0,
    adapt: bool = True,
    gate: float = 3.0,
) -> TrackerCalibration:
    """The tracker with an AR noise model (order by BIC, up to ``max_order``) of each
    residual's normalised innovation, fitted on fault-free flights (:func:`fdi.noise.fit_ar`)."""
    zs: dict[str, list[np.ndarray]] = {n: [] for n in cal.residuals}
    for f in flights:
        run = track(
            f,
            cal,
            biases,
            settling=settling,
            live_from=live_from,
            drift=0.0,
            noise_window=noise_window,
            adapt=adapt,
            gate=gate,
        )
        for n in cal.residuals:
            zs[n].append(run.z[n][f.time >= live_from])
    ar = {n: fit_ar(zs[n], max_order=max_order) for n in cal.residuals}
    return replace(cal, ar=ar)
