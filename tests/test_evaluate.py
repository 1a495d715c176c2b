"""Detection metrics (docs/detection.md §9.2) and the ``evaluate`` batch: local processes vs
Dask."""

from __future__ import annotations

import json
import math

import pytest

from rail_adhesion.cli.main import main
from rail_adhesion.evaluation.batch import make_tasks, run_batch, scenario_with_seed
from rail_adhesion.evaluation.detection import (
    _union_length,
    aggregate,
    markdown_report,
    match_patches,
)

TINY = """name: {name}
seed: 3
speed_mps: 30.0
track:
  geo_origin: {{lat_deg: 52.0, lon_deg: -1.0, heading_deg: 0.0}}
  sections:
    - {{kind: straight, length_m: 120}}
    - {{kind: transition, length_m: 40}}
    - {{kind: curve, length_m: 120, radius_m: 800, cant_mm: 120, direction: {direction}}}
  irregularity: {{kind: psd, level: low}}
adhesion:
  default: dry
  patches:
    - {{start_m: 200, end_m: 260, condition: low}}
sensors:
  rate_hz: 200
  noise_scale: 1.0
"""


def test_match_patches_tolerance_band_and_false_alarms():
    patches = [(100.0, 150.0, 2), (400.0, 430.0, 3)]
    events = [(160.0, 200.0, 2),   # 10 m after the first patch: inside the 20 m band
              (455.0, 470.0, 3),   # 25 m after the second: outside the band -> false alarm
              (700.0, 720.0, 2)]   # far away -> false alarm
    matches, false = match_patches(patches, events, tol_m=20.0)
    assert matches == [[0], []]
    assert false == [1, 2]


def test_union_length_merges_overlaps_and_clips():
    # [0,10) ∪ [5,20) ∪ [30,40) clipped to [2, 35): 18 + 5 = 23
    assert _union_length([(5, 20), (0, 10), (30, 40)], 2.0, 35.0) == pytest.approx(23.0)


def _run(name, seed, patches, false_alarms, free_m, confusion=None):
    return {"scenario": name, "seed": seed, "length_m": 1000.0, "background": "dry",
            "scored_from_m": 600.0, "scored_length_m": 400.0, "patch_free_length_m": free_m,
            "patches": patches, "false_alarms": false_alarms, "events": [],
            "window_confusion": confusion or [[0] * 5 for _ in range(4)],
            "dry_wet_curve_windows": 4, "dry_wet_curve_correct": 2}


def _patch(cond, length, detected, got=None, start_err=None):
    return {"start_m": 700.0, "end_m": 700.0 + length, "length_m": length, "condition": cond,
            "segment": "curve", "detected": detected, "detected_condition": got,
            "start_error_m": start_err, "end_error_m": None if start_err is None else 1.0,
            "latency_m": None if start_err is None else 5.0,
            "latency_s": None if start_err is None else 0.2, "confidence": 0.9, "events": 1,
            "position_error_m": None if start_err is None else 3.0,  # odometry 3 m ahead
            "detector_start_error_m": None if start_err is None else start_err - 3.0}


def test_aggregate_counts_by_hand():
    runs = [
        _run("b", 1, [_patch("low", 60, True, "low", -4.0),
                      _patch("very_low", 20, True, "low", 2.0)], [], 200.0),
        _run("a", 1, [_patch("very_low", 40, True, "low", 12.0),
                      _patch("low", 100, False)], [], 100.0),
        _run("c", 1, [], [{"start_m": 800, "end_m": 830, "condition": "low",
                           "segment": "straight", "confidence": 0.7}], 500.0),
    ]
    m = aggregate(runs, min_patch_m=30.0)
    assert (m["patches"], m["patches_ge_min"], m["detected_ge_min"]) == (4, 3, 2)
    assert m["detection_rate"] == pytest.approx(2 / 3)
    assert (m["short_patches"], m["short_detected"]) == (1, 1)
    assert m["start_error_abs_m"]["median"] == pytest.approx(8.0)  # |−4|, |12|
    assert m["position_error_abs_m"]["median"] == pytest.approx(3.0)
    assert m["detector_start_error_abs_m"]["median"] == pytest.approx(8.0)  # |−7|, |9|
    assert m["false_alarms_per_km_clean_runs"] == pytest.approx(1 / 0.5)
    assert m["false_alarms_per_km"] == pytest.approx(1 / 0.8)
    assert m["condition_accuracy"] == pytest.approx(0.5)  # low right, very_low seen as low
    assert m["patch_confusion"] == {"low": {"low": 1, "very_low": 0, "missed": 1},
                                    "very_low": {"low": 1, "very_low": 0, "missed": 0}}
    assert m["dry_wet_curve_accuracy"] == pytest.approx(0.5)
    assert [s["scenario"] for s in m["scenarios"]] == ["a", "b", "c"]
    # the same runs in another order give the same metrics (completion order is irrelevant)
    assert aggregate(list(reversed(runs)), min_patch_m=30.0) == m
    text = markdown_report(m)
    assert "a seed 1: low 700–800 m (curve)" in text


