"""Augmented linear model of the creep-force estimator (docs/estimator.md §7.2, §7.3, §7.5).

The §4.3 linearised wheelset + yaw-fixed suspended mass with every creep term replaced by two
unknown force states, the total lateral creep force F_y and the creep yaw moment M_z (§7.2)::

    x = [y, ẏ, ψ, ψ̇, y_s, ẏ_s, F_y, M_z]ᵀ          (STATE_NAMES)
    u = [a_nc, Vκ, d(Vκ)/dt]ᵀ                       (INPUT_NAMES; a_nc = V²κ − g θ_c)
    m_w ÿ   = F_y − K_gy y + k_y (y_s − y) + c_y (ẏ_s − ẏ) + m_w a_nc  (+ load-transfer term)
    I_w ψ̈   = M_z − (k_ψ + K_gψ) ψ − c_ψ ψ̇ + I_w d(Vκ)/dt
    M_s ÿ_s = k_y (y − y_s) + c_y (ẏ − ẏ_s) + M_s a_nc
    Ḟ_y = w_F,  Ṁ_z = w_M                           (random walks, ``random_walk``)

Force models (:data:`FORCE_MODELS`, per force). ``integrated_random_walk`` appends a rate state
(:data:`RATE_STATE_NAMES`) after the eight above, a second-order model that follows a ramp (the
1–5 Hz irregularity-driven content, §7.5) without the lag of a random walk::

    Ḟ = Ḟ_r + w_F,   Ḟ_r = −β Ḟ_r + w_Ḟ            (β = 0: integrated random walk; β > 0: the
                                                    rate is first-order Gauss–Markov noise of
                                                    bandwidth β, i.e. coloured force noise)

A holds no creep coefficient, so it does not depend on the speed V or on adhesion; V enters only
through u. The discretisation Φ, Γ, Q_d therefore depends on Δt alone and can be cached. The
public state (:data:`STATE_NAMES`) is always the first eight entries.

Measurements (§7.3), one scalar block each, names as in :mod:`rail_adhesion.sim.sensors`::

    wheelset_gyro                  z1 = ψ̇ − Vκ cos θ_c        C = e_ψ̇,  D = [0, −cos θ_c, 0]
    wheelset_accelerometer         z2 = ÿ − a_nc + gφ          C = row 1 of A (+ g dφ/dy on y)
    bogie_accelerometer            z3 = ÿ_s − a_nc             C = row 5 of A
    suspension_lateral_deflection  z4 = y − y_s
    suspension_yaw_deflection      z5 = ψ
    lateral_pseudo                 z6 : y ≈ a r0 κ/λ (pseudo-measurement, large variance)

The filter works internally on scaled states x̃ = S⁻¹x (:data:`STATE_SCALES`): forces are
~1e3 N and angles ~1e-4 rad, so an unscaled covariance spans ~16 decades, the edge of double
precision, and an unscaled rank test misreports observability (§7.3).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import expm

__all__ = [
    "FORCE_MODELS",
    "INPUT_NAMES",
    "NOISE_NAMES",
    "RATE_STATE_NAMES",
    "SENSOR_BLOCKS",
    "STATE_NAMES",
    "STATE_SCALES",
    "AugmentedModel",
    "MeasurementBlock",
    "ObservabilityReport",
    "UnobservableMode",
    "augmented_model",
    "creepages",
    "discretise",
    "observability_report",
    "van_loan",
]

STATE_NAMES: tuple[str, ...] = (
    "lateral_m",
    "lateral_rate_mps",
    "yaw_rad",
    "yaw_rate_radps",
    "mass_lateral_m",
    "mass_lateral_rate_mps",
    "lateral_force_n",
    "yaw_moment_nm",
)
N_STATE = len(STATE_NAMES)
Y, YD, PSI, PSID, YS, YSD, FY, MZ = range(N_STATE)

#: Known inputs u (§7.2): cant deficiency [m/s²], track yaw rate Vκ [rad/s], its rate [rad/s²].
INPUT_NAMES: tuple[str, ...] = ("cant_deficiency_mps2", "track_yaw_rate_radps",
                                "track_yaw_accel_radps2")

#: Force models per force state (module docstring).
FORCE_MODELS: tuple[str, ...] = ("random_walk", "integrated_random_walk")
#: Internal rate states of ``integrated_random_walk`` (appended after STATE_NAMES, in this
#: order, only for the forces that use it); never part of the public 8-element state.
RATE_STATE_NAMES: tuple[str, ...] = ("lateral_force_rate_nps", "yaw_moment_rate_nmps")
RATE_SCALE = 1e5  # [N/s, N m/s]: ≈ 1e3 N × 2π·15 Hz, the irregularity-driven force rates
#: Internal state of the cant-deficiency error δa = a_nc − a_nc(track input) (§7.2 "Cant
#: deficiency error"), appended after any rate state when ``cant_deficiency_error`` is on.
ANC_ERROR_NAME = "cant_deficiency_error_mps2"
ANC_ERROR_SCALE = 0.1  # [m/s²]: a cant error of 15 mm is 0.1 m/s² of a_nc

#: Process-noise channels and the state row each one drives (§7.2 G); the two rate channels
#: drive the rate states and are unused (zero column) for a random-walk force.
NOISE_NAMES: tuple[str, ...] = ("lateral_force", "yaw_moment", "lateral_accel", "yaw_accel",
                                "mass_accel", "lateral_force_rate", "yaw_moment_rate",
                                "cant_deficiency_error")
_NOISE_ROWS = (FY, MZ, YD, PSID, YSD)

#: Measurement blocks (§7.3) in their canonical order.
SENSOR_BLOCKS: tuple[str, ...] = (
    "wheelset_gyro",
    "wheelset_accelerometer",
    "bogie_accelerometer",
    "suspension_lateral_deflection",
    "suspension_yaw_deflection",
    "lateral_pseudo",
)
#: Blocks whose reading is an accelerometer (a constant bias is indistinguishable from a DC
#: state offset; see :func:`observability_report`).
ACCELEROMETER_BLOCKS = frozenset({"wheelset_accelerometer", "bogie_accelerometer"})

#: Typical magnitudes used to scale the states (x = S x̃). Rates are ~100 rad/s × the
#: displacement scale, i.e. the order of the wheelset modes (§7.5).
STATE_SCALES: NDArray[np.float64] = np.array([1e-3, 1e-1, 1e-4, 1e-2, 1e-3, 1e-1, 1e3, 1e3])


@dataclass(frozen=True)
class MeasurementBlock:
    """One scalar measurement z = C x + D(θ_c) u + v (§7.3), in physical units.

    ``cos_cant_input`` marks the gyro, whose D entry on Vκ is −cos θ_c (axis normal to the
    canted track plane); ``pseudo`` marks z6, whose "reading" a r0 κ/λ the estimator makes itself.
    """

    name: str
    unit: str
    c: NDArray[np.float64]
    d: NDArray[np.float64]
    cos_cant_input: bool = False
    pseudo: bool = False

    def d_row(self, cant_rad: float) -> NDArray[np.float64]:
        """D for the current cant angle."""
        if self.cos_cant_input:
            return np.array([0.0, -math.cos(cant_rad), 0.0])
        return self.d


@dataclass(frozen=True)
class AugmentedModel:
    """Continuous-time §7.2 model ẋ = A x + B u + G w, with the §7.3 measurement blocks.

    ``a``, ``b``, ``g`` are in physical units; :meth:`scaled` gives the matrices of x̃ = S⁻¹x.
    ``lateral_stiffness_total_npm`` is the K_gy of mode (ii) (= K_gy, or the sum of the y and
    y_s terms with load transfer); ``yaw_stiffness_total_nmprad`` = k_ψ + K_gψ of mode (i).
    """

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    g: NDArray[np.float64]
    blocks: dict[str, MeasurementBlock]
    half_spacing_m: float
    rolling_radius_m: float
    conicity: float
    gravity_mps2: float
    lateral_stiffness_total_npm: float
    yaw_stiffness_total_nmprad: float
    load_transfer: bool
    accel_roll_per_m: float
    roll_per_m: float
    scales: NDArray[np.float64] = field(default_factory=lambda: STATE_SCALES.copy())
    state_names: tuple[str, ...] = STATE_NAMES
    force_models: tuple[str, str] = ("random_walk", "random_walk")

    @property
    def n_state(self) -> int:
        """Number of internal states (8 + one per integrated-random-walk force)."""
        return len(self.state_names)

    @property
    def force_indices(self) -> tuple[int, ...]:
        """F_y, M_z and any rate states: the directions a PBH null vector must not move."""
        return (FY, MZ, *range(N_STATE, self.n_state))

    def scaled(self) -> tuple[NDArray, NDArray, NDArray]:
        """(Ã, B̃, G̃) = (S⁻¹AS, S⁻¹B, S⁻¹G)."""
        s = self.scales
        return self.a * s[None, :] / s[:, None], self.b / s[:, None], self.g / s[:, None]

    def pseudo_lateral_m(self, curvature_per_m: float) -> float:
        """Pure-rolling line y0 = a r0 κ/λ (§3.2), the z6 pseudo-reading."""
        return self.half_spacing_m * self.rolling_radius_m * curvature_per_m / self.conicity


def augmented_model(vehicle, accel_roll_term: bool = True,
                    force_models: Sequence[str] = ("random_walk", "random_walk"),
                    rate_decay_per_s: Sequence[float] = (0.0, 0.0),
                    cant_deficiency_error: bool = False) -> AugmentedModel:
    """Build the §7.2 A, B, G and the §7.3 blocks from a
    :class:`rail_adhesion.physics.vehicle.Vehicle`.

    ``force_models`` = (F_y model, M_z model), each one of :data:`FORCE_MODELS`;
    ``rate_decay_per_s`` = β of each rate state (0: integrated random walk).

    Without load transfer K_gy = ``vehicle.gravitational_stiffness_npm`` (= Wλ/a, the value the
    truth simulator's normal-load rule linearises to exactly). With ``vehicle.load_transfer``
    the quasi-static ΔN of §4.2 is linearised the way :mod:`rail_adhesion.sim.dynamics` applies it
    (N = P/cos δ0, lateral resultant −2ΔN tan δ0 − (Wλ/a) y)::

        A[1,0] = −(Wλ/a + m_w g tanδ0/a + k_y)/m_w,   A[1,4] = (k_y − M_s g tanδ0/a)/m_w
        B[1,0] = 1 − tanδ0 (m_w r0 + M_s h_s)/(a m_w),  and z2 gets D[0] = B[1,0] − 1

    (§7.2 "Load transfer" with δ0 → tan δ0; the weight terms sum to ≈ 2Wλ/a =
    ``vehicle.gravitational_stiffness_npm`` for δ0 = λ and y_s ≈ y, §4.3.)

    ``accel_roll_term`` adds g dφ/dy to C of z2 (the accelerometer rolls with the wheelset,
    §7.3); dφ/dy comes from the profile at y = 0 (λ/a for a cone).

    ``cant_deficiency_error`` appends the random-walk state δa (:data:`ANC_ERROR_NAME`), the
    error of the track input's a_nc: it enters wherever a_nc does (its column of A is B's a_nc
    column, z2 sees it as D does), so a wrong cant or radius moves δa, not F_y and y (§7.2).
    """
    lam = float(vehicle.conicity)
    a_half = float(vehicle.half_contact_spacing_m)
    g = float(vehicle.gravity_mps2)
    k_gy_y, k_gy_ys, b_anc = _weight_stiffness(vehicle)
    force_models = tuple(force_models)
    if len(force_models) != 2 or any(m not in FORCE_MODELS for m in force_models):
        raise ValueError(f"force_models must be two of {FORCE_MODELS} (got {force_models!r})")
    rate_of = {f: N_STATE + k for k, f in enumerate(
        f for f, m in zip((FY, MZ), force_models, strict=True) if m == "integrated_random_walk")}
    names = STATE_NAMES + tuple(RATE_STATE_NAMES[(FY, MZ).index(f)] for f in rate_of)
    names += (ANC_ERROR_NAME,) if cant_deficiency_error else ()
    n = len(names)
    a = _state_matrix(vehicle, n, k_gy_y, k_gy_ys)
    for f, r in rate_of.items():
        a[f, r] = 1.0
        a[r, r] = -float(rate_decay_per_s[(FY, MZ).index(f)])
    b = np.zeros((n, 3))
    b[YD, 0] = b_anc
    b[YSD, 0] = 1.0
    b[PSID, 2] = 1.0
    gm = np.zeros((n, len(NOISE_NAMES)))
    for j, row in enumerate(_NOISE_ROWS):
        gm[row, j] = 1.0
    for f, r in rate_of.items():
        gm[r, len(_NOISE_ROWS) + (FY, MZ).index(f)] = 1.0
    scales = np.concatenate([STATE_SCALES, np.full(n - N_STATE, RATE_SCALE)])
    if cant_deficiency_error:
        a[:, -1] = b[:, 0]  # δa acts as a_nc does
        gm[-1, NOISE_NAMES.index("cant_deficiency_error")] = 1.0
        scales[-1] = ANC_ERROR_SCALE
    profile = getattr(vehicle, "profile", None)
    roll_per_m = float(profile.evaluate(0.0).roll_per_m) if profile is not None else lam / a_half
    c_accel = a[YD].copy()
    if accel_roll_term:
        c_accel[Y] += g * roll_per_m
    blocks = _measurement_blocks(n, c_accel, a[YSD].copy(), b_anc)
    if cant_deficiency_error:  # z2 reads δa as it reads a_nc: D[0] = B[1,0] − 1
        blocks["wheelset_accelerometer"].c[-1] = b_anc - 1.0
        blocks["bogie_accelerometer"].c[-1] = 0.0
    r0 = float(vehicle.rolling_radius_m)
    k_psi = float(vehicle.yaw_stiffness_nmprad) + float(vehicle.yaw_gravitational_stiffness_nmprad)
    load_transfer = bool(getattr(vehicle, "load_transfer", False))
    return AugmentedModel(
        a=a, b=b, g=gm, blocks=blocks, half_spacing_m=a_half, rolling_radius_m=r0,
        conicity=lam, gravity_mps2=g, lateral_stiffness_total_npm=k_gy_y + k_gy_ys,
        yaw_stiffness_total_nmprad=k_psi, load_transfer=load_transfer,
        accel_roll_per_m=roll_per_m if accel_roll_term else 0.0, roll_per_m=roll_per_m,
        scales=scales, state_names=names, force_models=force_models,
    )


def _weight_stiffness(vehicle) -> tuple[float, float, float]:
    """(K_gy on y, K_gy on y_s, B[1,0]) of :func:`augmented_model`'s load-transfer rule."""
    if not bool(getattr(vehicle, "load_transfer", False)):
        return float(vehicle.gravitational_stiffness_npm), 0.0, 1.0
    m_w, m_s = float(vehicle.wheelset_mass_kg), float(vehicle.suspended_mass_kg)
    a_half, g = float(vehicle.half_contact_spacing_m), float(vehicle.gravity_mps2)
    tan_d0 = math.tan(float(vehicle.contact_angle_rad))
    k_gy_y = float(vehicle.axle_load_n) * float(vehicle.conicity) / a_half \
        + m_w * g * tan_d0 / a_half
    k_gy_ys = m_s * g * tan_d0 / a_half
    b_anc = 1.0 - tan_d0 * (m_w * float(vehicle.rolling_radius_m)
                            + m_s * float(vehicle.cg_height_m)) / (a_half * m_w)
    return k_gy_y, k_gy_ys, b_anc


