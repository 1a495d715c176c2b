"""``rail-adhesion curves``: force-creepage curves of the contact law (docs/physics.md
§2.1-§2.3)."""

from __future__ import annotations

import argparse
import dataclasses
import math

import numpy as np

from rail_adhesion.cli.common import InputError, output_dir
from rail_adhesion.physics.contact import ContactPatch, kalker_coefficients, preset_family
from rail_adhesion.physics.curves import creep_curve_table, default_creepages, write_creep_curves
from rail_adhesion.physics.vehicle import load_vehicle
from rail_adhesion.scenario.loader import load_scenario

DEFAULT_SPEED_MPS = 30.0  # the default scenario's speed; speed is not a vehicle property


def _positive(name: str, value: float | None) -> None:
    if value is not None and not (math.isfinite(value) and value > 0.0):
        raise InputError(f"{name}: must be a positive number (got {value})")


def run_curves(args: argparse.Namespace) -> int:
    vehicle = load_vehicle(args.vehicle)
    family = args.family or vehicle.preset_family
    conditions = _conditions(family, args.condition)
    _positive("--load-n", args.load_n)
    _positive("--shear-modulus-pa", args.shear_modulus_pa)
    _positive("--speed-mps", args.speed_mps)
    if args.poisson is not None and not (0.0 <= args.poisson <= 0.5):
        raise InputError(f"--poisson: must be within [0, 0.5] (got {args.poisson})")
    patch = _patch(args, vehicle.patch)
    if args.creepages is not None:
        creepages = np.asarray(args.creepages, dtype=float)
        if not np.all(np.isfinite(creepages)) or np.any(creepages <= 0.0):
            raise InputError("--creepages: every creepage must be a positive finite number")
    else:
        creepages = default_creepages()
    load_n = args.load_n if args.load_n is not None else vehicle.wheel_load_n
    if args.speed_mps is not None:
        speed = args.speed_mps
    else:
        speed = load_scenario().speed_mps if args.vehicle is None else DEFAULT_SPEED_MPS

    rows = creep_curve_table(conditions, creepages, load_n, patch, speed, family=family)
    out = output_dir(args.out)
    csv_path, png_path = write_creep_curves(
        out, rows, load_n=load_n, patch=patch, speed_mps=speed, family=family
    )
    peaks = {}
    for row in rows:
        if row.force_over_load > peaks.get(row.condition, (0.0, 0.0))[0]:
            peaks[row.condition] = (row.force_over_load, row.creepage)
    print(f"wrote {csv_path} and {png_path}")
    print(f"Q = {load_n:.0f} N, a_e x b_e = {patch.semi_axis_x_m * 1e3:g} x "
          f"{patch.semi_axis_y_m * 1e3:g} mm, V = {speed:g} m/s, family {family}")
    for condition, (peak, at) in peaks.items():
        print(f"  {condition:9s} peak F/Q on the grid {peak:.4f} at creepage {at:.2e}")
    return 0


def _conditions(family: str, asked: list[str] | None) -> list[str]:
    """The conditions to draw: those asked for (each in the family), else the family's."""
    try:
        presets = preset_family(family)
    except ValueError as exc:
        raise InputError(f"--family {family}: {exc}") from None
    conditions = asked or list(presets)
    unknown = [c for c in conditions if c not in presets]
    if unknown:
        raise InputError(
            f"--condition {' '.join(unknown)}: unknown in family {family!r} "
            f"(choose from {', '.join(presets)})"
        )
    return conditions


def _patch(args: argparse.Namespace, patch: ContactPatch) -> ContactPatch:
    """The vehicle's contact patch with the semi-axes, shear modulus and Poisson's ratio given
    on the command line (its semi-axis ratio within Kalker's table)."""
    changes = {}
    if args.semi_axes_mm is not None:
        a_mm, b_mm = args.semi_axes_mm
        _positive("--semi-axes-mm", a_mm)
        _positive("--semi-axes-mm", b_mm)
        changes.update(semi_axis_x_m=a_mm * 1e-3, semi_axis_y_m=b_mm * 1e-3)
    if args.shear_modulus_pa is not None:
        changes["shear_modulus_pa"] = args.shear_modulus_pa
    if args.poisson is not None:
        changes["poisson"] = args.poisson
    if not changes:
        return patch
    fields = {f.name: getattr(patch, f.name) for f in dataclasses.fields(ContactPatch) if f.init}
    fields.update(changes)
    try:
        ratio = fields["semi_axis_x_m"] / fields["semi_axis_y_m"]
        kalker_coefficients(ratio, fields["poisson"])
    except ValueError as exc:
        raise InputError(f"--semi-axes-mm: {exc}") from None
    return ContactPatch(**fields)