def test_scenario_with_seed_offsets_the_file_seed(tmp_path):
    p = tmp_path / "t.yaml"
    p.write_text(TINY.format(name="tiny", direction="right"))
    assert scenario_with_seed(p, 0).seed == 3
    assert scenario_with_seed(p, 4).seed == 7


def test_evaluate_rejects_bad_input(tmp_path, capsys):
    p = tmp_path / "t.yaml"
    p.write_text(TINY.format(name="tiny", direction="right"))
    assert main(["evaluate", str(p), "--out", str(tmp_path / "o"), "--scheduler",
                 "localhost"]) == 2
    assert "--scheduler" in capsys.readouterr().err
    assert main(["evaluate", str(tmp_path / "missing.yaml"), "--out",
                 str(tmp_path / "o")]) == 2
    bad = tmp_path / "bad.yaml"
    bad.write_text(TINY.format(name="tiny", direction="upward"))
    assert main(["evaluate", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "direction" in err and "Traceback" not in err


@pytest.fixture(scope="module")
def tiny_scenarios(tmp_path_factory):
    d = tmp_path_factory.mktemp("suite")
    paths = []
    for name, direction in (("tiny_right", "right"), ("tiny_left", "left")):
        p = d / f"{name}.yaml"
        p.write_text(TINY.format(name=name, direction=direction))
        paths.append(str(p))
    return paths


def test_local_processes_and_dask_cluster_give_identical_metrics(tiny_scenarios, tmp_path):
    distributed = pytest.importorskip("distributed")
    local = tmp_path / "local"
    assert main(["evaluate", *tiny_scenarios, "--out", str(local), "--seeds", "1",
                 "--workers", "2"]) == 0
    # threads in this process, reached over TCP on loopback like a remote scheduler
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  protocol="tcp://", host="127.0.0.1",
                                  dashboard_address="127.0.0.1:0") as cluster:
        remote = tmp_path / "dask"
        assert main(["evaluate", *tiny_scenarios, "--out", str(remote), "--seeds", "1",
                     "--scheduler", cluster.scheduler_address]) == 0
    a = json.loads((local / "metrics.json").read_text())
    b = json.loads((remote / "metrics.json").read_text())
    # bag paths are relative to --out, so the whole file must match
    assert a == b
    assert a["suite"]["runs"] == 2 and a["suite"]["patches"] == 2
    for run in a["runs"]:
        assert run["seed"] == 3
        assert not run["calibrated"] and run["scored_from_m"] == 0.0  # 120 m: no auto-zero
        # the truth of the patch is what the scenario file says
        assert [(p["start_m"], p["end_m"], p["condition"]) for p in run["patches"]] == [
            (200.0, 260.0, "low")]
        assert run["patches"][0]["segment"] == "curve"
        bag = local / run["bag"]
        assert (bag / "metadata.yaml").is_file()
        assert (bag / "report_forces.png").stat().st_size > 10_000
        assert (bag / "report_adhesion.png").stat().st_size > 10_000
    for f in ("report.md", "confusion.png", "events.png"):
        assert (local / f).stat().st_size > 500
    assert math.isfinite(a["suite"]["patch_free_km"])


def test_run_batch_returns_outputs_in_task_order(tiny_scenarios, tmp_path):
    tasks = make_tasks(tiny_scenarios[::-1], 1, tmp_path, plots=False)
    out = run_batch(tasks, workers=1)
    assert [o["run"]["scenario"] for o in out] == ["tiny_left", "tiny_right"]
