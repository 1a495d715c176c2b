"""Wheel–rail creep forces: Polach 2005 law, linear Kalker coefficients and spin (docs/physics.md
§2).

Conventions (docs/physics.md §1): creepage is the rigid slip velocity of the wheel relative to the
rail
divided by V; forces and the yaw moment act from the rail ON THE WHEEL and oppose the creepage
(linear limit F = −f·s).  Semi-axes are a_e (rolling direction, x) and b_e (lateral, y); the name
``a`` is reserved for the half contact-point spacing (docs/physics.md §0.3).

All force functions broadcast over every array argument (floats in → numpy floats out) and use no
Python loops, so they can sit in the simulator's right-hand side.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "CONDITIONS",
    "CONDITION_CODES",
    "PAPER_PRESETS",
    "POLACH_2005_PRESETS",
    "SPIN_METHODS",
    "UNKNOWN_CODE",
    "AdhesionPreset",
    "ContactPatch",
    "flange_contact",
    "friction_coefficient",
    "kalker_coefficients",
    "kalker_spin_coefficient",
    "open_rails_preset",
    "polach_force",
    "polach_wheel",
    "preset_family",
    "stacked_presets",
    "wheel_creep_forces",
]

CONDITIONS: tuple[str, ...] = ("dry", "wet", "low", "very_low")
"""Adhesion conditions; the order is the message code 0..3."""
CONDITION_CODES: dict[str, int] = {name: code for code, name in enumerate(CONDITIONS)}
UNKNOWN_CODE = 255
SPIN_METHODS: tuple[str, ...] = ("none", "linear", "polach1999")

# Creepage magnitudes beyond _S_CAP are saturated to double precision in ε (g(ε) = π/2 exactly for
# any load below ~1e180 N); capping s inside ε, and ε itself, keeps ε² finite for any finite input
# without changing any result.  The slip velocity w = |V| s is never capped.
_S_CAP = 1e200
_EPS_CAP = 1e100
_FLOAT_MAX = float(np.finfo(float).max)
#: flange slip below which friction builds up linearly (full sliding above, §4.5)
_FLANGE_SLIP_REG = 1e-3


# --------------------------------------------------------------------------------------------
# Adhesion presets, docs/physics.md §2.2
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class AdhesionPreset:
    """Polach 2005 curve parameters for one adhesion condition (docs/physics.md §2.1, §2.2).

    ``k_a``, ``k_s``: reduction factors in the areas of adhesion and slip; ``mu0``: limiting
    (maximum) friction coefficient; ``a_ratio``: A = μ∞/μ0; ``b_spm``: B [s/m], with the slip
    velocity w in m/s (eq 6).  The Coulomb bound |F| ≤ μ(w)Q of eq 1 (corrected) holds for every
    creepage only when k_s ≤ k_a, which all built-in presets satisfy.
    """

    name: str
    k_a: float
    k_s: float
    mu0: float
    a_ratio: float
    b_spm: float

    def __post_init__(self) -> None:
        for key in ("k_a", "k_s", "mu0", "a_ratio", "b_spm"):
            value = getattr(self, key)
            if not math.isfinite(value) or value < 0.0:
                raise ValueError(f"AdhesionPreset {self.name!r}: {key} must be finite and >= 0 "
                                 f"(got {value})")
        if self.mu0 <= 0.0 or self.a_ratio <= 0.0 or self.k_a + self.k_s <= 0.0:
            raise ValueError(f"AdhesionPreset {self.name!r}: mu0, a_ratio and k_a + k_s must be "
                             f"> 0 (got {self.mu0}, {self.a_ratio}, {self.k_a + self.k_s})")

    @property
    def kalker_slope_ratio(self) -> float:
        """Initial creep slope relative to linear Kalker, (k_A + k_S)/2 (docs/physics.md §2.3)."""
        return 0.5 * (self.k_a + self.k_s)


PAPER_PRESETS: dict[str, AdhesionPreset] = {
    # The paper's Table 2 (Charles et al. 2008), docs/physics.md §2.2.
    "dry": AdhesionPreset("paper_dry", k_a=1.00, k_s=1.00, mu0=0.55, a_ratio=0.40, b_spm=0.60),
    "wet": AdhesionPreset("paper_wet", k_a=1.00, k_s=1.00, mu0=0.30, a_ratio=0.40, b_spm=0.20),
    "low": AdhesionPreset("paper_low", k_a=0.60, k_s=0.20, mu0=0.06, a_ratio=0.40, b_spm=0.20),
    "very_low": AdhesionPreset("paper_very_low", k_a=0.30, k_s=0.10, mu0=0.03, a_ratio=0.40,
                               b_spm=0.10),
}

POLACH_2005_PRESETS: dict[str, AdhesionPreset] = {
    # Polach 2005 recommended sets; μ0 from the Open Rails interpolation (docs/physics.md §2.2).
    "dry": AdhesionPreset("polach2005_dry", k_a=1.00, k_s=0.40, mu0=0.55, a_ratio=0.40,
                          b_spm=0.60),
    "wet": AdhesionPreset("polach2005_wet", k_a=0.30, k_s=0.10, mu0=0.30, a_ratio=0.40,
                          b_spm=0.20),
}

_FAMILIES: dict[str, dict[str, AdhesionPreset]] = {
    "paper": PAPER_PRESETS,
    "polach2005": POLACH_2005_PRESETS,
}


def preset_family(name: str) -> dict[str, AdhesionPreset]:
    """Presets of a named family: ``"paper"`` (default, Table 2) or ``"polach2005"`` (§2.2)."""
    try:
        return _FAMILIES[name]
    except KeyError:
        raise ValueError(f"unknown preset family {name!r}; expected one of "
                         f"{', '.join(_FAMILIES)}") from None


def open_rails_preset(mu0: float) -> AdhesionPreset:
    """Continuous preset family of the older Open Rails ``PolachCalculator`` (docs/physics.md §2.2).

    B = 1.6μ0 − 0.28 (floor 0.2), k_A = 2.8μ0 − 0.54 (floor 0.3), k_S = 1.2μ0 − 0.26 (floor 0.1),
    A = 0.4.  Reproduces the Polach 2005 dry set at μ0 = 0.55 and the wet set at μ0 = 0.30.  No
    upper clamp is applied (§2.2 gives none), so k_A > 1 for μ0 > 0.55.
    """
    mu0 = float(mu0)
    if not math.isfinite(mu0) or mu0 <= 0.0:
        raise ValueError(f"open_rails_preset: mu0 must be finite and > 0 (got {mu0})")
    return AdhesionPreset(
        name=f"open_rails_mu{mu0:g}",
        k_a=max(2.8 * mu0 - 0.54, 0.3),
        k_s=max(1.2 * mu0 - 0.26, 0.1),
        mu0=mu0,
        a_ratio=0.4,
        b_spm=max(1.6 * mu0 - 0.28, 0.2),
    )


class StackedPresets(NamedTuple):
    """Several presets' parameters as (k, 1) columns: :func:`polach_force` then broadcasts over
    presets (rows) and creepages (columns), element by element the arithmetic of one preset."""

    names: tuple[str, ...]
    k_a: np.ndarray
    k_s: np.ndarray
    mu0: np.ndarray
    a_ratio: np.ndarray
    b_spm: np.ndarray


def stacked_presets(presets: Mapping[str, AdhesionPreset]) -> StackedPresets:
    """:class:`StackedPresets` of ``presets`` in their order."""
    def col(key):
        return np.array([[getattr(p, key)] for p in presets.values()], dtype=float)

    return StackedPresets(tuple(presets), col("k_a"), col("k_s"), col("mu0"), col("a_ratio"),
                          col("b_spm"))


def friction_coefficient(preset: AdhesionPreset, slip_velocity_mps: ArrayLike) -> np.ndarray:
    """Friction coefficient μ(w) = μ0 [(1 − A) exp(−B w) + A], docs/physics.md §2.1 eq 6.

    ``slip_velocity_mps`` is the slip (creep) velocity magnitude w = V·s [m/s]; its sign is ignored.
    """
    w = np.abs(slip_velocity_mps)
    if np.ndim(preset.b_spm) > 0:  # stacked presets (column arrays): both cases element-wise
        with np.errstate(invalid="ignore"):
            mu = preset.mu0 * ((1.0 - preset.a_ratio) * np.exp(-preset.b_spm * w)
                               + preset.a_ratio)
        return np.where(preset.b_spm == 0.0, preset.mu0, mu)
    if preset.b_spm == 0.0:  # constant μ; also avoids 0·∞ for an overflowing w
        return np.full_like(w, preset.mu0, dtype=float)[()]
    return preset.mu0 * ((1.0 - preset.a_ratio) * np.exp(-preset.b_spm * w) + preset.a_ratio)


# --------------------------------------------------------------------------------------------
# Linear Kalker coefficients, docs/physics.md §2.4
# --------------------------------------------------------------------------------------------
# Abscissa a_e/b_e: 0.1 … 1.0, then 1/0.9 … 1/0.1 (the table's 1.11, 1.25, … are these reciprocals).
_AB_NODES = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
                     + [1.0 / g for g in (0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1)])
# Rows ν = 0, 0.25, 0.5 (docs/physics.md §2.4 table; ORVD KALKER_COEFFICIENTS.en.md).
_C11 = np.array([
    [2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40,
     3.51, 3.65, 3.82, 4.06, 4.37, 4.84, 5.57, 6.96, 10.7],
    [3.31, 3.37, 3.44, 3.53, 3.62, 3.72, 3.81, 3.91, 4.01, 4.12,
     4.22, 4.36, 4.54, 4.78, 5.10, 5.57, 6.34, 7.78, 11.7],
    [4.85, 4.81, 4.80, 4.82, 4.83, 4.91, 4.97, 5.05, 5.12, 5.20,
     5.30, 5.42, 5.58, 5.80, 6.11, 6.57, 7.34, 8.82, 12.9],
])
_C22 = np.array([
    [2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40,
     3.51, 3.65, 3.82, 4.06, 4.37, 4.84, 5.57, 6.96, 10.7],
    [2.52, 2.63, 2.75, 2.88, 3.01, 3.14, 3.28, 3.41, 3.54, 3.67,
     3.81, 3.99, 4.21, 4.50, 4.90, 5.48, 6.40, 8.14, 12.8],
    [2.53, 2.66, 2.81, 2.98, 3.14, 3.31, 3.48, 3.65, 3.82, 3.98,
     4.16, 4.39, 4.67, 5.04, 5.56, 6.31, 7.51, 9.79, 16.0],
])
_C23 = np.array([
    [0.334, 0.483, 0.607, 0.720, 0.827, 0.930, 1.03, 1.13, 1.23, 1.33,
     1.44, 1.58, 1.76, 2.01, 2.35, 2.88, 3.79, 5.72, 12.2],
    [0.473, 0.603, 0.715, 0.823, 0.929, 1.03, 1.14, 1.25, 1.36, 1.47,
     1.59, 1.75, 1.95, 2.23, 2.62, 3.24, 4.32, 6.63, 14.6],
    [0.731, 0.809, 0.889, 0.977, 1.07, 1.18, 1.29, 1.40, 1.51, 1.63,
     1.77, 1.94, 2.18, 2.50, 2.96, 3.70, 5.01, 7.89, 18.0],
])
# C33 (spin moment) is NOT in the §2.4 source; these are Kalker's textbook values as commonly
# reproduced (Kalker 1967 table), [not found -> default: textbook, not verified against a primary
# source].  Consistency only: the closed-form fit of §2.4 gives c33 = 1.186 at a/b = 1, ν = 0.25.
_C33 = np.array([
    [6.42, 3.46, 2.49, 2.02, 1.74, 1.56, 1.43, 1.34, 1.27, 1.21,
     1.16, 1.10, 1.05, 1.01, 0.958, 0.912, 0.868, 0.828, 0.795],
    [8.28, 4.27, 2.96, 2.32, 1.93, 1.68, 1.50, 1.37, 1.27, 1.19,
     1.11, 1.04, 0.965, 0.892, 0.819, 0.747, 0.674, 0.601, 0.526],
    [11.7, 5.66, 3.72, 2.77, 2.22, 1.86, 1.60, 1.42, 1.27, 1.16,
     1.06, 0.954, 0.852, 0.751, 0.650, 0.549, 0.446, 0.341, 0.228],
])
_NU_NODES = (0.0, 0.25, 0.5)


def _check_table_domain(ae_over_be: np.ndarray, poisson: np.ndarray) -> None:
    if np.any(~np.isfinite(ae_over_be)) or np.any(ae_over_be < 0.1) or np.any(ae_over_be > 10.0):
        raise ValueError(f"a_e/b_e must lie in [0.1, 10] (Kalker table, docs/physics.md §2.4); "
                         f"got {ae_over_be}")
    if np.any(~np.isfinite(poisson)) or np.any(poisson < 0.0) or np.any(poisson > 0.5):
        raise ValueError("Poisson's ratio must lie in [0, 0.5] (docs/physics.md §2.4); "
                         f"got {poisson}")


def _table_lookup(table: np.ndarray, ae_over_be: np.ndarray, poisson: np.ndarray) -> np.ndarray:
    """Piecewise-linear in a_e/b_e, then quadratic Lagrange in ν through 0, 0.25, 0.5 (§2.4)."""
    rows = [np.interp(ae_over_be, _AB_NODES, row) for row in table]
    n0, n1, n2 = _NU_NODES
    l0 = (poisson - n1) * (poisson - n2) / ((n0 - n1) * (n0 - n2))
    l1 = (poisson - n0) * (poisson - n2) / ((n1 - n0) * (n1 - n2))
    l2 = (poisson - n0) * (poisson - n1) / ((n2 - n0) * (n2 - n1))
    return l0 * rows[0] + l1 * rows[1] + l2 * rows[2]


def _as_output(x: np.ndarray) -> float | np.ndarray:
    return float(x) if np.ndim(x) == 0 else x


def kalker_coefficients(ae_over_be: ArrayLike, poisson: ArrayLike
                        ) -> tuple[float | np.ndarray, float | np.ndarray, float | np.ndarray]:
    """Kalker's linear creep coefficients (C11, C22, C23) from the table of docs/physics.md §2.4.

    ``ae_over_be`` is a_e/b_e (rolling over lateral semi-axis), valid in [0.1, 10]; ``poisson`` ν in
    [0, 0.5].  Interpolation as ORVD: piecewise-linear in a_e/b_e, quadratic Lagrange in ν.  Values
    outside the table raise ValueError (no extrapolation).  Floats in → floats out.
    """
    ab = np.asarray(ae_over_be, dtype=float)
    nu = np.asarray(poisson, dtype=float)
    _check_table_domain(ab, nu)
    return tuple(_as_output(_table_lookup(t, ab, nu)) for t in (_C11, _C22, _C23))  # type: ignore[return-value]


def kalker_spin_coefficient(ae_over_be: ArrayLike, poisson: ArrayLike) -> float | np.ndarray:
    """Kalker's spin-moment coefficient C33, same interpolation as :func:`kalker_coefficients`.

    Textbook values, [not found -> default: not verified against a primary source] (docs/physics.md
    §2.4).
    """
    ab = np.asarray(ae_over_be, dtype=float)
    nu = np.asarray(poisson, dtype=float)
    _check_table_domain(ab, nu)
    return _as_output(_table_lookup(_C33, ab, nu))


@lru_cache(maxsize=256)
def _coefficients_cached(ae_over_be: float, poisson: float) -> tuple[float, float, float, float]:
    c11, c22, c23 = kalker_coefficients(ae_over_be, poisson)
    return float(c11), float(c22), float(c23), float(kalker_spin_coefficient(ae_over_be, poisson))


# --------------------------------------------------------------------------------------------
# Contact patch, docs/physics.md §2.4, §2.6
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ContactPatch:
    """Elliptical contact patch and its linear Kalker coefficients (docs/physics.md §2.4, §2.6).

    ``semi_axis_x_m`` = a_e (rolling direction), ``semi_axis_y_m`` = b_e (lateral),
    ``shear_modulus_pa`` = G, ``poisson`` = ν.  Derived at construction:

    * c11, c22, c23, c33 — Kalker coefficients at a_e/b_e, ν (§2.4 table; c33 textbook/unverified)
    * f11 = G a_e b_e C11 [N], f22 = G a_e b_e C22 [N], f23 = G (a_e b_e)^(3/2) C23 [N m],
      f33 = G (a_e b_e)² C33 [N m²] (§2.4; the f33 form is textbook, not verified)
    """

    semi_axis_x_m: float
    semi_axis_y_m: float
    shear_modulus_pa: float
    poisson: float
    c11: float = field(init=False, repr=False, compare=False)
    c22: float = field(init=False, repr=False, compare=False)
    c23: float = field(init=False, repr=False, compare=False)
    c33: float = field(init=False, repr=False, compare=False)
    f11_n: float = field(init=False, repr=False, compare=False)
    f22_n: float = field(init=False, repr=False, compare=False)
    f23_nm: float = field(init=False, repr=False, compare=False)
    f33_nm2: float = field(init=False, repr=False, compare=False)
    # π G a_e b_e / 4: ε = this · c_jj s / (Q μ), §2.1.
    _eps_factor: float = field(init=False, repr=False, compare=False)
    # Polach 1999 spin factor K_S = 1 + 6.3 (1 − exp(−a_e/b_e)), §2.5.
    _spin_k_s: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        a_e, b_e, g = self.semi_axis_x_m, self.semi_axis_y_m, self.shear_modulus_pa
        for key, value in (("semi_axis_x_m", a_e), ("semi_axis_y_m", b_e),
                           ("shear_modulus_pa", g)):
            if not math.isfinite(value) or value <= 0.0:
                raise ValueError(f"ContactPatch: {key} must be finite and > 0 (got {value})")
        self._set_derived(*_coefficients_cached(a_e / b_e, float(self.poisson)))

    def _set_derived(self, c11: float, c22: float, c23: float, c33: float) -> None:
        a_e, b_e, g = self.semi_axis_x_m, self.semi_axis_y_m, self.shear_modulus_pa
        ab = a_e * b_e
        derived = {
            "c11": c11, "c22": c22, "c23": c23, "c33": c33,
            "f11_n": g * ab * c11, "f22_n": g * ab * c22,
            "f23_nm": g * ab ** 1.5 * c23, "f33_nm2": g * ab**2 * c33,
            "_eps_factor": 0.25 * math.pi * g * ab,
            "_spin_k_s": 1.0 + 6.3 * (1.0 - math.exp(-a_e / b_e)),
        }
        for key, value in derived.items():
            object.__setattr__(self, key, value)

    def scaled(self, load_ratio: float) -> ContactPatch:
        """Patch under a load N = load_ratio·N_ref: Hertz a_e, b_e ∝ N^(1/3) (docs/physics.md §2.6).

        Hence f11, f22 ∝ N^(2/3), f23 ∝ N, f33 ∝ N^(4/3); a_e/b_e and the C's are unchanged.
        """
        if not math.isfinite(load_ratio) or load_ratio <= 0.0:
            raise ValueError(f"ContactPatch.scaled: load_ratio must be finite and > 0 "
                             f"(got {load_ratio})")
        k = float(load_ratio) ** (1.0 / 3.0)
        # a_e/b_e is unchanged, so reuse the C's rather than re-reading the table (hot loop).
        new = object.__new__(ContactPatch)
        for key, value in (("semi_axis_x_m", self.semi_axis_x_m * k),
                           ("semi_axis_y_m", self.semi_axis_y_m * k),
                           ("shear_modulus_pa", self.shear_modulus_pa), ("poisson", self.poisson)):
            object.__setattr__(new, key, value)
        new._set_derived(self.c11, self.c22, self.c23, self.c33)
        return new


# --------------------------------------------------------------------------------------------
# Polach 2005, docs/physics.md §2.1
# --------------------------------------------------------------------------------------------
def _direction(creepage_x: ArrayLike, creepage_y: ArrayLike):
    """Total creepage s (eq 3) and unit vector (s_x/s, s_y/s); (0, 0) at s = 0, never 0/0."""
    # hypot overflows only beyond the largest float; clipping keeps the direction and w = V·s
    # meaningful there (no ∞/∞ or 0·∞).
    s = np.minimum(np.hypot(creepage_x, creepage_y), _FLOAT_MAX)
    s_safe = s + (s == 0.0)  # divide (not multiply by 1/s): 1/s overflows for subnormal s
    return s, creepage_x / s_safe, creepage_y / s_safe


def _polach_magnitude(s, u_x, u_y, normal_load_n, speed_mps, preset, patch):
    """Returns (|F| of the corrected eq 1, μ(w), load clamped at 0); Q·μ = 0 is guarded."""
    q = np.maximum(normal_load_n, 0.0)  # a lifted wheel (Q ≤ 0) carries no creep force
    s_c = np.minimum(s, _S_CAP)
    mu = friction_coefficient(preset, np.abs(speed_mps) * s)  # eq 6, w = V s
    c_jj = np.hypot(patch.c11 * u_x, patch.c22 * u_y)          # §2.1, 0 at s = 0
    q_mu = q * mu
    eps = np.minimum(patch._eps_factor * c_jj * s_c / (q_mu + (q_mu == 0.0)), _EPS_CAP)
    x_a = preset.k_a * eps
    # Corrected eq 1 (squared denominator, docs/physics.md §0.3, §2.1).
    g = x_a / (1.0 + x_a * x_a) + np.arctan(preset.k_s * eps)
    return (2.0 / math.pi) * q_mu * g, mu, q


def polach_force(creepage_x: ArrayLike, creepage_y: ArrayLike, normal_load_n: ArrayLike,
                 speed_mps: ArrayLike, preset: AdhesionPreset, patch: ContactPatch
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Polach 2005 creep forces on the wheel, corrected form of docs/physics.md §2.1 (eqs 1–6).

    F = (2Qμ/π)[k_A ε/(1 + (k_A ε)²) + arctan(k_S ε)],  ε = π G a_e b_e c_jj s/(4 Q μ),
    c_jj = sqrt((c11 s_x/s)² + (c22 s_y/s)²),  μ = μ(w) (eq 6) with w = |V| s,
    F_x = −F s_x/s,  F_y = −F s_y/s.

    No iteration (μ depends on s only through w).  The direction s/|s| is formed with a guarded
    denominator, so s = 0 gives exactly F = 0, and for small ε the expression tends to the linear
    limit −((k_A + k_S)/2) G a_e b_e c_jj s (§2.1, §2.3) without cancellation.  Loads Q ≤ 0 give
    zero force.  Returns ``(force_x_n, force_y_n)``, broadcast over all array arguments.
    """
    s, u_x, u_y = _direction(creepage_x, creepage_y)
    magnitude, _, _ = _polach_magnitude(s, u_x, u_y, normal_load_n, speed_mps, preset, patch)
    return -magnitude * u_x, -magnitude * u_y


