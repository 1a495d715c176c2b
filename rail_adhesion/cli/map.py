"""``rail-adhesion map RUN_OR_BAG... --out DIR [--merge-m M] [--db SITES.gpkg]``.

Reads the runs' events (run directories, bags, or directories holding bags such as an
``evaluate`` output), merges them into low-adhesion sites (docs/network.md) and writes
``DIR/sites.geojson``, ``DIR/sites.csv``, ``DIR/map.html`` and ``DIR/map.png``. With ``--db``
the runs are merged into a GeoPackage site store first (a run already in it is not read again)
and the outputs are drawn from the store alone; ``map --db S.gpkg --out DIR`` with no run
redraws them.
"""

from __future__ import annotations

import argparse
import math
import sys

from rail_adhesion.cli.common import InputError, output_dir
from rail_adhesion.network.geopackage import SiteStore, StoreError
from rail_adhesion.network.outputs import write_csv, write_geojson, write_html, write_png
from rail_adhesion.network.runs import find_bags, read_run, run_id_of
from rail_adhesion.network.sites import load_settings, merge_sites, routes


def run_map(args: argparse.Namespace) -> int:
    if args.merge_m is not None and not (math.isfinite(args.merge_m) and args.merge_m >= 0):
        raise InputError(f"--merge-m {args.merge_m}: must be a finite distance >= 0")
    if not args.runs and args.db is None:
        raise InputError("give at least one run or bag, or --db SITES.gpkg to draw a store")
    settings = load_settings()
    bags = find_bags(args.runs)
    out = output_dir(args.out)
    try:
        store = SiteStore(args.db)
    except StoreError as exc:
        raise InputError(str(exc)) from None
    with store:
        known, added = store.run_ids(), 0
        for i, bag in enumerate(bags, 1):
            print(f"\r[map] reading runs: {i}/{len(bags)}", end="", file=sys.stderr,
                  flush=True)
            run_id = run_id_of(bag)
            if run_id in known:
                continue  # already in the store: not read again
            run = read_run(bag, settings.track_spacing_m, run_id)
            added += store.add_runs([run])
            known.add(run.run_id)
        if bags:
            print(file=sys.stderr)
        runs = store.runs()
        sites = merge_sites(runs, settings, args.merge_m)
        store.write_sites(sites)
    lines = routes(runs, settings)
    title = f"{len(sites)} sites from {len(runs)} runs on {len(lines)} route(s)"
    summary = title + (f"; store {args.db}" if args.db else "")
    write_geojson(sites, out / "sites.geojson")
    write_csv(sites, out / "sites.csv")
    write_html(sites, lines, out / "map.html", summary)
    write_png(sites, lines, out / "map.png", title)
    print(f"{summary} ({added} new, {len(bags) - added} already known); wrote "
          f"{out}/sites.geojson, sites.csv, map.html, map.png")
    return 0