def _state_matrix(vehicle, n: int, k_gy_y: float, k_gy_ys: float) -> NDArray[np.float64]:
    """The §7.2 A (n × n) of the wheelset, suspended mass and force states (rate states' rows
    and columns left zero)."""
    m_w = float(vehicle.wheelset_mass_kg)
    i_w = float(vehicle.wheelset_yaw_inertia_kgm2)
    m_s = float(vehicle.suspended_mass_kg)
    k_y, c_y = float(vehicle.lateral_stiffness_npm), float(vehicle.lateral_damping_nspm)
    k_psi = float(vehicle.yaw_stiffness_nmprad) + float(vehicle.yaw_gravitational_stiffness_nmprad)
    c_psi = float(vehicle.yaw_damping_nmsprad)
    a = np.zeros((n, n))
    a[Y, YD] = 1.0
    a[YD, Y] = -(k_gy_y + k_y) / m_w
    a[YD, YD] = -c_y / m_w
    a[YD, YS] = (k_y - k_gy_ys) / m_w
    a[YD, YSD] = c_y / m_w
    a[YD, FY] = 1.0 / m_w
    a[PSI, PSID] = 1.0
    a[PSID, PSI] = -k_psi / i_w
    a[PSID, PSID] = -c_psi / i_w
    a[PSID, MZ] = 1.0 / i_w
    a[YS, YSD] = 1.0
    a[YSD, Y] = k_y / m_s
    a[YSD, YD] = c_y / m_s
    a[YSD, YS] = -k_y / m_s
    a[YSD, YSD] = -c_y / m_s
    return a


