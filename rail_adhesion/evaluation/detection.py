"""Detection metrics of docs/detection.md §9.2 ("Classification", "Events") over offline runs.

Definitions (tolerance ``tol_m``, default :data:`DEFAULT_TOLERANCE_M`):

* **Scored stretch.** From the chainage where the estimator's straight-track auto-zero is
  calibrated (first estimate with ``calibrated``, docs/estimator.md) to the end of the route.
  Patches that start before it are not scored (the suite has none); events ending before it
  are ignored. A route that never calibrates is scored whole (``calibrated`` false).
  Before calibration the creepages carry the installation offsets.
* **True patches** are the scenario's Low and Very Low adhesion patches on a Dry or Wet
  background. A patch is *detected* if a final (closed) event overlaps
  [start − tol, end + tol]. Its *start error* is (first matching event start − patch start),
  its *end error* (last matching event end − patch end), both signed, in metres; the absolute
  values are what the targets speak of. *Latency* is the chainage (and time) at which the first
  matching event was OPENed minus the patch start: what a train has run past the patch start
  before the alarm is raised. The *detected condition* is that of the matching event that
  overlaps the patch most.
* **Position error and the detector's own start error.** Event chainages are the train's
  reported chainage (its position: the odometry of ``/train/position`` placed by the fixes,
  estimator.md §7.14), patches are in true chainage. A
  detected patch's *position error* is (reported − true chainage) as the train passes its
  start; its *detector start error* is the first matching event's start mapped to true
  chainage (at the truth sample where the train reported it) minus the patch start: the start
  error less what the odometry adds.
* **False alarms** are final events that overlap no patch's tolerance band; the rate is per km
  of *patch-free* scored track (scored length minus the union of the tolerance bands).
* **Windows** (``AdhesionState``) are scored if they lie in the scored stretch and entirely in
  one true condition ("pure" windows); the confusion matrix is true {DRY, WET, LOW, VERY_LOW}
  × detected {DRY, WET, LOW, VERY_LOW, UNKNOWN}. *Dry/Wet accuracy in curves*: pure Dry or
  Wet windows entirely in a curve body that were classified Dry or Wet, fraction with the
  right one of the two (§8.3: at normal-running creepage they share the initial slope, so ≈ 0.5
  is the honest expectation).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from rail_adhesion.detection.detector import EVENT_OPEN, AdhesionEvent, AdhesionState
from rail_adhesion.physics.contact import CONDITION_CODES, CONDITIONS, UNKNOWN_CODE
from rail_adhesion.pipeline.engine import sample_stamps_ns
from rail_adhesion.pipeline.positioning import run_chainage

__all__ = [
    "DEFAULT_TOLERANCE_M",
    "MIN_SCORED_PATCH_M",
    "RunLookups",
    "aggregate",
    "final_events",
    "markdown_report",
    "match_patches",
    "reported_chainage",
    "score_detections",
    "score_run",
    "scored_patches",
]

DEFAULT_TOLERANCE_M = 30.0
#: patches at least this long count for the detection-rate target; shorter ones are reported
MIN_SCORED_PATCH_M = 30.0
SEGMENT_NAMES = {0: "straight", 1: "transition", 2: "curve"}
LOW_CODES = (CONDITION_CODES["low"], CONDITION_CODES["very_low"])
DETECTED_COLUMNS = (*CONDITIONS, "normal", "unknown")  # "normal" at NORMAL_CODE = 4


def final_events(detections: Sequence) -> list:
    """The last message of every event id (the CLOSED one once the run has finished)."""

    last: dict[int, object] = {}
    for d in detections:
        if isinstance(d, AdhesionEvent):
            last[d.event_id] = d
    return [last[k] for k in sorted(last)]


def _opened_at_s(detections: Sequence) -> dict[int, float]:

    out: dict[int, float] = {}
    for d in detections:
        if isinstance(d, AdhesionEvent) and d.status == EVENT_OPEN and d.event_id not in out:
            out[d.event_id] = float(d.stamp_s)
    return out


def _overlap(a0: float, a1: float, b0: float, b1: float) -> float:
    return min(a1, b1) - max(a0, b0)


def match_patches(patches: Sequence[tuple[float, float, int]],
                  events: Sequence[tuple[float, float, int]],
                  tol_m: float = DEFAULT_TOLERANCE_M) -> tuple[list[list[int]], list[int]]:
    """Patches (start, end, code) against events (start, end, code).

    Returns (for every patch the indices of the events overlapping [start − tol, end + tol],
    the indices of the events that match no patch = false alarms). Touching counts as overlap.
    """
    matches = [[j for j, (e0, e1, _) in enumerate(events)
                if _overlap(p0 - tol_m, p1 + tol_m, e0, e1) >= 0.0]
               for p0, p1, _ in patches]
    used = {j for m in matches for j in m}
    return matches, [j for j in range(len(events)) if j not in used]


def _union_length(intervals: list[tuple[float, float]], lo: float, hi: float) -> float:
    total, cur0, cur1 = 0.0, None, None
    for a, b in sorted((max(a, lo), min(b, hi)) for a, b in intervals):
        if b <= a:
            continue
        if cur1 is None or a > cur1:
            if cur1 is not None:
                total += cur1 - cur0
            cur0, cur1 = a, b
        else:
            cur1 = max(cur1, b)
    if cur1 is not None:
        total += cur1 - cur0
    return total


def _segment_of(track, x0: float, x1: float) -> str:
    """straight / transition / curve if [x0, x1) lies in one kind of segment, else "mixed"."""
    codes = np.unique(np.asarray(track.segment(np.arange(x0, x1, 1.0) + 0.5)).astype(int))
    return SEGMENT_NAMES[int(codes[0])] if codes.size == 1 else "mixed"


def placed_chainage(result) -> np.ndarray:
    """The chainage the train reported at each estimate of a
    :class:`~rail_adhesion.pipeline.engine.PipelineRun`: its position (estimator.md §7.14),
    the odometry placed by the fixes as the detector's outputs are placed."""
    est, sim = result.estimates, result.simulation
    return run_chainage(sim, sample_stamps_ns(sim), est.t_ns, est.chainage_m,
                        getattr(sim, "positioning", None))


