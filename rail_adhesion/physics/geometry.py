"""Wheel–rail contact geometry r(y), δ(y), φ(y) (docs/physics.md §2.7).

Two profile models share one interface, ``evaluate(y_rel_m) -> ContactGeometry``:

* :class:`ConicalProfile` – knife-edge cone, the simplest default of §2.7.
* :class:`TabulatedProfile` – a table r_L(y), r_R(y), δ_L(y), δ_R(y), φ(y) read from CSV, linearly
  interpolated and clamped at the table ends (beyond the table the flange spring of §4.2 takes
  over in the dynamics, so the geometry must stay finite, never extrapolate).

``y_rel_m`` is the wheelset lateral displacement relative to the rails, y − y_t (§3.3), positive
to the left (§1). Left contact at y = +a, right at y = −a; a leftward shift moves the left
contact toward its flange, so r_L grows and r_R shrinks.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "TABLE_COLUMNS",
    "ConicalProfile",
    "ContactGeometry",
    "TabulatedProfile",
]

#: CSV header of a profile table, in this order.
TABLE_COLUMNS = (
    "y_m",
    "r_left_m",
    "r_right_m",
    "delta_left_rad",
    "delta_right_rad",
    "roll_rad",
)


@dataclass(frozen=True)
class ContactGeometry:
    """Contact geometry at one or more relative lateral displacements (§2.7).

    All fields are floats or arrays of the shape of the ``y_rel_m`` argument.
    ``angle_left_rad`` and ``angle_right_rad`` are positive magnitudes in the wheelset frame
    (§3.2 "Angle reference"); both normals lean toward the track centre line (§1).
    ``roll_per_m`` is dφ/dy, used for the roll rate φ̇ = (dφ/dy)(ẏ − V y_t′) (§3.2).
    """

    radius_left_m: np.ndarray | float
    radius_right_m: np.ndarray | float
    angle_left_rad: np.ndarray | float
    angle_right_rad: np.ndarray | float
    roll_rad: np.ndarray | float
    roll_per_m: np.ndarray | float


def _out(value: np.ndarray, scalar: bool) -> np.ndarray | float:
    return float(value) if scalar else value


class ConicalProfile:
    """Knife-edge conical wheels on knife-edge rails (§2.7 "Simplest default").

    r_L = r0 + λy, r_R = r0 − λy, δ_L = δ_R = δ0, φ = λy/a, dφ/dy = λ/a.

    The roll is the stated small-angle approximation of §2.7: the exact knife-edge value is
    φ = λy/(a − λ r0) (3 % larger at λ = 0.05, 10 % larger at λ = 0.15), because the contact
    points move around the tapered treads as the wheelset rolls. The approximation is kept
    because it is what the linear model of §4.3 (K_gy = Wλ/a with N_L = N_R) assumes.

    δ0 defaults to λ (the cone's own flank angle) but is configurable separately, since real
    tread contact angles are typically 0.02–0.05 (§2.7 "δ0 separate from λ").
    """

    def __init__(
        self,
        nominal_radius_m: float,
        conicity: float,
        contact_angle_rad: float | None,
        half_spacing_m: float,
    ) -> None:
        if nominal_radius_m <= 0 or half_spacing_m <= 0:
            raise ValueError("nominal_radius_m and half_spacing_m must be > 0")
        if conicity < 0:
            raise ValueError(f"conicity must be >= 0 (got {conicity})")
        self.nominal_radius_m = float(nominal_radius_m)
        self.conicity = float(conicity)
        self.contact_angle_rad = float(conicity if contact_angle_rad is None else contact_angle_rad)
        self.half_spacing_m = float(half_spacing_m)

    def evaluate(self, y_rel_m: ArrayLike) -> ContactGeometry:
        """Contact geometry at relative displacement y − y_t [m] (float or array)."""
        scalar = np.ndim(y_rel_m) == 0
        y = np.asarray(y_rel_m, dtype=float)
        lam, r0, a = self.conicity, self.nominal_radius_m, self.half_spacing_m
        delta = np.full_like(y, self.contact_angle_rad)
        return ContactGeometry(
            radius_left_m=_out(r0 + lam * y, scalar),
            radius_right_m=_out(r0 - lam * y, scalar),
            angle_left_rad=_out(delta, scalar),
            angle_right_rad=_out(delta.copy(), scalar),
            roll_rad=_out(lam * y / a, scalar),
            roll_per_m=_out(np.full_like(y, lam / a), scalar),
        )

    def equivalent_conicity(self, amplitude_m: float = 0.003) -> float:
        """λ_e; for a cone it is λ at every amplitude."""
        return self.conicity

    def __repr__(self) -> str:
        return (
            f"ConicalProfile(r0={self.nominal_radius_m}, λ={self.conicity}, "
            f"δ0={self.contact_angle_rad}, a={self.half_spacing_m})"
        )


class TabulatedProfile:
    """Contact geometry from a table of r_L, r_R, δ_L, δ_R, φ against y (§2.7 "Procedure").

    Between table rows every quantity is interpolated linearly; outside the table every
    quantity is held at the end value (clamped) and dφ/dy is zero there, consistent with the
    clamped φ. Inside, dφ/dy is the slope of the table segment containing y (the exact
    derivative of the interpolant; at a row the segment to the right is used).

    The δ columns are wheelset-frame angles (positive magnitudes, §3.2), as in
    :class:`ContactGeometry`.

    CSV format: ``#`` comment lines, of which ``# half_spacing_m: <value>`` and
    ``# nominal_radius_m: <value>`` are read as metadata, then a header row with
    :data:`TABLE_COLUMNS` and one row per y, y strictly increasing.
    """

    def __init__(
        self,
        y_m: ArrayLike,
        r_left_m: ArrayLike,
        r_right_m: ArrayLike,
        delta_left_rad: ArrayLike,
        delta_right_rad: ArrayLike,
        roll_rad: ArrayLike,
        half_spacing_m: float,
        nominal_radius_m: float | None = None,
        source: str = "<table>",
    ) -> None:
        cols = [np.asarray(c, dtype=float) for c in
                (y_m, r_left_m, r_right_m, delta_left_rad, delta_right_rad, roll_rad)]
        y = cols[0]
        if y.ndim != 1 or y.size < 2:
            raise ValueError(f"{source}: a profile table needs at least two rows")
        if any(c.shape != y.shape for c in cols):
            raise ValueError(f"{source}: all profile columns must have the same length")
        if not np.all(np.isfinite(np.stack(cols))):
            raise ValueError(f"{source}: profile table contains non-finite values")
        if np.any(np.diff(y) <= 0):
            raise ValueError(f"{source}: y_m must be strictly increasing")
        if not (y[0] <= 0.0 <= y[-1]):
            raise ValueError(f"{source}: the table must contain y = 0")
        if np.any(cols[1] <= 0) or np.any(cols[2] <= 0):
            raise ValueError(f"{source}: rolling radii must be > 0")
        if half_spacing_m <= 0:
            raise ValueError(f"{source}: half_spacing_m must be > 0")
        self._y = y
        self._r_left, self._r_right = cols[1], cols[2]
        self._delta_left, self._delta_right = cols[3], cols[4]
        self._roll = cols[5]
        self._roll_slope = np.diff(self._roll) / np.diff(y)
        self.half_spacing_m = float(half_spacing_m)
        if nominal_radius_m is None:
            nominal_radius_m = 0.5 * float(
                np.interp(0.0, y, self._r_left) + np.interp(0.0, y, self._r_right)
            )
        self.nominal_radius_m = float(nominal_radius_m)
        self.source = source

    @classmethod
    def from_file(
        cls,
        path: str | Path,
        half_spacing_m: float | None = None,
        nominal_radius_m: float | None = None,
    ) -> TabulatedProfile:
        """Read a CSV profile table; keyword arguments override the file's metadata."""
        path = Path(path)
        meta: dict[str, float] = {}
        rows: list[list[str]] = []
        with path.open(newline="") as fh:
            lines = []
            for line in fh:
                stripped = line.strip()
                if stripped.startswith("#"):
                    key, sep, value = stripped[1:].partition(":")
                    if sep and key.strip() in ("half_spacing_m", "nominal_radius_m"):
                        meta[key.strip()] = float(value)
                elif stripped:
                    lines.append(stripped)
            rows = list(csv.reader(lines))
        if not rows or tuple(h.strip() for h in rows[0]) != TABLE_COLUMNS:
            raise ValueError(f"{path.name}: header must be {','.join(TABLE_COLUMNS)}")
        try:
            data = np.array([[float(v) for v in row] for row in rows[1:]], dtype=float)
        except ValueError as exc:
            raise ValueError(f"{path.name}: non-numeric value in profile table ({exc})") from None
        if data.ndim != 2 or data.shape[1] != len(TABLE_COLUMNS):
            raise ValueError(f"{path.name}: every row needs {len(TABLE_COLUMNS)} values")
        a = half_spacing_m if half_spacing_m is not None else meta.get("half_spacing_m")
        if a is None:
            raise ValueError(f"{path.name}: half_spacing_m not given and not in the file header")
        r0 = nominal_radius_m if nominal_radius_m is not None else meta.get("nominal_radius_m")
        return cls(*data.T, half_spacing_m=a, nominal_radius_m=r0, source=path.name)

    @property
    def y_range_m(self) -> tuple[float, float]:
        """(y_min, y_max) covered by the table; outside it values are clamped."""
        return float(self._y[0]), float(self._y[-1])

    def evaluate(self, y_rel_m: ArrayLike) -> ContactGeometry:
        """Contact geometry at relative displacement y − y_t [m] (float or array)."""
        scalar = np.ndim(y_rel_m) == 0
        y = np.asarray(y_rel_m, dtype=float)
        # np.interp clamps at the ends, which is the behaviour wanted here.
        seg = np.clip(np.searchsorted(self._y, y, side="right") - 1, 0, self._y.size - 2)
        inside = (y >= self._y[0]) & (y <= self._y[-1])
        slope = np.where(inside, self._roll_slope[seg], 0.0)
        return ContactGeometry(
            radius_left_m=_out(np.interp(y, self._y, self._r_left), scalar),
            radius_right_m=_out(np.interp(y, self._y, self._r_right), scalar),
            angle_left_rad=_out(np.interp(y, self._y, self._delta_left), scalar),
            angle_right_rad=_out(np.interp(y, self._y, self._delta_right), scalar),
            roll_rad=_out(np.interp(y, self._y, self._roll), scalar),
            roll_per_m=_out(slope, scalar),
        )

    def equivalent_conicity(self, amplitude_m: float = 0.003) -> float:
        """λ_e = (r_L − r_R)/(2y) at y = ±amplitude (UIC 519 uses 3 mm), averaged over ±y.

        For a mirror-symmetric pair (r_L(−y) = r_R(y)) the two signs give the same value.
        """
        if amplitude_m <= 0:
            raise ValueError("amplitude_m must be > 0")
        g = self.evaluate(np.array([amplitude_m, -amplitude_m]))
        diff = np.asarray(g.radius_left_m) - np.asarray(g.radius_right_m)
        return float((diff[0] - diff[1]) / (4.0 * amplitude_m))

    def __repr__(self) -> str:
        lo, hi = self.y_range_m
        return (
            f"TabulatedProfile({self.source}, y ∈ [{lo * 1e3:.1f}, {hi * 1e3:.1f}] mm, "
            f"r0={self.nominal_radius_m}, a={self.half_spacing_m})"
        )