def _measurement_blocks(n: int, c_accel, c_bogie, b_anc: float) -> dict[str, MeasurementBlock]:
    """The §7.3 blocks z1–z5 and the lateral pseudo-measurement."""

    def unit_row(i: int) -> NDArray[np.float64]:
        r = np.zeros(n)
        r[i] = 1.0
        return r

    zero_d = np.zeros(3)
    lateral_defl = unit_row(Y)
    lateral_defl[YS] = -1.0
    return {
        "wheelset_gyro": MeasurementBlock("wheelset_gyro", "rad/s", unit_row(PSID), zero_d,
                                          cos_cant_input=True),
        "wheelset_accelerometer": MeasurementBlock(
            "wheelset_accelerometer", "m/s^2", c_accel, np.array([b_anc - 1.0, 0.0, 0.0])),
        "bogie_accelerometer": MeasurementBlock("bogie_accelerometer", "m/s^2", c_bogie,
                                                zero_d),
        "suspension_lateral_deflection": MeasurementBlock(
            "suspension_lateral_deflection", "m", lateral_defl, zero_d),
        "suspension_yaw_deflection": MeasurementBlock("suspension_yaw_deflection", "rad",
                                                      unit_row(PSI), zero_d),
        "lateral_pseudo": MeasurementBlock("lateral_pseudo", "m", unit_row(Y), zero_d,
                                           pseudo=True),
    }