def reported_chainage(result, placed: np.ndarray | None = None) -> np.ndarray:
    """The chainage the train reported as it passed each truth sample (``placed``: the
    :func:`placed_chainage` of the estimates, if known)."""
    est = result.estimates
    placed = placed_chainage(result) if placed is None else placed
    return np.interp(result.simulation.truth.t_s, np.asarray(est.t_ns) * 1e-9, placed)


class RunLookups:
    """The truth look-ups the scores make, over a whole run's per-sample arrays (a streamed
    run answers the same questions from what it kept: evaluation/stream_scores.py).

    ``true_x_at(t)``: true chainage at time t; ``time_at(x)``: time at true chainage x;
    ``reported_at(x)``: the chainage the train reported as it passed true chainage x;
    ``true_x_of(xr)``: the true chainage where the train reported xr."""

    def __init__(self, result, placed: np.ndarray | None = None) -> None:
        truth = result.simulation.truth
        self.t_s = np.asarray(truth.t_s, float)
        self.x_m = np.asarray(truth.chainage_m, float)
        self.reported_m = reported_chainage(result, placed)

    def true_x_at(self, t_s: float) -> float:
        return float(np.interp(t_s, self.t_s, self.x_m))

    def time_at(self, x_m: float) -> float:
        return float(np.interp(x_m, self.x_m, self.t_s))

    def reported_at(self, x_m: float) -> float:
        return float(np.interp(x_m, self.x_m, self.reported_m))

    def true_x_of(self, reported_m: float) -> float:
        return float(np.interp(reported_m, self.reported_m, self.x_m))


