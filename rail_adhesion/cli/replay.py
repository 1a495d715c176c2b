"""``rail-adhesion replay BAG... --out DIR``: recorded runs through estimator and detector
(the ROS node graph, or ``--engine offline`` in one process per bag)."""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path
from types import SimpleNamespace

from rail_adhesion.cli.checks import check_replay_options, check_scheduler, finite_option
from rail_adhesion.cli.common import (
    EXIT_BAD_INPUT,
    EXIT_FAILURE,
    InputError,
    one_line,
    output_dir,
    track_source,
)
from rail_adhesion.cli.run import Progress, warn_losses
from rail_adhesion.evaluation.batch import ReplayTask, map_tasks, replay_one
from rail_adhesion.io.bag import BagReader, extract_scenario
from rail_adhesion.reporting.summary import print_run_summary, print_summary
from rail_adhesion.ros.engine import run_replay
from rail_adhesion.scenario.loader import load_scenario


def run_replay_command(args: argparse.Namespace) -> int:
    if args.engine == "offline":
        return run_offline_replay(args)
    if len(args.bag) != 1:
        raise InputError("several bags: only with --engine offline")
    if args.workers is not None or args.scheduler is not None:
        raise InputError("--workers, --scheduler: only with --engine offline")
    args.bag = args.bag[0]
    reader = BagReader(args.bag)  # missing, empty, not MCAP: BagError (exit 2) at once
    check_replay_options(args, reader)  # numbers finite, topics known and complete
    with tempfile.TemporaryDirectory(prefix="rail_adhesion_replay_") as tmp:
        scenario_path = args.scenario or extract_scenario(args.bag, tmp)
        if scenario_path is None:
            raise InputError(f"{args.bag}: the bag carries no scenario (track database); "
                             "give one with --scenario")
        scenario = load_scenario(scenario_path)
        out = output_dir(args.out, must_be_new=True)
        started = time.monotonic()
        summary = run_replay(args.bag, out, scenario_path, rate=args.rate,
                             topics=args.topics, start_offset_s=args.start_offset_s,
                             progress=Progress(f"replay {scenario.name}"),
                             track_source=track_source(args) or "database")
    print(f"replayed {summary['replayed']} messages of {args.bag} in "
          f"{time.monotonic() - started:.1f} s")
    warn_losses("replay", print_summary(out))
    return 0


def run_offline_replay(args: argparse.Namespace) -> int:
    """``replay --engine offline``: every bag in parts through estimator and detector, without
    DDS, on local processes or a Dask cluster; a failed bag is reported, the others finish
    (exit 1 if any failed)."""
    if args.rate != 0:
        raise InputError("--rate: only with --engine ros (offline replay runs as fast as it can)")
    finite_option("--start-offset-s", args.start_offset_s, ge=0.0)
    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers: must be >= 1 (got {args.workers})")
    check_scheduler(args.scheduler)  # a refused connection: exit 2 before any bag
    if len(args.bag) == 1:  # one bag: its errors are the command's (exit 2)
        check_replay_options(args, BagReader(args.bag[0]))
    out = output_dir(args.out, must_be_new=True)
    names = [Path(b).resolve().name for b in args.bag]
    if len(set(names)) != len(names):
        raise InputError("several input bags with one name: their outputs would collide")
    outs = [out] if len(args.bag) == 1 else [out / Path(n).stem for n in names]
    scenario = str(Path(args.scenario).resolve()) if args.scenario else None
    source = track_source(args) or "database"
    tasks = [ReplayTask(str(Path(b).resolve()), str(o), scenario,
                        tuple(args.topics) if args.topics else None, args.start_offset_s,
                        source)
             for b, o in zip(args.bag, outs, strict=True)]
    started = time.monotonic()

    def report(done: int, total: int, result: dict) -> None:
        what = (f"failed: {result['error']}" if "error" in result else
                f"{result['samples']} stamps, {result['events']} events, "
                f"{result['seconds']:.1f} s")
        print(f"[{done}/{total}] {result['bag']}: {what}", file=sys.stderr, flush=True)

    results = map_tasks(replay_one, tasks, args.workers, args.scheduler, report)
    failed = [r for r in results if "error" in r]
    print(f"replayed {len(results) - len(failed)} of {len(results)} bags offline in "
          f"{time.monotonic() - started:.1f} s")
    for r in results:  # from what each replay tallied on the way: no read-back of its bag
        if "error" not in r:
            print_run_summary(r["out"], SimpleNamespace(tally=r["tally"],
                                                        message_counts=r["message_counts"]))
    for r in failed:
        print(f"rail-adhesion replay: {r['bag']}: {one_line(r['error'])}", file=sys.stderr)
    if failed and len(results) == 1:
        return EXIT_BAD_INPUT
    return EXIT_FAILURE if failed else 0
