"""The detector's window arithmetic compiled: every window of a part classified in one call
(docs/detection.md §8).

:meth:`rail_adhesion.detection.classify.WindowClassifier.classify` is the readable form, one
window at a time in named steps (slope fits, preset ratios, response bank, friction limit,
flange evidence, posterior); this module computes the same quantities with numba for many
windows at once, which is what the detector runs (stream, parts and whole run alike, so they
still give the same numbers). The operations are those of the readable form in the same order;
sums and dot products are plain loops here where numpy sums pairwise and BLAS in blocks, so the
two agree to rounding (tests/test_window_kernel.py holds them equal, class for class). What
depends on the track (κ and a_nc at the bin centres) and the creep-only curving limits per
preset (a cached table per speed) are evaluated in Python, vectorised over the part, and handed
in.

Constants go in as one float64 array (:data:`PARAMETER_NAMES` order), the presets as a (4, 5)
array [k_A, k_S, μ0, A, B] in CONDITIONS order; ``cache=True`` keeps the machine code between
processes.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from rail_adhesion.detection.bins import LL, NIS
from rail_adhesion.detection.evidence import BANK_DOF
from rail_adhesion.detection.outputs import (
    LOW_CODES,
    NORMAL_CODE,
    AdhesionState,
    WindowResult,
)
from rail_adhesion.physics.contact import _EPS_CAP, _FLOAT_MAX, _S_CAP, CONDITIONS

__all__ = ["BIN_ROWS", "PARAMETER_NAMES", "CompiledWindows", "Cover", "classify_many",
           "window_cover"]

#: Order of the ``prm`` array.
PARAMETER_NAMES = (
    "bin_length_m", "min_window_coverage", "window_bins", "min_speed_mps",
    "flange_window_fraction", "use_response_bank", "response_min_coverage",
    "response_correlation_time_s", "response_flange_nis_ratio", "response_max_nis_ratio",
    "response_split_low", "longitudinal_min_curvature_per_m", "flange_clearance_fraction",
    "slope_ratio_model_std_longitudinal", "slope_ratio_model_std_lateral", "min_bins_per_fit",
    "min_rms_creepage", "fit_intercept", "min_fit_r2", "creepage_noise_correction",
    "min_signal_fraction", "max_model_distance_sigma", "saturation_check",
    "saturation_quantile", "saturation_margin", "flange_evidence_factor",
    "normal_min_dry_wet_share", "cov_scale", "n_eff_scale", "tangent_flange_evidence_factor",
    "flange_friction_allowance", "hard_flange_nis_ratio", "hard_flange_evidence_factor",
    "flange_tread_min_share", "flange_tread_evidence_factor", "hard_flange_tread_limit",
    "fit_pair_weight_without_bank", "response_min_speed_mps",
    # the vehicle
    "half_spacing_m", "f11_n", "f22_n", "c11", "c22", "eps_factor", "rolling_radius_m",
    "conicity", "flange_clearance_m", "wheel_load_n",
)
(_BL, _MIN_COV, _WB, _MIN_V, _FL_FRAC, _USE_BANK, _BANK_COV, _BANK_TAU, _BANK_FL_NIS,
 _BANK_MAX_NIS, _SPLIT_LOW, _LONG_CURV, _FL_CLEAR_FRAC, _STD_X, _STD_Y, _MIN_BINS, _MIN_RMS,
 _INTERCEPT, _MIN_R2, _NOISE_CORR, _MIN_SIGNAL, _MAX_DIST, _SAT, _SAT_Q, _SAT_MARGIN,
 _FL_FACTOR, _NORMAL_SHARE, _COV_SCALE, _NEFF_SCALE, _TANGENT_FL_FACTOR, _FL_FRICTION, _HARD_NIS,
 _HARD_FACTOR, _TREAD_SHARE, _TREAD_FACTOR, _TREAD_LIMIT, _PAIR_WEIGHT, _BANK_MIN_V,
 _A,
 _F11, _F22,
 _C11, _C22, _EPS_F, _R0, _LAMBDA, _CLEARANCE, _Q) = range(len(PARAMETER_NAMES))

#: Bin columns, the rows of the ``bins`` array.
BIN_ROWS = ("n", "t_first", "t_last", "x_first", "x_last", "f_y", "m_z", "s_y", "s_x",
            "var_f", "var_m", "hint", "n_bank", *LL, *NIS)
(_N, _T0, _T1, _X0, _X1, _FY, _MZ, _SY, _SX, _VF, _VM, _HINT, _NBANK) = range(13)
_LL0, _NIS0 = 13, 17
_LOW, _VERY_LOW = LOW_CODES

#: Columns of a window's result row.
(_STATUS, _EXC, _RY, _RX, _FLANGE, _P0, _CLS, _REPORTED, _CONF, _UTIL) = (
    0, 1, 2, 3, 4, 5, 9, 10, 11, 12)
N_OUT = 13
UNKNOWN_WITH_FITS, DECIDED = 1.0, 2.0  # status column (else NaN: not classified)

_jit = numba.njit(cache=True, nogil=True)


@_jit
def window_cover(bins, lo, hi, prm):
    """Per window [lo, hi) of bin positions: (stamp, speed, whether it can be classified),
    :meth:`WindowClassifier.classify`'s first steps (coverage, window speed)."""
    nw = lo.size
    stamp = np.full(nw, np.nan)
    speed = np.full(nw, np.nan)
    usable = np.zeros(nw, np.bool_)
    finite = np.zeros(bins.shape[1], np.bool_)
    for j in range(bins.shape[1]):
        finite[j] = (np.isfinite(bins[_SY, j]) and np.isfinite(bins[_SX, j])
                     and np.isfinite(bins[_FY, j]) and np.isfinite(bins[_MZ, j]))
    for w in range(nw):
        if hi[w] <= lo[w]:
            continue
        count = 0
        t_hi, tc_lo, tc_hi, xc_lo, xc_hi = -np.inf, np.inf, -np.inf, np.inf, -np.inf
        for j in range(lo[w], hi[w]):
            t_hi = max(t_hi, bins[_T1, j])
            if finite[j]:
                count += 1
                tc_lo, tc_hi = min(tc_lo, bins[_T0, j]), max(tc_hi, bins[_T1, j])
                xc_lo, xc_hi = min(xc_lo, bins[_X0, j]), max(xc_hi, bins[_X1, j])
        stamp[w] = t_hi
        if count == 0 or count < prm[_MIN_COV] * prm[_WB]:
            continue
        dt = tc_hi - tc_lo
        speed[w] = (xc_hi - xc_lo) / dt if dt > 0 else np.nan
        usable[w] = speed[w] >= prm[_MIN_V]
    return stamp, speed, usable, finite


