"""The braking measures of ``evaluate`` (rail_adhesion/evaluation/braking.py, docs/detection.md
"Braking: tuning and validation side by side") on hand-built runs whose answers are counted
by hand, and once through ``evaluate`` on a braking scenario."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rail_adhesion.cli.main import main
from rail_adhesion.evaluation.braking import aggregate_braking, braking_markdown, braking_scores

DRY, WET, LOW, VERY_LOW, NORMAL, UNKNOWN = 0, 1, 2, 3, 4, 255


def _truth():
    """1 m samples over 0–1000 m on Dry; a 5 kN brake over 400–900 m; Low 500–560 m and
    700–720 m (both braked), Very Low 300–340 m (coasting)."""
    x = np.arange(0.0, 1001.0)
    demand = np.where((x >= 400.0) & (x <= 900.0), -5000.0, 0.0)
    cond = np.full(x.size, DRY)
    patches = [(300.0, 340.0, VERY_LOW), (500.0, 560.0, LOW), (700.0, 720.0, LOW)]
    for p0, p1, c in patches:
        cond[(x >= p0) & (x < p1)] = c
    return x, demand, cond, patches


def test_braked_through_patch_found_with_its_start_error_and_condition():
    x, demand, cond, patches = _truth()
    events = [(505.0, 570.0, LOW), (510.0, 520.0, VERY_LOW)]
    s = braking_scores(x, demand, cond, patches, events, [])
    # 300–340 m is coasting, 700–720 m is shorter than 30 m: one patch braked through
    assert [(p["start_m"], p["end_m"]) for p in s["patches"]] == [(500.0, 560.0)]
    p = s["patches"][0]
    assert p["found"] and p["braking_fraction"] == 1.0
    assert p["start_error_m"] == pytest.approx(5.0)  # the first event starts at 505 m
    assert p["detected_condition"] == "low"  # 55 m of overlap against 10 m
    assert s["false_alarms"] == 0


def test_patch_braked_over_less_than_80_percent_is_not_braked_through():
    x, demand, cond, _ = _truth()
    # 380–440 m: braking from 400 m, 40 of its 60 samples (67 %)
    s = braking_scores(x, demand, cond, [(380.0, 440.0, LOW)], [], [])
    assert s["patches"] == []
    # 390–440 m: 40 of 50 (80 %): braked through, not found
    s = braking_scores(x, demand, cond, [(390.0, 440.0, LOW)], [], [])
    assert [(p["found"], p["start_error_m"]) for p in s["patches"]] == [(False, None)]


def test_false_alarms_with_braking_and_the_braked_dry_km():
    x, demand, cond, patches = _truth()
    events = [(800.0, 810.0, LOW),    # braking, clear of every patch: with braking
              (100.0, 110.0, LOW),    # coasting: a false alarm, not with braking
              (575.0, 585.0, LOW),    # 15 m after a patch: not a false alarm
              (905.0, 915.0, LOW),    # the brake is released at 900 m: not with braking
              (895.0, 899.0, LOW)]    # inside the braking stretch: with braking
    s = braking_scores(x, demand, cond, patches, events, [])
    assert s["false_alarms"] == 4
    assert s["false_alarms_braking"] == 2
    assert [(f["start_m"], f["end_m"]) for f in s["false_alarms_braking_list"]] == [
        (800.0, 810.0), (895.0, 899.0)]
    # braking samples 400…900 m (501 of them, 1 m each) less the 80 on Low: 421 m of Dry
    assert s["braked_dry_wet_km"] == pytest.approx(0.421)


def test_dry_wet_windows_while_braking_tallied_by_class():
    x, demand, cond, patches = _truth()
    windows = [(600.0, 620.0, DRY), (600.0, 620.0, NORMAL), (610.0, 630.0, LOW),
               (620.0, 640.0, UNKNOWN), (640.0, 660.0, WET),
               (520.0, 540.0, LOW),      # on Low: not a Dry/Wet window
               (480.0, 510.0, DRY),      # Dry and Low: not pure
               (100.0, 120.0, DRY),      # not braking
               (380.0, 420.0, DRY)]      # braking over 20 of 40 samples
    s = braking_scores(x, demand, cond, patches, [], windows)
    assert s["windows"] == {"right": 1, "normal": 1, "low_or_very_low": 1, "unknown": 1,
                            "other_dry_wet": 1}


def test_positioning_error_is_reported_and_windows_read_in_the_true_frame():
    x, demand, cond, patches = _truth()
    reported = 1.01 * x  # odometry reading 1 % long
    # reported 606–626.2 m is true 600–620 m: Dry, braking; reported 722–742 m is true
    # 714.9–734.7 m: Low up to 720 m, then Dry (read as true chainage it would be all Dry)
    windows = [(606.0, 626.2, DRY), (722.0, 742.0, DRY)]
    s = braking_scores(x, demand, cond, patches, [(510.0, 570.0, LOW)], windows, reported)
    (p,) = s["patches"]
    assert p["position_error_m"] == pytest.approx(5.0)  # 1 % of 500 m
    assert p["signed_start_error_m"] == pytest.approx(10.0) and p["start_error_m"] == 10.0
    # the event's reported 510 m is true 510 / 1.01 = 504.95 m: 4.95 m of it is the detector's
    assert p["detector_start_error_m"] == pytest.approx(510.0 / 1.01 - 500.0)
    assert s["windows"]["right"] == 1 and sum(s["windows"].values()) == 1
    # without the reported chainage the second window is taken as true 722–742 m: Dry
    assert braking_scores(x, demand, cond, patches, [], windows)["windows"]["right"] == 2


def _run(start_errors, found_flags, fa_braking, km, windows=None):
    patches = [{"start_m": 0.0, "end_m": 50.0, "condition": "low", "braking_fraction": 1.0,
                "found": f, "start_error_m": e if f else None,
                "signed_start_error_m": -e if f else None, "position_error_m": 1.0,
                "detector_start_error_m": 0.5 * e if f else None,
                "detected_condition": "low" if f else None}
               for e, f in zip(start_errors, found_flags, strict=True)]
    return {"scenario": "x", "seed": 0,
            "braking": {"patches": patches, "false_alarms": fa_braking,
                        "false_alarms_braking": fa_braking, "braked_dry_wet_km": km,
                        "windows": windows or {"right": 0, "normal": 0, "low_or_very_low": 0,
                                               "unknown": 0, "other_dry_wet": 0}}}


def test_aggregate_braking_counts_by_hand():
    runs = [_run([2.0, 10.0], [True, True], 1, 1.5,
                 {"right": 3, "normal": 5, "low_or_very_low": 1, "unknown": 0,
                  "other_dry_wet": 1}),
            _run([4.0, 0.0], [True, False], 0, 0.5),
            {"scenario": "constant_speed", "seed": 0}]  # no speed profile: not counted
    m = aggregate_braking(runs)
    assert m["runs"] == 2 and (m["found"], m["braked_patches"]) == (3, 4)
    assert m["start_error_median_m"] == pytest.approx(4.0)
    assert m["start_error_p90_m"] == pytest.approx(8.8)  # 4 + 0.8 · (10 − 4)
    assert m["signed_start_error_median_m"] == pytest.approx(-4.0)
    assert m["position_error_abs_median_m"] == pytest.approx(1.0)
    assert m["detector_start_error_median_m"] == pytest.approx(2.0)
    assert m["false_alarms_braking_per_km"] == pytest.approx(0.5)  # 1 in 2 km
    assert m["dry_wet_windows_total"] == 10 and m["dry_wet_right_share"] == pytest.approx(0.3)
    text = braking_markdown(m)
    assert "3/4 = 75.0 %" in text and "1 in 2.00 km = 0.50 /km" in text
    assert aggregate_braking([{"scenario": "constant_speed", "seed": 0}]) is None
    assert braking_markdown(None) == ""


BRAKING = """name: brake_through_low
seed: 5
# 10 s at 25 m/s, 1.0 m/s² to 10 m/s from 250 m (to 512.5 m), then on at 10 m/s
speed_profile:
  - {chainage_m: 0, speed_mps: 25}
  - {chainage_m: 250, speed_mps: 25}
  - {chainage_m: 512.5, speed_mps: 10}
  - {chainage_m: 600, speed_mps: 10}
track:
  sections:
    - {kind: straight, length_m: 600}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
  patches:
    - {start_m: 350, end_m: 410, condition: low}
sensors:
  rate_hz: 200
  noise_scale: 1.0
"""


def test_evaluate_writes_the_braking_measures_for_a_speed_profile(tmp_path):
    p = tmp_path / "brake.yaml"
    p.write_text(BRAKING)
    out = tmp_path / "out"
    assert main(["evaluate", str(p), "--out", str(out), "--seeds", "1", "--workers", "1",
                 "--no-plots"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    b = metrics["suite"]["braking"]
    # the patch lies wholly in the 250–512.5 m brake: braked through
    assert b["runs"] == 1 and b["braked_patches"] == 1
    (run,) = metrics["runs"]
    assert [(q["start_m"], q["end_m"]) for q in run["braking"]["patches"]] == [(350.0, 410.0)]
    # Dry braked over: the 262.5 m of the brake less the 60 m patch, within the controller's
    # lead and lag at the ends
    assert run["braking"]["braked_dry_wet_km"] == pytest.approx(0.2025, abs=0.02)
    assert "Braking (1 runs with a speed profile)" in (out / "report.md").read_text()
