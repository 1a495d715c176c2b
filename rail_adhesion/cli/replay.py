"""``rail-adhesion replay BAG --out DIR``: a recorded run through estimator and detector."""

from __future__ import annotations

import argparse
import tempfile
import time

from rail_adhesion.cli.checks import check_replay_options
from rail_adhesion.cli.common import InputError, output_dir
from rail_adhesion.cli.run import Progress
from rail_adhesion.io.bag import BagReader, extract_scenario
from rail_adhesion.reporting.summary import print_summary
from rail_adhesion.ros.engine import run_replay
from rail_adhesion.scenario.loader import load_scenario


def run_replay_command(args: argparse.Namespace) -> int:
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
                             progress=Progress(f"replay {scenario.name}"))
    print(f"replayed {summary['replayed']} messages of {args.bag} in "
          f"{time.monotonic() - started:.1f} s")
    print_summary(out)
    return 0