@_jit
def _mean(a):
    total = 0.0
    for v in a:
        total += v
    return total / a.size


@_jit
def _nanmean(a):
    """Mean of the non-NaN values (:func:`rail_adhesion.detection.stats.nanmean`)."""
    total, count = 0.0, 0
    for v in a:
        if not np.isnan(v):
            total += v
            count += 1
    return total / count


@_jit
def _dot(a, b):
    total = 0.0
    for i in range(a.size):
        total += a[i] * b[i]
    return total


@_jit
def _slope(force, creep, intercept):
    """:func:`rail_adhesion.detection.evidence._fit`: (b, residuals, Σŝ², R²)."""
    if intercept:
        f = force - _mean(force)
        s = creep - _mean(creep)
    else:
        f, s = force, creep
    sxx = _dot(s, s)
    sff = _dot(f, f)
    if sxx <= 0.0:
        return np.nan, force * np.nan, 0.0, 0.0
    fs = _dot(f, s)
    b = fs / sxx
    r2 = fs * fs / (sff * sxx) if sff > 0 else 0.0
    return b, f - b * s, sxx, r2


@_jit
def _fit(force, creep, scale, var, floor, prm):
    """:func:`rail_adhesion.detection.evidence.fit_slope` on the bins given: (found, ok,
    mean square creepage, ratio, σ); found is False below ``min_bins_per_fit``."""
    n = force.size
    if n < prm[_MIN_BINS]:
        return False, False, np.nan, np.nan, np.nan
    ms = _mean(creep * creep)
    if math.sqrt(ms) < prm[_MIN_RMS]:
        return True, False, ms, np.nan, np.nan
    intercept = prm[_INTERCEPT] != 0.0
    b, resid, sxx, r2 = _slope(force, creep, intercept)
    dof = max(n - (2 if intercept else 1), 1)
    res_var = _dot(resid, resid) / dof
    cov_var = _nanmean(var) * prm[_COV_SCALE] if np.isfinite(var).any() else 0.0
    n_eff = max(n * prm[_NEFF_SCALE], 1.0)
    big = res_var if not (cov_var > res_var) else cov_var  # Python's max(res_var, cov_var)
    se_force = math.sqrt(big * n / n_eff / sxx) if sxx > 0 else np.inf
    gain = 1.0
    fit_ok = r2 >= prm[_MIN_R2]
    if prm[_NOISE_CORR] != 0.0:
        noise_ss = np.inf
        if n > 2:
            d2 = 0.0
            for i in range(n - 1):
                d2 += (creep[i + 1] - creep[i]) ** 2
            noise_ss = 0.5 * (d2 / (n - 1)) * n
        frac = 1.0 - noise_ss / sxx if sxx > 0 else 0.0
        fit_ok = frac >= prm[_MIN_SIGNAL]
        gain = 1.0 / frac if frac > 0 else np.nan
    ratio = b / scale * gain
    se = se_force / abs(scale) * gain
    ok = fit_ok and np.isfinite(ratio) and ratio > 0.0
    return True, ok, ms, ratio, math.hypot(se, floor)


