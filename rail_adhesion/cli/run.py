"""``rail-adhesion run``: simulate, estimate, detect and record."""

from __future__ import annotations

import argparse
import resource
import sys
import time

from rail_adhesion.cli.checks import check_run_size
from rail_adhesion.cli.common import InputError, one_line, output_dir, track_source
from rail_adhesion.estimation.track_matching import load_track_match_config
from rail_adhesion.pipeline.engine import run_offline
from rail_adhesion.pipeline.recording import record_pipeline
from rail_adhesion.pipeline.stream import run_stream
from rail_adhesion.reporting.summary import creep_scale_line, print_run_summary, print_summary
from rail_adhesion.ros.engine import run_pipeline
from rail_adhesion.scenario.loader import load_scenario


class Progress:
    """A one-line progress indicator on stderr for long runs."""

    def __init__(self, label: str) -> None:
        self.label = label
        self.start = time.monotonic()
        self.tty = sys.stderr.isatty()
        self.last_step = -1

    def __call__(self, fraction: float) -> None:
        step = int(100 * fraction) if self.tty else int(4 * fraction) * 25
        if step == self.last_step:
            return
        self.last_step = step
        elapsed = time.monotonic() - self.start
        end = "\r" if self.tty and fraction < 1.0 else "\n"
        print(f"{self.label}: {step:3d} % ({elapsed:.1f} s)", end=end, file=sys.stderr,
              flush=True)


def memory_mb() -> float:
    """Resident memory of this process now [MB] (its peak where /proc is not available)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * resource.getpagesize() / 1e6
    except (OSError, ValueError, IndexError):
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


class StreamProgress:
    """The progress line of a streamed run on stderr: distance, speed-up, memory; at most
    one line a second on a terminal (rewritten in place), one every ``every_s`` otherwise."""

    def __init__(self, label: str, length_m: float, every_s: float = 10.0) -> None:
        self.label = label
        self.length_km = length_m / 1000.0
        self.start = time.monotonic()
        self.tty = sys.stderr.isatty()
        self.every_s = 1.0 if self.tty else every_s
        self.last = self.start

    def __call__(self, status) -> None:
        now = time.monotonic()
        done = status.fraction >= 1.0
        if now - self.last < self.every_s and not done:
            return
        self.last = now
        elapsed = now - self.start
        end = "\r" if self.tty and not done else "\n"
        print(f"{self.label}: {status.chainage_m / 1000.0:.1f} of {self.length_km:.1f} km, "
              f"{status.simulated_s / max(elapsed, 1e-9):.0f}x real time, "
              f"{memory_mb():.0f} MB", end=end, file=sys.stderr, flush=True)


def run_scenario(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)  # validates before anything runs
    check_run_size(scenario)  # sample count, memory, speed: refused before allocation
    out = output_dir(args.out, must_be_new=True)
    if args.processes and args.engine != "ros":
        raise InputError("--processes: only with --engine ros")
    source = track_source(args) or load_track_match_config().source
    progress = Progress(f"{scenario.name} ({args.engine})")
    started = time.monotonic()
    result = None
    if args.engine == "offline":
        if source == "database":  # streamed (map
            # matching and the on-board profile need the whole run)
            result = run_stream(scenario, out, progress=StreamProgress(
                f"{scenario.name} (offline)", scenario.track.length_m), background=True)
        else:
            record_pipeline(out, run_offline(scenario, progress=progress, track_source=source))
    else:
        progress = Progress(f"{scenario.name} ({args.engine})")
        run_pipeline(args.scenario, out, processes=args.processes,
                     progress=None if args.processes else progress, track_source=source)
    elapsed = time.monotonic() - started

    print(f"scenario {scenario.name}: {scenario.track.length_m:.0f} m at "
          f"{scenario.speed_mps:g} m/s, {scenario.duration_s:.1f} s simulated in {elapsed:.1f} s "
          f"({scenario.duration_s / max(elapsed, 1e-9):.1f}x real time), engine {args.engine}")
    if result is not None:
        print_run_summary(out, result)
        if result.tally.creep_scale is not None:  # the detector's, not in the bag
            print(creep_scale_line(*result.tally.creep_scale))
    else:
        warn_losses("run", print_summary(out))
    return 0


def warn_losses(verb: str, losses: list[str]) -> None:
    """One warning line on stderr when the stream lost messages or nodes (the run is
    complete, its bag holds what arrived; the summary has one line per node)."""
    if losses:
        print(one_line(f"rail-adhesion {verb}: warning: incomplete stream: "
                       + "; ".join(losses)), file=sys.stderr)
