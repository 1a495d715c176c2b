"""Segment-wise creep-force estimation accuracy (docs/detection.md §9.2 "Force estimation").

For each scenario: simulate (truth + sensors), run the estimator through the pipeline stage
(:func:`rail_adhesion.pipeline.engine.estimate`), and score F̂_y and M̂_z against the creep-only truth
(§4.2 "Truth definition") per segment (straight / transition / curve body).

Rules (stated in the report):

* **Settling.** Samples within ``settle_m`` after each segment change (truth segment code) are
  excluded; so are samples before the straight-track auto-zero is flagged calibrated
  (:mod:`rail_adhesion.estimation.calibration`). Both are counted.
* **Flange contact.** Samples with a non-zero flange force (|F_fl| > 0), and the ``settle_m``
  after each flange-contact interval, are excluded from the creep-force scores and counted;
  the model has no flange term, so there F̂_y → F_y + F_fl (§7.2), and the report gives the
  error against F_y + F_fl on those samples separately.
  A scenario with flange contact over more than 25 % of its curve body is a *flange case*
  and reported separately (its targets do not apply).
* **Normalisation.** Errors are normalised by the RMS of the truth over the scenario's curve
  body (all curve-body samples, creep force only): ``rms_err / rms(truth, curve body)``, per
  quantity. Peak = max |error| over the scored samples of the segment.
* **Creepages** (the detector's inputs, §8.2), on the same scored samples: ŝ_y against the
  mean of the per-wheel truth creepage_y_left/right, ŝ_xL against creepage_x_left; bias (mean
  error), RMS error and the RMS of the truth per segment, absolute (no normalisation).

Command line::

    python -m rail_adhesion.evaluation.force_accuracy config/scenarios/estimator/*.yaml \\
        [--out DIR] [--config estimator.yaml] [--settle-m 20] [--jobs 2]

prints a markdown table and writes ``force_accuracy.csv``, ``force_accuracy.json`` and one
``<scenario>.png`` (estimate vs truth along chainage, segments shaded) per scenario to DIR.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from rail_adhesion.estimation.estimator import load_estimator_config
from rail_adhesion.pipeline.engine import estimate, simulate
from rail_adhesion.scenario.loader import Scenario, load_scenario
from rail_adhesion.sim.sensors import SensorSuite

__all__ = [
    "SEGMENT_NAMES",
    "ScenarioAccuracy",
    "SegmentAccuracy",
    "evaluate",
    "evaluate_scenario",
    "main",
    "markdown_table",
    "plot_run",
]

SEGMENT_NAMES = {0: "straight", 1: "transition", 2: "curve"}
#: Targets of the issue: normalised RMS error per segment (curve body / elsewhere).
TARGETS = {"straight": 0.10, "transition": 0.10, "curve": 0.05}
DEFAULT_SETTLE_M = 20.0
FLANGE_CASE_FRACTION = 0.25


@dataclass
class SegmentAccuracy:
    """Scores of one quantity pair in one segment of one run."""

    segment: str
    n_samples: int
    n_settling: int
    n_flange: int
    n_scored: int
    rms_err_fy_n: float
    rms_err_mz_nm: float
    norm_err_fy: float
    norm_err_mz: float
    peak_err_fy_n: float
    peak_err_mz_nm: float
    bias_fy_n: float
    bias_mz_nm: float
    flange_rms_err_fy_n: float  # F̂_y vs F_y + F_fl on flange-contact samples (NaN if none)
    bias_sy: float = math.nan  # ŝ_y − s_y truth (mean of the two wheels), scored samples
    rms_err_sy: float = math.nan
    rms_sy: float = math.nan  # RMS of the truth s_y
    bias_sxl: float = math.nan  # ŝ_xL − s_xL truth
    rms_err_sxl: float = math.nan
    rms_sxl: float = math.nan

    def meets(self) -> bool:
        t = TARGETS[self.segment]
        return bool(self.n_scored == 0 or (self.norm_err_fy <= t and self.norm_err_mz <= t))


@dataclass
class ScenarioAccuracy:
    """All scores of one scenario."""

    name: str
    condition: str
    speed_mps: float
    radius_m: float
    direction: str
    cant_deficiency_mps2: float
    irregularity: str
    settle_m: float
    curve_rms_fy_n: float
    curve_rms_mz_nm: float
    flange_fraction_curve: float
    max_flange_force_n: float
    calibrated_at_m: float
    calibration_residual: dict[str, float]
    sensor_bias: dict[str, float]
    nis_mean: float
    segments: list[SegmentAccuracy] = field(default_factory=list)
    rejected_updates: int = 0  # χ²-gate refusals over the run
    resets: int = 0  # divergence resets over the run

    @property
    def flange_case(self) -> bool:
        """Persistent flange contact: more than :data:`FLANGE_CASE_FRACTION` of the curve
        body (the Low/Very Low cases above the creep-only a_nc limits, §4.4). Occasional
        irregularity-driven flange hits only remove their samples from the scores."""
        return self.flange_fraction_curve > FLANGE_CASE_FRACTION


def _rms(x: np.ndarray) -> float:
    """RMS with the sum of squares exact, rounded once (math.fsum): the same number whatever
    the order of the samples, so a run scored part by part (evaluation/stream_scores.py)
    gives it bit for bit."""
    return math.sqrt(math.fsum((x**2).tolist()) / x.size) if x.size else math.nan


def _describe(scenario) -> tuple[str, float, str, float, str]:
    """(condition, radius, direction, a_nc, irregularity) of a one-curve scenario."""
    raw = scenario.raw
    curves = [s for s in scenario.track.sections if s.kind == "curve"]
    radius = float(curves[0].radius_m) if curves else math.inf
    direction = str(curves[0].direction) if curves else "-"
    a_nc = math.nan
    if curves:
        x = float(scenario.track.breakpoints_m[list(scenario.track.sections).index(curves[0])])
        x += 0.5 * curves[0].length_m
        a_nc = float(scenario.track.cant_deficiency_mps2(x, scenario.speed_mps))
    irr = raw.get("track", {}).get("irregularity", {"kind": "none"})
    level = irr.get("level", "none") if irr.get("kind", "none") != "none" else "none"
    return str(scenario.adhesion.default), radius, direction, a_nc, str(level)


def _settling(tr, x: np.ndarray, calibrated: np.ndarray, in_flange: np.ndarray,
              settle_m: float) -> np.ndarray:
    """Estimates left out of the scores: before calibration, within ``settle_m`` of a segment
    change (the start of the route counts as one) and of the end of a flange contact."""
    change = np.flatnonzero(np.diff(tr.segment.astype(int)) != 0) + 1
    starts = np.concatenate([[0.0], tr.chainage_m[change]])
    since = x - starts[np.searchsorted(starts, x, side="right") - 1]
    settling = (since < settle_m) & (np.arange(x.size) > 0)
    settling |= ~calibrated
    if in_flange.any():  # the F_y state absorbed F_fl (§7.2): let it settle afterwards too
        last_fl = np.maximum.accumulate(np.where(in_flange, x, -np.inf))
        settling |= ~in_flange & (x - last_fl < settle_m)
    return settling


def _mean_or_nan(v: np.ndarray) -> float:
    return float(np.mean(v)) if v.size else math.nan


def evaluate(run, record, settle_m: float = DEFAULT_SETTLE_M) -> ScenarioAccuracy:
    """Score an :class:`~rail_adhesion.pipeline.engine.EstimateRecord` against its run's truth."""

    tr = run.truth
    t_ns = np.round(tr.t_s * 1e9).astype(np.int64)
    idx = np.searchsorted(t_ns, record.t_ns)  # estimate k belongs to truth sample idx[k]
    idx = np.clip(idx, 0, len(tr) - 1)
    x = tr.chainage_m[idx]
    seg = tr.segment[idx].astype(int)
    fy_true, mz_true = tr.lateral_force_n[idx], tr.yaw_moment_nm[idx]
    flange = tr.flange_force_n[idx]
    ef = record.lateral_force_n - fy_true
    em = record.yaw_moment_nm - mz_true
    sy_true = 0.5 * (tr.creepage_y_left[idx] + tr.creepage_y_right[idx])
    sxl_true = tr.creepage_x_left[idx]
    esy = record.creepage_lateral - sy_true
    esx = record.creepage_longitudinal_left - sxl_true
    calibrated = record.calibrated
    in_flange = np.abs(flange) > 0.0
    settling = _settling(tr, x, calibrated, in_flange, settle_m)
    curve = seg == 2
    rms_fy = _rms(fy_true[curve])
    rms_mz = _rms(mz_true[curve])
    segments = []
    for code, name in SEGMENT_NAMES.items():
        m = seg == code
        ok = m & ~settling & ~in_flange
        fl = m & in_flange
        segments.append(SegmentAccuracy(
            segment=name, n_samples=int(m.sum()), n_settling=int((m & settling).sum()),
            n_flange=int(fl.sum()), n_scored=int(ok.sum()),
            rms_err_fy_n=_rms(ef[ok]), rms_err_mz_nm=_rms(em[ok]),
            norm_err_fy=_rms(ef[ok]) / rms_fy, norm_err_mz=_rms(em[ok]) / rms_mz,
            peak_err_fy_n=float(np.max(np.abs(ef[ok]))) if ok.any() else math.nan,
            peak_err_mz_nm=float(np.max(np.abs(em[ok]))) if ok.any() else math.nan,
            bias_fy_n=_mean_or_nan(ef[ok]), bias_mz_nm=_mean_or_nan(em[ok]),
            flange_rms_err_fy_n=_rms((record.lateral_force_n - fy_true - flange)[fl]),
            bias_sy=_mean_or_nan(esy[ok]), rms_err_sy=_rms(esy[ok]), rms_sy=_rms(sy_true[ok]),
            bias_sxl=_mean_or_nan(esx[ok]), rms_err_sxl=_rms(esx[ok]),
            rms_sxl=_rms(sxl_true[ok]),
        ))
    # calibration: subtracted offset − true per-run bias (the bias is the first draw of each
    # sensor's stream, reproduced here from the scenario seed)
    biases = SensorSuite.from_scenario(run.scenario).biases
    last = record.estimate_at(len(record) - 1)
    residual = {k: float(v - biases[k]) for k, v in last.sensor_offsets.items()}
    cal_x = x[calibrated]
    nis = record.nis[calibrated] / np.maximum(record.nis_dof[calibrated], 1)
    cond, radius, direction, a_nc, irr = _describe(run.scenario)
    return ScenarioAccuracy(
        name=run.scenario.name, condition=cond, speed_mps=float(run.scenario.speed_mps),
        radius_m=radius, direction=direction, cant_deficiency_mps2=a_nc, irregularity=irr,
        settle_m=float(settle_m), curve_rms_fy_n=rms_fy, curve_rms_mz_nm=rms_mz,
        flange_fraction_curve=float(np.mean(in_flange[curve])) if curve.any() else 0.0,
        max_flange_force_n=float(np.max(np.abs(flange))) if flange.size else 0.0,
        calibrated_at_m=float(cal_x[0]) if cal_x.size else math.nan,
        calibration_residual=residual,
        sensor_bias={k: float(biases[k]) for k in last.sensor_offsets},
        nis_mean=float(np.mean(nis)) if nis.size else math.nan,
        segments=segments,
        rejected_updates=int(last.rejected_updates), resets=int(last.resets),
    )


