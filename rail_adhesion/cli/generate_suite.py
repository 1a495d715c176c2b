"""``rail-adhesion generate-suite``: random realistic scenario files and their index."""

from __future__ import annotations

import argparse

from rail_adhesion.cli.common import InputError, output_dir
from rail_adhesion.cli.run import Progress
from rail_adhesion.scenario.generate import MISMATCH_MODES, PROFILES, generate_suite

#: more files than any evaluation would run (a typo guard, not a resource limit)
MAX_COUNT = 100_000


def add_parser(sub) -> None:
    gen = sub.add_parser("generate-suite",
                         help="random realistic scenarios (and DIR/index.csv of what each draws)")
    gen.add_argument("--out", required=True, help="output directory")
    gen.add_argument("--count", type=int, required=True, help="number of scenarios")
    gen.add_argument("--seed", type=int, default=0, help="suite seed (default 0)")
    gen.add_argument("--mismatch", choices=MISMATCH_MODES, default="none",
                     help="none: the model is the truth; realistic: vehicle, contact, track "
                          "database and positioning differ from the nominal")
    gen.add_argument("--profile", choices=PROFILES, default="constant",
                     help="constant: one speed per run; braking: a speed profile with a service "
                          "brake through the first patch, some to a stop (docs/detection.md "
                          "\"Generated suites\")")


def run_generate_suite(args: argparse.Namespace) -> int:
    if not 1 <= args.count <= MAX_COUNT:
        raise InputError(f"--count {args.count}: must be an integer in 1..{MAX_COUNT}")
    if args.seed < 0:
        raise InputError(f"--seed {args.seed}: must be an integer >= 0")
    out = output_dir(args.out)
    paths = generate_suite(out, args.count, args.seed, args.mismatch,
                           progress=Progress(f"generate-suite {out}"), profile=args.profile)
    print(f"{len(paths)} scenarios (mismatch {args.mismatch}, seed {args.seed}) in {out}, "
          f"index {out / 'index.csv'}")
    return 0
