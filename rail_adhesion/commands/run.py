"""``rail-adhesion run``: simulate, estimate, detect and record."""

from __future__ import annotations

import argparse
import sys
import time

from rail_adhesion.cli import InputError, NotAvailable, output_dir


class Progress:
    """A one-line progress indicator on stderr for long runs."""

    def __init__(self, label: str) -> None:
        self.label = label
        self.start = time.monotonic()
        self.tty = sys.stderr.isatty()
        self.last_pct = -1

    def __call__(self, fraction: float) -> None:
        pct = int(100 * fraction)
        if pct == self.last_pct or (not self.tty and pct % 25 and pct != 100):
            return
        self.last_pct = pct
        elapsed = time.monotonic() - self.start
        end = "\r" if self.tty and pct < 100 else "\n"
        print(f"{self.label}: {pct:3d} % ({elapsed:.1f} s)", end=end, file=sys.stderr, flush=True)


def run_scenario(args: argparse.Namespace) -> int:
    from rail_adhesion.scenario import load_scenario

    if args.engine == "ros":
        raise NotAvailable(
            "rail-adhesion run --engine ros: not available in this version yet; "
            "use --engine offline"
        )
    scenario = load_scenario(args.scenario)
    out = output_dir(args.out, must_be_new=True)
    if (out / "metadata.yaml").exists():
        raise InputError(f"--out {args.out}: already holds a bag")

    from rail_adhesion.engine import simulate
    from rail_adhesion.recording import record_simulation

    started = time.monotonic()
    run = simulate(scenario, progress=Progress(f"simulating {scenario.name}"))
    record_simulation(out, run)
    elapsed = time.monotonic() - started
    truth = run.truth
    print(f"scenario {scenario.name}: {scenario.track.length_m:.0f} m at {scenario.speed_mps:g} m/s"
          f" ({scenario.duration_s:.1f} s simulated in {elapsed:.1f} s), {len(truth)} samples")
    print(f"  peak |F_y| {abs(truth.lateral_force_n).max():.0f} N, "
          f"peak |M_z| {abs(truth.yaw_moment_nm).max():.0f} N m, "
          f"flange contact {100 * (truth.flange_force_n != 0).mean():.1f} % of samples")
    print(f"bag written to {out}")
    return 0