def evaluate_scenario(scenario, config=None, settle_m: float = DEFAULT_SETTLE_M,
                      plot_path: str | Path | None = None):
    """Simulate, estimate and score one scenario (a :class:`Scenario` or a YAML path).

    Returns ``(ScenarioAccuracy, SimulationRun, EstimateRecord)``."""

    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    run = simulate(scenario)
    record = estimate(run, config)
    result = evaluate(run, record, settle_m)
    if plot_path is not None:
        plot_run(run, record, result, plot_path)
    return result, run, record


# ---------------------------------------------------------------------------------------------
# Output


def _pct(v: float) -> str:
    return "–" if not math.isfinite(v) else f"{100 * v:.1f}"


def markdown_table(results: list[ScenarioAccuracy]) -> str:
    """One row per scenario and segment; a ✗ marks a missed target (TARGETS)."""
    head = ("| scenario | cond | V m/s | R m | dir | a_nc m/s² | irr | segment | scored | settle | "
            "flange | RMS F_y N | F_y % | peak F_y N | RMS M_z N m | M_z % | peak M_z N m | "
            "target |")
    lines = [head, "|" + "|".join(["---"] * (head.count("|") - 1)) + "|"]
    for r in results:
        for s in r.segments:
            mark = "ok" if s.meets() else "✗"
            if r.flange_case:
                mark = "flange case"
            lines.append(
                f"| {r.name} | {r.condition} | {r.speed_mps:g} | {r.radius_m:g} | {r.direction} |"
                f" {r.cant_deficiency_mps2:+.3f} | {r.irregularity} | {s.segment} | {s.n_scored} |"
                f" {s.n_settling} | {s.n_flange} | {s.rms_err_fy_n:.0f} | {_pct(s.norm_err_fy)} |"
                f" {s.peak_err_fy_n:.0f} | {s.rms_err_mz_nm:.0f} | {_pct(s.norm_err_mz)} |"
                f" {s.peak_err_mz_nm:.0f} | {mark} |")
    return "\n".join(lines)


