"""``rail-adhesion run``: simulate, estimate, detect and record."""

from __future__ import annotations

import argparse

from rail_adhesion.cli import NotAvailable


def run_scenario(args: argparse.Namespace) -> int:
    raise NotAvailable("rail-adhesion run: not available in this version yet")
