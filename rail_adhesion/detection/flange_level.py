"""The tread's force level in flange contact (docs/detection.md §8.5 "Low or Very Low in flange
contact"): the median over a window's bins of |M̂_z|/(2a) over the wheel load.

On a Low or Very Low railhead a wheelset in flange contact bounces between the flanges: the
flange forces come as short impacts, and between them the wheelset runs on the tread with its
creep forces saturated at μ0·Q. The flange's friction μ_f does not follow the railhead
(physics.md §4.5), so the impacts carry the same yaw moment on Low and Very Low and fill the
top of the window's distribution of |M̂_z|; its median reads the bins between the impacts,
whose yaw moment 2a·F_x is the tread's and scales with μ0."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

__all__ = ["flange_moment_level"]


def flange_moment_level(vehicle, arr: Mapping[str, np.ndarray]) -> float:
    """Median over the window's bins of |M̂_z| / (2a Q) [-] (NaN without a bin)."""
    m_z = np.asarray(arr["m_z"], float)
    if m_z.size == 0:
        return float("nan")
    wheel_x_n = np.abs(m_z) / (2.0 * vehicle.half_contact_spacing_m)
    return float(np.median(wheel_x_n)) / vehicle.wheel_load_n