def score_run(result, tol_m: float = DEFAULT_TOLERANCE_M) -> dict:
    """Scores of one :class:`~rail_adhesion.pipeline.engine.PipelineRun` (plain data,
    JSON-ready)."""

    calibrated = result.estimates.calibrated
    placed = placed_chainage(result)  # the events' frame: the train's reported position
    # a route too short to calibrate (unit-test routes) is scored whole, and says so
    scored_from = float(placed[calibrated][0]) if calibrated.any() else 0.0
    return score_detections(result.simulation.scenario, bool(calibrated.any()), scored_from,
                            result.detections, RunLookups(result, placed), tol_m)


def scored_patches(adhesion, scored_from: float) -> list[tuple[float, float, int]]:
    """The run's Low / Very Low patches on a Dry or Wet background starting in the scored
    stretch (start, end, code)."""
    background = CONDITION_CODES[adhesion.default]
    return [(float(s), float(e), CONDITION_CODES[c]) for s, e, c in adhesion.patches
            if CONDITION_CODES[c] in LOW_CODES and background not in LOW_CODES
            and s >= scored_from]


def score_detections(scenario, calibrated: bool, scored_from: float, detections: Sequence,
                     lookups, tol_m: float = DEFAULT_TOLERANCE_M) -> dict:
    """The scores of :func:`score_run` from a run's detector outputs, where the scored stretch
    starts, and its truth look-ups (:class:`RunLookups` or a streamed run's)."""
    track, adhesion = scenario.track, scenario.adhesion
    length = float(track.length_m)
    patches = scored_patches(adhesion, scored_from)
    events_all = [e for e in final_events(detections) if e.end_chainage_m >= scored_from]
    events = [(float(e.start_chainage_m), float(e.end_chainage_m), int(e.condition))
              for e in events_all]
    matches, false_idx = match_patches(patches, events, tol_m)
    patch_rows = _patch_rows(track, detections, patches, matches, events_all, events, lookups)

    bands = [(p0 - tol_m, p1 + tol_m) for p0, p1, _ in patches]
    scored_len = max(length - scored_from, 0.0)
    free_len = scored_len - _union_length(bands, scored_from, length)
    false_rows = [{"start_m": events[j][0], "end_m": events[j][1],
                   "condition": CONDITIONS[events[j][2]],
                   "segment": _segment_of(track, events[j][0], max(events[j][1],
                                                                   events[j][0] + 1.0)),
                   "confidence": float(events_all[j].confidence)} for j in false_idx]
    confusion, dw_total, dw_right = _window_confusion(detections, track, adhesion,
                                                      scored_from)
    return {
        "scenario": scenario.name, "seed": int(scenario.seed), "length_m": length,
        "background": adhesion.default, "calibrated": calibrated,
        "scored_from_m": scored_from,
        "scored_length_m": scored_len, "patch_free_length_m": free_len,
        "patches": patch_rows, "false_alarms": false_rows,
        "events": [{"start_m": s, "end_m": e, "condition": CONDITIONS[c]}
                   for s, e, c in events],
        "window_confusion": confusion.tolist(),
        "dry_wet_curve_windows": dw_total, "dry_wet_curve_correct": dw_right,
    }