@_jit
def _wheel_force(cx, cy, q, speed, preset, prm):
    """:func:`rail_adhesion.physics.contact.polach_force` on one wheel: (F_x, F_y)."""
    s = min(math.hypot(cx, cy), _FLOAT_MAX)
    s_safe = s + (1.0 if s == 0.0 else 0.0)
    u_x, u_y = cx / s_safe, cy / s_safe
    q = max(q, 0.0)
    s_c = min(s, _S_CAP)
    k_a, k_s, mu0, a_ratio, b_spm = preset[0], preset[1], preset[2], preset[3], preset[4]
    w = abs(abs(speed) * s)
    mu = mu0 if b_spm == 0.0 else mu0 * ((1.0 - a_ratio) * math.exp(-b_spm * w) + a_ratio)
    c_jj = math.hypot(prm[_C11] * u_x, prm[_C22] * u_y)
    q_mu = q * mu
    eps = min(prm[_EPS_F] * c_jj * s_c / (q_mu + (1.0 if q_mu == 0.0 else 0.0)), _EPS_CAP)
    x_a = k_a * eps
    g = x_a / (1.0 + x_a * x_a) + math.atan(k_s * eps)
    magnitude = (2.0 / math.pi) * q_mu * g
    return -magnitude * u_x, -magnitude * u_y


@_jit
def _predicted(sy, sx, speed, presets, prm, lateral):
    """:func:`rail_adhesion.detection.evidence.predicted_slope_ratios` per preset, the lateral
    (r_y) or the longitudinal (r_x) one."""
    n, k = sy.size, presets.shape[0]
    out = np.empty(k)
    intercept = prm[_INTERCEPT] != 0.0
    for c in range(k):
        f = np.empty(n)
        for i in range(n):
            fx_l, fy_l = _wheel_force(sx[i], sy[i], prm[_Q], speed, presets[c], prm)
            fx_r, fy_r = _wheel_force(-sx[i], sy[i], prm[_Q], speed, presets[c], prm)
            f[i] = fy_l + fy_r if lateral else fx_r - fx_l
        if lateral:
            out[c] = -_slope(f, sy, intercept)[0] / (2.0 * prm[_F22])
        else:
            out[c] = _slope(f, sx, intercept)[0] / (2.0 * prm[_F11])
    return out


