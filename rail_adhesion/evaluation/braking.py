"""Braking measures of ``rail-adhesion evaluate`` (docs/detection.md "Braking: tuning and
validation side by side"), for runs with a ``speed_profile``.

Definitions (on the run's ground truth, its final events and its windows):

* **Braking.** A truth sample brakes when the control system's demand is a brake of at least
  :data:`BRAKE_DEMAND_N` (F_d ≤ −3 kN).
* **Braked-through patch.** A Low / Very Low patch of at least :data:`MIN_PATCH_M` whose
  truth samples brake in at least :data:`BRAKED_THROUGH_FRACTION` of them. It is *found* when
  a final event overlaps the patch itself (no tolerance band); its *start error* is
  |start of the first overlapping event − patch start|; its *detected condition* that of the
  overlapping event that covers most of it.
* **False alarm with braking.** A final event more than :data:`CLEARANCE_M` from every Low /
  Very Low patch (of any length) that overlaps track where the truth brakes; the rate is per
  km of Dry / Wet track braked over (the chainage advanced by braking samples on Dry or Wet).
* **Dry / Wet windows while braking.** Windows whose truth samples are all Dry or all Wet and
  brake in at least :data:`BRAKED_THROUGH_FRACTION` of them, tallied by the detected class:
  right, NORMAL, Low or Very Low, UNKNOWN, the other of Dry and Wet.
* **Positioning.** Events and windows are in the chainage the train reports (odometry); given
  that chainage at every truth sample, a window's ends are taken to the true chainage before
  its truth samples are read, and each braked-through patch carries the *position error* at
  its start (reported − true chainage as the train passes it), the part of the start error
  that is the train's position, and the *detector's start error*: |true chainage at which the
  first overlapping event starts − patch start|, the part that is the detector's.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from rail_adhesion.detection.outputs import NORMAL_CODE, AdhesionState
from rail_adhesion.evaluation.detection import final_events, reported_chainage
from rail_adhesion.physics.contact import CONDITION_CODES, CONDITIONS, UNKNOWN_CODE

__all__ = ["BRAKED_THROUGH_FRACTION", "BRAKE_DEMAND_N", "CLEARANCE_M", "MIN_PATCH_M",
           "SampleFacts", "aggregate_braking", "braking_markdown", "braking_scores",
           "braking_scores_from", "braking_scores_of_run", "run_braking_inputs",
           "window_verdict"]

#: a sample brakes when the demand is a brake of at least this (N)
BRAKE_DEMAND_N = 3000.0
#: share of a patch's (or window's) samples that must brake for it to count as braked through
BRAKED_THROUGH_FRACTION = 0.8
#: patches at least this long count (the issue's "patches ≥ 30 m")
MIN_PATCH_M = 30.0
#: an event further than this from every patch is a false alarm (m)
CLEARANCE_M = 20.0
_LOW = (CONDITION_CODES["low"], CONDITION_CODES["very_low"])
_DRY_WET = (CONDITION_CODES["dry"], CONDITION_CODES["wet"])
WINDOW_TALLIES = ("right", "normal", "low_or_very_low", "unknown", "other_dry_wet")


def _overlap(a0: float, a1: float, b0: float, b1: float) -> float:
    return min(a1, b1) - max(a0, b0)


def _braked_km(chainage_m: np.ndarray, braking: np.ndarray, condition: np.ndarray) -> float:
    """Chainage advanced by braking samples on Dry / Wet track (km)."""
    step = np.abs(np.diff(chainage_m))
    dry_wet = np.isin(condition[1:], _DRY_WET)
    return math.fsum(step[braking[1:] & dry_wet].tolist()) / 1e3  # exact: as in parts


def _braking_stretches(chainage_m: np.ndarray, braking: np.ndarray) -> list[tuple[float, float]]:
    """[first, last] chainage of every run of consecutive braking samples."""
    edges = np.flatnonzero(np.diff(np.concatenate(([0], braking.astype(np.int8), [0]))))
    return [(float(chainage_m[a]), float(chainage_m[b - 1]))
            for a, b in zip(edges[0::2], edges[1::2], strict=True)]


def window_verdict(codes: np.ndarray, braking_share: float, detected: int) -> str | None:
    """The tally a window goes to, from the conditions of its truth samples and the share of
    them that brake (None: not a Dry / Wet window braked through)."""
    if codes.size != 1 or int(codes[0]) not in _DRY_WET \
            or braking_share < BRAKED_THROUGH_FRACTION:
        return None
    return ("right" if detected == int(codes[0]) else "normal" if detected == NORMAL_CODE
            else "low_or_very_low" if detected in _LOW else
            "unknown" if detected == UNKNOWN_CODE else "other_dry_wet")


class SampleFacts:
    """What the braking measures read from a run's truth samples, over the whole arrays (a
    streamed run keeps the same figures as it goes: evaluation/stream_scores.py)."""

    def __init__(self, chainage_m, demand_n, condition, reported_chainage_m=None) -> None:
        self.x = np.asarray(chainage_m, float)
        self.cond = np.asarray(condition).astype(int)
        self.braking = np.asarray(demand_n, float) <= -BRAKE_DEMAND_N
        self.reported = (self.x if reported_chainage_m is None
                         else np.asarray(reported_chainage_m, float))
        self.stretches = _braking_stretches(self.x, self.braking)
        self.braked_km = _braked_km(self.x, self.braking, self.cond)

    def to_true(self, xr: float) -> float:
        """The true chainage where the train reported ``xr``."""
        return float(np.interp(xr, self.reported, self.x))

    def patch_braking(self, p0: float, p1: float) -> float:
        """Share of the samples in [p0, p1) that brake (0 with none)."""
        inside = (self.x >= p0) & (self.x < p1)
        return float(self.braking[inside].mean()) if inside.any() else 0.0

    def position_error(self, p0: float) -> float:
        """Reported − true chainage at the first sample at or past ``p0``."""
        k = int(np.argmax(self.x >= p0))
        return float(self.reported[k] - self.x[k])

    def window_samples(self, w0: float, w1: float) -> tuple[np.ndarray, float] | None:
        """(the conditions, the braking share) of the samples of a window [w0, w1) in
        reported chainage (None: no sample)."""
        inside = (self.x >= self.to_true(w0)) & (self.x < self.to_true(w1))
        if not inside.any():
            return None
        return np.unique(self.cond[inside]), float(self.braking[inside].mean())


def _patch_row(p0: float, p1: float, code: int, fraction: float,
               events: Sequence[tuple[float, float, int]], position_error_m: float,
               to_true) -> dict:
    hits = [e for e in events if _overlap(p0, p1, e[0], e[1]) >= 0.0]
    row = {"start_m": p0, "end_m": p1, "condition": CONDITIONS[code],
           "braking_fraction": fraction, "found": bool(hits), "start_error_m": None,
           "signed_start_error_m": None, "detected_condition": None,
           "position_error_m": position_error_m, "detector_start_error_m": None}
    if hits:
        best = max(hits, key=lambda e: _overlap(p0, p1, e[0], e[1]))
        first = min(e[0] for e in hits)
        row.update(start_error_m=abs(first - p0), signed_start_error_m=first - p0,
                   detected_condition=CONDITIONS[best[2]],
                   detector_start_error_m=abs(to_true(first) - p0))
    return row


def _window_tally(windows, facts) -> dict:
    tally = dict.fromkeys(WINDOW_TALLIES, 0)
    for w0, w1, detected in windows:
        samples = facts.window_samples(w0, w1)
        key = None if samples is None else window_verdict(*samples, detected)
        if key is not None:
            tally[key] += 1
    return tally


def braking_scores(chainage_m, demand_n, condition, patches: Sequence[tuple[float, float, int]],
                   events: Sequence[tuple[float, float, int]],
                   windows: Sequence[tuple[float, float, int]],
                   reported_chainage_m=None) -> dict:
    """The braking measures of one run (module docstring; plain data, JSON-ready).

    ``chainage_m``, ``demand_n``, ``condition``: the truth samples; ``patches``: the run's Low
    / Very Low patches (start, end, code); ``events``: its final events (start, end, code);
    ``windows``: its windows (start, end, detected code); ``reported_chainage_m``: the chainage
    the train reports at each truth sample (None: the true one)."""
    return braking_scores_from(SampleFacts(chainage_m, demand_n, condition,
                                           reported_chainage_m), patches, events, windows)


def braking_scores_from(facts, patches: Sequence[tuple[float, float, int]],
                        events: Sequence[tuple[float, float, int]],
                        windows: Sequence[tuple[float, float, int]]) -> dict:
    """:func:`braking_scores` from what the truth samples give (:class:`SampleFacts` or a
    streamed run's)."""
    rows = []
    for p0, p1, code in patches:
        fraction = facts.patch_braking(p0, p1)
        if p1 - p0 >= MIN_PATCH_M and fraction >= BRAKED_THROUGH_FRACTION:
            rows.append(_patch_row(p0, p1, code, fraction, events, facts.position_error(p0),
                                   facts.to_true))
    stretches = facts.stretches
    false_alarms = [e for e in events
                    if all(_overlap(p0 - CLEARANCE_M, p1 + CLEARANCE_M, e[0], e[1]) < 0.0
                           for p0, p1, _ in patches)]
    with_braking = [e for e in false_alarms
                    if any(_overlap(a, b, e[0], e[1]) >= 0.0 for a, b in stretches)]
    return {"patches": rows, "false_alarms": len(false_alarms),
            "false_alarms_braking": len(with_braking),
            "false_alarms_braking_list": [{"start_m": e[0], "end_m": e[1],
                                           "condition": CONDITIONS[e[2]]} for e in with_braking],
            "braked_dry_wet_km": facts.braked_km,
            "windows": _window_tally(windows, facts)}


def run_braking_inputs(detections, adhesion, scored_from_m: float) -> tuple[list, list, list]:
    """(every Low / Very Low patch, the final events ending after ``scored_from_m``, the
    windows starting there or later) of a run, as :func:`braking_scores` takes them."""
    patches = [(float(s), float(e), CONDITION_CODES[c]) for s, e, c in adhesion.patches
               if CONDITION_CODES[c] in _LOW]
    events = [(float(e.start_chainage_m), float(e.end_chainage_m), int(e.condition))
              for e in final_events(detections) if e.end_chainage_m >= scored_from_m]
    windows = [(float(d.window_start_m), float(d.chainage_m), int(d.condition))
               for d in detections
               if isinstance(d, AdhesionState) and d.window_start_m >= scored_from_m]
    return patches, events, windows


def braking_scores_of_run(result, scored_from_m: float) -> dict:
    """:func:`braking_scores` of a :class:`~rail_adhesion.pipeline.engine.PipelineRun`: its
    final events ending after ``scored_from_m``, its windows starting there or later, every
    Low / Very Low patch of its scenario, the chainage it reported."""
    truth = result.simulation.truth
    patches, events, windows = run_braking_inputs(
        result.detections, result.simulation.scenario.adhesion, scored_from_m)
    return braking_scores(truth.chainage_m, truth.traction_demand_n, truth.condition,
                          patches, events, windows, reported_chainage(result))


def _median_p90(values: list[float]) -> tuple[float | None, float | None]:
    if not values:
        return None, None
    return float(np.median(values)), float(np.percentile(values, 90))


def aggregate_braking(runs: Sequence[dict]) -> dict | None:
    """The braking measures over the runs that have them (None: no run brakes)."""
    scored = [r["braking"] for r in runs if r.get("braking") is not None]
    if not scored:
        return None
    patches = [p for r in scored for p in r["patches"]]
    found = [p for p in patches if p["found"]]
    median, p90 = _median_p90([p["start_error_m"] for p in found])
    signed, _ = _median_p90([p["signed_start_error_m"] for p in found])
    position, _ = _median_p90([abs(p["position_error_m"]) for p in found])
    detector, detector_p90 = _median_p90([p["detector_start_error_m"] for p in found])
    fa_braking = sum(r["false_alarms_braking"] for r in scored)
    km = sum(r["braked_dry_wet_km"] for r in scored)
    windows = {k: sum(r["windows"][k] for r in scored) for k in WINDOW_TALLIES}
    n_windows = sum(windows.values())
    return {"runs": len(scored), "braked_patches": len(patches), "found": len(found),
            "found_rate": len(found) / len(patches) if patches else None,
            "start_error_median_m": median, "start_error_p90_m": p90,
            "signed_start_error_median_m": signed, "position_error_abs_median_m": position,
            "detector_start_error_median_m": detector,
            "detector_start_error_p90_m": detector_p90,
            "condition_right": sum(p["detected_condition"] == p["condition"] for p in found),
            "false_alarms_braking": fa_braking, "braked_dry_wet_km": km,
            "false_alarms_braking_per_km": fa_braking / km if km > 0.0 else None,
            "dry_wet_windows": windows, "dry_wet_windows_total": n_windows,
            "dry_wet_right_share": windows["right"] / n_windows if n_windows else None}


def _f(v: float | None, fmt: str = ".1f") -> str:
    return "–" if v is None or not math.isfinite(v) else format(v, fmt)


def braking_markdown(m: dict | None) -> str:
    """The braking table of the evaluate report ('' when no run brakes)."""
    if m is None:
        return ""
    w = m["dry_wet_windows"]
    rate = m["found_rate"]
    share = m["dry_wet_right_share"]
    lines = ["", f"Braking ({m['runs']} runs with a speed profile):", "",
             "| measure | value | target |", "|---|---|---|",
             f"| braked-through patches ≥ {MIN_PATCH_M:g} m found | {m['found']}/"
             f"{m['braked_patches']} = {_f(rate and 100 * rate)} % | ≥ 95 % |",
             f"| their start error, median / p90 | {_f(m['start_error_median_m'])} / "
             f"{_f(m['start_error_p90_m'])} m (signed median {_f(m['signed_start_error_median_m'])}"
             f" m) | median ≤ 10 m |",
             f"| the train's position error at their start, abs median | "
             f"{_f(m['position_error_abs_median_m'])} m | – |",
             f"| the detector's start error (event start in true chainage), median / p90 | "
             f"{_f(m['detector_start_error_median_m'])} / {_f(m['detector_start_error_p90_m'])} m "
             "| – |",
             f"| their condition right (Low / Very Low) | {m['condition_right']}/{m['found']} "
             "| – |",
             f"| false alarms with braking (Dry/Wet track braked over) | "
             f"{m['false_alarms_braking']} in {m['braked_dry_wet_km']:.2f} km = "
             f"{_f(m['false_alarms_braking_per_km'], '.2f')} /km | ≤ 0.1 /km |",
             f"| Dry/Wet windows while braking: right / NORMAL / Low or Very Low / UNKNOWN / "
             f"the other of Dry, Wet | {' / '.join(str(w[k]) for k in WINDOW_TALLIES)} of "
             f"{m['dry_wet_windows_total']} = {_f(share and 100 * share)} % right | ≥ 90 % "
             "right |"]
    return "\n".join(lines) + "\n"
