"""The ``rail-adhesion`` command: run, replay, report, evaluate, curves, reindex, map
(docs/interface.md).

Exit codes: 0 success; 2 bad input (one line on stderr naming the problem, no traceback);
1 anything else.
"""

from __future__ import annotations

import argparse
import atexit
import os
import signal
import sys
import threading
from collections.abc import Sequence
from pathlib import Path

from rail_adhesion.cli import _interrupted_while_starting
from rail_adhesion.cli.common import (
    EXIT_BAD_INPUT,
    EXIT_FAILURE,
    InputError,
    NotAvailable,
    add_track_source_options,
    one_line,
)
from rail_adhesion.cli.generate_suite import add_parser as add_generate_suite_parser
from rail_adhesion.config import ConfigError
from rail_adhesion.io.bag import BagError


def _csv_floats(text: str) -> list[float]:
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(
            f"not a comma-separated list of numbers: {text!r}"
        ) from exc
    if not values:
        raise argparse.ArgumentTypeError("empty list")
    return values


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rail-adhesion",
        description="On-board low wheel-rail adhesion detection: simulate, estimate, detect.",
    )
    sub = parser.add_subparsers(dest="verb", required=True, metavar="VERB")

    run = sub.add_parser("run", help="simulate a scenario, estimate, detect and record a bag")
    run.add_argument("scenario", nargs="?", help="scenario YAML (default: the built-in one)")
    run.add_argument("--out", required=True, help="output rosbag2 directory")
    run.add_argument("--engine", choices=("ros", "offline"), default="ros")
    run.add_argument("--processes", action="store_true", help="run each node in its own process")
    add_track_source_options(run)

    replay = sub.add_parser("replay", help="feed recorded bags through estimator and detector")
    replay.add_argument("bag", nargs="+", help="rosbag2 directory or .mcap file (several: "
                                               "--engine offline, one output bag each)")
    replay.add_argument("--out", required=True,
                        help="output rosbag2 directory (several bags: a directory that gets "
                             "one output bag per input, named after it)")
    replay.add_argument("--engine", choices=("ros", "offline"), default="ros",
                        help="ros: through the node graph (default); offline: in one process, "
                             "no DDS")
    replay.add_argument("--workers", type=int, default=None,
                        help="offline: local processes for several bags (default: one per core)")
    replay.add_argument("--scheduler", default=None,
                        help="offline: Dask scheduler address tcp://HOST:PORT for several bags")
    replay.add_argument("--rate", type=float, default=0.0,
                        help="0: as fast as the graph allows (default); >0: recorded timing x rate")
    replay.add_argument("--topics", nargs="+", default=None, metavar="TOPIC",
                        help="topics to replay (default: sensors, /train/fix, ground truth)")
    replay.add_argument("--start-offset-s", type=float, default=0.0,
                        help="skip this much of the bag from its start [s]")
    replay.add_argument("--scenario", default=None,
                        help="scenario (track database) to use instead of the one in the bag")
    add_track_source_options(replay)

    report = sub.add_parser("report", help="plots and a summary of a recorded run")
    report.add_argument("dir", help="rosbag2 directory written by run or replay")

    evaluate = sub.add_parser("evaluate", help="batch: scenarios x seeds, metrics and report")
    evaluate.add_argument("scenarios", nargs="+", help="scenario YAML files")
    evaluate.add_argument("--out", required=True)
    evaluate.add_argument("--seeds", type=int, default=1)
    evaluate.add_argument("--workers", type=int, default=None)
    evaluate.add_argument("--no-plots", action="store_true",
                          help="skip the per-run plots (bags and suite report still written)")
    evaluate.add_argument(
        "--scheduler", default=None, help="Dask scheduler address tcp://HOST:PORT"
    )
    add_track_source_options(evaluate)

    reindex = sub.add_parser("reindex", help="recover a bag whose recorder was killed or cut "
                                             "short (rebuild summary and metadata.yaml)")
    reindex.add_argument("bag", help="rosbag2 directory or .mcap file")
    reindex.add_argument("--out", default=None,
                         help="write the recovered bag here (default: repair the directory "
                              "in place)")

    _add_curves_parser(sub)
    add_generate_suite_parser(sub)
    _add_map_parser(sub)
    return parser