def _polach_1999(creepage_x, creepage_y, spin_per_m, normal_load_n, speed_mps, preset, patch):
    """Polach 1999 spin method with the Polach 2005 curve (docs/physics.md §2.5).

    s_yC = s_y + φ_s a_e if |s_y + φ_s a_e| > |s_y| else s_y (the rule as usually quoted; see the
    §2.5 branch note), s_C = sqrt(s_x² + s_yC²), ε = π G a_e b_e c_jj s_C/(4Qμ) with c_jj from the
    translational creepage, μ_F = (2μ/π)(k_A ε/(1 + (k_A ε)²) + arctan(k_S ε)), μ = μ(|V| s).
    The spin term uses ε_M = 8 b_e sqrt(a_e b_e) G c23 |s_yC|/(3 K_S Q μ) and the bracket of §2.5,
    (9/16) a_e μ K_S [ε_M(−δ_M³/3 + δ_M²/2 − 1/6) + (1/3)(1 − δ_M²)^(3/2)],
    δ_M = (ε_M² − 1)/(ε_M² + 1), which simplifies exactly to F_yS = (3/8) a_e μ K_S ε_M/(1 + ε_M²)²
    (evaluated in that form: no cancellation near δ_M = ±1).
    F_x = −Q μ_F s_x/s_C,  F_y = −Q (μ_F s_y + F_yS φ_s)/s_C.
    """
    a_e, b_e = patch.semi_axis_x_m, patch.semi_axis_y_m
    s, u_x, u_y = _direction(creepage_x, creepage_y)
    s_y_spin = creepage_y + spin_per_m * a_e
    s_yc = np.where(np.abs(s_y_spin) > np.abs(creepage_y), s_y_spin, creepage_y)
    s_cmb = np.minimum(np.hypot(creepage_x, s_yc), _FLOAT_MAX)
    s_cmb_safe = s_cmb + (s_cmb == 0.0)
    q = np.maximum(normal_load_n, 0.0)
    mu = friction_coefficient(preset, np.abs(speed_mps) * s)
    q_mu = q * mu
    inv_q_mu = 1.0 / (q_mu + (q_mu == 0.0))
    c_jj = np.hypot(patch.c11 * u_x, patch.c22 * u_y)
    s_cmb_c = np.minimum(s_cmb, _S_CAP)
    eps = np.minimum(patch._eps_factor * c_jj * s_cmb_c * inv_q_mu, _EPS_CAP)
    x_a = preset.k_a * eps
    q_mu_f = (2.0 / math.pi) * q_mu * (x_a / (1.0 + x_a * x_a) + np.arctan(preset.k_s * eps))
    k_spin = patch._spin_k_s
    eps_m = np.minimum(
        (8.0 / 3.0) * b_e * math.sqrt(a_e * b_e) * patch.shear_modulus_pa * patch.c23
        / k_spin * np.minimum(np.abs(s_yc), _S_CAP) * inv_q_mu,
        _EPS_CAP,
    )
    one_eps2 = 1.0 + eps_m * eps_m
    q_f_ys = 0.375 * a_e * k_spin * q_mu * eps_m / one_eps2 / one_eps2  # Q·F_yS
    force_x = -q_mu_f * (creepage_x / s_cmb_safe)
    force_y = -(q_mu_f * (creepage_y / s_cmb_safe) + q_f_ys * (spin_per_m / s_cmb_safe))
    return force_x, force_y, mu, q