@_jit
def _quantile(values, q):
    """:func:`rail_adhesion.detection.stats.quantile_linear`."""
    v = np.sort(values)
    n = v.size
    virtual = (n - 1) * q
    lo = min(max(math.floor(virtual), 0), n - 1)
    a, b = v[lo], v[min(lo + 1, n - 1)]
    gamma = virtual - lo if virtual < n - 1 else 0.0
    diff = b - a
    return b - diff * (1.0 - gamma) if gamma >= 0.5 else a + diff * gamma


@_jit
def _log_norm_cdf(z):
    return max(math.log(max(0.5 * math.erfc(-z / math.sqrt(2.0)), 1e-300)), math.log(1e-12))


@_jit
def _wheel_forces(fy, mz, flange, prm):
    """Per-bin wheel force of :func:`~rail_adhesion.detection.evidence.wheel_force_statistic_n`."""
    a = prm[_A]
    n = fy.size
    wheel = np.empty(n)
    for i in range(n):
        wx = mz[i] / (2.0 * a)
        wheel[i] = abs(wx) if flange else math.hypot(wx, 0.5 * fy[i])
    return wheel


@_jit
def _friction(fy, mz, var_m, flange, hard, presets, prm):
    """:func:`rail_adhesion.detection.evidence.friction_limit_loglik`."""
    a = prm[_A]
    n = fy.size
    wheel = _wheel_forces(fy, mz, flange, prm)
    f_stat = _quantile(wheel, prm[_SAT_Q])
    if np.isfinite(var_m).any():
        noise = math.sqrt(_nanmean(var_m) * prm[_COV_SCALE]) / (2.0 * a)
    else:
        n_eff = max(n * prm[_NEFF_SCALE], 1.0)
        spread = 0.0
        if n > 1:
            centre = _mean(wheel)
            spread = math.sqrt(_dot(wheel - centre, wheel - centre) / (n - 1))
        noise = spread / math.sqrt(n_eff)
    sig = math.sqrt(noise**2 + 1e-6 * f_stat**2) + 1e-9
    extra = prm[_FL_FRICTION] * prm[_Q] if hard else 0.0
    out = np.empty(presets.shape[0])
    for c in range(presets.shape[0]):
        out[c] = _log_norm_cdf((presets[c, 2] * prm[_Q] * (1.0 + prm[_SAT_MARGIN]) + extra
                                - f_stat) / sig)
    if hard and prm[_TREAD_LIMIT] != 0.0:  # the tread between the impacts (evidence.py)
        tread = _quantile(_wheel_forces(fy, mz, False, prm), 0.5)
        sig_t = math.sqrt(noise**2 + 1e-6 * tread**2) + 1e-9
        for c in range(presets.shape[0]):
            out[c] += _log_norm_cdf((presets[c, 2] * prm[_Q] * (1.0 + prm[_SAT_MARGIN])
                                     - tread) / sig_t)
    return out