def _add_curves_parser(sub) -> None:
    """The ``curves`` verb's options (every contact parameter can be overridden)."""
    curves = sub.add_parser("curves", help="force-creepage curves of the contact law")
    curves.add_argument("--out", required=True, help="output directory")
    curves.add_argument(
        "--condition",
        nargs="+",
        default=None,
        metavar="NAME",
        help="dry wet low very_low (default: all four)",
    )
    curves.add_argument("--family", default=None, help="preset family: paper or polach2005")
    curves.add_argument("--load-n", type=float, default=None, help="wheel normal load Q [N]")
    curves.add_argument(
        "--semi-axes-mm",
        type=float,
        nargs=2,
        default=None,
        metavar=("A", "B"),
        help="contact ellipse semi-axes: rolling direction a_e, then lateral b_e [mm]",
    )
    curves.add_argument("--shear-modulus-pa", type=float, default=None)
    curves.add_argument("--poisson", type=float, default=None)
    curves.add_argument("--speed-mps", type=float, default=None)
    curves.add_argument("--creepages", type=_csv_floats, default=None, help="comma-separated list")
    curves.add_argument("--vehicle", default=None, help="vehicle YAML (default: the packaged one)")


def _add_map_parser(sub) -> None:
    """The ``map`` verb's options."""
    p = sub.add_parser("map", help="low-adhesion sites merged across runs: GeoJSON, CSV, "
                                   "HTML, PNG, and a GeoPackage site store")
    p.add_argument("runs", nargs="*", metavar="RUN_OR_BAG",
                   help="run directories or bags (directories are searched for bags)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--merge-m", type=float, default=None,
                   help="merge distance [m] (default: from the runs' chainage uncertainty)")
    p.add_argument("--db", default=None, help="GeoPackage site store to merge the runs into")


def _not_yet(verb: str) -> int:
    raise NotAvailable(f"rail-adhesion {verb}: not available in this version yet")


def dispatch(args: argparse.Namespace) -> int:
    """The verb's own module is imported here: each verb loads only what it needs (the
    other verbs' modules were ≈ 0.3 s of every command's start-up)."""
    verb = args.verb
    if verb == "curves":
        from rail_adhesion.cli.curves import run_curves  # deferred: verb start-up
        return run_curves(args)
    if verb == "report":
        from rail_adhesion.cli.report import run_report  # deferred: verb start-up
        return run_report(args)
    if verb == "replay":
        from rail_adhesion.cli.replay import run_replay_command  # deferred: verb start-up
        return run_replay_command(args)
    if verb == "reindex":
        from rail_adhesion.cli.reindex import run_reindex  # deferred: verb start-up
        return run_reindex(args)
    if verb == "run":
        from rail_adhesion.cli.run import run_scenario  # deferred: verb start-up
        return run_scenario(args)
    if verb == "evaluate":
        from rail_adhesion.cli.evaluate import run_evaluate  # deferred: verb start-up
        return run_evaluate(args)
    if verb == "generate-suite":
        from rail_adhesion.cli.generate_suite import run_generate_suite  # deferred: verb start-up
        return run_generate_suite(args)
    if verb == "map":
        from rail_adhesion.cli.map import run_map  # deferred: verb start-up
        return run_map(args)
    return _not_yet(verb)


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)  # argparse itself exits 2 on bad usage
    return _main_parsed(args)


def console_main() -> None:
    """The console script: :func:`main`, then the process ends without the interpreter's
    teardown where nothing is left for it to do (see :func:`_ends_without_teardown`)."""
    args = build_parser().parse_args()
    code = _main_parsed(args)
    if _ends_without_teardown(args):
        atexit._run_exitfuncs()  # what was registered still runs (a coverage run's data)
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):  # a closed pipe: nothing more can be said
                pass
        os._exit(code)
    sys.exit(code)


def _ends_without_teardown(args: argparse.Namespace) -> bool:
    """True for ``run --engine offline`` once only the main thread is left: its bag is closed
    and its summary printed when :func:`main` returns, and the interpreter's teardown (freeing
    ≈ 900 modules and numba's compiled code) was ≈ 0.3 s of every such command."""
    return (args.verb == "run" and args.engine == "offline"
            and threading.active_count() == 1)


