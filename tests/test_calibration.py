"""rail_adhesion.estimation.calibration: the whole-run auto-zero against the per-reading one."""

from __future__ import annotations

import numpy as np
import pytest

from rail_adhesion.estimation.calibration import (
    CALIBRATABLE_SENSORS,
    CalibrationConfig,
    OffsetCalibrator,
)
from rail_adhesion.physics.track import Section, Track

NAMES = ("wheelset_gyro", "wheelset_accelerometer", "bogie_accelerometer",
         "suspension_lateral_deflection", "suspension_yaw_deflection")


def _track():
    return Track([Section("straight", 300.0), Section("transition", 40.0),
                  Section("curve", 100.0, radius_m=600.0, cant_mm=60.0, direction="left"),
                  Section("transition", 40.0), Section("straight", 300.0)])


def _per_reading(cal, z, t, xc, v):
    z = z.copy()
    flags = np.zeros(t.size, bool)
    offsets = np.zeros_like(z)
    for k in range(t.size):
        zone = cal.in_zone(float(xc[k]))
        for i, s in enumerate(NAMES):
            z[i, k] = cal.correct(s, float(z[i, k]), float(t[k]), float(xc[k]), float(v[k]),
                                  zone)
            offsets[i, k] = cal.offsets.get(s, 0.0)
        flags[k] = cal.calibrated
    return z, flags, offsets


@pytest.mark.parametrize("memory_length_m", [0.0, 200.0])
def test_whole_run_auto_zero_equals_the_per_reading_one(memory_length_m):
    """Same corrected readings, calibrated flags, offsets and final state, bit for bit, over
    zones, curves, a speed change and a gap longer than max_gap_s (no weight)."""
    rng = np.random.default_rng(8)
    n = 14000
    t = np.arange(n) / 500.0
    t[2500:] += 0.2                                      # a 0.2 s gap (> max_gap_s)
    v = np.where(np.arange(n) < 1500, 25.0, 27.5)
    xc = np.concatenate([[0.0], np.cumsum(v[1:] * np.diff(t))])
    z = rng.normal(0.0, 1.0, (len(NAMES), n)) * 1e-3 + np.array([[1e-4], [2e-2], [-1e-2],
                                                                  [5e-5], [2e-5]])
    sensors = tuple(s for s in CALIBRATABLE_SENSORS if s in NAMES)
    cfg = CalibrationConfig(min_length_m=150.0, memory_length_m=memory_length_m)
    ref = OffsetCalibrator(cfg, _track(), NAMES)
    run = OffsetCalibrator(cfg, _track(), NAMES)
    z_ref, flags_ref, off_ref = _per_reading(ref, z, t, xc, v)
    z_run, flags_run, off_run = run.correct_run(NAMES, z, t, xc, v)
    np.testing.assert_array_equal(z_run, z_ref)
    np.testing.assert_array_equal(flags_run, flags_ref)
    zeroed = [NAMES.index(s) for s in sensors]
    np.testing.assert_array_equal(off_run[zeroed], off_ref[zeroed])
    assert flags_ref.any() and not flags_ref.all()      # calibrates part way along
    assert run.offsets == ref.offsets and run.calibrated == ref.calibrated
    assert run.averaged_length_m == ref.averaged_length_m