@_jit
def _bank(bins, pos, prm):
    """:func:`~rail_adhesion.detection.evidence.response_stats`, then ``response_misfit`` and
    ``response_evidence``: (misfit, hard flange, usable, tempered log-likelihoods)."""
    evidence = np.zeros(4)
    if prm[_USE_BANK] == 0.0:
        return False, False, False, evidence
    n, n_bank, t_lo, t_hi = 0.0, 0.0, np.inf, -np.inf
    ll, nis = np.zeros(4), np.zeros(4)
    for j in pos:
        n += bins[_N, j]
        n_bank += bins[_NBANK, j]
        t_lo, t_hi = min(t_lo, bins[_T0, j]), max(t_hi, bins[_T1, j])
        for h in range(4):
            ll[h] += bins[_LL0 + h, j]
            nis[h] += bins[_NIS0 + h, j]
    if n_bank <= 0 or n_bank < prm[_BANK_COV] * n:
        return False, False, False, evidence
    span = t_hi - t_lo
    dt = span / (n - 1.0) if n > 1 and span > 0 else 0.0
    weight = min(1.0, dt / prm[_BANK_TAU])
    best_nis = np.min(nis / n_bank)
    misfit = best_nis > prm[_BANK_FL_NIS] * BANK_DOF
    hard = best_nis > prm[_HARD_NIS] * BANK_DOF
    if best_nis > prm[_BANK_MAX_NIS] * BANK_DOF:
        return misfit, hard, False, evidence
    normal = max(ll[0], ll[1])
    evidence[0] = normal
    evidence[1] = normal
    if prm[_SPLIT_LOW] != 0.0:
        evidence[2] = ll[2]
        evidence[3] = ll[3]
    else:
        evidence[2] = evidence[3] = max(ll[2], ll[3])
    return misfit, hard, True, weight * (evidence - evidence.max())


