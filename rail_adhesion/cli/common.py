"""What every verb shares: exit codes, the input error, one-line messages, output folders."""

from __future__ import annotations

from pathlib import Path

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2


class InputError(Exception):
    """Bad input from the user: reported as one line, exit code 2."""


class NotAvailable(Exception):
    """A verb that this version does not provide yet: exit code 1."""


MAX_LINE_CHARS = 260  # of an error's text; with the verb's prefix a line stays within 300


def one_line(exc: BaseException | str, limit: int = MAX_LINE_CHARS) -> str:
    """The error as one line of at most ``limit`` characters (a key or value read from a file
    may hold a line break, or be megabytes long)."""
    text = str(exc).replace("\r", "\\r").replace("\n", "\\n")
    return text if len(text) <= limit else text[:limit - 1] + "…"


def output_dir(path: str, *, must_be_new: bool = False) -> Path:
    """Create an output directory, refusing to overwrite a bag when ``must_be_new``."""
    out = Path(path)
    try:
        if out.exists() and not out.is_dir():
            raise InputError(f"--out {path}: exists and is not a directory")
        if must_be_new and out.exists() and any(out.iterdir()):
            raise InputError(f"--out {path}: directory exists and is not empty")
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".rail_adhesion_write_check"
        probe.touch()  # a read-only place (/sys, /proc) fails here, before any work
        probe.unlink()
    except OSError as exc:
        raise InputError(f"--out {path}: cannot write there ({exc.strerror or exc})") from None
    return out


#: ``--track-source`` choices (estimation/track_matching.py SOURCES)
TRACK_SOURCES = ("database", "matched", "on_board")


def add_track_source_options(parser) -> None:
    """``--track-source`` and ``--no-track-database`` (= ``--track-source on_board``)."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--track-source", choices=TRACK_SOURCES, default=None,
                       help="where the estimator reads κ and θ_c: the track database, the "
                            "database map-matched on board, the on-board estimate alone "
                            "(default: config/track_matching.yaml)")
    group.add_argument("--no-track-database", action="store_true",
                       help="run on on-board curvature and cant estimates alone")


def track_source(args) -> str | None:
    """The track source the options ask for (None: the configured one)."""
    if getattr(args, "no_track_database", False):
        return "on_board"
    return getattr(args, "track_source", None)