def polach_wheel(sx: float, sy: float, spin: float, q: float, k_a: float, k_s: float,
                 mu0: float, a_ratio: float, b_spm: float, speed_mps: float, g_ab: float,
                 c11: float, c22: float, f23: float, f33: float, limit: float = 0.0
                 ) -> tuple[float, float, float]:
    """(F_x, F_y, M_z) on one wheel from Polach 2005 (§2.1, squared denominator) with linear spin
    (§2.5), on floats: creepages s_x, s_y, spin ω [1/m], normal load Q, the preset's k_A, k_S,
    μ0, A, B [s/m], speed V, G·a·b of the patch and its Kalker c11, c22, f23 [N m], f33 [N m²].
    With ``limit`` ≠ 0 the combined (F_x, F_y), spin included, is scaled back to |F| ≤ μ(w)Q
    (§2.5 "Friction limit"; ``wheel_creep_forces(..., limit_to_friction=True)``).

    Plain ``math`` on scalars, the same function for the simulator's Python path and, compiled,
    for :mod:`rail_adhesion.sim.rk4_kernel`; :func:`wheel_creep_forces` is the vectorised form
    (tests compare the two)."""
    s = math.sqrt(sx * sx + sy * sy)
    mu = mu0
    if s == 0.0:
        fx = 0.0   # zero creepage, zero force (the §2.1 expression tends to its linear limit)
        fy = 0.0
    else:
        mu = mu0 * ((1.0 - a_ratio) * math.exp(-b_spm * speed_mps * s) + a_ratio)
        cx = c11 * sx
        cy = c22 * sy
        c_jj = math.sqrt(cx * cx + cy * cy) / s
        eps = math.pi * g_ab * c_jj * s / (4.0 * q * mu)
        ke = k_a * eps
        force = (2.0 * q * mu / math.pi) * (ke / (1.0 + ke * ke) + math.atan(k_s * eps))
        fx = -force * sx / s
        fy = -force * sy / s
    fy -= f23 * spin
    mz = f23 * sy - f33 * spin
    if limit != 0.0:
        magnitude = math.sqrt(fx * fx + fy * fy)
        bound = mu * max(q, 0.0)
        if magnitude > bound:   # spin pushed the wheel past Coulomb: full sliding
            ratio = bound / magnitude
            fx *= ratio
            fy *= ratio
    return fx, fy, mz


