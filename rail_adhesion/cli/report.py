"""``rail-adhesion report DIR``: plots and a summary written into DIR."""

from __future__ import annotations

import argparse
from pathlib import Path

from rail_adhesion.reporting.report import write_report


def run_report(args: argparse.Namespace) -> int:

    write_report(args.dir)
    out = Path(args.dir)
    print((out / "summary.txt").read_text(), end="")
    written = [p.name for p in sorted(out.glob("report_*.png"))]
    print(f"wrote {', '.join([*written, 'summary.json', 'summary.txt'])} in {out}")
    return 0
