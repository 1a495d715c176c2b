"""When an estimate may be judged: the filter's start-up and the auto-zero (docs/estimator.md
§7.13).

The filter starts from x̂₀ = 0 with P₀ large on the forces (§7.4) and after a divergence reset
returns there; for its first ≈ 0.2 s the forces are converging, and the detector's first windows
would take the transient for a low slope. Until the straight-track auto-zero is calibrated the
sensors' offsets are in the forces and, through the yaw deflection, directly in ŝ_y (20 µrad
of offset is 2e-4 of creepage, the size of a curve's creepage at 55 m/s). An estimate is
therefore *valid* once the filter has run ``settle_m`` since its start (or a restart of the
stream) and,
with ``require_calibration``, once the auto-zero is calibrated (or zeroes nothing). The detector
holds back what is not valid. A divergence reset does not start the settling again: the
filter re-converges within ≈ 0.1 s, and resets come in runs on Low patches and in flange
contact (holding 50 m after each lost a third of the tuning suite's patches).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rail_adhesion.config import Reader, default_config_dir, load_yaml

__all__ = ["StartUpConfig", "StartUpValidity", "load_start_up_config"]


@dataclass(frozen=True)
class StartUpConfig:
    """``start_up`` block of ``config/start_up.yaml`` (units there)."""

    settle_m: float = 50.0
    require_calibration: bool = False


def load_start_up_config(path: str | Path | None = None) -> StartUpConfig:
    """Read and validate ``start_up.yaml`` (``None`` → the packaged one)."""
    path = Path(path) if path is not None else default_config_dir() / "start_up.yaml"
    rd = Reader(path.name)
    top = rd.mapping(load_yaml(path), "", {"start_up"}, set())
    m = rd.mapping(top["start_up"], "start_up", {"settle_m", "require_calibration"}, set())
    return StartUpConfig(
        settle_m=rd.number(m["settle_m"], "start_up.settle_m", ge=0, le=10000.0, unit="m"),
        require_calibration=rd.boolean(m["require_calibration"],
                                       "start_up.require_calibration"))


class StartUpValidity:
    """The validity of successive estimates of one filter (module docstring): the chainage
    from which the filter counts as settled, moved on by every (re)start."""

    def __init__(self, config: StartUpConfig | None = None, zeroes: bool = True) -> None:
        self.config = config if config is not None else load_start_up_config()
        self.zeroes = zeroes  # whether the auto-zero has sensors to zero
        self.restart()

    def restart(self) -> None:
        """The filter starts again: the next estimate's chainage starts the settling."""
        self._settled_from_m: float | None = None

    def one(self, chainage_m: float, reset: bool, calibrated: bool) -> bool:
        """Whether one estimate (its chainage, whether it reports a divergence reset — which
        does not restart the settling —, whether the auto-zero is calibrated) is valid."""
        if self._settled_from_m is None:
            self._settled_from_m = float(chainage_m) + self.config.settle_m
        return (float(chainage_m) >= self._settled_from_m
                and (calibrated or not self.zeroes or not self.config.require_calibration))

    def many(self, chainage_m, reset, calibrated) -> np.ndarray:
        """:meth:`one` over a run's estimates at once (a part of a run goes on from the
        previous one)."""
        x = np.asarray(chainage_m, float)
        if self._settled_from_m is None and x.size:
            self._settled_from_m = float(x[0]) + self.config.settle_m
        settled_from = math.nan if self._settled_from_m is None else self._settled_from_m
        ok = x >= settled_from
        if self.zeroes and self.config.require_calibration:
            ok &= np.asarray(calibrated, bool)
        return ok