# one window's decision kept in one function, so that its branches read as classify.py's
# long kernel: the readable form's steps in their order, side by side with classify.py
@_jit
def _classify_one(bins, pos, kappa, a_nc, speed, limits, presets, prior, prm, scale, offset,
                  out):
    """One window over its covered bins ``pos`` (``kappa``, ``a_nc`` at their centres), the
    presets' slopes predicted at the creep-coefficient scale ``scale``, the bank's {Low, Very
    Low} lowered by ``offset``: the result row ``out`` (:data:`N_OUT` columns)."""
    fy, mz, sy, sx = bins[_FY, pos], bins[_MZ, pos], bins[_SY, pos], bins[_SX, pos]
    hint = bins[_HINT, pos] != 0.0
    m_y = np.logical_not(hint)
    nb = pos.size
    a_nc_mean = _mean(a_nc)
    flange = (_mean(hint.astype(np.float64)) >= prm[_FL_FRAC]) if nb else False
    misfit, hard, bank_ok, bank = _bank(bins, pos, prm)
    flange = flange or misfit
    bank_ok = bank_ok and speed >= prm[_BANK_MIN_V]  # classify.py: slower, no bank evidence
    if bank_ok and offset > 0.0:  # evidence.shift_bank_pairs
        bank[2:4] -= offset
        bank = bank - bank.max()
    use_x = _mean(np.abs(kappa)) >= prm[_LONG_CURV]
    has_x = has_y = False
    rx = sig_x = ry = sig_y = np.nan
    if use_x:
        found, ok, _, ratio, sig = _fit(mz, sx, 2.0 * prm[_A] * prm[_F11], bins[_VM, pos],
                                        prm[_STD_X], prm)
        if found and ok:
            y_qs = prm[_R0] * (prm[_A] * _mean(kappa) - _mean(sx)) / prm[_LAMBDA]
            if abs(y_qs) >= prm[_FL_CLEAR_FRAC] * prm[_CLEARANCE]:
                flange = True
            has_x, rx, sig_x = True, ratio, sig
    if not flange and m_y.sum() >= prm[_MIN_BINS]:
        found, ok, _, ratio, sig = _fit(fy[m_y], sy[m_y], -2.0 * prm[_F22], bins[_VF, pos][m_y],
                                        prm[_STD_Y], prm)
        if found and ok:
            has_y, ry, sig_y = True, ratio, sig
    excitation = _mean(sy * sy) + (_mean(sx * sx) if use_x else 0.0)
    out[_EXC] = excitation
    if not has_x and not has_y and not bank_ok and not flange:
        _unknown(out, ry, rx, flange)
        return
    k = presets.shape[0]
    # classify.py: the scaled contact's ratio is scale × the nominal one at scale × ŝ
    pred_y = (scale * _predicted(scale * sy[m_y], scale * sx[m_y], speed, presets, prm, True)
              if has_y else np.zeros(k))
    pred_x = (scale * _predicted(scale * sy, scale * sx, speed, presets, prm, False)
              if has_x else np.zeros(k))
    log_prior = np.log(prior + 1e-300)
    if has_x and has_y:   # flange (c): the two channels disagree about curving creep-only
        bx = np.argmax(-0.5 * ((rx - pred_x) / sig_x) ** 2 + log_prior)
        by = np.argmax(-0.5 * ((ry - pred_y) / sig_y) ** 2 + log_prior)
        if limits[bx] < abs(a_nc_mean) <= limits[by]:
            flange, has_y, ry = True, False, np.nan
    ll = np.zeros(k)
    z2 = np.zeros(k)
    n_fits = 0
    if has_x:
        ll += -0.5 * ((rx - pred_x) / sig_x) ** 2
        z2 += ((rx - pred_x) / sig_x) ** 2
        n_fits += 1
    if has_y:
        ll += -0.5 * ((ry - pred_y) / sig_y) ** 2
        z2 += ((ry - pred_y) / sig_y) ** 2
        n_fits += 1
    if n_fits and math.sqrt(z2.min() / n_fits) > prm[_MAX_DIST]:
        if not bank_ok:
            _unknown(out, ry, rx, flange)
            return
        ll = np.zeros(k)
    if bank_ok:   # combine_with_response: the bank decides between the pairs
        ll[0:2] -= ll[0:2].max()
        ll[2:4] -= ll[2:4].max()
        ll = ll + bank
    elif n_fits:  # fits_without_bank: their split between the pairs weighted
        m_dw, m_low = ll[0:2].max(), ll[2:4].max()
        top = max(m_dw, m_low)
        ll[0:2] = (ll[0:2] - m_dw) + prm[_PAIR_WEIGHT] * (m_dw - top)
        ll[2:4] = (ll[2:4] - m_low) + prm[_PAIR_WEIGHT] * (m_low - top)
    if prm[_SAT] != 0.0:
        ll = ll + _friction(fy, mz, bins[_VM, pos], flange, hard, presets, prm)
    k_hard = prm[_HARD_FACTOR]
    if hard:   # thrown onto the flange: the nearly free wheelset of a Low contact
        for c in range(k):
            if c != _LOW and c != _VERY_LOW:
                ll[c] += math.log(k_hard)
    elif flange:
        n_creep = 0
        for c in range(k):
            if limits[c] >= abs(a_nc_mean):
                n_creep += 1
        if 0 < n_creep < k:
            for c in range(k):
                if limits[c] >= abs(a_nc_mean):
                    ll[c] += math.log(prm[_FL_FACTOR])
        elif not use_x and n_creep == k:  # straight track: flange contact speaks against Dry, Wet
            for c in range(k):
                if c != _LOW and c != _VERY_LOW:
                    ll[c] += math.log(prm[_TANGENT_FL_FACTOR])
    if flange and prm[_TREAD_SHARE] > 0.0:  # the tread's level on the flange (classify.py)
        level = np.median(np.abs(mz) / (2.0 * prm[_A])) / prm[_Q]
        for c in range(k):
            if level < prm[_TREAD_SHARE] * presets[c, 2]:
                ll[c] += math.log(prm[_TREAD_FACTOR])
    logp = ll + log_prior
    logp -= logp.max()
    p = np.exp(logp) * (prior > 0)
    p /= p.sum()
    cls = np.argmax(p)
    reported, confidence = cls, p[cls]
    dry_wet = p[0] + p[1]
    if cls < 2 and p[cls] < prm[_NORMAL_SHARE] * dry_wet:
        reported, confidence = NORMAL_CODE, dry_wet
    _unknown(out, ry, rx, flange)
    out[_STATUS] = DECIDED
    for c in range(k):
        out[_P0 + c] = p[c]
    out[_CLS] = cls
    out[_REPORTED] = reported
    out[_CONF] = confidence
    if not flange:  # utilised adhesion F/Q (classify.py: the event's Low / Very Low call)
        out[_UTIL] = _quantile(_wheel_forces(fy, mz, False, prm), prm[_SAT_Q]) / prm[_Q]