def _patch_rows(track, detections, patches, matches, events_all, events, lookups
                ) -> list[dict]:
    """One row per scored patch: detected or not, by which class, start/end errors against
    its first/last matching event, latency to the first opening, confidence."""
    opened = _opened_at_s(detections)

    def opened_x(j: int) -> float:
        t = opened.get(events_all[j].event_id, math.nan)
        return lookups.true_x_at(t) if math.isfinite(t) else math.nan

    rows = []
    for (p0, p1, code), m in zip(patches, matches, strict=True):
        row = {"start_m": p0, "end_m": p1, "length_m": p1 - p0, "condition": CONDITIONS[code],
               "segment": _segment_of(track, p0, p1), "detected": bool(m),
               "detected_condition": None, "start_error_m": None, "end_error_m": None,
               "latency_m": None, "latency_s": None, "confidence": None, "events": len(m),
               "position_error_m": None, "detector_start_error_m": None}
        if m:
            first = min(m, key=lambda j: events[j][0])
            last = max(m, key=lambda j: events[j][1])
            best = max(m, key=lambda j: _overlap(p0, p1, events[j][0], events[j][1]))
            x_open = min(opened_x(j) for j in m)
            t_open = lookups.time_at(x_open)
            t_start = lookups.time_at(p0)
            row.update(detected_condition=CONDITIONS[events[best][2]],
                       start_error_m=events[first][0] - p0, end_error_m=events[last][1] - p1,
                       latency_m=x_open - p0, latency_s=t_open - t_start,
                       confidence=float(events_all[best].confidence),
                       position_error_m=lookups.reported_at(p0) - p0,
                       detector_start_error_m=lookups.true_x_of(events[first][0]) - p0)
        rows.append(row)
    return rows


def _window_confusion(detections, track, adhesion, scored_from: float
                      ) -> tuple[np.ndarray, int, int]:
    """Window states against the true condition of windows lying in one condition (rows:
    truth, columns: detected class or UNKNOWN), and the Dry/Wet windows in curves: how many,
    how many right."""
    confusion = np.zeros((len(CONDITIONS), len(DETECTED_COLUMNS)), dtype=int)
    dw_right = dw_total = 0
    for d in detections:
        if not isinstance(d, AdhesionState) or d.window_start_m < scored_from:
            continue
        grid = np.arange(d.window_start_m, d.chainage_m, 1.0) + 0.5
        codes = np.unique(np.asarray(adhesion.condition_code(grid)))
        if codes.size != 1:
            continue
        true = int(codes[0])
        col = len(DETECTED_COLUMNS) - 1 if d.condition == UNKNOWN_CODE else int(d.condition)
        confusion[true, col] += 1
        if true in (0, 1) and d.condition in (0, 1) and \
                _segment_of(track, d.window_start_m, d.chainage_m) == "curve":
            dw_total += 1
            dw_right += int(d.condition == true)
    return confusion, dw_total, dw_right


# ---------------------------------------------------------------------------------------------
# Aggregation


def _stats(values: list[float]) -> dict:
    v = np.asarray([x for x in values if x is not None and math.isfinite(x)], float)
    if v.size == 0:
        return {"n": 0, "median": None, "mean": None, "p90": None, "max": None}
    return {"n": int(v.size), "median": float(np.median(v)), "mean": float(v.mean()),
            "p90": float(np.percentile(v, 90)), "max": float(v.max())}


def _ratio(a: int, b: int) -> float | None:
    return a / b if b else None


