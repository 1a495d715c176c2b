"""Variants of generated scenarios whose run is one long Low or Very Low stretch entered near
its start (300 m to 50 m before the end; Low and Very Low in turn), for the check that the
detector's run-level identification does not learn such a run as the vehicle (docs/detection.md
"False alarms and the wheel's conicity").

    python scripts/long_patch_variants.py OUT config/scenarios/tuning_mismatch_b/g4242_0[0-2]*.yaml

Each variant is written beside a copy of its truth vehicle, under its own name + "_long"."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import yaml

START_M, END_MARGIN_M = 300.0, 50.0


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print("usage: long_patch_variants.py OUT_DIR SCENARIO...", file=sys.stderr)
        return 2
    out = Path(argv[0])
    (out / "vehicles").mkdir(parents=True, exist_ok=True)
    for k, name in enumerate(sorted(argv[1:])):
        src = Path(name)
        d = yaml.safe_load(src.read_text())
        length_m = sum(float(s["length_m"]) for s in d["track"]["sections"])
        d["name"] = f"{d['name']}_long"
        d["adhesion"] = {"default": d["adhesion"]["default"], "patches": [
            {"start_m": START_M, "end_m": length_m - END_MARGIN_M,
             "condition": "low" if k % 2 == 0 else "very_low"}]}
        vehicle = d.get("truth", {}).get("vehicle")
        if vehicle:
            shutil.copy(src.parent / vehicle, out / vehicle)
        (out / f"{d['name']}.yaml").write_text(yaml.safe_dump(d, sort_keys=False))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
