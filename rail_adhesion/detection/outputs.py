"""What the detector puts out: :class:`AdhesionState` per window, :class:`AdhesionEvent` per
event change (the fields of ``msg_defs/msg/AdhesionState.msg`` / ``AdhesionEvent.msg``, the ROS
header as ``stamp_s`` and ``frame_id``), and the window result the event logic reads."""

from __future__ import annotations

import math
from dataclasses import dataclass

from rail_adhesion.physics.contact import CONDITION_CODES, UNKNOWN_CODE

__all__ = ["EVENT_CLOSED", "EVENT_OPEN", "EVENT_UPDATE", "LOW_CODES", "NORMAL_CODE",
           "AdhesionEvent",
           "AdhesionState", "WindowResult"]

EVENT_OPEN, EVENT_UPDATE, EVENT_CLOSED = 0, 1, 2
LOW_CODES = (CONDITION_CODES["low"], CONDITION_CODES["very_low"])
#: Dry or Wet, not Low or Very Low, where the evidence cannot tell Dry from Wet (§8.3)
NORMAL_CODE = 4


@dataclass(frozen=True)
class AdhesionState:
    """Adhesion inferred over one distance window (``AdhesionState.msg``).

    ``stamp_s`` = time of the last sample of the window (header.stamp), ``frame_id`` "track".
    ``probabilities`` = P(DRY), P(WET), P(LOW), P(VERY_LOW), all 0 when UNKNOWN.
    ``excitation`` = mean squared creepage of the channels considered [-].
    """

    stamp_s: float
    frame_id: str
    chainage_m: float
    window_start_m: float
    condition: int
    probabilities: tuple[float, float, float, float]
    excitation_ok: bool
    excitation: float
    slope_ratio_lateral: float
    slope_ratio_longitudinal: float
    confidence: float
    flange_contact: bool


@dataclass(frozen=True)
class AdhesionEvent:
    """A low-adhesion event (``AdhesionEvent.msg``); ``frame_id`` "map"."""

    stamp_s: float
    frame_id: str
    event_id: int
    status: int
    condition: int
    start_chainage_m: float
    end_chainage_m: float
    latitude_deg: float
    longitude_deg: float
    end_latitude_deg: float
    end_longitude_deg: float
    confidence: float
    min_slope_ratio: float



@dataclass
class WindowResult:
    """One evaluated window: its state, its bins [start_bin, end_bin), whether it is low, the
    smaller of its finite slope ratios (NaN without one) and, for a decided window without
    flange contact, its utilised adhesion: the friction-limit statistic of the wheel force over
    the wheel load, F/Q (§8.5; NaN otherwise), which the event's Low / Very Low call reads;
    for a window in flange contact the tread's moment level, the median |M̂_z|/(2a Q) of its
    bins (§8.5 "Low or Very Low in flange contact"; NaN otherwise), which that call reads when
    the event has no window without flange contact. ``braking_slide``: the window was decided
    with braking evidence in which the wheel-slide protection acted (§8.6), so its own Low /
    Very Low split is the sliding force's."""

    state: AdhesionState
    start_bin: int
    end_bin: int
    low: bool
    min_ratio: float
    utilised_adhesion: float = math.nan
    flange_moment_level: float = math.nan
    braking_slide: bool = False

    @classmethod
    def unknown(cls, stamp_s: float, start_bin: int, end_bin: int, bin_length_m: float,
                excitation: float = 0.0, ratio_y: float = math.nan, ratio_x: float = math.nan,
                flange: bool = False) -> WindowResult:
        """A window without a decision (UNKNOWN, every probability 0)."""
        st = AdhesionState(stamp_s, "track", end_bin * bin_length_m, start_bin * bin_length_m,
                           UNKNOWN_CODE, (0.0, 0.0, 0.0, 0.0), False, float(excitation),
                           float(ratio_y), float(ratio_x), 0.0, bool(flange))
        return cls(st, start_bin, end_bin, False, math.nan)
