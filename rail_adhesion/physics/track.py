"""Track geometry along the chainage: curvature, cant, position, irregularity, adhesion (§5).

Conventions (docs/physics.md §1): signed curvature κ > 0 for a right-hand curve (track turns toward
−y, left rail high); signed cant θ_c > 0 with the left rail raised, sign θ_c = sign κ on designed
track. Every evaluation method accepts a float or an array of chainages x [m] and returns the
same shape; chainage outside [0, length_m] is clamped to the track ends.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from rail_adhesion.physics.contact import CONDITION_CODES, CONDITIONS

__all__ = [
    "GERMAN_SPECTRUM",
    "SEGMENT_CURVE",
    "SEGMENT_STRAIGHT",
    "SEGMENT_TRANSITION",
    "AdhesionMap",
    "AlignmentIrregularity",
    "GeoOrigin",
    "Section",
    "TabulatedIrregularity",
    "Track",
    "german_alignment_psd",
    "german_alignment_variance",
]

SEGMENT_STRAIGHT, SEGMENT_TRANSITION, SEGMENT_CURVE = 0, 1, 2
_SEGMENT_CODES = {"straight": SEGMENT_STRAIGHT, "transition": SEGMENT_TRANSITION,
                  "curve": SEGMENT_CURVE}

# WGS84 ellipsoid.
_WGS84_A_M = 6378137.0
_WGS84_F = 1.0 / 298.257223563
_WGS84_E2 = _WGS84_F * (2.0 - _WGS84_F)

#: Spacing of the grid on which heading and position are integrated and then interpolated.
_GEO_STEP_M = 0.25


def local_plane_radii_m(lat_deg: float) -> tuple[float, float]:
    """(meridian radius M, parallel radius N cos φ0) [m] of the WGS84 local plane at latitude
    φ0: north = M Δφ, east = N cos φ0 Δλ (:meth:`Track.latlon`)."""
    lat0 = math.radians(lat_deg)
    w = 1.0 - _WGS84_E2 * math.sin(lat0) ** 2
    meridian = _WGS84_A_M * (1.0 - _WGS84_E2) / w**1.5
    prime_vertical = _WGS84_A_M / math.sqrt(w)
    return meridian, prime_vertical * math.cos(lat0)


def _as_array(x: ArrayLike) -> tuple[np.ndarray, bool]:
    return np.asarray(x, dtype=float), np.ndim(x) == 0


def _out(value: np.ndarray, scalar: bool):
    return value.item() if scalar else value


@dataclass(frozen=True)
class Section:
    """One piece of alignment (§5.1).

    ``kind`` is "straight", "transition" or "curve". A curve needs ``radius_m`` and
    ``direction`` ("right" → κ > 0, "left" → κ < 0); ``cant_mm`` is the cant height h (≥ 0, its
    sign follows the direction; default 0). A transition takes its end values from its neighbours.
    """

    kind: str
    length_m: float
    radius_m: float | None = None
    cant_mm: float | None = None
    direction: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in _SEGMENT_CODES:
            raise ValueError(f"unknown section kind {self.kind!r}")
        if not self.length_m > 0:
            raise ValueError(f"section length must be > 0 (got {self.length_m})")
        if self.kind == "curve":
            if self.radius_m is None or not self.radius_m > 0:
                raise ValueError(f"a curve needs radius_m > 0 (got {self.radius_m})")
            if self.direction not in ("right", "left"):
                raise ValueError(
                    f"curve direction must be 'right' or 'left' (got {self.direction!r})")
            if self.cant_mm is not None and self.cant_mm < 0:
                raise ValueError(f"cant_mm must be >= 0 (got {self.cant_mm})")
        elif (self.radius_m, self.cant_mm, self.direction) != (None, None, None):
            raise ValueError(f"a {self.kind} takes no radius_m, cant_mm or direction")

    @property
    def sign(self) -> float:
        """+1 for a right-hand curve, −1 for a left-hand curve, 0 otherwise."""
        if self.kind != "curve":
            return 0.0
        return 1.0 if self.direction == "right" else -1.0


@dataclass(frozen=True)
class GeoOrigin:
    """Geographic position and compass heading (clockwise from north) of chainage 0."""

    lat_deg: float
    lon_deg: float
    heading_deg: float = 0.0


# ---------------------------------------------------------------------------------------------
# Irregularity (§5.3)

#: German track spectrum constants (§5.3): Ω_c, Ω_r [rad/m]; alignment A_a [m rad] by level.
GERMAN_SPECTRUM = {
    "omega_c": 0.8246,
    "omega_r": 0.0206,
    "A_alignment": {"low": 2.119e-7, "high": 6.125e-7},
}


def german_alignment_psd(omega_radpm: ArrayLike, level: str = "low") -> np.ndarray:
    """S_a(Ω) = A_a Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)) [m²/(rad/m)], read as one-sided (§5.3)."""
    w = np.asarray(omega_radpm, dtype=float)
    oc, orr = GERMAN_SPECTRUM["omega_c"], GERMAN_SPECTRUM["omega_r"]
    amp = GERMAN_SPECTRUM["A_alignment"][level]
    return amp * oc**2 / ((w**2 + orr**2) * (w**2 + oc**2))


def german_alignment_variance(omega_lo: float, omega_hi: float, level: str = "low") -> float:
    """∫ S_a dΩ over [omega_lo, omega_hi] in closed form (partial fractions of §5.3's S_a)."""
    oc, orr = GERMAN_SPECTRUM["omega_c"], GERMAN_SPECTRUM["omega_r"]
    amp = GERMAN_SPECTRUM["A_alignment"][level]

    def primitive(w: float) -> float:
        return (math.atan(w / orr) / orr - math.atan(w / oc) / oc) * oc**2 / (oc**2 - orr**2)

    return amp * (primitive(omega_hi) - primitive(omega_lo))


#: Grid spacing of :meth:`AlignmentIrregularity.tabulated` [m]: 20 nodes per shortest wave.
TABULATION_STEP_M = 0.05


class AlignmentIrregularity:
    """Lateral alignment y_t(x) drawn from the German spectrum (§5.3), with analytic y_t′(x).

    y_t(x) = Σ_k sqrt(2 S_a(Ω_k) ΔΩ_k) cos(Ω_k x + ϕ_k), ϕ_k ~ U[0, 2π).

    Band (our choice): wavelengths from ``wavelength_min_m`` = 1 m to ``wavelength_max_m`` = 200 m,
    i.e. Ω ∈ [2π/200, 2π] rad/m — shorter waves are filtered by the contact patch and the
    wheel, longer ones are followed quasi-statically and belong to the design alignment. The band
    is split into ``n_components`` logarithmically spaced bins (S_a varies fastest at low Ω);
    Ω_k is drawn uniformly inside bin k so that the sum does not repeat with a common period.
    S_a is read as one-sided, so the variance is Σ A_k²/2 ≈ ∫ S_a dΩ over the band (an
    assumption flagged in §5.3). The random stream is derived from ``seed`` and a fixed
    stream tag, so a given seed always gives the same track, independent of the sensor noise.
    ``length_m`` is the chainage range the sample is meant for (informational; evaluation
    anywhere is defined).
    """

    STREAM_TAG = 0x7472_6B  # "trk": separates this stream from other users of the seed

    def __init__(
        self,
        level: str,
        seed: int,
        length_m: float | None = None,
        wavelength_min_m: float = 1.0,
        wavelength_max_m: float = 200.0,
        n_components: int = 512,
    ) -> None:
        if level not in GERMAN_SPECTRUM["A_alignment"]:
            raise ValueError(f"irregularity level must be 'low' or 'high' (got {level!r})")
        if not 0 < wavelength_min_m < wavelength_max_m:
            raise ValueError("need 0 < wavelength_min_m < wavelength_max_m")
        if n_components < 1:
            raise ValueError("n_components must be >= 1")
        self.level = level
        self.seed = int(seed)
        self.length_m = length_m
        self.omega_min_radpm = 2.0 * math.pi / wavelength_max_m
        self.omega_max_radpm = 2.0 * math.pi / wavelength_min_m
        rng = np.random.default_rng([self.STREAM_TAG, self.seed])
        edges = np.geomspace(self.omega_min_radpm, self.omega_max_radpm, n_components + 1)
        width = np.diff(edges)
        self.omega_radpm = edges[:-1] + rng.uniform(0.0, 1.0, n_components) * width
        self.amplitude_m = np.sqrt(2.0 * german_alignment_psd(self.omega_radpm, level) * width)
        self.phase_rad = rng.uniform(0.0, 2.0 * math.pi, n_components)

    @property
    def variance_m2(self) -> float:
        """Ensemble variance of y_t, Σ A_k²/2 [m²]."""
        return float(0.5 * np.sum(self.amplitude_m**2))

    def band_variance_m2(self) -> float:
        """∫ S_a dΩ over the configured band (closed form) [m²]."""
        return german_alignment_variance(self.omega_min_radpm, self.omega_max_radpm, self.level)

    def __call__(self, x: ArrayLike) -> tuple[np.ndarray | float, np.ndarray | float]:
        """(y_t [m], dy_t/dx [-]) at chainage x."""
        xa, scalar = _as_array(x)
        flat = xa.reshape(-1)
        y = np.empty_like(flat)
        dy = np.empty_like(flat)
        chunk = max(1, 2**20 // self.omega_radpm.size)  # bound the temporary matrix
        for i in range(0, flat.size, chunk):
            arg = np.outer(flat[i:i + chunk], self.omega_radpm) + self.phase_rad
            y[i:i + chunk] = np.cos(arg) @ self.amplitude_m
            dy[i:i + chunk] = -(np.sin(arg) @ (self.amplitude_m * self.omega_radpm))
        return _out(y.reshape(xa.shape), scalar), _out(dy.reshape(xa.shape), scalar)

    def derivative_bound(self, order: int) -> float:
        """max |d^n y_t/dx^n| ≤ Σ_k A_k Ω_k^n (every term's amplitude adds at worst)."""
        return float(np.sum(self.amplitude_m * self.omega_radpm**order))

    def tabulated(self, x_min_m: float, x_max_m: float,
                  step_m: float = TABULATION_STEP_M) -> TabulatedIrregularity:
        """y_t and y_t′ as quintic Hermite interpolants on a uniform grid over
        [x_min_m, x_max_m] (see :class:`TabulatedIrregularity` for the error bound)."""
        return TabulatedIrregularity(self, x_min_m, x_max_m, step_m)


class TabulatedIrregularity:
    """An :class:`AlignmentIrregularity` on a uniform grid, evaluated by interpolation (§5.3).

    The exact sum costs 2 × 512 trigonometric terms per point; the simulator evaluates it at
    two points per RK4 substep, which made it the largest single cost of the simulation. Here
    y_t, y_t′, y_t″, y_t‴ are computed exactly once at the nodes x_j = x_min + j h and

    * y_t between nodes is the quintic Hermite interpolant of (y_t, y_t′, y_t″) at both ends,
    * y_t′ the quintic Hermite interpolant of (y_t′, y_t″, y_t‴),

    whose remainder is f⁽⁶⁾(ξ)/6! · (x − x_j)³(x − x_{j+1})³, so (``error_bound``)

        |Δy_t| ≤ h⁶/46080 · Σ A_k Ω_k⁶,   |Δy_t′| ≤ h⁶/46080 · Σ A_k Ω_k⁷.

    For h = 0.05 m and the 1 m shortest wavelength these are ≈ 3e-12 m and ≈ 2e-11 (the
    "high" level), i.e. 1e-9 of the irregularity's standard deviation. The nodes are computed
    blockwise as e^{i(Ω x_b + ϕ)} · e^{iΩ d} (a complex matrix product, exact to rounding).
    Points outside [x_min, x_max] use the exact sum.
    """

    _BLOCK = 64  # nodes per block of the node computation

    def __init__(self, exact: AlignmentIrregularity, x_min_m: float, x_max_m: float,
                 step_m: float = TABULATION_STEP_M) -> None:
        if not step_m > 0 or not x_max_m > x_min_m:
            raise ValueError("need step_m > 0 and x_max_m > x_min_m")
        self.exact = exact
        self.step_m = float(step_m)
        self.x_min_m = float(x_min_m)
        n_int = max(1, math.ceil((x_max_m - x_min_m) / step_m))
        self.x_max_m = self.x_min_m + n_int * self.step_m
        w, amp = exact.omega_radpm, exact.amplitude_m
        d = np.arange(self._BLOCK) * self.step_m
        n_blocks = (n_int + 1 + self._BLOCK - 1) // self._BLOCK
        self._base = self.x_min_m + np.arange(n_blocks) * (self._BLOCK * self.step_m)
        rot = np.exp(1j * np.outer(w, d))  # (K, D)
        # S_p = Σ A Ω^p e^{iθ}: y = Re S0, y′ = −Im S1, y″ = −Re S2, y‴ = Im S3.
        self._weights = np.concatenate([(amp * w**p)[:, None] * rot for p in range(4)], axis=1)
        self._nodes = np.zeros((4, n_blocks * self._BLOCK))
        # the nodes are computed a group of blocks at a time, each group when a point first
        # needs it (a simulator in parts pays as it goes, on its own thread); the groups are
        # the whole table's, so every node has the value it has when all are computed at once
        self._group = max(1, 2**18 // w.size)  # blocks per product: bounds the temporaries
        self._computed = np.zeros((n_blocks + self._group - 1) // self._group, dtype=bool)
        self._n_int = n_int

    def _compute_nodes(self, j_lo: int, j_hi: int) -> None:
        """Nodes ``j_lo``..``j_hi`` (and the rest of their groups), if not yet computed."""
        span = self._group * self._BLOCK
        for g in range(j_lo // span, min(j_hi // span, self._computed.size - 1) + 1):
            if self._computed[g]:
                continue
            i = g * self._group
            e_base = np.exp(1j * (np.outer(self._base[i:i + self._group], self.exact.omega_radpm)
                                  + self.exact.phase_rad))
            s = (e_base @ self._weights).reshape(-1, 4, self._BLOCK)
            sl = slice(i * self._BLOCK, (i + s.shape[0]) * self._BLOCK)
            self._nodes[0, sl] = s[:, 0].real.ravel()
            self._nodes[1, sl] = -s[:, 1].imag.ravel()
            self._nodes[2, sl] = -s[:, 2].real.ravel()
            self._nodes[3, sl] = s[:, 3].imag.ravel()
            self._computed[g] = True

    def error_bound(self) -> tuple[float, float]:
        """Interpolation bounds (|Δy_t| [m], |Δy_t′| [-]) of the class docstring."""
        c = self.step_m**6 / 46080.0
        return c * self.exact.derivative_bound(6), c * self.exact.derivative_bound(7)

    def __call__(self, x: ArrayLike) -> tuple[np.ndarray | float, np.ndarray | float]:
        """(y_t [m], dy_t/dx [-]) at chainage x."""
        xa, scalar = _as_array(x)
        flat = xa.reshape(-1)
        u = (flat - self.x_min_m) / self.step_m
        j = np.clip(np.floor(u), 0, self._n_int - 1).astype(np.intp)
        if j.size:
            self._compute_nodes(int(j.min()), int(j.max()) + 1)
        t = u - j
        t2 = t * t
        t3 = t2 * t
        t4 = t3 * t
        t5 = t4 * t
        h0 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5
        h1 = t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5
        h2 = 0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5)
        g0 = 1.0 - h0
        g1 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5
        g2 = 0.5 * (t3 - 2.0 * t4 + t5)
        h = self.step_m
        f = self._nodes
        a, b = j, j + 1

        def hermite(p):
            return (f[p, a] * h0 + f[p, b] * g0 + h * (f[p + 1, a] * h1 + f[p + 1, b] * g1)
                    + h * h * (f[p + 2, a] * h2 + f[p + 2, b] * g2))

        y, dy = hermite(0), hermite(1)
        outside = (flat < self.x_min_m) | (flat > self.x_max_m)
        if outside.any():
            y[outside], dy[outside] = self.exact(flat[outside])
        return _out(y.reshape(xa.shape), scalar), _out(dy.reshape(xa.shape), scalar)


# ---------------------------------------------------------------------------------------------
# Track


class Track:
    """Alignment built from an ordered list of sections; chainage starts at 0 (§5.1).

    Straights have κ = θ_c = 0, curves constant κ_c = ±1/R and θ_c = ±arcsin(h/2b_r). A
    transition ramps κ and θ_c linearly (clothoid with a linear cant ramp, §5.1) from the value
    at the end of the previous section to the value at the start of the next; a missing
    neighbour (track end) counts as straight, so straight–transition–curve ramps 0 → κ_c and
    curve–transition–curve ramps κ_1 → κ_2. A transition may not touch another transition, and
    at least one of its neighbours must be a curve.

    Values are right-continuous at breakpoints (a breakpoint belongs to the section that starts
    there); κ and θ_c are continuous wherever a transition joins, dκ/dx steps there.
    """

    def __init__(
        self,
        sections: Sequence[Section],
        rail_spacing_m: float = 1.5,
        geo_origin: GeoOrigin | None = None,
        irregularity: AlignmentIrregularity | None = None,
    ) -> None:
        sections = tuple(sections)
        if not sections:
            raise ValueError("a track needs at least one section")
        if not rail_spacing_m > 0:
            raise ValueError("rail_spacing_m must be > 0")
        self.sections = sections
        self.rail_spacing_m = float(rail_spacing_m)
        self.geo_origin = geo_origin
        self.irregularity_model = irregularity

        lengths = np.array([s.length_m for s in sections], dtype=float)
        self.breakpoints_m = np.concatenate([[0.0], np.cumsum(lengths)])
        self.length_m = float(self.breakpoints_m[-1])

        # Constant-section values, then transitions from their neighbours.
        kappa = np.zeros(len(sections))
        theta = np.zeros(len(sections))
        for i, s in enumerate(sections):
            if s.kind == "curve":
                kappa[i] = s.sign / s.radius_m
                h_m = (s.cant_mm or 0.0) / 1000.0
                if h_m >= self.rail_spacing_m:
                    raise ValueError(f"cant {s.cant_mm} mm is not below the rail spacing")
                theta[i] = s.sign * math.asin(h_m / self.rail_spacing_m)
        k0, k1, t0, t1 = kappa.copy(), kappa.copy(), theta.copy(), theta.copy()
        for i, s in enumerate(sections):
            if s.kind != "transition":
                continue
            prev = sections[i - 1] if i > 0 else None
            nxt = sections[i + 1] if i + 1 < len(sections) else None
            if any(n is not None and n.kind == "transition" for n in (prev, nxt)):
                raise ValueError(f"section {i}: a transition may not adjoin another transition")
            if not any(n is not None and n.kind == "curve" for n in (prev, nxt)):
                raise ValueError(f"section {i}: a transition needs a curve on at least one side")
            k0[i] = kappa[i - 1] if prev is not None else 0.0
            t0[i] = theta[i - 1] if prev is not None else 0.0
            k1[i] = kappa[i + 1] if nxt is not None else 0.0
            t1[i] = theta[i + 1] if nxt is not None else 0.0
        self._k0, self._dk = k0, (k1 - k0) / lengths
        self._t0, self._dt = t0, (t1 - t0) / lengths
        self._codes = np.array([_SEGMENT_CODES[s.kind] for s in sections], dtype=np.uint8)
        self._heading_before: np.ndarray | None = None
        self._build_geo()

    # -- piecewise-linear evaluation -----------------------------------------------------------

    def _locate(self, x: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
        """Section index, distance into the section, inside-track mask."""
        xa, scalar = _as_array(x)
        xc = np.clip(xa, 0.0, self.length_m)
        idx = np.searchsorted(self.breakpoints_m[1:-1], xc, side="right")
        inside = (xa >= 0.0) & (xa <= self.length_m)
        return idx, xc - self.breakpoints_m[idx], inside, scalar

    def section_index(self, x: ArrayLike):
        """Index into ``sections`` of the section containing x."""
        idx, _, _, scalar = self._locate(x)
        return _out(idx, scalar)

    def curvature(self, x: ArrayLike):
        """Signed curvature κ [1/m]; right-hand curve > 0 (§1)."""
        idx, s, _, scalar = self._locate(x)
        return _out(self._k0[idx] + self._dk[idx] * s, scalar)

    def curvature_gradient(self, x: ArrayLike):
        """dκ/dx [1/m²]: ±κ_c/L_t in transitions, 0 elsewhere and off the track (κ̇ = V dκ/dx)."""
        idx, _, inside, scalar = self._locate(x)
        return _out(np.where(inside, self._dk[idx], 0.0), scalar)

    def cant_rad(self, x: ArrayLike):
        """Signed cant angle θ_c [rad], left rail up > 0; arcsin(h/2b_r) in curves (§5.2)."""
        idx, s, _, scalar = self._locate(x)
        return _out(self._t0[idx] + self._dt[idx] * s, scalar)

    def cant_gradient(self, x: ArrayLike):
        """dθ_c/dx [rad/m]; nonzero only in transitions."""
        idx, _, inside, scalar = self._locate(x)
        return _out(np.where(inside, self._dt[idx], 0.0), scalar)

    def cant_height_m(self, x: ArrayLike):
        """Signed cant height h = 2b_r sin θ_c [m]."""
        return self.rail_spacing_m * np.sin(self.cant_rad(x))

    def cant_deficiency_mps2(self, x: ArrayLike, speed_mps: float, gravity_mps2: float = 9.81):
        """Unbalanced lateral acceleration a_nc = V²κ − g θ_c [m/s²] (§1, §5.2).

        Small-angle form, as used by the equations of motion (§4.2, §4.3); the exact value is
        V²κ cos θ_c − g sin θ_c, smaller by < 0.4 % at θ_c = 0.08 rad.
        """
        return speed_mps**2 * self.curvature(x) - gravity_mps2 * self.cant_rad(x)

    def segment(self, x: ArrayLike):
        """Section kind code: SEGMENT_STRAIGHT 0, SEGMENT_TRANSITION 1, SEGMENT_CURVE 2."""
        idx, _, _, scalar = self._locate(x)
        return _out(self._codes[idx], scalar)

    def irregularity(self, x: ArrayLike):
        """(y_t [m], dy_t/dx) of the lateral alignment irregularity; zeros without one."""
        if self.irregularity_model is None:
            xa, scalar = _as_array(x)
            zero = np.zeros_like(xa)
            return _out(zero, scalar), _out(zero.copy(), scalar)
        return self.irregularity_model(x)

    # -- plan position ------------------------------------------------------------------------

    def _heading_change(self, x: np.ndarray) -> np.ndarray:
        """∫_0^x κ dx' [rad], exact for the piecewise-linear κ."""
        idx, s, _, _ = self._locate(x)
        before = self._heading_before
        if before is None:  # ∫κ up to each section start, once (the same arithmetic each call)
            seg_int = self._k0 * np.diff(self.breakpoints_m) + 0.5 * self._dk * np.diff(
                self.breakpoints_m) ** 2
            before = self._heading_before = np.concatenate([[0.0], np.cumsum(seg_int)])
        return before[idx] + self._k0[idx] * s + 0.5 * self._dk[idx] * s**2

    def _build_geo(self) -> None:
        n = max(2, math.ceil(self.length_m / _GEO_STEP_M) + 1)
        grid = np.linspace(0.0, self.length_m, n)
        heading0 = math.radians(self.geo_origin.heading_deg) if self.geo_origin else 0.0
        # Compass heading χ is clockwise from north; a right-hand curve (κ > 0) turns clockwise.
        chi = heading0 + self._heading_change(grid)
        dx = np.diff(grid)
        east = np.concatenate([[0.0], np.cumsum(0.5 * (np.sin(chi[1:]) + np.sin(chi[:-1])) * dx)])
        north = np.concatenate([[0.0], np.cumsum(0.5 * (np.cos(chi[1:]) + np.cos(chi[:-1])) * dx)])
        self._geo_grid, self._east, self._north = grid, east, north

    def heading_deg(self, x: ArrayLike):
        """Compass heading of the track centre line [deg, clockwise from north, unwrapped].

        Starts at the geo origin's heading, or at 0 without a geo origin.
        """
        xa, scalar = _as_array(x)
        heading0 = self.geo_origin.heading_deg if self.geo_origin else 0.0
        return _out(heading0 + np.degrees(self._heading_change(xa)), scalar)

    def plan_nodes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The centre line as the plan holds it: chainages every ≈ 0.25 m and their (east,
        north) from chainage 0 [m]; :meth:`local_en_m` interpolates linearly between them."""
        return self._geo_grid, self._east, self._north

    def local_en_m(self, x: ArrayLike):
        """(east, north) displacement of the centre line from chainage 0 [m]."""
        xa, scalar = _as_array(x)
        east = np.interp(xa, self._geo_grid, self._east)
        north = np.interp(xa, self._geo_grid, self._north)
        return _out(east, scalar), _out(north, scalar)

    def latlon(self, x: ArrayLike, east_offset_m: ArrayLike = 0.0,
               north_offset_m: ArrayLike = 0.0):
        """(lat_deg, lon_deg) of the centre line, moved by the given east/north offsets [m]
        (a GNSS fix's error); NaN without a geo origin.

        The local east/north displacement is mapped with the WGS84 meridian radius M and
        prime-vertical radius N at the origin (local tangent plane; adequate for tracks of
        tens of km).
        """
        xa, scalar = _as_array(x)
        if self.geo_origin is None:
            nan = np.full_like(xa, np.nan)
            return _out(nan, scalar), _out(nan.copy(), scalar)
        east, north = self.local_en_m(xa)
        east = np.asarray(east) + east_offset_m
        north = np.asarray(north) + north_offset_m
        meridian, parallel = local_plane_radii_m(self.geo_origin.lat_deg)
        lat = self.geo_origin.lat_deg + np.degrees(np.asarray(north) / meridian)
        lon = self.geo_origin.lon_deg + np.degrees(np.asarray(east) / parallel)
        return _out(lat, scalar), _out(lon, scalar)

    def en_of_latlon(self, lat_deg: ArrayLike, lon_deg: ArrayLike):
        """(east, north) [m] from chainage 0 of a latitude/longitude in the local plane of
        :meth:`latlon` (its inverse; a GNSS fix on the plan); NaN without a geo origin."""
        lat, scalar = _as_array(lat_deg)
        lon = np.asarray(lon_deg, dtype=float)
        if self.geo_origin is None:
            nan = np.full_like(lat, np.nan)
            return _out(nan, scalar), _out(nan.copy(), scalar)
        meridian, parallel = local_plane_radii_m(self.geo_origin.lat_deg)
        north = np.radians(lat - self.geo_origin.lat_deg) * meridian
        east = np.radians(lon - self.geo_origin.lon_deg) * parallel
        return _out(east, scalar), _out(north, scalar)


# ---------------------------------------------------------------------------------------------
# Adhesion along the track


class AdhesionMap:
    """Adhesion condition along the chainage: a default plus half-open patches [start, end).

    Conditions and their message codes come from :mod:`rail_adhesion.physics.contact`
    (dry 0, wet 1, low 2, very_low 3).
    """

    def __init__(
        self,
        default: str = "dry",
        patches: Sequence[tuple[float, float, str]] = (),
    ) -> None:
        if default not in CONDITION_CODES:
            raise ValueError(f"unknown condition {default!r}")
        ordered = sorted((float(s), float(e), c) for s, e, c in patches)
        for s, e, c in ordered:
            if c not in CONDITION_CODES:
                raise ValueError(f"unknown condition {c!r}")
            if not (0.0 <= s < e):
                raise ValueError(f"patch [{s}, {e}) needs 0 <= start < end")
        for (s0, e0, _), (s1, e1, _) in itertools.pairwise(ordered):
            if s1 < e0:
                raise ValueError(f"patches [{s0}, {e0}) and [{s1}, {e1}) overlap")
        self.default = default
        self.patches = tuple(ordered)
        self._starts = np.array([p[0] for p in ordered])
        self._ends = np.array([p[1] for p in ordered])
        self._codes = np.array([CONDITION_CODES[p[2]] for p in ordered], dtype=np.uint8)
        self.breakpoints_m = np.unique(np.concatenate([self._starts, self._ends]))

    def condition_code(self, x: ArrayLike):
        """uint8 condition code at chainage x."""
        xa, scalar = _as_array(x)
        code = np.full(xa.shape, CONDITION_CODES[self.default], dtype=np.uint8)
        if self._codes.size:
            k = np.searchsorted(self._starts, xa, side="right") - 1
            kc = np.clip(k, 0, None)
            hit = (k >= 0) & (xa < self._ends[kc])
            code = np.where(hit, self._codes[kc], code).astype(np.uint8)
        return _out(code, scalar)

    def condition(self, x: ArrayLike):
        """Condition name at chainage x (str for a scalar, array of str otherwise)."""
        code = self.condition_code(x)
        names = np.asarray(CONDITIONS)
        return str(names[code]) if np.ndim(code) == 0 else names[code]
