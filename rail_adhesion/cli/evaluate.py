"""``rail-adhesion evaluate``: scenarios × seeds through the offline engine, metrics and report.

Output directory::

    DIR/runs/<scenario>__seed<seed>/   one bag per run, with report_forces.png (force estimate
                                       vs truth, segments shaded), report_adhesion.png (detected
                                       windows and events vs the true condition), summary.*
    DIR/metrics.json                   suite metrics (evaluation.detection.aggregate, with the
                                       per-segment force accuracy under "force_accuracy", the
                                       braking measures under "braking" when a run has a
                                       speed profile) and the per-run scores; depends on the
                                       inputs only
    DIR/report.md                      the metrics table, misses and false alarms
    DIR/confusion.png                  window and patch confusion matrices
    DIR/events.png                     every run: true patches vs detected events along chainage
    DIR/timing.json                    wall time per run (not part of the metrics)
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from pathlib import Path

from rail_adhesion.cli.checks import check_run_size, check_scheduler
from rail_adhesion.cli.common import InputError, output_dir, track_source
from rail_adhesion.config import clip
from rail_adhesion.evaluation.batch import make_tasks, run_batch, scenario_with_seed
from rail_adhesion.evaluation.braking import aggregate_braking, braking_markdown
from rail_adhesion.evaluation.detection import aggregate, markdown_report
from rail_adhesion.evaluation.force_summary import aggregate_forces, force_markdown

_ADDRESS = re.compile(r"^(tcp|tls|inproc|ucx)://\S+$")


def _check(args: argparse.Namespace) -> list[str]:

    if args.seeds is None or args.seeds < 1:
        raise InputError(f"--seeds {args.seeds}: must be an integer >= 1")
    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers {args.workers}: must be an integer >= 1")
    if args.scheduler is not None and not _ADDRESS.match(args.scheduler):
        raise InputError(f"--scheduler {clip(args.scheduler, 80)}: expected an address like "
                         "tcp://HOST:PORT")
    check_scheduler(args.scheduler)  # a refused connection: exit 2 before any run
    paths = []
    names: dict[str, str] = {}
    for p in args.scenarios:
        if not Path(p).is_file():
            raise InputError(f"{p}: no such scenario file")
        sc = scenario_with_seed(p, 0)  # validates; ScenarioError → exit 2 naming the key
        check_run_size(sc)
        if sc.name in names and names[sc.name] != p:
            raise InputError(f"{p}: scenario name {sc.name!r} also used by {names[sc.name]}")
        names[sc.name] = p
        paths.append(p)
    return paths


def plot_confusion(metrics: dict, path: Path) -> None:
    """Window confusion (row-normalised, counts printed) and the patch condition confusion."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    wc = metrics["window_confusion"]
    counts = np.array(wc["counts"], float)
    pc = metrics["patch_confusion"]
    pcounts = np.array([[pc[t][c] for c in ("low", "very_low", "missed")]
                        for t in ("low", "very_low")], float)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), gridspec_kw={"width_ratios": [5, 3]})
    for ax, mat, rows, cols, title in (
            (axes[0], counts, wc["rows"], wc["columns"],
             f"Windows ({int(counts.sum())} pure windows, rows: truth)"),
            (axes[1], pcounts, ["low", "very_low"], ["low", "very_low", "missed"],
             f"Patches ≥ {metrics['min_patch_length_m']:g} m (rows: truth)")):
        frac = mat / np.maximum(mat.sum(axis=1, keepdims=True), 1.0)
        ax.imshow(frac, cmap="Blues", vmin=0, vmax=1)
        for i in range(mat.shape[0]):
            for j in range(mat.shape[1]):
                ax.text(j, i, f"{int(mat[i, j])}\n{100 * frac[i, j]:.0f} %", ha="center",
                        va="center", fontsize=8,
                        color="white" if frac[i, j] > 0.6 else "black")
        ax.set_xticks(range(len(cols)), [c.upper() for c in cols], fontsize=8)
        ax.set_yticks(range(len(rows)), [r.upper() for r in rows], fontsize=8)
        ax.set_xlabel("detected")
        ax.set_ylabel("true")
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_events(runs: list[dict], path: Path) -> None:
    """One row per run: true Low/Very Low patches and detected events along the chainage."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"low": "tab:orange", "very_low": "tab:red"}
    runs = sorted(runs, key=lambda r: (r["scenario"], r["seed"]))
    fig, ax = plt.subplots(figsize=(12, max(3.0, 0.2 * len(runs) + 1.5)))
    for i, r in enumerate(runs):
        y = len(runs) - 1 - i
        ax.plot([r["scored_from_m"], r["length_m"]], [y, y], color="0.85", lw=1, zorder=0)
        for p in r["patches"]:
            ax.barh(y + 0.18, p["end_m"] - p["start_m"], left=p["start_m"], height=0.32,
                    color=colours[p["condition"]], alpha=0.45, edgecolor="black", lw=0.4)
        for e in r["events"]:
            ax.barh(y - 0.18, max(e["end_m"] - e["start_m"], 2.0), left=e["start_m"],
                    height=0.32, color=colours.get(e["condition"], "grey"), edgecolor="black",
                    lw=0.4, hatch="///")
        for f in r["false_alarms"]:
            ax.plot(0.5 * (f["start_m"] + f["end_m"]), y, "kx", ms=6)
    ax.set_yticks(range(len(runs)), [f"{r['scenario'][:28]} #{r['seed']}"
                                     for r in reversed(runs)], fontsize=6)
    ax.set_xlabel("chainage [m]  (grey line: scored stretch, after the auto-zero is calibrated)")
    from matplotlib.patches import Patch

    ax.legend(handles=[Patch(color=colours["low"], alpha=0.45, label="true LOW patch (upper)"),
                       Patch(color=colours["very_low"], alpha=0.45,
                             label="true VERY_LOW patch (upper)"),
                       Patch(facecolor="white", edgecolor="black", hatch="///",
                             label="detected event (lower, colour = class)"),
                       plt.Line2D([], [], color="k", marker="x", ls="", label="false alarm")],
              loc="upper left", fontsize=7, ncol=4)
    ax.set_title("Detected low-adhesion events against the true patches", fontsize=10)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run_evaluate(args: argparse.Namespace) -> int:

    paths = _check(args)
    out = output_dir(args.out)
    tasks = make_tasks(paths, args.seeds, out, plots=not args.no_plots,
                       track_source=track_source(args))
    where = f"Dask scheduler {args.scheduler}" if args.scheduler else \
        f"{args.workers or 'all'} local processes"
    print(f"evaluate: {len(paths)} scenarios x {args.seeds} seeds = {len(tasks)} runs on "
          f"{where}", file=sys.stderr)
    started = time.monotonic()

    def progress(done: int, total: int, output: dict) -> None:
        r = output["run"]
        print(f"[{done}/{total}] {r['scenario']} seed {r['seed']}: {output['seconds']:.1f} s",
              file=sys.stderr, flush=True)

    outputs = run_batch(tasks, workers=args.workers, scheduler=args.scheduler,
                        progress=progress)
    runs = sorted((o["run"] for o in outputs), key=lambda r: (r["scenario"], r["seed"]))
    metrics = aggregate(runs)
    metrics["force_accuracy"] = aggregate_forces(runs)
    braking = aggregate_braking(runs)
    if braking is not None:  # runs with a speed profile
        metrics["braking"] = braking
    (out / "metrics.json").write_text(json.dumps({"suite": metrics, "runs": runs}, indent=1,
                                                 sort_keys=True))
    (out / "timing.json").write_text(json.dumps(
        {"wall_s": time.monotonic() - started, "executor": where,
         "runs": {f"{o['run']['scenario']}__seed{o['run']['seed']}": o["seconds"]
                  for o in outputs}}, indent=1))
    text = (markdown_report(metrics) + force_markdown(metrics["force_accuracy"])
            + braking_markdown(braking))
    (out / "report.md").write_text("# Detection evaluation\n\n" + text)
    plot_confusion(metrics, out / "confusion.png")
    plot_events(runs, out / "events.png")
    print(text)
    print(f"wrote metrics.json, report.md, confusion.png, events.png and {len(runs)} run "
          f"directories in {out} ({time.monotonic() - started:.0f} s)", file=sys.stderr)
    return 0