def flange_contact(y_rel_m: float, lateral_rate_mps: float, yaw_rad: float,
                   yaw_rate_radps: float, kappa_per_m: float, speed_mps: float,
                   half_spacing_m: float, rolling_radius_m: float, clearance_m: float,
                   stiffness_npm: float, angle_rad: float, friction: float,
                   radius_offset_m: float) -> tuple[float, float, float, float]:
    """Flange contact of the wheel on the side the wheelset has moved to (docs/physics.md
    §4.5): (lateral force on the wheelset F_fl [N], the flange's longitudinal creep force
    F_xf [N], its yaw moment M_f [N m], the flange normal force N_f [N]); all 0 on the tread.

    Beyond the clearance y_fl the flange face (angle γ to the horizontal) is pressed with
    N_f = k_fl (|y_rel| − y_fl)/sin γ, so that its lateral part is the spring k_fl·d of the
    minimum model. The contact slides: longitudinally by s_xf = ±aκ − Δr_f/r0 ∓ a ψ̇/V (the
    flange radius r0 + Δr_f turns faster than the rail passes) and across the face by
    s_tf = (ẏ/V − ψ) cos γ; the friction μ_f N_f opposes that slip (regularised below
    s_reg = 1e-3). F_fl = −sign(y_rel)·N_f sin γ + F_tf cos γ, M_f = ∓a F_xf (left wheel:
    lateral position +a)."""
    d = abs(y_rel_m) - clearance_m
    if d <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    side = 1.0 if y_rel_m > 0.0 else -1.0           # +1: the left wheel's flange
    sin_g = math.sin(angle_rad)
    cos_g = math.cos(angle_rad)
    normal = stiffness_npm * d / sin_g
    a = half_spacing_m
    s_x = side * a * kappa_per_m - radius_offset_m / rolling_radius_m \
        - side * a * yaw_rate_radps / speed_mps
    s_t = (lateral_rate_mps / speed_mps - yaw_rad) * cos_g
    s = math.sqrt(s_x * s_x + s_t * s_t)
    scale = friction * normal / math.sqrt(s * s + _FLANGE_SLIP_REG * _FLANGE_SLIP_REG)
    f_x = -scale * s_x
    f_t = -scale * s_t
    f_lat = -side * normal * sin_g + f_t * cos_g
    return f_lat, f_x, -side * a * f_x, normal