@_jit
def _unknown(out, ry, rx, flange):
    out[_STATUS] = UNKNOWN_WITH_FITS
    out[_RY] = ry
    out[_RX] = rx
    out[_FLANGE] = 1.0 if flange else 0.0


@_jit
def classify_many(bins, offsets, pos, kappa, a_nc, speed, limits, presets, prior, prm,
                  scale, bank_offset):
    """Windows w whose covered bins are ``pos[offsets[w]:offsets[w + 1]]``, judged at the
    creep-coefficient scale ``scale[w]`` and the bank offset ``bank_offset[w]``: one result
    row each."""
    nw = speed.size
    out = np.full((nw, N_OUT), np.nan)
    for w in range(nw):
        a, b = offsets[w], offsets[w + 1]
        _classify_one(bins, pos[a:b], kappa[a:b], a_nc[a:b], speed[w], limits[w], presets,
                      prior, prm, scale[w], bank_offset[w], out[w])
    return out


def parameters(classifier) -> np.ndarray:
    """The ``prm`` array of a :class:`~rail_adhesion.detection.classify.WindowClassifier`."""
    cfg, veh = classifier.config, classifier.vehicle
    patch = veh.patch
    values = {name: getattr(cfg, name) for name in PARAMETER_NAMES if hasattr(cfg, name)}
    values.update(
        window_bins=cfg.window_bins, cov_scale=classifier._cov_scale,
        n_eff_scale=classifier._n_eff_scale, half_spacing_m=veh.half_contact_spacing_m,
        f11_n=patch.f11_n, f22_n=patch.f22_n, c11=patch.c11, c22=patch.c22,
        eps_factor=patch._eps_factor, rolling_radius_m=veh.rolling_radius_m,
        conicity=veh.conicity, flange_clearance_m=veh.flange_clearance_m,
        wheel_load_n=veh.wheel_load_n)
    return np.array([float(values[name]) for name in PARAMETER_NAMES])


def preset_table(presets) -> np.ndarray:
    """(4, 5) [k_A, k_S, μ0, A, B] per condition, in CONDITIONS order."""
    return np.array([[presets[c].k_a, presets[c].k_s, presets[c].mu0, presets[c].a_ratio,
                      presets[c].b_spm] for c in CONDITIONS], float)


def bin_matrix(arr) -> np.ndarray:
    """The window bins of :meth:`~rail_adhesion.detection.bins.BinStore.arrays` as the
    kernel's (len(BIN_ROWS), n) array."""
    return np.array([np.asarray(arr[name], float) for name in BIN_ROWS]).reshape(
        len(BIN_ROWS), arr["n"].size)


class Cover(NamedTuple):
    """Windows over a store's arrays: the kernel's ``bins``, each window's ``stamp`` and
    ``speed``, the ``windows`` that can be classified and their covered bins, window k's
    ``pos[offsets[k]:offsets[k + 1]]`` (positions in the arrays)."""

    bins: np.ndarray
    stamp: np.ndarray
    speed: np.ndarray
    windows: np.ndarray
    pos: np.ndarray
    offsets: np.ndarray