def aggregate(runs: Sequence[dict], min_patch_m: float = MIN_SCORED_PATCH_M,
              tol_m: float = DEFAULT_TOLERANCE_M) -> dict:
    """Suite metrics over the per-run scores (runs sorted by scenario and seed first, so the
    result does not depend on the order in which the runs completed)."""
    runs = sorted(runs, key=lambda r: (r["scenario"], r["seed"]))
    patches = [dict(p, scenario=r["scenario"], seed=r["seed"]) for r in runs
               for p in r["patches"]]
    big = [p for p in patches if p["length_m"] >= min_patch_m]
    det = [p for p in big if p["detected"]]
    clean = [r for r in runs if not r["patches"]]
    fa_all = sum(len(r["false_alarms"]) for r in runs)
    km_all = sum(r["patch_free_length_m"] for r in runs) / 1e3
    fa_clean = sum(len(r["false_alarms"]) for r in clean)
    km_clean = sum(r["patch_free_length_m"] for r in clean) / 1e3
    conf = np.sum([r["window_confusion"] for r in runs], axis=0) if runs else \
        np.zeros((len(CONDITIONS), len(DETECTED_COLUMNS)), int)
    dw_n = sum(r["dry_wet_curve_windows"] for r in runs)
    dw_ok = sum(r["dry_wet_curve_correct"] for r in runs)
    right_class = [p for p in det if p["detected_condition"] == p["condition"]]
    windows_scored = int(conf.sum())
    return {
        "tolerance_m": tol_m, "min_patch_length_m": min_patch_m, "runs": len(runs),
        "patches": len(patches), "patches_ge_min": len(big), "detected_ge_min": len(det),
        "detection_rate": _ratio(len(det), len(big)),
        "short_patches": len(patches) - len(big),
        "short_detected": sum(p["detected"] for p in patches if p["length_m"] < min_patch_m),
        **_error_stats(det),
        "false_alarms": fa_all, "patch_free_km": km_all,
        "false_alarms_per_km": _ratio(fa_all, km_all) if km_all else None,
        "false_alarms_clean_runs": fa_clean, "clean_runs_km": km_clean,
        "false_alarms_per_km_clean_runs": fa_clean / km_clean if km_clean else None,
        "condition_correct": len(right_class),
        "condition_accuracy": _ratio(len(right_class), len(det)),
        "patch_confusion": _patch_confusion(big),
        "by": {key: _detection_by(big, key) for key in ("condition", "segment")},
        "window_confusion": {"rows": list(CONDITIONS), "columns": list(DETECTED_COLUMNS),
                             "counts": conf.tolist()},
        "windows_scored": windows_scored,
        "unknown_fraction": _ratio(int(conf[:, -1].sum()), windows_scored),
        "normal_fraction": _ratio(int(conf[:, -2].sum()), windows_scored),
        # Dry/Wet windows not called Low or Very Low (§9.2 "normal running")
        "normal_running_not_low": _ratio(int(conf[:2].sum() - conf[:2, 2:4].sum()),
                                         int(conf[:2].sum())),
        "dry_wet_curve_windows": dw_n,
        "dry_wet_curve_accuracy": _ratio(dw_ok, dw_n),
        "scenarios": _scenario_rows(runs, min_patch_m),
        "missed": [{k: p[k] for k in ("scenario", "seed", "condition", "segment", "start_m",
                                      "end_m")} for p in patches if not p["detected"]],
        "false_alarm_list": [dict(f, scenario=r["scenario"], seed=r["seed"])
                             for r in runs for f in r["false_alarms"]],
    }


def _error_stats(det: list[dict]) -> dict:
    """Start/end errors (absolute and signed) and latencies over the detected patches."""
    return {
        "start_error_abs_m": _stats([abs(p["start_error_m"]) for p in det]),
        "end_error_abs_m": _stats([abs(p["end_error_m"]) for p in det]),
        "start_error_signed_m": _stats([p["start_error_m"] for p in det]),
        "end_error_signed_m": _stats([p["end_error_m"] for p in det]),
        "latency_m": _stats([p["latency_m"] for p in det]),
        "latency_s": _stats([p["latency_s"] for p in det]),
        "position_error_abs_m": _stats([abs(p["position_error_m"]) for p in det]),
        "detector_start_error_abs_m": _stats([abs(p["detector_start_error_m"]) for p in det]),
    }


def _patch_confusion(big: list[dict]) -> dict:
    """Per true class (low, very_low): how many patches were called low, very_low, missed."""
    conf = {t: {c: 0 for c in ("low", "very_low", "missed")} for t in ("low", "very_low")}
    for p in big:
        conf[p["condition"]][p["detected_condition"] if p["detected"] else "missed"] += 1
    return conf