def wheel_creep_forces(creepage_x: ArrayLike, creepage_y: ArrayLike, spin_per_m: ArrayLike,
                       normal_load_n: ArrayLike, speed_mps: ArrayLike, preset: AdhesionPreset,
                       patch: ContactPatch, spin_method: str = "linear",
                       limit_to_friction: bool = False
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Creep forces and yaw moment on one wheel, Polach 2005 plus spin (docs/physics.md §2.1, §2.5).

    ``spin_method``:

    * ``"none"`` — Polach 2005 only (§2.1); M_z = 0.
    * ``"linear"`` (paper default, §2.5) — F_y gets −f23 φ_s; M_z = f23 s_y − f33 φ_s (§2.4).
      Linear spin is not bounded by friction and does not depend on Q (§2.5 caution).
    * ``"polach1999"`` — Polach's 1999 spin method with the 2005 curve (§2.5, branch rule
      s_yC = s_y + φ_s a_e when |s_y + φ_s a_e| > |s_y|); M_z as for ``"linear"`` (the method
      gives no moment).

    ``limit_to_friction`` scales (F_x, F_y) so that |F| ≤ μ(w)Q with w = |V| sqrt(s_x² + s_y²)
    (§2.5 option a); M_z is not scaled.  ``spin_per_m`` is the spin creepage φ_s [1/m].
    Returns ``(force_x_n, force_y_n, yaw_moment_nm)`` with the broadcast shape of all inputs.
    """
    if spin_method == "polach1999":
        force_x, force_y, mu, q = _polach_1999(creepage_x, creepage_y, spin_per_m, normal_load_n,
                                               speed_mps, preset, patch)
    elif spin_method in ("linear", "none"):
        s, u_x, u_y = _direction(creepage_x, creepage_y)
        magnitude, mu, q = _polach_magnitude(s, u_x, u_y, normal_load_n, speed_mps, preset,
                                             patch)
        force_x = -magnitude * u_x
        force_y = -magnitude * u_y
        if spin_method == "linear":
            force_y = force_y - patch.f23_nm * spin_per_m
    else:
        raise ValueError(f"unknown spin_method {spin_method!r}; expected one of "
                         f"{', '.join(SPIN_METHODS)}")

    if spin_method == "none":
        yaw_moment = 0.0 * (force_x + spin_per_m)
    else:
        yaw_moment = patch.f23_nm * creepage_y - patch.f33_nm2 * spin_per_m

    if limit_to_friction:
        magnitude = np.hypot(force_x, force_y)
        with np.errstate(over="ignore"):  # a subnormal |F|: the ratio is ∞, the scale 1
            scale = np.minimum(1.0, mu * q / (magnitude + (magnitude == 0.0)))
        force_x = force_x * scale
        force_y = force_y * scale

    shape = np.broadcast_shapes(np.shape(creepage_x), np.shape(creepage_y), np.shape(spin_per_m),
                                np.shape(normal_load_n), np.shape(speed_mps))
    return tuple(_broadcast(x, shape) for x in (force_x, force_y, yaw_moment))


def _broadcast(x, shape):
    if np.shape(x) == shape:
        return x
    return np.broadcast_to(x, shape).copy()
