"""Time stamps as integer nanoseconds: one rounding rule for every path (no ROS imports)."""

from __future__ import annotations


def seconds_to_ns(t_s: float) -> int:
    return round(t_s * 1e9)


def ns_to_seconds(t_ns: int) -> float:
    return t_ns * 1e-9