# ---------------------------------------------------------------------------------------------
# Discretisation (§7.5b)


def van_loan(a: NDArray, gqg: NDArray, dt_s: float) -> tuple[NDArray, NDArray]:
    """Van Loan (1978): M = [[−A, GQGᵀ], [0, Aᵀ]]Δt, expm(M) = [[E11, E12], [0, E22]],
    Φ = E22ᵀ, Q_d = Φ E12 (§7.5b). Returns (Φ, Q_d), Q_d symmetrised."""
    n = a.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a * dt_s
    m[:n, n:] = gqg * dt_s
    m[n:, n:] = a.T * dt_s
    e = expm(m)
    phi = e[n:, n:].T
    qd = phi @ e[:n, n:]
    return phi, 0.5 * (qd + qd.T)


def discretise(a: NDArray, b: NDArray, gqg: NDArray, dt_s: float
               ) -> tuple[NDArray, NDArray, NDArray]:
    """Sampled-data model over Δt with zero-order-hold inputs (§7.5b).

    Φ = expm(AΔt); Γ = upper-right block of expm([[A, B], [0, 0]]Δt) = ∫₀^Δt e^{Aτ} dτ B;
    Q_d by Van Loan. Returns (Φ, Γ, Q_d).
    """
    n, m_in = b.shape
    aug = np.zeros((n + m_in, n + m_in))
    aug[:n, :n] = a * dt_s
    aug[:n, n:] = b * dt_s
    e = expm(aug)
    phi = e[:n, :n]
    gamma = e[:n, n:]
    _, qd = van_loan(a, gqg, dt_s)
    return phi, gamma, qd