def summary_table(results: list[ScenarioAccuracy]) -> str:
    """Per scenario: curve-body normalisers, flange share, calibration, NIS."""
    lines = ["| scenario | curve RMS F_y N | curve RMS M_z N m | flange % of curve | max F_fl N |"
             " calibrated at m | yaw-defl. residual µrad | lat-defl. residual µm | mean NIS |"
             " gated | resets |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        res = r.calibration_residual
        lines.append(
            f"| {r.name} | {r.curve_rms_fy_n:.0f} | {r.curve_rms_mz_nm:.0f} |"
            f" {100 * r.flange_fraction_curve:.1f} | {r.max_flange_force_n:.0f} |"
            f" {r.calibrated_at_m:.0f} |"
            f" {1e6 * res.get('suspension_yaw_deflection', math.nan):+.1f} |"
            f" {1e6 * res.get('suspension_lateral_deflection', math.nan):+.1f} |"
            f" {r.nis_mean:.2f} | {r.rejected_updates} | {r.resets} |")
    return "\n".join(lines)


def creepage_table(results: list[ScenarioAccuracy]) -> str:
    """Per scenario and segment: bias and RMS error of ŝ_y and ŝ_xL against the truth, with
    the RMS of the truth (units 1e-4)."""
    lines = ["| scenario | segment | ŝ_y bias | ŝ_y RMS err | s_y RMS | ŝ_xL bias | ŝ_xL RMS err |"
             " s_xL RMS |", "|---|---|---|---|---|---|---|---|"]
    for r in results:
        for s in r.segments:
            if s.n_scored == 0:
                continue
            lines.append(
                f"| {r.name} | {s.segment} | {1e4 * s.bias_sy:+.2f} | {1e4 * s.rms_err_sy:.2f} |"
                f" {1e4 * s.rms_sy:.2f} | {1e4 * s.bias_sxl:+.2f} | {1e4 * s.rms_err_sxl:.2f} |"
                f" {1e4 * s.rms_sxl:.2f} |")
    return "\n".join(lines)


def _rows(results: list[ScenarioAccuracy]) -> list[dict]:
    rows = []
    for r in results:
        base = {k: v for k, v in asdict(r).items()
                if k not in ("segments", "calibration_residual", "sensor_bias")}
        base["flange_case"] = r.flange_case
        for s in r.segments:
            rows.append({**base, **asdict(s), "meets_target": s.meets()})
    return rows


def plot_run(run, record, result: ScenarioAccuracy | None, path: str | Path,
             max_points: int = 4000) -> None:
    """Estimate vs truth of F_y and M_z along chainage; transitions and the curve body shaded,
    flange-contact samples marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tr = run.truth
    t_ns = np.round(tr.t_s * 1e9).astype(np.int64)
    idx = np.clip(np.searchsorted(t_ns, record.t_ns), 0, len(tr) - 1)
    step = max(1, idx.size // max_points)
    k = slice(None, None, step)
    x = tr.chainage_m[idx][k]
    fig, axes = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True)
    pairs = ((axes[0], record.lateral_force_n, tr.lateral_force_n, "F_y [kN]"),
             (axes[1], record.yaw_moment_nm, tr.yaw_moment_nm, "M_z [kN m]"))
    bp = run.scenario.track.breakpoints_m
    colours = {"transition": "#ffe9a8", "curve": "#c9dcf5"}
    for ax, est, truth, label in pairs:
        for i, sec in enumerate(run.scenario.track.sections):
            if sec.kind in colours:
                ax.axvspan(bp[i], bp[i + 1], color=colours[sec.kind], lw=0,
                           label=sec.kind if i < 3 else None)
        ax.plot(x, truth[idx][k] / 1e3, color="k", lw=0.8, label="truth (creep only)")
        ax.plot(x, est[k] / 1e3, color="tab:red", lw=0.6, alpha=0.8, label="estimate")
        fl = np.abs(tr.flange_force_n[idx][k]) > 0
        if fl.any():
            ax.plot(x[fl], (truth[idx][k] / 1e3)[fl], ".", ms=2, color="tab:purple",
                    label="flange contact")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1].set_xlabel("chainage [m]")
    handles, labels = axes[0].get_legend_handles_labels()
    uniq = dict(zip(labels, handles, strict=False))
    axes[0].legend(uniq.values(), uniq.keys(), loc="best", fontsize=8, ncol=3)
    title = run.scenario.name
    if result is not None:
        c = next(s for s in result.segments if s.segment == "curve")
        title += (f" — curve body RMS error F_y {_pct(c.norm_err_fy)} %, "
                  f"M_z {_pct(c.norm_err_mz)} % of curve-body RMS")
    axes[0].set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# Command line


def _worker(path: str, config_path: str | None, settle_m: float, out: str | None):

    t0 = time.perf_counter()
    config = load_estimator_config(config_path) if config_path else None
    plot = None
    if out:
        plot = Path(out) / f"{Path(path).stem}.png"
    result, _, _ = evaluate_scenario(path, config, settle_m, plot)
    return result, time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m rail_adhesion.evaluation.force_accuracy",
        description="Segment-wise creep-force estimation accuracy against the simulator truth.")
    ap.add_argument("scenarios", nargs="+", help="scenario YAML files")
    ap.add_argument("--out", help="directory for CSV, JSON and PNG plots")
    ap.add_argument("--config", help="estimator.yaml (default: packaged)")
    ap.add_argument("--settle-m", type=float, default=DEFAULT_SETTLE_M,
                    help=f"excluded distance after each segment change [m] "
                         f"(default {DEFAULT_SETTLE_M:g})")
    ap.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    args = ap.parse_args(argv)
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
    results: dict[str, ScenarioAccuracy] = {}
    n = len(args.scenarios)
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = {pool.submit(_worker, p, args.config, args.settle_m, args.out): p
                   for p in args.scenarios}
        for done, fut in enumerate(as_completed(futures), 1):
            path = futures[fut]
            result, seconds = fut.result()
            results[path] = result
            print(f"[{done}/{n}] {Path(path).name}: {seconds:.1f} s", file=sys.stderr)
    ordered = [results[p] for p in args.scenarios]
    print(f"Settling: {args.settle_m:g} m after each segment change, and until the auto-zero is "
          "calibrated. Errors normalised by the curve-body RMS of the creep-only truth.\n")
    print(markdown_table(ordered))
    print()
    print(summary_table(ordered))
    print("\nCreepages (units 1e-4):\n")
    print(creepage_table(ordered))
    if args.out:
        rows = _rows(ordered)
        with open(Path(args.out) / "force_accuracy.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        (Path(args.out) / "force_accuracy.json").write_text(
            json.dumps([asdict(r) | {"flange_case": r.flange_case} for r in ordered], indent=1))
    missed = [r for r in ordered if not r.flange_case and not all(s.meets() for s in r.segments)]
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
