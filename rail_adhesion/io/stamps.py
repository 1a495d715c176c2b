"""Time stamps as integer nanoseconds: one rounding rule for every path (no ROS imports)."""

from __future__ import annotations

import numpy as np


def seconds_to_ns(t_s: float) -> int:
    return round(t_s * 1e9)


def seconds_to_ns_array(t_s) -> np.ndarray:
    """:func:`seconds_to_ns` over an array: the same product and the same round-half-even
    rule (``np.rint``), as int64."""
    return np.rint(np.asarray(t_s, dtype=float) * 1e9).astype(np.int64)


def ns_to_seconds(t_ns: int) -> float:
    return t_ns * 1e-9
