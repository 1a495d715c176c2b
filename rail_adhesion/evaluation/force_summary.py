"""Force accuracy per segment in ``rail-adhesion evaluate`` (docs/detection.md §9.2 "Force
estimation"): every run is scored by :func:`rail_adhesion.evaluation.force_accuracy.evaluate`
(the same rules: settling, flange samples apart, errors normalised by the curve body's RMS of
the truth), and the suite gives, per segment, the median and 90th percentile over the runs.

A run without a curve has no curve-body normaliser: its normalised errors are None and only its
absolute RMS errors count. Runs with persistent flange contact (flange cases) are counted apart
and left out of the percentiles, as in the estimator's accuracy table.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from rail_adhesion.evaluation.force_accuracy import SEGMENT_NAMES, TARGETS, evaluate

__all__ = ["aggregate_forces", "finite_or_none", "force_markdown", "force_scores"]

_SCORES = ("norm_err_fy", "norm_err_mz", "rms_err_fy_n", "rms_err_mz_nm")


def finite_or_none(v: float) -> float | None:
    """A score as JSON keeps it: the float, or None where it is not finite."""
    return float(v) if math.isfinite(v) else None


def force_scores(result) -> dict:
    """Per-segment force scores of one :class:`~rail_adhesion.pipeline.engine.PipelineRun`
    (plain data, JSON-ready: NaN becomes None)."""
    acc = evaluate(result.simulation, result.estimates)
    return {
        "flange_case": bool(acc.flange_case),
        "flange_fraction_curve": float(acc.flange_fraction_curve),
        "segments": {s.segment: {"n_scored": s.n_scored,
                                 **{k: finite_or_none(getattr(s, k)) for k in _SCORES}}
                     for s in acc.segments},
    }


def _percentiles(values: list[float]) -> dict:
    if not values:
        return {"n": 0, "median": None, "p90": None, "max": None}
    v = np.asarray(values, dtype=float)
    return {"n": int(v.size), "median": float(np.median(v)), "p90": float(np.percentile(v, 90)),
            "max": float(v.max())}


def aggregate_forces(runs: Sequence[dict]) -> dict:
    """Per segment and quantity: median / p90 / max over the runs that score it (flange cases
    apart), and the share of runs within the segment's target."""
    scored = [r["forces"] for r in runs if "forces" in r and not r["forces"]["flange_case"]]
    out: dict = {"runs": len(scored),
                 "flange_cases": sum(1 for r in runs if r.get("forces", {}).get("flange_case"))}
    for seg in SEGMENT_NAMES.values():
        rows = [f["segments"][seg] for f in scored if f["segments"][seg]["n_scored"] > 0]
        entry = {k: _percentiles([r[k] for r in rows if r[k] is not None]) for k in _SCORES}
        both = [r for r in rows if r["norm_err_fy"] is not None and r["norm_err_mz"] is not None]
        within = sum(max(r["norm_err_fy"], r["norm_err_mz"]) <= TARGETS[seg] for r in both)
        entry["within_target"] = within
        entry["normalised_runs"] = len(both)
        entry["target"] = TARGETS[seg]
        out[seg] = entry
    return out


def _pct(v: float | None) -> str:
    return "–" if v is None else f"{100 * v:.1f}"


def force_markdown(m: dict) -> str:
    """The per-segment force table of the evaluate report."""
    lines = ["", f"Force accuracy per segment ({m['runs']} runs scored, {m['flange_cases']} "
             "flange cases apart; errors normalised by the curve body's RMS of the truth, "
             "median / p90 over runs):", "",
             "| segment | runs | F_y err % median / p90 | M_z err % median / p90 | "
             "RMS F_y err N median | RMS M_z err N m median | within target |",
             "|---|---|---|---|---|---|---|"]
    for seg in SEGMENT_NAMES.values():
        e = m[seg]
        fy, mz = e["norm_err_fy"], e["norm_err_mz"]
        lines.append(
            f"| {seg} | {e['rms_err_fy_n']['n']} | {_pct(fy['median'])} / {_pct(fy['p90'])} | "
            f"{_pct(mz['median'])} / {_pct(mz['p90'])} | "
            f"{e['rms_err_fy_n']['median'] or 0:.0f} | {e['rms_err_mz_nm']['median'] or 0:.0f} | "
            f"{e['within_target']}/{e['normalised_runs']} (≤ {100 * e['target']:.0f} %) |")
    return "\n".join(lines) + "\n"
