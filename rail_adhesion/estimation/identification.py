"""On-line identification of the primary suspension's stiffness (docs/estimator.md §7.12).

The suspended mass's equation (§7.2) holds no creep force and no track input:

    M_s (ÿ_s − a_nc) = k_y (y − y_s) + c_y (ẏ − ẏ_s),   i.e.   M_s z3 = k_y z4 + c_y ż4

with z3 the suspended-mass accelerometer and z4 the lateral suspension deflection, so the ratio
k_y/M_s is a regression coefficient of two readings, whatever the adhesion, the conicity or the
track database. With constant offsets b3, b4 the relation gains a constant, b3 − (k_y/M_s) b4,
so the offsets do not bias the slope. The readings are averaged over blocks of
``block_s`` (a boxcar low-pass, applied to both sides, keeps the relation exact; the sensor
noise of disjoint blocks is independent); the damping term is taken with the nominal c_y/M_s
(±20 % of a term ≲ 3e-4 m/s² in transitions); a curve's deflection of ≈ M_s a_nc/k_y (0.6 mm
at 0.5 m/s²) is what fixes the slope. The slope comes from an instrumental-variable fit (the
previous block's deflection as instrument), which the deflection's own noise cannot bias.
Its covariance is the textbook IV one, σ² A⁻¹ Σζζᵀ A⁻ᵀ, σ² the residual variance per block.

The yaw stiffness k_ψ = 2 k_x b₁² cannot be told from the creep moment (it is mode (i) of
§7.3: M_z and k_ψ ψ enter the yaw equation only together), so its scale is taken as the
lateral one (``yaw_follows_lateral``): the longitudinal and lateral rates of a primary spring
come from one elastomer, whose temperature, ageing and batch move both.

Both the per-stamp path (:meth:`SuspensionIdentifier.add`) and the batch path
(:meth:`SuspensionIdentifier.feed`) form the block sums as running sums in sample order, so
they give the same numbers bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np

from rail_adhesion.config import Reader, default_config_dir, load_yaml

__all__ = [
    "Identification",
    "IdentificationConfig",
    "OnlineIdentification",
    "SuspensionIdentifier",
    "hand_over",
    "identified_vehicle",
    "load_identification_config",
]


@dataclass(frozen=True)
class IdentificationConfig:
    """``identification`` block of ``config/identification.yaml`` (units there)."""

    enabled: bool = True
    use_in_estimator: bool = True
    block_s: float = 0.5
    min_blocks: int = 20
    max_relative_std: float = 0.02
    straight_curvature_per_m: float = 5.0e-5
    min_speed_mps: float = 2.0
    yaw_follows_lateral: bool = True


def load_identification_config(path: str | Path | None = None) -> IdentificationConfig:
    """Read and validate ``identification.yaml`` (``None`` → the packaged one)."""
    path = Path(path) if path is not None else default_config_dir() / "identification.yaml"
    rd = Reader(path.name)
    fields = set(IdentificationConfig.__dataclass_fields__)
    top = rd.mapping(load_yaml(path), "", {"identification"}, set())
    m = rd.mapping(top["identification"], "identification", fields, set())
    key = "identification."
    return IdentificationConfig(
        enabled=rd.boolean(m["enabled"], key + "enabled"),
        use_in_estimator=rd.boolean(m["use_in_estimator"], key + "use_in_estimator"),
        block_s=rd.number(m["block_s"], key + "block_s", gt=0, le=60.0, unit="s"),
        min_blocks=rd.integer(m["min_blocks"], key + "min_blocks", ge=3),
        max_relative_std=rd.number(m["max_relative_std"], key + "max_relative_std", gt=0,
                                   le=1.0),
        straight_curvature_per_m=rd.number(m["straight_curvature_per_m"],
                                           key + "straight_curvature_per_m", gt=0, le=10.0,
                                           unit="1/m"),
        min_speed_mps=rd.number(m["min_speed_mps"], key + "min_speed_mps", ge=0, le=100,
                                unit="m/s"),
        yaw_follows_lateral=rd.boolean(m["yaw_follows_lateral"], key + "yaw_follows_lateral"),
    )


class Identification(NamedTuple):
    """The identified suspension: stiffness scales against the nominal vehicle with their 1σ
    (NaN before two blocks), the fitted ratio k_y/M_s [1/s²] and constant b3 − (k_y/M_s) b4
    [m/s²] with their 1σ, the blocks used, and whether the estimator may use it (``usable``:
    ``min_blocks`` and the lateral scale's 1σ below ``max_relative_std``)."""

    lateral_scale: float
    lateral_scale_std: float
    yaw_scale: float
    yaw_scale_std: float
    ratio_per_s2: float
    ratio_std_per_s2: float
    offset_mps2: float
    offset_std_mps2: float
    blocks: int
    usable: bool


_NAN = math.nan
_NO_IDENTIFICATION = Identification(_NAN, _NAN, _NAN, _NAN, _NAN, _NAN, _NAN, _NAN, 0, False)


class SuspensionIdentifier:
    """The instrumental-variable fit of M_s z3 = k_y z4 + c_y ż4 (module docstring).

    ``vehicle`` is the model in use (its M_s, nominal c_y); ``nominal_lateral_npm`` the
    stiffness the scale is taken against (default the vehicle's); ``mass_relative_std`` the
    1σ of M_s (the load-weigh reading's), which the stiffness scale's 1σ includes but the ratio
    does not."""

    def __init__(self, vehicle, config: IdentificationConfig | None = None,
                 nominal_lateral_npm: float | None = None, mass_relative_std: float = 0.0
                 ) -> None:
        self.config = cfg = config if config is not None else IdentificationConfig()
        self.mass_kg = float(vehicle.suspended_mass_kg)
        self.damping_ratio = float(vehicle.lateral_damping_nspm) / self.mass_kg
        self.nominal_npm = float(nominal_lateral_npm if nominal_lateral_npm is not None
                                 else vehicle.lateral_stiffness_npm)
        self.mass_relative_std = float(mass_relative_std)
        self.block_s = float(cfg.block_s)
        self.reset()

    def reset(self) -> None:
        self._t0: float | None = None
        self._block = -1.0
        self._sum3 = self._sum4 = 0.0
        self._count = 0
        self._last = (math.nan, math.nan)  # (t, z4) of the last sample of the open block
        self._edge = (math.nan, math.nan)  # (t, z4) of the last sample of the block before
        self._previous_mean4 = math.nan
        self._usable = False  # :attr:`usable` after the last closed block
        # Σζφᵀ (2×2), Σζy, Σζζᵀ, Σφφᵀ, Σφy, Σy², blocks
        self._s = [0.0] * 14
        self.blocks = 0
        self._current = _NO_IDENTIFICATION
        #: (stamp of the block's last sample, identification after it) per closed block, until
        #: :meth:`drain`
        self.history: list[tuple[float, Identification]] = []

    # -- samples -----------------------------------------------------------------------------
    def add(self, t_s: float, z3: float, z4: float, speed_mps: float) -> bool:
        """One sample; True when a block closed with it (the identification may have changed).
        Samples below ``min_speed_mps`` or non-finite are skipped."""
        if not (math.isfinite(t_s) and math.isfinite(z3) and math.isfinite(z4)
                and speed_mps >= self.config.min_speed_mps):
            return False
        if self._t0 is None:
            self._t0 = float(t_s)
        block = float(math.floor((t_s - self._t0) / self.block_s))
        closed = False
        if block != self._block:
            closed = self._close()
            self._block, self._sum3, self._sum4, self._count = block, 0.0, 0.0, 0
        self._sum3 += z3
        self._sum4 += z4
        self._count += 1
        self._last = (t_s, z4)
        return closed

    def feed(self, t_s, z3, z4, speed_mps, straight=None) -> int | None:
        """:meth:`add` of the samples in order, as arrays. With ``straight`` (a bool per
        sample) it stops after the first sample k at which :attr:`usable` and straight[k]
        hold and returns k + 1, the samples it took (the rest are the caller's to give after
        the switch); None: it took them all."""
        t = np.asarray(t_s, float)
        a3, a4, v = (np.asarray(a, float) for a in (z3, z4, speed_mps))
        flags = (np.zeros(t.size, bool) if straight is None
                 else np.asarray(straight, bool))
        ok = np.isfinite(t) & np.isfinite(a3) & np.isfinite(a4) & (v >= self.config.min_speed_mps)
        if not ok.all():  # rare: sample by sample
            for k in range(t.size):
                self.add(float(t[k]), float(a3[k]), float(a4[k]), float(v[k]))
                if self._usable and flags[k]:
                    return k + 1
            return None
        if t.size == 0:
            return None
        if self._t0 is None:
            self._t0 = float(t[0])
        blocks = np.floor((t - self._t0) / self.block_s)
        edges = np.flatnonzero(np.diff(np.concatenate([[self._block], blocks])) != 0)
        bounds = np.concatenate([[0], edges, [t.size]]) if edges.size == 0 or edges[0] != 0 \
            else np.concatenate([edges, [t.size]])
        for lo, hi in zip(bounds[:-1].tolist(), bounds[1:].tolist(), strict=True):
            if blocks[lo] != self._block:
                self._close()
                self._block, self._sum3, self._sum4, self._count = float(blocks[lo]), 0.0, 0.0, 0
            hit = self._usable and bool(flags[lo:hi].any())
            stop = lo + int(np.argmax(flags[lo:hi])) + 1 if hit else hi
            self._extend(t, a3, a4, lo, stop)
            if hit:
                return stop
        return None

    def _extend(self, t, a3, a4, lo: int, hi: int) -> None:
        """Add samples lo..hi−1 of one block to the open block's running sums (np.cumsum adds
        in order, as :meth:`add` does)."""
        self._sum3 = float(np.cumsum(np.concatenate([[self._sum3], a3[lo:hi]]))[-1])
        self._sum4 = float(np.cumsum(np.concatenate([[self._sum4], a4[lo:hi]]))[-1])
        self._count += hi - lo
        self._last = (float(t[hi - 1]), float(a4[hi - 1]))

    def _close(self) -> bool:
        """Close the open block: its means enter the fit (from the second block on)."""
        if self._count == 0:
            return False
        mean3, mean4 = self._sum3 / self._count, self._sum4 / self._count
        (t1, z1), (t0, z0) = self._last, self._edge
        self._edge = self._last
        z4_rate = (z1 - z0) / (t1 - t0) if t1 > t0 else 0.0
        instrument = self._previous_mean4
        self._previous_mean4 = mean4
        if not (math.isfinite(instrument) and math.isfinite(z4_rate)):
            return False
        y = mean3 - self.damping_ratio * z4_rate
        s = self._s
        for i, (a, b) in enumerate(((instrument, mean4), (instrument, 1.0), (1.0, mean4),
                                    (1.0, 1.0))):
            s[i] += a * b
        s[4] += instrument * y
        s[5] += y
        s[6] += instrument * instrument
        s[7] += instrument
        s[8] += mean4 * mean4
        s[9] += mean4
        s[10] += mean4 * y
        s[11] += y * y
        s[12] += 1.0
        self.blocks += 1
        self._current = self._identify()
        self._usable = self._current.usable
        self.history.append((t1, self._current))
        return True

    def drain(self) -> list[tuple[float, Identification]]:
        """:attr:`history` so far, emptied (a run in parts keeps flat memory)."""
        out, self.history = self.history, []
        return out

    # -- the estimate ------------------------------------------------------------------------
    def fit(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(θ = [k_y/M_s, constant], its covariance), or None with fewer than 3 blocks or a
        singular fit."""
        s = self._s
        n = s[12]
        if n < 3:
            return None
        a = np.array([[s[0], s[1]], [s[2], s[3]]])
        c = np.array([s[4], s[5]])
        szz = np.array([[s[6], s[7]], [s[7], n]])
        sff = np.array([[s[8], s[9]], [s[9], n]])
        sfy = np.array([s[10], s[5]])
        try:
            theta = np.linalg.solve(a, c)
            a_inv = np.linalg.inv(a)
        except np.linalg.LinAlgError:
            return None
        rss = max(s[11] - 2.0 * float(theta @ sfy) + float(theta @ sff @ theta), 0.0)
        cov = rss / (n - 2.0) * (a_inv @ szz @ a_inv.T)
        if not (np.isfinite(theta).all() and np.isfinite(cov).all()):
            return None
        return theta, cov

    @property
    def usable(self) -> bool:
        """Enough blocks and the lateral scale's 1σ (the ratio's share) below the bound, as
        of the last closed block."""
        return self._usable

    def identification(self) -> Identification:
        """The :class:`Identification` as of the last closed block."""
        return self._current

    def _identify(self) -> Identification:
        fitted = self.fit()
        if fitted is None:
            return _NO_IDENTIFICATION._replace(blocks=self.blocks)
        theta, cov = fitted
        ratio, ratio_std = float(theta[0]), math.sqrt(float(cov[0, 0]))
        scale = ratio * self.mass_kg / self.nominal_npm
        relative = ratio_std / abs(ratio) if ratio else math.inf
        scale_std = abs(scale) * math.hypot(relative, self.mass_relative_std)
        yaw = (scale, scale_std) if self.config.yaw_follows_lateral else (1.0, math.nan)
        usable = (self.blocks >= self.config.min_blocks and ratio > 0
                  and relative < self.config.max_relative_std)
        return Identification(scale, scale_std, yaw[0], yaw[1], ratio, ratio_std,
                              float(theta[1]), math.sqrt(float(cov[1, 1])), self.blocks, usable)


def identified_vehicle(vehicle, identification: Identification):
    """``vehicle`` with the identified stiffnesses (k_y × lateral scale; k_x, hence k_ψ, ×
    yaw scale). The scales are against the model's own M_s (what the regression fixes)."""
    ratio = identification.ratio_per_s2
    lateral = ratio * float(vehicle.suspended_mass_kg) / float(vehicle.lateral_stiffness_npm)
    yaw = lateral if math.isfinite(identification.yaw_scale_std) else 1.0
    return vehicle.with_changes(
        lateral_stiffness_npm=float(vehicle.lateral_stiffness_npm) * lateral,
        longitudinal_stiffness_npm=float(vehicle.longitudinal_stiffness_npm) * yaw)


def _rebank(bank, vehicle) -> None:
    """The response bank's models on ``vehicle``, its state kept (the states mean the same:
    the stiffness changes the matrices only); the models of the current speed are rebuilt
    now, so that the next stamp steps on."""
    speed = bank._h.speed_mps if bank._h is not None else None
    bank.vehicle = vehicle
    bank._models = {}
    bank._h = None
    if speed is not None:
        bank._h = bank._hypotheses(speed)


def hand_over(old, new) -> None:
    """Give ``new`` (a :class:`~rail_adhesion.estimation.estimator.CreepForceEstimator` on the
    identified vehicle, freshly built) everything ``old`` carries, so that it goes on from
    ``old``'s last stamp: filter state and health, clock, auto-zero, discretisations (at the
    intervals ``old`` has used, so that both paths take the same Φ̃), and the response bank
    (which keeps its model: its per-condition filters are detector inputs that do not use
    the suspension's identified stiffness)."""
    f_old, f_new = old.filter, new.filter
    f_new.x = f_old.x.copy()
    f_new.p = f_old.p.copy()
    f_new.tally = f_old.tally.copy()
    f_new.consecutive = f_old.consecutive.copy()
    f_new.released = f_old.released.copy()
    for entry in old.discretisation._cache.values():
        new.discretisation.at(entry.dt_s)
    if old.batch_discrete is not None:
        new.batch_discrete = new.discrete(old.batch_discrete.dt_s)
    for name in ("t_s", "_chainage_m", "_speed_mps", "_t_pseudo", "_inputs", "late_measurements",
                 "nonfinite_readings", "_bank_t", "calibration", "response_bank"):
        setattr(new, name, getattr(old, name))
    new._bank_z = dict(old._bank_z)
    if new.response_bank is not None and new.response_bank.vehicle is not new.vehicle:
        _rebank(new.response_bank, new.vehicle)
    if new._compiled is not None:  # its model holds the calibration and bank taken over
        new._compiled = new._cs.CompiledStamp(new._stamp_model(new._cs.StampModel))


class OnlineIdentification:
    """The identifier beside a running estimator, and the one change of the estimator's model
    to the identified stiffness: once the fit is :attr:`~SuspensionIdentifier.usable`, at the
    first stamp on straight track (|κ| below ``straight_curvature_per_m``), when
    ``use_in_estimator``. ``vehicle`` is the model in use (nominal, with the load-weigh
    reading), ``nominal`` the vehicle file's (the scales are against its k_y)."""

    def __init__(self, vehicle, nominal, config: IdentificationConfig | None = None,
                 mass_relative_std: float = 0.0) -> None:
        self.config = cfg = config if config is not None else load_identification_config()
        self.identifier = SuspensionIdentifier(vehicle, cfg, nominal.lateral_stiffness_npm,
                                               mass_relative_std)
        self.switched_at_s: float | None = None  # stamp after which the model changed
        self.in_use: Identification | None = None  # the identification the model took

    @property
    def pending(self) -> bool:
        """Whether the model may still change."""
        return self.config.use_in_estimator and self.switched_at_s is None

    def add(self, t_s: float, z3: float, z4: float, speed_mps: float,
            curvature_per_m: float) -> bool:
        """One stamp's readings; whether the model is to change after it."""
        self.identifier.add(t_s, z3, z4, speed_mps)
        return (self.pending and self.identifier.usable
                and abs(curvature_per_m) < self.config.straight_curvature_per_m)

    def feed(self, t_s, z3, z4, speed_mps, curvature_per_m) -> int | None:
        """A run's readings at once: the number of samples after which the model is to
        change (the identifier has taken those only), or None (it has taken them all)."""
        straight = None
        if self.pending:
            straight = np.abs(np.asarray(curvature_per_m, float)) < \
                self.config.straight_curvature_per_m
        return self.identifier.feed(t_s, z3, z4, speed_mps, straight)

    def switch(self, estimator, build):
        """The estimator on the identified vehicle (``build(vehicle)`` makes it), going on
        from ``estimator`` (:func:`hand_over`)."""
        self.in_use = self.identifier.identification()
        new = build(identified_vehicle(estimator.vehicle, self.in_use))
        hand_over(estimator, new)
        self.switched_at_s = estimator.t_s
        return new

    def identification(self) -> Identification:
        """The identification as of the last closed block."""
        return self.identifier.identification()

    def drain(self) -> list[tuple[float, Identification, bool]]:
        """(stamp, identification, whether the estimator's model was the identified one by
        then) per block closed since the last call."""
        switched = self.switched_at_s
        return [(t, ident, switched is not None and t >= switched)
                for t, ident in self.identifier.drain()]
