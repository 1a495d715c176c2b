"""The estimator (``est``, a :class:`~rail_adhesion.estimation.estimator.CreepForceEstimator`)
over a whole recorded run at once (offline): inputs formed with numpy, then the
compiled step per sample.

:func:`run` forms over the run what the per-stamp path forms stamp by stamp — the auto-zeroed
readings (:meth:`~rail_adhesion.estimation.calibration.OffsetCalibrator.correct_run`), the track
inputs now and at each predict's mid-chainage (the one track look-up,
:class:`~rail_adhesion.estimation.track_inputs.TrackInputSource`), z − D u, the
pseudo-measurement's schedule — and runs the filter's compiled step over it
(:func:`rail_adhesion.estimation.kalman_kernel.run_stamps`), the step the message path calls once
per stamp; so the numbers and counters are the message path's, bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from rail_adhesion.estimation.model import FY, MZ, N_STATE, PSI, PSID, YD, Y, creepages
from rail_adhesion.estimation.records import BatchEstimate, TrackInputs

__all__ = ["RunInputs", "form_inputs", "run"]


class RunInputs(NamedTuple):
    """What the compiled run needs, over n samples: stamps, chainage, speed (n,); the reading
    blocks (m, message order); auto-zeroed readings (m, n), calibrated flags (n,) and offsets
    (n, zeroed sensors); the inputs now (a_nc, Vκ, d(Vκ)/dt, κ, θ_c), each (n,); the predict's
    inputs (n−1, 3); z − D u (m, n); the pseudo-measurement's schedule and reading (n,) or
    None; Φ̃, Γ̃, Q̃_d of the interval."""

    t: np.ndarray
    chainage: np.ndarray
    speed: np.ndarray
    names: list
    z: np.ndarray
    calibrated: np.ndarray
    offsets: np.ndarray
    now: tuple
    u_mid: np.ndarray
    z_eff: np.ndarray
    due: np.ndarray
    z_pseudo: np.ndarray | None
    discrete: Any


def _arrays(est, t_s, chainage_m, speed_mps, readings, resume: bool = False):
    """The run's stamps, chainage, speed, reading blocks and readings (m, n), checked."""
    if (est.t_s is None) == resume:
        raise ValueError("a batch run needs a freshly reset filter" if not resume else
                         "a continued batch run needs a filter that has run")
    t = np.asarray(t_s, float)
    xc = np.asarray(chainage_m, float)
    v = np.asarray(speed_mps, float)
    names = [s for s in est.sensors if s != "lateral_pseudo"]
    if set(readings) != set(names):
        raise ValueError(f"readings must hold exactly {', '.join(names)}")
    z = np.array([np.asarray(readings[s], float) for s in names])
    n = t.size
    if n < (1 if resume else 2) or not all(a.shape == (n,) for a in (xc, v)) \
            or z.shape != (len(names), n):
        raise ValueError("t_s, chainage_m, speed_mps and every reading need one length")
    if not (np.isfinite(t).all() and np.isfinite(xc).all() and np.isfinite(v).all()
            and np.isfinite(z).all()):
        raise ValueError("a batch run needs finite stamps and readings")
    return t, xc, v, names, z


def _pseudo_schedule(est, t: np.ndarray, kappa: np.ndarray, last: float | None = None):
    """The pseudo-measurement's schedule (the per-stamp clock's rule, from its last reading
    ``last``) and reading."""
    due = np.zeros(t.size, bool)
    if est._pseudo_row < 0:
        return due, None
    period = (1.0 / est._rate["lateral_pseudo"]) * (1.0 - 1e-6)
    for k, tk in enumerate(t.tolist()):
        if last is None or tk - last >= period:
            due[k], last = True, tk
    return due, est.model.pseudo_lateral_m(kappa)


