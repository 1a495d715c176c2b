"""Dynamic-response likelihood bank: which creep slope explains the measured wheelset motion.

The slope-ratio fits of :mod:`rail_adhesion.detection.detector` (§8.2) regress *estimated* forces on
*estimated* creepages; both carry the estimator's errors, and the errors-in-variables bias
pulls the fitted slope toward LOW (§8.4). This module asks the question the other way round,
on the raw (auto-zeroed) sensor readings: for each hypothesised creep slope ratio r, how likely
is the measured response of the wheelset to the track? It is a multiple-model bank of
steady-state Kalman filters, one per distinct ratio among the configured presets'
small-creepage ratios r_c = (k_A + k_S)/2 (§2.3, §8.2), on the §4.3 linear model with linear
creep forces (§4.3 with f11, f22 × r)::

    x = [y, ẏ, ψ, ψ̇, y_s, ẏ_s, y_t, q, F_r, M_r]ᵀ
    F_y = −2 r f22 (ẏ (1 + r0 dφ/dy)/V − ψ) + F_r                    (§3.2 eq 8', no y_t′ term)
    M_z = −2 a r f11 (a ψ̇/V + λ (y − y_t)/r0 − a κ) + M_r           (§3.2 eq 7, §3.3)
    m_w ÿ = F_y − K_gy (y − y_t) + k_y (y_s − y) + c_y (ẏ_s − ẏ) + m_w a_nc       (§4.3, §3.3)
    I_w ψ̈ = M_z − (k_ψ + K_gψ) ψ − c_ψ ψ̇ + I_w d(Vκ)/dt
    M_s ÿ_s = k_y (y − y_s) + c_y (ẏ − ẏ_s) + M_s a_nc
    y_t′ = Ω_c (q − y_t),  q′ = −Ω_r q + w                           (German spectrum, §5.3)
    Ḟ_r = w_F,  Ṁ_r = w_M                                            (slow residual forces)

The alignment irregularity y_t is a state with the two poles of the German spectrum (§5.3:
S_a = A Ω_c²/((Ω² + Ω_r²)(Ω² + Ω_c²)) is exactly the spectrum of this shaping filter driven by
spatial white noise of intensity π A, one-sided); in time at speed V its noise intensity is
π A V. The residual forces absorb what the linear creep law does not hold quasi-statically
(spin, steady-curving saturation, sensor offsets left by the auto-zero), so that the test
rests on the *dynamic* response to the irregularity (the creep damping 2 r f22/V, 2 a² r f11/V
and the creep-coupled kinematic stiffness), which is what r changes. The y_t′ term of the
lateral creepage (r0 dφ/dy y_t′, §8.4) is left out: with this two-pole irregularity model it
made the dry straight-track likelihood peak at r ≈ 0.25 (measured on the suite's straight
scenarios), while without it dry windows peak at r = 0.8–1.25.

Measurements are the §7.3 blocks z1–z5 with the forces substituted
(:mod:`rail_adhesion.estimation.model`; the wheelset accelerometer rolls with φ = (dφ/dy)
(y − y_t)). Each filter runs with its steady-state (DARE) gain at the nominal sample interval;
the per-sample output is the innovation log-likelihood −½(νᵀS⁻¹ν + ln det S) (the constant
−(m/2) ln 2π left out) and the NIS νᵀS⁻¹ν (χ² with 5 dof when the hypothesis is right). The
bank is valid only in creep contact: in flange contact (§4.2) every hypothesis misfits by
orders of magnitude, visible in the NIS.

Why a bank and not one more estimator state: r enters A multiplicatively (bilinear), and
the question asked is a discrete one (which preset?), which a likelihood ratio answers with
the Neyman–Pearson optimum. Pure core: no ROS.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import solve_discrete_are

from rail_adhesion.estimation.model import (
    FY,
    MZ,
    PSI,
    PSID,
    YD,
    Y,
    augmented_model,
    discretise,
)
from rail_adhesion.physics.contact import CONDITIONS, polach_force, preset_family
from rail_adhesion.physics.track import GERMAN_SPECTRUM

__all__ = ["BANK_SENSORS", "ResponseBank", "ResponseBankConfig", "bank_model"]

#: The measurement blocks the bank needs, every one at every sample (§7.3 z1–z5).
BANK_SENSORS: tuple[str, ...] = (
    "wheelset_gyro",
    "wheelset_accelerometer",
    "bogie_accelerometer",
    "suspension_lateral_deflection",
    "suspension_yaw_deflection",
)
N_BANK = 10
YT, QT, FR, MR = 6, 7, 8, 9
#: state scales for a well-conditioned DARE (as estimator_model.STATE_SCALES)
_SCALES = np.array([1e-3, 1e-1, 1e-4, 1e-2, 1e-3, 1e-1, 1e-3, 1e-3, 1e3, 1e3])


@dataclass(frozen=True)
class ResponseBankConfig:
    """``response_bank`` block of estimator.yaml (documented there)."""

    enabled: bool = True
    irregularity_level: str = "low"
    lateral_accel_m2ps3: float = 1.0e-3
    yaw_accel_rad2ps3: float = 1.0e-2
    residual_force_n2ps: float = 1.0e2
    residual_moment_n2m2ps: float = 1.0e2
    settle_s: float = 0.5
    speed_relative_tolerance: float = 0.02
    operating_creepage: float = 5.0e-4


def tangent_slope_ratio(preset, vehicle, creepage: float, speed_mps: float = 30.0) -> float:
    """dF_x/ds_x of the Polach law (§2.1) at longitudinal creepage ``creepage`` (s_y = 0, static
    wheel load W/2), over the Kalker slope f11: the incremental creep coefficient the wheelset's
    response to small perturbations sees at that operating point. ``creepage`` = 0 gives the
    small-creepage ratio (k_A + k_S)/2 (§2.3)."""
    if creepage <= 0.0:
        return float(preset.kalker_slope_ratio)
    q, patch = vehicle.wheel_load_n, vehicle.patch
    h = 1e-3 * creepage
    f_hi = polach_force(creepage + h, 0.0, q, speed_mps, preset, patch)[0]
    f_lo = polach_force(creepage - h, 0.0, q, speed_mps, preset, patch)[0]
    return float(-(f_hi - f_lo) / (2.0 * h) / patch.f11_n)


def bank_model(vehicle, speed_mps: float, slope_ratio: float, cfg: ResponseBankConfig):
    """Continuous (A, B, G Q Gᵀ, C, D) of one hypothesis (module docstring), physical units;
    u = [a_nc, Vκ, d(Vκ)/dt] as the estimator; C, D rows in :data:`BANK_SENSORS` order (the
    gyro's D entry on Vκ is −cos θ_c, applied by the caller)."""
    m = augmented_model(vehicle, accel_roll_term=True)
    v, r = float(speed_mps), float(slope_ratio)
    f11, f22 = vehicle.patch.f11_n, vehicle.patch.f22_n
    a, r0, lam = (vehicle.half_contact_spacing_m, vehicle.rolling_radius_m, vehicle.conicity)
    rho = m.roll_per_m
    k_gy = m.lateral_stiffness_total_npm
    # forces as rows over the bank state
    lf = np.zeros(N_BANK)
    lm = np.zeros(N_BANK)
    lf[YD] = -2.0 * r * f22 * (1.0 + r0 * rho) / v
    lf[PSI] = 2.0 * r * f22
    lf[FR] = 1.0
    lm[PSID] = -2.0 * r * f11 * a * a / v
    lm[Y] = -2.0 * r * f11 * a * lam / r0
    lm[YT] = 2.0 * r * f11 * a * lam / r0
    lm[MR] = 1.0
    a8 = m.a[:8, :8]
    col_f = np.r_[a8[:6, FY], np.zeros(4)]
    col_m = np.r_[a8[:6, MZ], np.zeros(4)]
    am = np.zeros((N_BANK, N_BANK))
    am[:6, :6] = a8[:6, :6]
    am += np.outer(col_f, lf) + np.outer(col_m, lm)
    am[YD, YT] += k_gy / vehicle.wheelset_mass_kg          # K_gy acts on y − y_t (§3.3)
    oc, orr = GERMAN_SPECTRUM["omega_c"], GERMAN_SPECTRUM["omega_r"]
    am[YT, YT], am[YT, QT], am[QT, QT] = -v * oc, v * oc, -v * orr
    bm = np.zeros((N_BANK, 3))
    bm[:6] = m.b[:6, :3]
    bm[:, 1] += col_m * 2.0 * r * f11 * a * a / v           # M_z ∋ 2a² r f11 κ = (…/V)·Vκ
    amp = GERMAN_SPECTRUM["A_alignment"][cfg.irregularity_level]
    q = np.zeros(N_BANK)
    q[QT] = math.pi * amp * v
    q[YD] = cfg.lateral_accel_m2ps3
    q[PSID] = cfg.yaw_accel_rad2ps3
    q[FR] = cfg.residual_force_n2ps
    q[MR] = cfg.residual_moment_n2m2ps
    gqg = np.diag(q)
    c_rows, d_rows = [], []
    for name in BANK_SENSORS:
        blk = m.blocks[name]
        if name == "wheelset_accelerometer":   # z2 = ÿ − a_nc + g (dφ/dy)(y − y_t)
            row = am[YD].copy()
            row[Y] += m.gravity_mps2 * m.accel_roll_per_m
            row[YT] -= m.gravity_mps2 * m.accel_roll_per_m
            d = bm[YD].copy()
            d[0] -= 1.0
        else:
            row = np.zeros(N_BANK)
            row[:6] = blk.c[:6]
            row += blk.c[FY] * lf + blk.c[MZ] * lm
            d = blk.d.copy()
        c_rows.append(row)
        d_rows.append(d)
    return am, bm, gqg, np.array(c_rows), np.array(d_rows)


class _Hypotheses:
    """Stacked steady-state filters of all hypotheses at one speed and sample interval."""

    def __init__(self, vehicle, speed_mps: float, dt_s: float, ratios: Sequence[float],
                 rd: NDArray, cfg: ResponseBankConfig) -> None:
        h, n, m = len(ratios), N_BANK, len(BANK_SENSORS)
        self.speed_mps = float(speed_mps)
        self.phi = np.zeros((h * n, h * n))
        self.gamma = np.zeros((h * n, 3))
        self.c = np.zeros((h * m, h * n))
        self.d = np.zeros((h * m, 3))
        self.k = np.zeros((h * n, h * m))
        self.w = np.zeros((h * m, h * m))       # blockdiag(S_h^{-1/2}): q_h = |W ν|² per block
        self.log_det = np.zeros(h)
        s = _SCALES
        for i, r in enumerate(ratios):
            am, bm, gqg, cm, dm = bank_model(vehicle, speed_mps, r, cfg)
            a_s = am * s[None, :] / s[:, None]
            b_s = bm / s[:, None]
            g_s = gqg / np.outer(s, s)
            c_s = cm * s[None, :]
            phi, gam, qd = discretise(a_s, b_s, g_s, dt_s)
            p = solve_discrete_are(phi.T, c_s.T, qd, rd)
            sm = c_s @ p @ c_s.T + rd
            sm = 0.5 * (sm + sm.T)
            kg = p @ c_s.T @ np.linalg.inv(sm)
            ev, evec = np.linalg.eigh(sm)
            if not (np.isfinite(kg).all() and (ev > 0.0).all()):
                raise np.linalg.LinAlgError("no positive innovation covariance")
            sl, xl = slice(i * n, (i + 1) * n), slice(i * m, (i + 1) * m)
            self.phi[sl, sl], self.gamma[sl], self.c[xl, sl], self.d[xl] = phi, gam, c_s, dm
            self.k[sl, xl] = kg
            self.w[xl, xl] = (evec / np.sqrt(ev)) @ evec.T
            self.log_det[i] = float(np.sum(np.log(ev)))
        self.n_hyp, self.m = h, m
        # One product per sample (the hot path): with v = [x; a_nc, Vκ, d(Vκ)/dt, cosθ_c Vκ; z],
        #   ν      = T z − D′u′ − C(Φx + Γ′u′)         (T stacks z once per hypothesis)
        #   x_new  = Φx + Γ′u′ + K ν,   W ν            (the same equations, multiplied out)
        # D′ moves the gyro's −cos θ_c Vκ term into the fourth input; Γ′ = [Γ, 0].
        nx = h * n
        d4 = np.zeros((h * m, 4))
        d4[:, :3] = self.d
        d4[0::m, 1] = 0.0
        d4[0::m, 3] = -1.0
        g4 = np.zeros((nx, 4))
        g4[:, :3] = self.gamma
        tile = np.tile(np.eye(m), (h, 1))
        nu_x = -self.c @ self.phi
        nu_u = -(self.c @ g4 + d4)
        fused = np.zeros((nx + h * m, nx + 4 + m))
        fused[:nx, :nx] = self.phi + self.k @ nu_x
        fused[:nx, nx:nx + 4] = g4 + self.k @ nu_u
        fused[:nx, nx + 4:] = self.k @ tile
        fused[nx:, :nx] = self.w @ nu_x
        fused[nx:, nx:nx + 4] = self.w @ nu_u
        fused[nx:, nx + 4:] = self.w @ tile
        self.fused = fused
        self.n_x = nx
        self.d4, self.tile = d4, tile


class ResponseBank:
    """Per-sample innovation log-likelihood of each adhesion condition's creep slope.

    ``update(readings, inputs)`` takes one complete sample (every :data:`BANK_SENSORS` block,
    auto-zeroed, in sensor units) and the estimator's track inputs (``TrackInputs``), and
    returns (log-likelihood per condition, NIS per condition) in :data:`CONDITIONS` order, or
    None while settling (after a start, a reset, a gap or a speed change beyond
    ``speed_relative_tolerance``). Conditions sharing a ratio share a filter.
    """

    def __init__(self, vehicle, config: ResponseBankConfig, noise_variance: Mapping[str, float],
                 rate_hz: float, presets: Mapping | None = None) -> None:
        self.vehicle = vehicle
        self.config = config
        family = dict(presets) if presets is not None else preset_family(vehicle.preset_family)
        if any(c not in family for c in CONDITIONS):
            paper = preset_family("paper")
            family = {c: family.get(c, paper[c]) for c in CONDITIONS}
        ratios = [round(tangent_slope_ratio(family[c], vehicle, config.operating_creepage), 6)
                  for c in CONDITIONS]
        self.ratios = tuple(sorted(set(ratios), reverse=True))
        self._of_condition = [self.ratios.index(r) for r in ratios]
        self.condition_index = tuple(self._of_condition)  # condition → hypothesis
        self._rd = np.diag([float(noise_variance[s]) for s in BANK_SENSORS])
        self.dt_s = 1.0 / float(rate_hz)
        self._models: dict[float, _Hypotheses | None] = {}
        self._h: _Hypotheses | None = None
        self._x: NDArray | None = None
        self._t: float | None = None
        self._settle_until = -math.inf
        from rail_adhesion.estimation.stamp_kernel import bank_step  # deferred: numba

        self._step = bank_step
        self._llq = np.empty((2, len(self.ratios)))  # a step's log-likelihoods and NIS
        self._ll, self._q = self._llq

    def _hypotheses(self, speed_mps: float) -> _Hypotheses | None:
        tol = self.config.speed_relative_tolerance
        h = self._h
        if h is not None and abs(speed_mps - h.speed_mps) <= tol * h.speed_mps:
            return h
        # quantise so that a slowly drifting speed does not rebuild at every step
        step = max(tol, 1e-3)
        key = round(math.exp(round(math.log(speed_mps) / step) * step), 6)
        if key not in self._models:
            if len(self._models) >= 32:
                self._models.pop(next(iter(self._models)))
            self._models[key] = self._build(key)
        return self._models[key]

    def _build(self, speed_mps: float) -> _Hypotheses | None:
        """The hypotheses at ``speed_mps``, or None where the sampled model has no stabilising
        Riccati solution: at a few m/s the creep damping ∝ 1/V makes Φ nearly singular over
        one sample interval (at 100 Hz below ≈ 3 m/s, at 250 Hz near 1 m/s). The bank then
        gives no output there, as at V ≤ 1 m/s; the slope evidence it feeds is meaningless at
        walking pace anyway."""
        try:
            return _Hypotheses(self.vehicle, speed_mps, self.dt_s, self.ratios, self._rd,
                               self.config)
        except (np.linalg.LinAlgError, ValueError):
            return None

    def prepare(self, speed_mps: float) -> None:
        """Build the hypotheses' models for ``speed_mps`` now (a cache: the state is kept)."""
        self._hypotheses(float(speed_mps))

    def reset(self) -> None:
        """Forget the state (next sample restarts the settling time)."""
        self._x, self._t = None, None

    def run_batch(self, t_s, readings, cant_deficiency_mps2, track_yaw_rate_radps,
                  track_yaw_accel_radps2, cant_rad, speed_mps, resume: bool = False
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
        """:meth:`update` over a record, vectorised: (log-likelihood, NIS), each (n, 4) in
        :data:`CONDITIONS` order, NaN where :meth:`update` returns None; from a fresh start,
        or (``resume``) stepping on from the bank's state when the record follows its last
        sample by one interval (a run in parts).

        Valid for one run of uniform samples at one speed model with finite readings, i.e.
        when :meth:`update` would never restart after the first sample; returns None
        otherwise (then call :meth:`update` per sample). The recursion is the same fused
        product, split into its state and output rows (:func:`rail_adhesion.estimation.recursion.
        linear_recursion` runs the state rows)."""
        from rail_adhesion.estimation.recursion import (  # deferred: numba
            linear_recursion,  # numba: only offline batch runs
        )

        t = np.asarray(t_s, dtype=np.float64)
        z = np.asarray(readings, dtype=np.float64)
        v = np.asarray(speed_mps, dtype=np.float64)
        n = t.size
        if n == 0 or not (v > 1.0).all() or not np.isfinite(z).all():
            return None
        h = self.stepping(float(t[0]), float(v[0])) if resume else None
        if resume and h is None:
            return None
        if h is None:
            self.reset()
            self._h = None
            h = self._hypotheses(float(v[0]))
            if h is None:
                return None
        tol = self.config.speed_relative_tolerance
        if (np.abs(v - h.speed_mps) > tol * h.speed_mps).any() or (
                np.abs(np.diff(t) - self.dt_s) > 0.05 * self.dt_s).any():
            return None
        vk = np.asarray(track_yaw_rate_radps, dtype=np.float64)
        u = np.column_stack([np.asarray(cant_deficiency_mps2, dtype=np.float64), vk,
                             np.asarray(track_yaw_accel_radps2, dtype=np.float64),
                             np.cos(np.asarray(cant_rad, dtype=np.float64)) * vk])
        skip = 0 if resume else 1  # a fresh start: the first sample only updates x = 0
        x0 = self._x if resume else h.k @ (h.tile @ z[0] - h.d4 @ u[0])
        w = np.concatenate([u[skip:], z[skip:]], axis=1)
        nx = h.n_x
        # row by row products (einsum, not BLAS, whose sums depend on the number of rows):
        # a record in parts gives the whole record's numbers
        states = linear_recursion(h.fused[:nx, :nx], _rows(w, h.fused[:nx, nx:]), x0)
        previous = np.vstack([x0[None, :], states[:-1]]) if n > skip else np.zeros((0, nx))
        wn = (_rows(previous, h.fused[nx:, :nx]) + _rows(w, h.fused[nx:, nx:])).reshape(
            n - skip, h.n_hyp, h.m)
        q_h = np.einsum("kij,kij->ki", wn, wn)
        idx = self._of_condition
        ll = np.full((n, len(CONDITIONS)), np.nan)
        q = np.full((n, len(CONDITIONS)), np.nan)
        if not resume:
            self._settle_until = float(t[0]) + self.config.settle_s
        settled = t[skip:] >= self._settle_until
        ll[skip:][settled] = (-0.5 * (q_h + h.log_det))[:, idx][settled]
        q[skip:][settled] = q_h[:, idx][settled]
        self._h, self._t = h, float(t[-1])
        self._x = (states[-1] if n > skip else x0).copy()
        return ll, q

    @property
    def state(self) -> NDArray | None:
        """The stacked filters' state (stepped in place by ``stamp_kernel.bank_step``)."""
        return self._x

    def stepping(self, t_s: float, speed_mps: float) -> _Hypotheses | None:
        """The hypotheses :meth:`update` steps at (t_s, speed): the current ones when the
        speed model is unchanged and t_s follows the last sample by one interval; None when
        it would restart (the first sample, a new speed model, a gap) or reset (V ≤ 1 m/s).
        A predicate: only the models' cache may grow."""
        v = float(speed_mps)
        if not v > 1.0:
            return None
        h = self._hypotheses(v)
        if (h is self._h and self._x is not None and self._t is not None
                and abs((t_s - self._t) - self.dt_s) <= 0.05 * self.dt_s):
            return h
        return None

    def stepped(self, t_s: float) -> bool:
        """Record a step at t_s (:meth:`stepping`); whether its outputs count (settled)."""
        self._t = float(t_s)
        return t_s >= self._settle_until

    def update(self, t_s: float, readings: Sequence[float], inputs
               ) -> tuple[tuple[float, ...], tuple[float, ...]] | None:
        """One complete sample (module and class docstrings)."""
        v = float(inputs.speed_mps)
        if not v > 1.0 or not all(math.isfinite(z) for z in readings):
            self.reset()
            return None
        vk = inputs.track_yaw_rate_radps
        u = [inputs.cant_deficiency_mps2, vk, inputs.track_yaw_accel_radps2,
             math.cos(inputs.cant_rad) * vk]
        h = self.stepping(t_s, v)
        if h is None:  # (re)start: a new speed model, the first sample, or a gap
            h = self._h = self._hypotheses(v)
            if h is None:  # no stabilising model at this speed (_build)
                self.reset()
                return None
            self._settle_until = t_s + self.config.settle_s
            self._t = float(t_s)
            # update the zero state, no prediction
            nu = h.tile @ np.asarray(readings, float) - h.d4 @ np.asarray(u)
            self._x = h.k @ nu
            return None
        # the fused product, x in place (stamp_kernel.bank_step)
        self._step(h.fused, self._x, np.array(u), np.array(readings, dtype=np.float64),
                   h.n_hyp, h.m, h.log_det, self._ll, self._q)
        return self.outputs(t_s)

    @property
    def step_arrays(self) -> NDArray:
        """Where a step writes its log-likelihood and NIS per hypothesis, as rows
        (``stamp_kernel.bank_step``; :meth:`outputs` reads them)."""
        return self._llq

    def outputs(self, t_s: float) -> tuple[tuple[float, ...], tuple[float, ...]] | None:
        """After a step at t_s (:meth:`stepping`): the step recorded (:meth:`stepped`), and its
        (log-likelihood, NIS) per condition, or None while settling."""
        if not self.stepped(t_s):
            return None
        ll, q = self._ll.tolist(), self._q.tolist()
        idx = self._of_condition
        return tuple(ll[i] for i in idx), tuple(q[i] for i in idx)


def _rows(a: NDArray[np.float64], m: NDArray[np.float64]) -> NDArray[np.float64]:
    """a @ m.T, each row's sums in one fixed order whatever the number of rows."""
    return np.einsum("kj,ij->ki", a, m)
