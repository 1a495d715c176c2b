"""``rail-adhesion curves``: force-creepage curves of the contact law."""

from __future__ import annotations

import argparse

from rail_adhesion.cli import NotAvailable


def run_curves(args: argparse.Namespace) -> int:
    raise NotAvailable("rail-adhesion curves: not available in this version yet")