def _detection_by(big: list[dict], key: str) -> dict:
    """Patches, detections and rate per value of ``key`` (condition or segment)."""
    groups: dict[str, list] = {}
    for p in big:
        groups.setdefault(p[key], []).append(p)
    return {g: {"patches": len(v), "detected": sum(p["detected"] for p in v),
                "rate": _ratio(sum(p["detected"] for p in v), len(v))}
            for g, v in sorted(groups.items())}


def _scenario_rows(runs: list[dict], min_patch_m: float) -> list[dict]:
    """One summary row per scenario over its seeds."""
    rows = []
    for name in sorted({r["scenario"] for r in runs}):
        rs = [r for r in runs if r["scenario"] == name]
        ps = [p for r in rs for p in r["patches"]]
        pb = [p for p in ps if p["length_m"] >= min_patch_m]
        rows.append({
            "scenario": name, "runs": len(rs),
            "patches": len(ps), "patches_ge_min": len(pb),
            "detected_ge_min": sum(p["detected"] for p in pb),
            "short_patches": len(ps) - len(pb),
            "short_detected": sum(p["detected"] for p in ps if p["length_m"] < min_patch_m),
            "median_abs_start_error_m": _stats([abs(p["start_error_m"]) for p in pb
                                                if p["detected"]])["median"],
            "class_correct": sum(p["detected"] and p["detected_condition"] == p["condition"]
                                 for p in pb),
            "false_alarms": sum(len(r["false_alarms"]) for r in rs),
            "patch_free_km": sum(r["patch_free_length_m"] for r in rs) / 1e3,
        })
    return rows


def _f(v, fmt: str = ".1f", none: str = "–") -> str:
    return none if v is None else format(v, fmt)


def markdown_report(m: dict) -> str:
    """The suite table, the targets and every miss / false alarm, as markdown."""
    return "\n".join(_targets_table(m) + _breakdown_tables(m) + _misses(m)) + "\n"


def _targets_table(m: dict) -> list[str]:
    """The suite metrics against their targets."""
    se, ee, lat = m["start_error_abs_m"], m["end_error_abs_m"], m["latency_m"]
    dse = m["detector_start_error_abs_m"]
    rate = m["detection_rate"]
    lines = [
        f"Runs: {m['runs']}; tolerance ±{m['tolerance_m']:g} m; patches ≥ "
        f"{m['min_patch_length_m']:g} m: {m['patches_ge_min']}; shorter: {m['short_patches']}.",
        "",
        "| metric | value | target |", "|---|---|---|",
        f"| Low/Very Low patches ≥ {m['min_patch_length_m']:g} m detected | "
        f"{m['detected_ge_min']}/{m['patches_ge_min']} = {_f(rate and 100 * rate)} % | ≥ 90 % |",
        f"| shorter patches detected | {m['short_detected']}/{m['short_patches']} | – |",
        f"| start error abs, median / p90 / max | {_f(se['median'])} / {_f(se['p90'])} / "
        f"{_f(se['max'])} m | median ≤ 10 m |",
        f"| · the train's position error at the patch start, abs median | "
        f"{_f(m['position_error_abs_m']['median'])} m | – |",
        f"| · start error in true chainage (the detector's own), abs median / p90 | "
        f"{_f(dse['median'])} / {_f(dse['p90'])} m | – |",
        f"| end error abs, median / p90 / max | {_f(ee['median'])} / {_f(ee['p90'])} / "
        f"{_f(ee['max'])} m | – |",
        f"| latency (open − patch start), median / p90 | {_f(lat['median'])} / "
        f"{_f(lat['p90'])} m ({_f(m['latency_s']['median'], '.2f')} s median) | – |",
        f"| false alarms, runs without patch | {m['false_alarms_clean_runs']} in "
        f"{m['clean_runs_km']:.2f} km = {_f(m['false_alarms_per_km_clean_runs'], '.3f')} /km "
        f"| ≤ 0.1 /km |",
        f"| false alarms, all runs (patch-free track) | {m['false_alarms']} in "
        f"{m['patch_free_km']:.2f} km = {_f(m['false_alarms_per_km'], '.3f')} /km | – |",
        f"| Low told from Very Low (detected patches) | {m['condition_correct']}/"
        f"{m['detected_ge_min']} = {_f(m['condition_accuracy'] and 100 * m['condition_accuracy'])}"
        f" % | ≥ 80 % |",
        f"| Dry/Wet accuracy in curve bodies (windows) | "
        f"{_f(m['dry_wet_curve_accuracy'] and 100 * m['dry_wet_curve_accuracy'])} % of "
        f"{m['dry_wet_curve_windows']} | – (§8.3) |",
        f"| windows UNKNOWN | {_f(m['unknown_fraction'] and 100 * m['unknown_fraction'])} % of "
        f"{m['windows_scored']} | – |",
        f"| windows NORMAL (Dry or Wet, undecided) | "
        f"{_f(m.get('normal_fraction') and 100 * m['normal_fraction'])} % | – |",
        f"| normal running (Dry/Wet windows) not called Low/Very Low | "
        f"{_f(m.get('normal_running_not_low') and 100 * m['normal_running_not_low'])} % | "
        f"≥ 98 % |",
    ]
    return lines


