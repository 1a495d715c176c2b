"""``rail-adhesion reindex BAG [--out DIR]``: make a bag whose recorder did not finish readable.

A recorder killed with SIGKILL (or a power loss, a full disk, a copy cut short) leaves an MCAP
file without its summary and a bag directory without metadata.yaml. The recorder finishes a
chunk at least every second of log time, so everything but the last second is on disk;
:func:`rail_adhesion.io.bag.recover_bag` reads it back up to the damage and writes a complete bag.

Without ``--out`` a bag directory is repaired in place: the rebuilt MCAP file takes the damaged
one's name and the damaged file is kept beside it as ``<name>.damaged``. A bare ``.mcap`` file
needs ``--out``.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
from pathlib import Path

from rail_adhesion.cli.common import InputError
from rail_adhesion.io.bag import bag_is_complete, recover_bag, resolve_bag


def run_reindex(args: argparse.Namespace) -> int:

    bag = Path(args.bag)
    source = resolve_bag(bag)  # missing bag: BagError, exit 2
    if args.out is None:
        if not bag.is_dir():
            raise InputError(f"{bag}: a bare .mcap file is not repaired in place; give --out DIR")
        if bag_is_complete(bag):
            print(f"{bag}: complete bag (summary and metadata.yaml present); nothing to do")
            return 0
        with tempfile.TemporaryDirectory(prefix=".reindex_", dir=bag) as tmp:
            rebuilt = Path(tmp) / bag.name
            recovery = recover_bag(source, rebuilt)
            damaged = source.with_name(source.name + ".damaged")
            source.replace(damaged)
            target = bag / source.name
            shutil.move(str(rebuilt / f"{rebuilt.name}_0.mcap"), target)
            meta = (rebuilt / "metadata.yaml").read_text()
            meta = meta.replace(f"{rebuilt.name}_0.mcap", target.name)
            (bag / "metadata.yaml").write_text(meta)
        print(recovery.describe())
        print(f"repaired {bag} in place (the damaged file is kept as {damaged.name})")
        return 0
    out = Path(args.out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise InputError(f"--out {out}: exists and is not an empty directory")
    recovery = recover_bag(source, out)
    print(recovery.describe())
    print(f"wrote {out}")
    return 0