# ---------------------------------------------------------------------------------------------
# Observability (§7.3)


@dataclass(frozen=True)
class UnobservableMode:
    """A PBH null direction: eigenvalue s, the direction in physical units (normalised to a
    unit largest displacement/angle component) and whether it moves the force states."""

    eigenvalue: complex
    direction: NDArray[np.float64]
    moves_forces: bool
    description: str


@dataclass(frozen=True)
class ObservabilityReport:
    """Scaled PBH test at every eigenvalue of A.

    ``min_singular`` maps each distinct eigenvalue to σ_min/σ_max of the scaled PBH matrix
    [Ã − sI; C̃] (C̃ rows normalised); a mode counts as unobservable below ``tolerance``.
    """

    sensors: tuple[str, ...]
    min_singular: dict[complex, float]
    modes: tuple[UnobservableMode, ...]
    tolerance: float
    bias_robust: bool

    @property
    def forces_observable(self) -> bool:
        """True when no unobservable mode moves F_y or M_z and every mode is detectable."""
        return not any(m.moves_forces or m.eigenvalue.real >= -1e-9 for m in self.modes)


def _describe(v: NDArray, model: AugmentedModel) -> str:
    names = {Y: "y", YD: "ẏ", PSI: "ψ", PSID: "ψ̇", YS: "y_s", YSD: "ẏ_s", FY: "F_y", MZ: "M_z"}
    for i in range(N_STATE, model.n_state):
        names[i] = "dF_y/dt" if model.state_names[i] == RATE_STATE_NAMES[0] else "dM_z/dt"
    vs = np.abs(v) / model.scales  # compare in scaled units: physical ones are incommensurate
    big = {i for i in range(model.n_state) if vs[i] > 1e-6 * vs.max()}
    text = ", ".join(f"δ{names[i]} = {v[i]:.4g}" for i in sorted(big))
    if big == {PSI, MZ}:
        text += (f" — mode (i): a yaw offset held by δM_z = (k_ψ + K_gψ)·δψ "
                 f"(k_ψ + K_gψ = {model.yaw_stiffness_total_nmprad:.4g} N m/rad); "
                 "add suspension_yaw_deflection")
    elif big == {Y, YS, FY}:
        text += (f" — mode (ii): a common lateral offset held by δF_y = K_gy·δy "
                 f"(K_gy = {model.lateral_stiffness_total_npm:.4g} N/m); "
                 "add lateral_pseudo (or a wheelset-to-rail displacement)")
    return text


