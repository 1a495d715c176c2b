"""``rail-adhesion report``: plots and a summary of a recorded run, written into its directory.

Files: ``report_forces.png`` (estimated vs true creep force and yaw moment along the chainage,
track segments shaded, flange contact marked), ``report_adhesion.png`` (detected condition per
window and low-adhesion events against the true condition), ``summary.json`` and
``summary.txt``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from rail_adhesion.io.bag import BagReader
from rail_adhesion.reporting.summary import CONDITION_NAMES, final_events

SEGMENT_COLOURS = {1: "#fde9c8", 2: "#d9e8f7"}  # transition, curve body (straight: none)


def _series(reader: BagReader, topic: str, fields: tuple[str, ...]) -> dict[str, np.ndarray]:
    rows = []
    stamps = []
    for _, t, m in reader.messages([topic]):
        stamps.append(t)
        rows.append([getattr(m, f) for f in fields])
    data = np.array(rows, dtype=float).reshape(-1, len(fields))
    out = {f: data[:, i] for i, f in enumerate(fields)}
    out["t_ns"] = np.array(stamps, dtype=np.int64)
    return out


def _shade_segments(ax, chainage: np.ndarray, segment: np.ndarray) -> None:
    if chainage.size == 0:
        return
    edges = np.flatnonzero(np.diff(segment)) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [chainage.size - 1]])
    for s, e in zip(starts, ends, strict=True):
        colour = SEGMENT_COLOURS.get(int(segment[s]))
        if colour:
            ax.axvspan(chainage[s], chainage[e], color=colour, lw=0, zorder=0)


def _segment_errors(truth: dict, est: dict) -> dict:
    index = {t: i for i, t in enumerate(truth["t_ns"].tolist())}
    pairs = [(i, index[t]) for i, t in enumerate(est["t_ns"].tolist()) if t in index]
    if not pairs:
        return {}
    ie, it = (np.array(v) for v in zip(*pairs, strict=True))
    seg = truth["segment"][it]
    ok = truth["flange_force_n"][it] == 0.0
    curve = (seg == 2) & ok
    scale_f = scale_m = 0.0
    if curve.any():
        scale_f = float(np.sqrt(np.mean(truth["lateral_force_n"][it][curve] ** 2)))
        scale_m = float(np.sqrt(np.mean(truth["yaw_moment_nm"][it][curve] ** 2)))
    out = {"curve_body_rms_lateral_force_n": scale_f, "curve_body_rms_yaw_moment_nm": scale_m,
           "flange_contact_fraction": float(np.mean(~ok))}
    for code, name in ((0, "straight"), (1, "transition"), (2, "curve")):
        sel = ok & (seg == code)
        if not sel.any():
            continue
        ef = est["lateral_force_n"][ie][sel] - truth["lateral_force_n"][it][sel]
        em = est["yaw_moment_nm"][ie][sel] - truth["yaw_moment_nm"][it][sel]
        out[name] = {"samples": int(sel.sum()),
                     "rms_lateral_force_error_n": float(np.sqrt(np.mean(ef**2))),
                     "rms_yaw_moment_error_nm": float(np.sqrt(np.mean(em**2)))}
    return out


def write_report(directory: str | Path) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    directory = Path(directory)
    reader = BagReader(directory)
    have = reader.topics
    summary: dict = {"bag": str(directory), "message_counts": reader.message_counts}
    truth, est, states = _read_series(reader)
    events = final_events(reader) if "/adhesion/events" in have else []
    summary["events"] = [{
        "event_id": e.event_id, "condition": CONDITION_NAMES.get(e.condition, e.condition),
        "start_chainage_m": e.start_chainage_m, "end_chainage_m": e.end_chainage_m,
        "latitude_deg": None if math.isnan(e.latitude_deg) else e.latitude_deg,
        "longitude_deg": None if math.isnan(e.longitude_deg) else e.longitude_deg,
        "confidence": e.confidence} for e in events]
    if truth is not None and est is not None:
        summary["force_errors"] = _segment_errors(truth, est)
    if est is not None:
        _plot_forces(plt, directory, truth, est)
    if states is not None:
        _plot_adhesion(plt, directory, truth, states, events)
    (directory / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    (directory / "summary.txt").write_text("\n".join(_summary_lines(directory, reader,
                                                                    summary, events)) + "\n")
    return summary


def _read_series(reader: BagReader) -> tuple[dict | None, dict | None, dict | None]:
    """Ground truth, creep-force estimates (with their 1σ) and window states, each None when
    the bag does not hold its topic."""
    have = reader.topics
    truth = est = states = None
    if "/sim/ground_truth" in have:
        truth = _series(reader, "/sim/ground_truth", (
            "chainage_m", "lateral_force_n", "yaw_moment_nm", "flange_force_n", "segment",
            "condition"))
    if "/adhesion/creep_forces" in have:
        est = _series(reader, "/adhesion/creep_forces", (
            "chainage_m", "lateral_force_n", "yaw_moment_nm"))
        cov = np.array([list(m.covariance) for _, _, m in
                        reader.messages(["/adhesion/creep_forces"])]).reshape(-1, 4)
        est["std_f"] = np.sqrt(np.maximum(cov[:, 0], 0.0))
        est["std_m"] = np.sqrt(np.maximum(cov[:, 3], 0.0))
    if "/adhesion/state" in have:
        states = _series(reader, "/adhesion/state", ("chainage_m", "window_start_m",
                                                     "condition", "confidence"))
    return truth, est, states


def _plot_forces(plt, directory: Path, truth: dict | None, est: dict) -> None:
    """report_forces.png: F_y and M_z estimates (± 2σ) against the truth."""
    fig, axes = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True)
    for ax, key, label, std in ((axes[0], "lateral_force_n", "lateral creep force F_y [kN]",
                                 "std_f"),
                                (axes[1], "yaw_moment_nm", "creep yaw moment M_z [kN m]",
                                 "std_m")):
        if truth is not None:
            _shade_segments(ax, truth["chainage_m"], truth["segment"])
            ax.plot(truth["chainage_m"], truth[key] / 1e3, color="black", lw=1.0,
                    label="truth (tread creep forces)")
            flange = truth["flange_force_n"] != 0.0
            if flange.any():
                ax.plot(truth["chainage_m"][flange], truth[key][flange] / 1e3, ".",
                        color="crimson", ms=2, label="flange contact (scored apart)")
        ax.plot(est["chainage_m"], est[key] / 1e3, color="tab:blue", lw=0.9,
                label="estimate")
        ax.fill_between(est["chainage_m"], (est[key] - 2 * est[std]) / 1e3,
                        (est[key] + 2 * est[std]) / 1e3, color="tab:blue", alpha=0.2,
                        lw=0, label="estimate ± 2σ")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", fontsize=8, ncol=2)
    axes[1].set_xlabel("chainage [m]   (shaded: orange transition, blue curve body)")
    fig.suptitle(f"Creep-force estimate vs truth — {directory.name}")
    fig.tight_layout()
    fig.savefig(directory / "report_forces.png", dpi=110)
    plt.close(fig)


def _plot_adhesion(plt, directory: Path, truth: dict | None, states: dict, events) -> None:
    """report_adhesion.png: window classes (coloured by confidence) and events vs truth."""
    fig, ax = plt.subplots(figsize=(11, 3.6))
    if truth is not None:
        _shade_segments(ax, truth["chainage_m"], truth["segment"])
        ax.step(truth["chainage_m"], truth["condition"], where="post", color="black",
                lw=1.5, label="true condition")
    known = states["condition"] != 255
    mid = 0.5 * (states["chainage_m"] + states["window_start_m"])
    ax.scatter(mid[known], states["condition"][known], c=states["confidence"][known],
               cmap="viridis", vmin=0, vmax=1, s=14, zorder=3,
               label="window (colour: confidence)")
    ax.scatter(mid[~known], np.full((~known).sum(), 4.0), marker="|", color="grey", s=20,
               label="UNKNOWN (too little excitation)")
    for e in events:
        ax.axvspan(e.start_chainage_m, e.end_chainage_m, ymin=0.02, ymax=0.12,
                   color="crimson", alpha=0.8)
    if events:
        ax.plot([], [], color="crimson", lw=6, label="detected low-adhesion event")
    ax.set_yticks([0, 1, 2, 3, 4], ["DRY", "WET", "LOW", "VERY_LOW", "UNKNOWN"])
    ax.set_ylim(-0.6, 4.6)
    ax.invert_yaxis()
    ax.set_xlabel("chainage [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(f"Detected adhesion vs truth — {directory.name}")
    fig.tight_layout()
    fig.savefig(directory / "report_adhesion.png", dpi=110)
    plt.close(fig)


def _summary_lines(directory: Path, reader: BagReader, summary: dict, events) -> list[str]:
    """summary.txt: message counts, events, RMS force errors per segment kind."""
    lines = [f"bag {directory}"]
    lines += [f"  {t}: {n}" for t, n in sorted(reader.message_counts.items())]
    lines.append(f"low-adhesion events: {len(events)}")
    lines += [f"  #{e['event_id']} {e['condition']} {e['start_chainage_m']:.1f}-"
              f"{e['end_chainage_m']:.1f} m confidence {e['confidence']:.2f}"
              for e in summary["events"]]
    for name in ("straight", "transition", "curve"):
        seg = summary.get("force_errors", {}).get(name)
        if seg:
            lines.append(f"  RMS error {name}: F_y {seg['rms_lateral_force_error_n']:.0f} N, "
                         f"M_z {seg['rms_yaw_moment_error_nm']:.0f} N m ({seg['samples']} samples)")
    return lines
