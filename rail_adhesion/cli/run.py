"""``rail-adhesion run``: simulate, estimate, detect and record."""

from __future__ import annotations

import argparse
import sys
import time

from rail_adhesion.cli.common import InputError, output_dir, track_source
from rail_adhesion.pipeline.engine import run_offline
from rail_adhesion.pipeline.recording import record_pipeline
from rail_adhesion.reporting.summary import print_summary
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


def run_scenario(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)  # validates before anything runs
    out = output_dir(args.out, must_be_new=True)
    if args.processes and args.engine != "ros":
        raise InputError("--processes: only with --engine ros")
    source = track_source(args)
    if source not in (None, "database") and args.engine != "offline":
        raise InputError("--no-track-database / --track-source: only with --engine offline")
    progress = Progress(f"{scenario.name} ({args.engine})")
    started = time.monotonic()
    if args.engine == "offline":
        record_pipeline(out, run_offline(scenario, progress=progress, track_source=source))
    else:
        run_pipeline(args.scenario, out, processes=args.processes,
                     progress=None if args.processes else progress)
    elapsed = time.monotonic() - started

    print(f"scenario {scenario.name}: {scenario.track.length_m:.0f} m at "
          f"{scenario.speed_mps:g} m/s, {scenario.duration_s:.1f} s simulated in {elapsed:.1f} s "
          f"({scenario.duration_s / max(elapsed, 1e-9):.1f}x real time), engine {args.engine}")
    print_summary(out)
    return 0