def _breakdown_tables(m: dict) -> list[str]:
    """Detection by condition and segment, patch and window confusion, per scenario."""
    lines = ["", "Detection by condition and by segment (patches ≥ the minimum length):", "",
             "| group | patches | detected | rate |", "|---|---|---|---|"]
    for key in ("condition", "segment"):
        for g, v in m["by"][key].items():
            lines.append(f"| {key} = {g} | {v['patches']} | {v['detected']} | "
                         f"{_f(v['rate'] and 100 * v['rate'])} % |")
    lines += ["", "Patch condition confusion (true → detected):", "",
              "| true | low | very_low | missed |", "|---|---|---|---|"]
    for t, row in m["patch_confusion"].items():
        lines.append(f"| {t} | {row['low']} | {row['very_low']} | {row['missed']} |")
    wc = m["window_confusion"]
    lines += ["", "Window confusion (pure windows in the scored stretch; rows true):", "",
              "| true \\ detected | " + " | ".join(wc["columns"]) + " |",
              "|---" * (len(wc["columns"]) + 1) + "|"]
    for name, row in zip(wc["rows"], wc["counts"], strict=True):
        lines.append(f"| {name} | " + " | ".join(str(v) for v in row) + " |")
    lines += ["", "Per scenario:", "",
              "| scenario | runs | patches ≥ min detected | short detected | median abs start "
              "err m | class right | false alarms | patch-free km |",
              "|---|---|---|---|---|---|---|---|"]
    for s in m["scenarios"]:
        lines.append(f"| {s['scenario']} | {s['runs']} | {s['detected_ge_min']}/"
                     f"{s['patches_ge_min']} | {s['short_detected']}/{s['short_patches']} | "
                     f"{_f(s['median_abs_start_error_m'])} | {s['class_correct']} | "
                     f"{s['false_alarms']} | {s['patch_free_km']:.2f} |")
    return lines


def _misses(m: dict) -> list[str]:
    """Every missed patch and every false alarm."""
    lines = ["", f"Missed patches ({len(m['missed'])}):", ""]
    lines += [f"- {p['scenario']} seed {p['seed']}: {p['condition']} {p['start_m']:g}–"
              f"{p['end_m']:g} m ({p['segment']})" for p in m["missed"]] or ["- none"]
    lines += ["", f"False alarms ({len(m['false_alarm_list'])}):", ""]
    lines += [f"- {f['scenario']} seed {f['seed']}: {f['condition']} {f['start_m']:.0f}–"
              f"{f['end_m']:.0f} m ({f['segment']}, confidence {f['confidence']:.2f})"
              for f in m["false_alarm_list"]] or ["- none"]
    return lines
