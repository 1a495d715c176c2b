#!/usr/bin/env python3
"""Soak test (not run in CI): 1 kHz sensors through the ROS graph at real-time pace.

The four nodes run as separate processes (as in a deployment); the simulator paces the stream
at real time. Every ``--sample-s`` seconds the resident memory (VmRSS) of each node process
is sampled; at the end the bag's message counts are checked against the number of samples
(nothing may be lost) and an RSS table and the memory growth per node are printed. A node
whose RSS grows by more than ``--max-growth-mb`` over the second half of the run fails the
soak (exit 1), as does any lost sample.

    . scripts/env.sh && python scripts/soak.py --duration-s 600       # the 10-minute soak
    . scripts/env.sh && python scripts/soak.py --duration-s 90        # a shorter one
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

SENSOR_TOPICS = ("/wheelset/imu", "/bogie/imu", "/suspension/deflection", "/train/position",
                 "/sim/ground_truth")
NODES = ("simulator", "estimator", "detector", "recorder")


def scenario_text(duration_s: float, speed_mps: float, rate_hz: int) -> str:
    """A route long enough for ``duration_s`` at ``speed_mps``: straight, curves, patches."""
    length = duration_s * speed_mps
    unit = length / 10.0
    return (
        "name: soak\nseed: 1\n"
        f"speed_mps: {speed_mps}\n"
        "track:\n  sections:\n"
        f"    - {{kind: straight, length_m: {2 * unit:.1f}}}\n"
        f"    - {{kind: transition, length_m: {unit:.1f}}}\n"
        f"    - {{kind: curve, length_m: {3 * unit:.1f}, radius_m: 1200, cant_mm: 100, "
        "direction: left}\n"
        f"    - {{kind: transition, length_m: {unit:.1f}}}\n"
        f"    - {{kind: straight, length_m: {3 * unit:.1f}}}\n"
        "  irregularity: {kind: psd, level: low}\n"
        "adhesion:\n  default: dry\n  patches:\n"
        f"    - {{start_m: {3 * unit:.1f}, end_m: {4 * unit:.1f}, condition: low}}\n"
        f"sensors: {{rate_hz: {rate_hz}, noise_scale: 1.0}}\n")


def node_processes() -> dict[str, int]:
    """PIDs of this process's descendants that run a node executable, by node name."""
    me = os.getpid()
    parent: dict[int, int] = {}
    cmd: dict[int, str] = {}
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
            parent[int(d.name)] = int(fields[1])
            cmd[int(d.name)] = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode()
        except (OSError, IndexError, ValueError):
            continue

    def descends(pid: int) -> bool:
        while pid > 1:
            pid = parent.get(pid, 0)
            if pid == me:
                return True
        return False

    found = {}
    for pid, line in cmd.items():
        if not descends(pid):
            continue
        for name in NODES:
            if f"/{name} " in line + " " or f"rail_adhesion/{name}" in line:
                found.setdefault(name, pid)
    return found


def rss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration-s", type=float, default=600.0, help="simulated (= wall) time")
    ap.add_argument("--rate-hz", type=int, default=1000)
    ap.add_argument("--speed-mps", type=float, default=30.0)
    ap.add_argument("--sample-s", type=float, default=10.0, help="RSS sampling period")
    ap.add_argument("--max-growth-mb", type=float, default=20.0)
    ap.add_argument("--out", default=None, help="keep the bag here (default: a temporary dir)")
    ap.add_argument("--json", default=None, help="write the results as JSON here")
    args = ap.parse_args(argv)

    from rail_adhesion.io.bag import BagReader
    from rail_adhesion.ros.engine import run_pipeline

    work = Path(tempfile.mkdtemp(prefix="rail_adhesion_soak_"))
    scenario = work / "soak.yaml"
    scenario.write_text(scenario_text(args.duration_s, args.speed_mps, args.rate_hz))
    out = Path(args.out) if args.out else work / "bag"
    n_samples = 1 + round(args.duration_s * args.rate_hz)
    result: dict = {}

    def run():
        try:
            result["summary"] = run_pipeline(str(scenario), out, pace="realtime",
                                             processes=True,
                                             timeout_s=args.duration_s * 3 + 120)
        except BaseException as exc:  # reported below
            result["error"] = repr(exc)

    thread = threading.Thread(target=run, daemon=True)
    started = time.monotonic()
    thread.start()
    samples: list[tuple[float, dict[str, float]]] = []
    while thread.is_alive():
        thread.join(timeout=args.sample_s)
        pids = node_processes()
        if pids:
            samples.append((time.monotonic() - started,
                            {n: rss_mb(p) for n, p in sorted(pids.items())}))
            row = "  ".join(f"{n} {v:6.1f}" for n, v in samples[-1][1].items())
            print(f"t = {samples[-1][0]:6.0f} s  RSS [MB]  {row}", flush=True)
    elapsed = time.monotonic() - started
    if "error" in result:
        print(f"soak: the pipeline failed: {result['error']}", file=sys.stderr)
        return 1
    counts = BagReader(out).message_counts
    lost = {t: n_samples - counts.get(t, 0) for t in SENSOR_TOPICS}
    lost["/adhesion/creep_forces"] = n_samples - counts.get("/adhesion/creep_forces", 0)
    growth = {}
    half = [s for s in samples if s[0] >= elapsed / 2]
    for name in NODES:
        series = [s[1][name] for s in half if name in s[1]]
        if len(series) >= 2:
            growth[name] = series[-1] - series[0]
    print(f"\n{n_samples} samples at {args.rate_hz} Hz, {args.duration_s:g} s simulated in "
          f"{elapsed:.0f} s wall")
    print("lost samples per topic:", json.dumps(lost))
    print("RSS growth over the second half [MB]:",
          json.dumps({k: round(v, 1) for k, v in growth.items()}))
    print("\n| t [s] | " + " | ".join(f"{n} RSS [MB]" for n in NODES) + " |")
    print("|---|" + "---|" * len(NODES))
    for t, row in samples:
        print(f"| {t:.0f} | " + " | ".join(f"{row.get(n, float('nan')):.1f}" for n in NODES)
              + " |")
    if args.json:
        Path(args.json).write_text(json.dumps({"samples": samples, "lost": lost,
                                               "growth_mb": growth, "wall_s": elapsed}))
    ok = all(v == 0 for v in lost.values()) and all(
        g <= args.max_growth_mb for g in growth.values())
    print("soak:", "PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