def _pivoted_basis(null: NDArray, model: AugmentedModel) -> NDArray:
    """Re-express a null-space basis (scaled coordinates, one column per direction) so that
    each vector is 1 on its own pivot state and 0 on the others, pivots chosen in the order
    ψ, y, y_s, ...: the §7.3 modes (i) and (ii) then come out separately, not mixed."""
    k = null.shape[1]
    order = [PSI, Y, YS, YD, PSID, YSD, FY, MZ, *range(N_STATE, null.shape[0])]
    pivots: list[int] = []
    for r in order:
        if len(pivots) == k:
            break
        cand = [*pivots, r]
        sub = null[cand]
        if np.linalg.svd(sub, compute_uv=False)[-1] > 1e-6 * np.abs(null).max():
            pivots.append(r)
    if len(pivots) < k:
        return null
    return null @ np.linalg.inv(null[pivots])


def observability_report(
    model: AugmentedModel,
    sensors: Sequence[str],
    *,
    bias_robust: bool = True,
    tolerance: float = 1e-7,
) -> ObservabilityReport:
    """Scaled PBH test (§7.3): rank [A − sI; C] = n at every eigenvalue s of A.

    The states are scaled by :data:`STATE_SCALES` and each C row normalised, then the smallest
    singular value relative to the largest is compared with ``tolerance``; the unscaled rank
    test is wrong here (§7.3). With ``bias_robust`` every accelerometer block gets a constant
    unknown bias state for the test: the gφ = g(dφ/dy)·y term of z2 formally observes mode (ii)
    through the DC level of the accelerometer only (≈ 2 s⁻² × 3.6 mm = 7e-3 m/s², below a
    typical 2e-2 m/s² MEMS bias), so a sensor set must not rely on it.
    """
    sensors = tuple(sensors)
    unknown = [s for s in sensors if s not in model.blocks]
    if unknown:
        raise ValueError(f"unknown sensor block(s): {', '.join(unknown)}")
    a_aug, c_aug = _pbh_pair(model, sensors, bias_robust)
    n = a_aug.shape[0]
    eig = np.linalg.eigvals(a_aug)
    distinct: list[complex] = [0.0 + 0.0j]
    for s in eig:
        if all(abs(s - d) > 1e-6 * max(1.0, abs(s)) for d in distinct):
            distinct.append(complex(s))
    scale_a = np.linalg.norm(a_aug, 2)
    min_sv: dict[complex, float] = {}
    modes: list[UnobservableMode] = []
    for s in distinct:
        pbh = np.vstack([a_aug - s * np.eye(n), c_aug])
        _, sv, vh = np.linalg.svd(pbh)
        ref = max(sv[0], scale_a, 1.0)
        ratio = sv / ref
        min_sv[s] = float(ratio[-1])
        null = np.nonzero(ratio < tolerance)[0]
        if null.size == 0:
            continue
        basis = _pivoted_basis(vh[null].conj().T, model)
        modes += [m for m in (_unobservable_mode(v_s, s, model) for v_s in basis.T)
                  if m is not None]
    return ObservabilityReport(sensors=sensors, min_singular=min_sv, modes=tuple(modes),
                               tolerance=tolerance, bias_robust=bias_robust)