class CompiledWindows:
    """The compiled classification of a :class:`~rail_adhesion.detection.classify.
    WindowClassifier`'s windows: its parameters packed once."""

    def __init__(self, classifier) -> None:
        self.classifier = classifier
        self.prm = parameters(classifier)
        self.presets = preset_table(classifier.presets)
        self.prior = np.asarray(classifier._prior, float)

    def cover(self, arr, starts: np.ndarray, ends: np.ndarray) -> Cover:
        """The windows [starts[w], ends[w]) over ``arr`` (the store's arrays spanning them):
        those covered enough and fast enough to be classified, with their covered bins."""
        bins = bin_matrix(arr)
        index = np.asarray(arr["index"])
        lo = np.searchsorted(index, starts, side="left")
        hi = np.searchsorted(index, ends, side="left")
        stamp, speed, usable, finite = window_cover(bins, lo, hi, self.prm)
        sel = np.flatnonzero(usable)
        pieces = [lo[w] + np.flatnonzero(finite[lo[w]:hi[w]]) for w in sel]
        counts = np.array([p.size for p in pieces], dtype=np.int64)
        pos = np.concatenate(pieces) if pieces else np.zeros(0, np.int64)
        offsets = np.concatenate([np.zeros(1, np.int64), np.cumsum(counts)])
        return Cover(bins, stamp, speed, sel, pos, offsets)

    def classify(self, arr, starts: np.ndarray, ends: np.ndarray,
                 creep_scale: np.ndarray | None = None,
                 bank_offset: np.ndarray | None = None,
                 cover: Cover | None = None) -> list[WindowResult]:
        """The windows [starts[w], ends[w]) of bins over ``arr`` (the store's arrays spanning
        them), as :meth:`WindowClassifier.classify` gives them one by one; ``creep_scale``:
        each window's creep-coefficient scale (None: 1), ``bank_offset`` its bank offset
        (None: 0); ``cover``: :meth:`cover` of these windows, if already formed."""
        cl = self.classifier
        cfg, track = cl.config, cl.track
        cover = self.cover(arr, starts, ends) if cover is None else cover
        bins, stamp, speed, sel, pos, offsets = (cover.bins, cover.stamp, cover.speed,
                                                 cover.windows, cover.pos, cover.offsets)
        counts = np.diff(offsets)
        index = np.asarray(arr["index"])
        centres = (index[pos] + 0.5) * cfg.bin_length_m
        v = np.repeat(speed[sel], counts)
        kappa = np.asarray(track.curvature(centres), float)
        a_nc = np.asarray(track.cant_deficiency_mps2(centres, v, cl.vehicle.gravity_mps2),
                          float)
        limits = np.array([cl.limits(float(s)) for s in speed[sel]]).reshape(sel.size, 4)
        scale = (np.ones(len(starts)) if creep_scale is None
                 else np.asarray(creep_scale, float).reshape(len(starts)))
        shift = (np.zeros(len(starts)) if bank_offset is None
                 else np.asarray(bank_offset, float).reshape(len(starts)))
        rows = classify_many(bins, offsets, pos, kappa, a_nc, speed[sel], limits,
                             self.presets, self.prior, self.prm, scale[sel], shift[sel])
        bl = cfg.bin_length_m
        out = [WindowResult.unknown(_float(stamp[w]), int(starts[w]), int(ends[w]), bl)
               for w in range(len(starts))]
        for k, w in enumerate(sel):
            out[w] = _result(rows[k], _float(stamp[w]), int(starts[w]), int(ends[w]), bl)
        return out


def _float(v) -> float:
    """A Python float, NaN as ``math.nan`` itself: the readable path's NaNs are that one
    object, and equal tuples of states (``==`` takes identical NaNs as equal) stay equal."""
    v = float(v)
    return v if v == v else math.nan


def _result(row: np.ndarray, stamp: float, start: int, end: int, bl: float) -> WindowResult:
    ry, rx, flange = _float(row[_RY]), _float(row[_RX]), bool(row[_FLANGE])
    if row[_STATUS] != DECIDED:
        return WindowResult.unknown(stamp, start, end, bl, _float(row[_EXC]), ry, rx, flange)
    probs = tuple(_float(v) for v in row[_P0:_P0 + 4])
    cls = int(row[_CLS])
    st = AdhesionState(stamp, "track", end * bl, start * bl, int(row[_REPORTED]), probs, True,
                       _float(row[_EXC]), ry, rx, _float(row[_CONF]), flange)
    ratios = [r for r in (ry, rx) if math.isfinite(r)]
    return WindowResult(st, start, end, cls in LOW_CODES, min(ratios) if ratios else math.nan,
                        _float(row[_UTIL]))