def form_inputs(est, t_s, chainage_m, speed_mps,
                readings: Mapping[str, Any], resume: bool = False) -> RunInputs:
    """:class:`RunInputs` of a run, formed as the per-stamp path forms them stamp by stamp.

    ``resume``: the samples continue the estimator's previous batch run (one part of a run
    streamed in parts): the first predict starts from its last sample, the auto-zero and the
    pseudo-measurement's clock go on from where it left them, and the interval is the one
    the run started with, so the parts give the whole run's numbers."""
    t, xc, v, names, z = _arrays(est, t_s, chainage_m, speed_mps, readings, resume)
    if resume:
        d = getattr(est, "batch_discrete", None)
        if d is None:
            raise ValueError("a continued batch run needs a previous batch run")
        te = np.concatenate([[est.t_s], t])
        xe = np.concatenate([[est._chainage_m], xc])
        ve = np.concatenate([[est._speed_mps], v])
    else:
        te, xe, ve = t, xc, v
        d = est.discrete(float(te[1] - te[0]))
    dt = np.diff(te)
    tol = est.config.dt_relative_tolerance
    if (np.abs(dt - d.dt_s) > tol * d.dt_s).any() or d.dt_s > est.config.max_predict_step_s:
        raise ValueError("a batch run needs a uniform sample interval")
    cal = est.calibration  # the auto-zero depends on the readings only, not on x̂
    z, cal_flags, offset_rows = cal.correct_run(names, z, t, xc, v)
    offsets = offset_rows[[names.index(s) for s in cal.sensors]].T
    now = est.track_inputs.over(xc, v)
    mid = est.track_inputs.over(0.5 * (xe[1:] + xe[:-1]), 0.5 * (ve[1:] + ve[:-1]))
    a_nc, vk, dvk, kappa, cant = now
    z_eff = z.copy()
    for i, s in enumerate(names):
        blk = est.model.blocks[s]
        if blk.cos_cant_input:
            z_eff[i] -= -np.cos(cant) * vk
        elif blk.d.any():
            z_eff[i] -= blk.d[0] * a_nc + blk.d[1] * vk + blk.d[2] * dvk
    due, z_p = _pseudo_schedule(est, t, kappa, est._t_pseudo if resume else None)
    return RunInputs(t, xc, v, names, z, cal_flags, offsets, now, np.stack(mid[:3], axis=1),
                     z_eff, due, z_p, d)


def run(est, t_s, chainage_m, speed_mps,
        readings: Mapping[str, Any], resume: bool = False) -> BatchEstimate:
    """:meth:`CreepForceEstimator.run_batch` (``resume``: :func:`form_inputs`)."""
    if est.config.backend != "numpy":
        raise ValueError("a batch run needs backend numpy (the compiled step)")
    groups = {s: g for g, names in enumerate(est.STAMP_GROUPS) for s in names}
    names = [s for s in est.sensors if s != "lateral_pseudo"]
    if [groups[s] for s in names] != sorted(groups[s] for s in names):
        raise ValueError("a batch run needs the blocks in message order")
    r = form_inputs(est, t_s, chainage_m, speed_mps, readings, resume)
    n = r.t.size
    d, kk = r.discrete, est._kk
    step = kk.Predict(d.phi, d.gamma, d.qd, np.zeros(d.gamma.shape[1]), 1, d.nz)
    out = est.filter.run(step, r.u_mid, [est._index[s] for s in r.names], r.z_eff.T, r.due,
                         r.z_pseudo if r.z_pseudo is not None else np.zeros(n), est._pseudo_row,
                         int(resume))
    est.batch_discrete = d
    state, s_y, s_xl, rate = _finish(est, r, out.x)
    return BatchEstimate(
        t_s=r.t, lateral_force_n=state[:, FY].copy(), yaw_moment_nm=state[:, MZ].copy(),
        force_covariance=out.p_force * est._force_scale_sq, state=state,
        state_variance=out.p_diag[:, :N_STATE] * est._scales_sq, creepage_lateral=s_y,
        creepage_longitudinal_left=s_xl, innovation=out.nu, nis=out.nis,
        sensors=tuple(r.names), calibrated=r.calibrated, offsets=r.offsets,
        offset_sensors=tuple(est.calibration.sensors), force_rate=rate,
        corrected=r.z.T.copy(), inputs_now=r.now, applied=out.applied,
        rejected_updates=out.rejected, covariance_repairs=out.repairs, resets=out.resets,
        reset=out.reset)


def _finish(est, r: RunInputs, xs: np.ndarray) -> tuple:
    """The run's outputs in physical units, as the per-stamp output forms them (state,
    creepages, force rates), and the estimator's clock left where the per-stamp path would."""
    scales = est._scales
    state = xs[:, :N_STATE] * scales[:N_STATE]
    with np.errstate(divide="ignore", invalid="ignore"):
        s_y, s_xl = creepages(est.model, state[:, Y], state[:, YD], state[:, PSI],
                              state[:, PSID], r.speed, r.now[3])
    slow = r.speed < est.config.min_speed_mps
    s_y[slow] = s_xl[slow] = math.nan
    est.t_s = float(r.t[-1])
    est._chainage_m, est._speed_mps = float(r.chainage[-1]), float(r.speed[-1])
    est._inputs = TrackInputs(*(float(a[-1]) for a in r.now), float(r.speed[-1]))
    if r.due.any():
        est._t_pseudo = float(r.t[r.due][-1])
    rate = np.zeros((xs.shape[0], 2))
    for j, ri in enumerate(est._out_rate):
        if ri is not None:
            rate[:, j] = xs[:, ri] * scales[ri]
    return state, s_y, s_xl, rate