def _pbh_pair(model: AugmentedModel, sensors: Sequence[str], bias_robust: bool):
    """Scaled A and row-normalised C of the PBH test, with a constant bias state per
    accelerometer block when ``bias_robust``."""
    a_s, _, _ = model.scaled()
    biased = [s for s in sensors if bias_robust and s in ACCELEROMETER_BLOCKS]
    nm = model.n_state
    n = nm + len(biased)
    a_aug = np.zeros((n, n))
    a_aug[:nm, :nm] = a_s
    rows = []
    for name in sensors:
        r = np.zeros(n)
        r[:nm] = model.blocks[name].c * model.scales
        if name in biased:
            r[nm + biased.index(name)] = np.linalg.norm(r[:nm]) or 1.0
        norm = np.linalg.norm(r)
        rows.append(r / norm if norm > 0 else r)
    return a_aug, (np.array(rows) if rows else np.zeros((0, n)))


def _unobservable_mode(v_s, s: complex, model: AugmentedModel) -> UnobservableMode | None:
    """The mode of one null direction (scaled, with any bias states) at eigenvalue s, in
    physical units; None for a pure accelerometer-bias direction."""
    nm = model.n_state
    v = v_s[:nm] * model.scales
    v = np.real(v) if np.allclose(np.imag(v), 0.0) else np.abs(v)
    if np.max(np.abs(v)) == 0:
        return None
    vs = np.abs(v) / model.scales
    kin = [i for i in (PSI, Y, YS) if vs[i] > 1e-6 * vs.max()]
    if kin:
        v = v / v[kin[0]]
    force_part = np.abs(v_s[list(model.force_indices)]).max() / np.abs(v_s[:nm]).max()
    return UnobservableMode(
        eigenvalue=s, direction=np.asarray(v, float), moves_forces=bool(force_part > 1e-6),
        description=f"s = {s.real:.4g}{s.imag:+.4g}j: " + _describe(v, model))


def creepages(model: AugmentedModel, y, yd, psi, psid, speed, kappa):
    """ŝ_y = (ẏ̂ + r0 (dφ/dy) ẏ̂)/V − ψ̂ and ŝ_xL = aκ − λŷ/r0 − aψ̂̇/V (§8.2), on floats or
    arrays alike."""
    m = model
    s_y = (yd * (1.0 + m.rolling_radius_m * m.roll_per_m)) / speed - psi
    s_xl = (m.half_spacing_m * kappa - m.conicity * y / m.rolling_radius_m
            - m.half_spacing_m * psid / speed)
    return s_y, s_xl
