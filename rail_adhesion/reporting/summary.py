"""A short text summary of a recorded run: what is in the bag, the events, the estimate error."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rail_adhesion.io.bag import BagReader

CONDITION_NAMES = {0: "DRY", 1: "WET", 2: "LOW", 3: "VERY_LOW", 255: "UNKNOWN"}
STATUS_NAMES = {0: "OPEN", 1: "UPDATE", 2: "CLOSED"}
SEGMENTS = ((0, "straight"), (1, "transition"), (2, "curve"))


def final_events(reader: BagReader) -> list:
    """The last message of every event id (its final extent and condition)."""
    last = {}
    for _, _, msg in reader.messages(["/adhesion/events"]):
        last[msg.event_id] = msg
    return [last[k] for k in sorted(last)]


def stream_losses(reader: BagReader) -> list[str]:
    """What the ROS graph's stream lost, from each node's last /diagnostics status that
    reports it (``missing.<topic>``, ``lost_producers``, ``lost_consumers``: the stream's
    end, docs/reliability.md): one ``node: what`` line per node; empty for a whole run."""
    if "/diagnostics" not in reader.topics:
        return []
    last = {}
    for _, _, msg in reader.messages(["/diagnostics"]):
        for status in msg.status:
            keys = {kv.key for kv in status.values}
            if "missing_messages" in keys or keys & {"lost_producers", "lost_consumers"}:
                last[status.hardware_id or status.name] = status.message
    return [f"{node}: {text}" for node, text in sorted(last.items())]


def print_summary(path: str | Path) -> list[str]:
    """The summary of the bag at ``path``, read back from it; returns the stream's losses
    (:func:`stream_losses`), which it prints too."""
    reader = BagReader(path)
    events = final_events(reader) if "/adhesion/events" in reader.topics else None
    rms, flange = None, 0.0
    if "/sim/ground_truth" in reader.topics and "/adhesion/creep_forces" in reader.topics:
        truth = {t: (m.lateral_force_n, m.yaw_moment_nm, m.segment, m.flange_force_n)
                 for _, t, m in reader.messages(["/sim/ground_truth"])}
        err = []
        for _, t, m in reader.messages(["/adhesion/creep_forces"]):
            if t in truth:
                f, mz, seg, fl = truth[t]
                err.append((m.lateral_force_n - f, m.yaw_moment_nm - mz, seg, fl != 0.0))
        if err:
            e = np.array(err, dtype=float)
            ok = e[:, 3] == 0
            rms = [(label, float(np.sqrt(np.mean(e[sel, 0] ** 2))),
                    float(np.sqrt(np.mean(e[sel, 1] ** 2))))
                   for seg, label in SEGMENTS if (sel := ok & (e[:, 2] == seg)).any()]
            flange = float((~ok).mean())
    ident = None
    if "/estimator/identification" in reader.topics:
        for _, _, msg in reader.messages(["/estimator/identification"]):
            ident = msg
    line = None
    if ident is not None:
        line = _identification_line(
            ident.lateral_stiffness_scale, ident.lateral_stiffness_scale_std,
            ident.yaw_stiffness_scale, ident.yaw_stiffness_scale_std, ident.blocks,
            ident.usable, ident.in_use)
    print_summary_lines(path, reader.message_counts, events, rms, flange, line)
    losses = stream_losses(reader)
    for loss in losses:
        print(f"  lost on the way: {loss}")
    return losses


def print_run_summary(path: str | Path, result) -> None:
    """The same summary from what a streamed offline run accumulated on the way
    (:class:`rail_adhesion.pipeline.stream.StreamResult`): no read-back of the bag."""
    tally = result.tally
    line = None
    if tally.identification is not None:
        _, i, in_use = tally.identification
        line = _identification_line(i.lateral_scale, i.lateral_scale_std, i.yaw_scale,
                                    i.yaw_scale_std, i.blocks, i.usable, in_use)
    print_summary_lines(path, result.message_counts, tally.final_events(),
                        tally.rms_errors() if tally.scored else None, tally.flange_fraction,
                        line)


def creep_scale_line(scale, bank_offset: float) -> str:
    """The detector's identified creep-coefficient scale (a
    :class:`~rail_adhesion.detection.creep_scale.CreepScale`) and the response bank's offset
    at the run's end as one line (docs/detection.md "The creep coefficient identified on
    line")."""
    if scale.windows == 0:
        return "creep coefficient: nominal (no qualifying window)"
    use = "in use" if scale.used else "not yet in use"
    return (f"creep coefficient: x {scale.estimate:.3f} (log sigma {scale.sigma_log:.3f}), "
            f"{scale.windows} windows, {use}; bank offset {bank_offset:.2f}")


def _identification_line(lateral: float, lateral_std: float, yaw: float, yaw_std: float,
                         blocks: int, usable: bool, in_use: bool) -> str:
    """The last identification (docs/estimator.md §7.12) as one line: the stiffness scales
    against the nominal vehicle with their 1σ."""
    if not math.isfinite(lateral):
        return f"suspension identification: no fit yet ({blocks} blocks)"
    use = "in use" if in_use else "usable, not in use" if usable else "not yet usable"
    yaw_text = (f"k_psi x {yaw:.3f} +- {yaw_std:.3f}" if math.isfinite(yaw_std)
                else "k_psi nominal")
    return (f"suspension identification: k_y x {lateral:.3f} +- {lateral_std:.3f} (1 sigma), "
            f"{yaw_text}; {blocks} blocks, {use}")


def print_summary_lines(path, counts: dict, events: list | None,
                        rms: list | None, flange_fraction: float,
                        identification: str | None = None) -> None:
    """Topics and counts; the events (None: the bag has no event topic); the RMS estimate
    error per segment, (label, F_y [N], M_z [N m]) rows (None: no estimates or no truth),
    the fraction of samples in flange contact, and the identification's line (None: none)."""
    print(f"bag {path}: " + ", ".join(f"{t} {n}" for t, n in sorted(counts.items())))
    if identification is not None:
        print(identification)
    if events is not None:
        print(f"low-adhesion events: {len(events)}")
        for e in events:
            where = ("" if math.isnan(e.latitude_deg)
                     else f"  at {e.latitude_deg:.6f}, {e.longitude_deg:.6f}")
            print(f"  #{e.event_id} {CONDITION_NAMES.get(e.condition, e.condition):8s} "
                  f"{e.start_chainage_m:7.1f}-{e.end_chainage_m:7.1f} m  confidence "
                  f"{e.confidence:.2f}  {STATUS_NAMES.get(e.status, e.status)}{where}")
    if rms is None:
        return
    for label, f_y, m_z in rms:
        print(f"  estimate RMS error on {label:10s}: F_y {f_y:7.0f} N, M_z {m_z:7.0f} N m")
    if flange_fraction > 0:
        print(f"  flange contact: {100 * flange_fraction:.1f} % of samples (scored apart)")