def _main_parsed(args: argparse.Namespace) -> int:
    previous = _terminate_as_interrupt()
    ended = _quiet_finalizers(args.verb)
    try:
        return _dispatch_reporting(args)
    except KeyboardInterrupt:
        # the outcome is settled: a finalizer failing from here on (another thread's
        # teardown) is noise, and must not follow the last line that says what happened
        ended.set()
        nothing = " (nothing written)" if _nothing_in(getattr(args, "out", None)) else ""
        print(f"rail-adhesion {args.verb}: interrupted{nothing}", file=sys.stderr)
        return 130
    finally:
        ended.set()
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _nothing_in(out: str | None) -> bool:
    """True when the verb's ``--out`` directory holds nothing yet (interrupted before its first
    record)."""
    if not out:
        return False
    path = Path(out)
    try:
        return path.is_dir() and not any(path.iterdir())
    except OSError:
        return False


def _quiet_finalizers(verb: str) -> threading.Event:
    """An interrupt that lands inside a library's half-built object (numba's llvmlite, loading
    compiled code) leaves a finalizer that fails later, which Python reports as an ignored
    exception with a traceback. While the verb runs, one line says so; once it has ended (its
    outcome and exit code are settled) such teardown noise is dropped. Returns the event to set
    at the end."""
    ended = threading.Event()

    def hook(unraisable) -> None:
        if not ended.is_set():
            exc = unraisable.exc_value
            print(one_line(f"rail-adhesion {verb}: warning: ignored in a finalizer: "
                           f"{type(exc).__name__}: {exc}"), file=sys.stderr)

    sys.unraisablehook = hook
    return ended


def _terminate_as_interrupt() -> dict:
    """SIGTERM ends a verb as SIGINT does (KeyboardInterrupt): the bag in progress is closed
    with its summary and metadata.yaml, where the default action would kill the process
    mid-write. Only where a signal has its default action or the start-up one (a caller's own
    is kept); returns the handlers to restore."""
    def on_term(signum, frame):
        raise KeyboardInterrupt

    previous = {}
    for sig, handler in ((signal.SIGINT, signal.default_int_handler),
                         (signal.SIGTERM, on_term)):
        current = signal.getsignal(sig)
        if current in (signal.SIG_DFL, signal.default_int_handler,
                       _interrupted_while_starting):
            previous[sig] = current
            signal.signal(sig, handler)
    return previous


def _dispatch_reporting(args: argparse.Namespace) -> int:
    """Run the verb; every failure becomes one line on stderr and an exit code."""
    try:
        return dispatch(args)
    except NotAvailable as exc:
        print(one_line(exc), file=sys.stderr)
        return EXIT_FAILURE
    except (InputError, FileNotFoundError, IsADirectoryError, NotADirectoryError,
            PermissionError) as exc:
        print(f"rail-adhesion {args.verb}: {one_line(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ValueError as exc:
        # configuration and bag errors are ValueError subclasses that name the key or file
        if isinstance(exc, ConfigError | BagError):
            print(f"rail-adhesion {args.verb}: {one_line(exc)}", file=sys.stderr)
            return EXIT_BAD_INPUT
        return _unexpected(args, exc)
    except (RuntimeError, TimeoutError, OSError) as exc:
        # a run that could not complete (a node gave up, a timeout, a full disk): one line
        print(f"rail-adhesion {args.verb}: failed: {one_line(exc)}", file=sys.stderr)
        return EXIT_FAILURE
    except (MemoryError, RecursionError, ArithmeticError, LookupError, TypeError,
            AttributeError, AssertionError) as exc:
        return _unexpected(args, exc)


def _unexpected(args: argparse.Namespace, exc: BaseException) -> int:
    """A failure nobody foresaw: one line naming it (the traceback only with
    RAIL_ADHESION_TRACEBACK=1, for a bug report), exit 1."""
    if os.environ.get("RAIL_ADHESION_TRACEBACK") == "1":
        raise exc
    text = one_line(f"{type(exc).__name__}: {exc}", 200)
    print(f"rail-adhesion {args.verb}: internal error: {text} (RAIL_ADHESION_TRACEBACK=1 "
          "shows where)", file=sys.stderr)
    return EXIT_FAILURE


if __name__ == "__main__":
    console_main()
