"""Force–creepage curves of the contact law for the adhesion conditions (docs/physics.md §2.1–§2.3).

Pure longitudinal creepage s_x = s, s_y = 0: the curve is the Polach 2005 force magnitude |F_x(s)|
(corrected eq 1 with μ(w), w = V s, eq 6).  Output files: ``creep_curves.csv`` and
``creep_curves.png``.  Command-line parsing lives elsewhere.
"""

from __future__ import annotations

import csv
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from rail_adhesion.physics.contact import ContactPatch, polach_force, preset_family

__all__ = [
    "CSV_HEADER",
    "CreepCurveRow",
    "creep_curve_table",
    "curve_title",
    "default_creepages",
    "write_creep_curves",
]

CSV_HEADER: tuple[str, ...] = ("condition", "creepage", "force_n", "force_over_load")
CSV_NAME = "creep_curves.csv"
PNG_NAME = "creep_curves.png"


class CreepCurveRow(NamedTuple):
    """One point of a creep curve: force magnitude [N] and F/Q at a longitudinal creepage."""

    condition: str
    creepage: float
    force_n: float
    force_over_load: float


def default_creepages() -> np.ndarray:
    """Log-spaced creepage grid 1e-5 … 1e-1, ten points per decade (41 values)."""
    return np.logspace(-5.0, -1.0, 41)


def creep_curve_table(conditions: Iterable[str], creepages: ArrayLike, load_n: float,
                      patch: ContactPatch, speed_mps: float, family: str = "paper"
                      ) -> list[CreepCurveRow]:
    """Rows (condition, creepage, force_n, force_over_load) for pure longitudinal creepage.

    One row per (condition, creepage), conditions in the given order.  ``force_n`` is the force
    magnitude |F_x| of :func:`rail_adhesion.physics.contact.polach_force` (docs/physics.md §2.1) at
    wheel
    load
    ``load_n`` = Q and speed V; ``force_over_load`` = force_n / Q.  Conditions not in the preset
    ``family`` (``"paper"`` or ``"polach2005"``, §2.2) raise ValueError.
    """
    presets = preset_family(family)
    load = float(load_n)
    if not np.isfinite(load) or load <= 0.0:
        raise ValueError(f"load_n must be finite and > 0 (got {load_n})")
    s = np.atleast_1d(np.asarray(creepages, dtype=float))
    if s.ndim != 1 or not np.all(np.isfinite(s)) or np.any(s < 0.0):
        raise ValueError("creepages must be a 1-D sequence of finite values >= 0")
    rows: list[CreepCurveRow] = []
    for condition in conditions:
        if condition not in presets:
            raise ValueError(f"unknown condition {condition!r} for preset family {family!r}; "
                             f"expected one of {', '.join(presets)}")
        force_x, _ = polach_force(s, 0.0, load, speed_mps, presets[condition], patch)
        force = np.abs(force_x)
        rows.extend(CreepCurveRow(condition, float(si), float(fi), float(fi) / load)
                    for si, fi in zip(s, force, strict=True))
    return rows


def curve_title(load_n: float | None = None, patch: ContactPatch | None = None,
                speed_mps: float | None = None, family: str | None = None) -> str:
    """Plot title naming the load, patch and speed that define the curves."""
    parts = ["Polach 2005 creep curves"]
    if family:
        parts[0] += f" ({family} presets)"
    details = []
    if load_n is not None:
        details.append(f"Q = {load_n / 1e3:g} kN")
    if patch is not None:
        details.append(f"a_e × b_e = {patch.semi_axis_x_m * 1e3:g} × "
                       f"{patch.semi_axis_y_m * 1e3:g} mm, G = {patch.shear_modulus_pa:.3g} Pa, "
                       f"ν = {patch.poisson:g}")
    if speed_mps is not None:
        details.append(f"V = {speed_mps:g} m/s")
    return parts[0] + ("\n" + ", ".join(details) if details else "")


def write_creep_curves(out_dir: str | Path, rows: Sequence[CreepCurveRow], *,
                       load_n: float | None = None, patch: ContactPatch | None = None,
                       speed_mps: float | None = None, family: str | None = None
                       ) -> tuple[Path, Path]:
    """Write ``creep_curves.csv`` and ``creep_curves.png`` into ``out_dir`` (created if needed).

    CSV header ``condition,creepage,force_n,force_over_load``.  PNG: F/Q against creepage on a
    log-x axis, one line per condition.  The keyword arguments only feed the title; without
    ``load_n`` the load is recovered from the rows (force_n / force_over_load).
    Returns ``(csv_path, png_path)``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / CSV_NAME
    with csv_path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(CSV_HEADER)
        for row in rows:
            writer.writerow((row.condition, f"{row.creepage:.10g}", f"{row.force_n:.10g}",
                             f"{row.force_over_load:.10g}"))

    if load_n is None:
        loads = [r.force_n / r.force_over_load for r in rows if r.force_over_load > 0.0]
        load_n = loads[0] if loads else None
    png_path = out / PNG_NAME
    _plot(png_path, rows, curve_title(load_n, patch, speed_mps, family))
    return csv_path, png_path


def _plot(path: Path, rows: Sequence[CreepCurveRow], title: str) -> None:
    # Object-oriented Agg canvas: no pyplot global state, no display needed.
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 5.0), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    conditions = list(dict.fromkeys(r.condition for r in rows))
    for condition in conditions:
        pts = [(r.creepage, r.force_over_load) for r in rows
               if r.condition == condition and r.creepage > 0.0]
        if pts:
            s, f = zip(*pts, strict=True)
            ax.plot(s, f, marker=".", label=condition.replace("_", " "))
    ax.set_xscale("log")
    ax.set_xlabel("longitudinal creepage s [-]")
    ax.set_ylabel("creep force / wheel load F/Q [-]")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    if conditions:
        ax.legend(title="condition")
    fig.tight_layout()
    fig.savefig(path, format="png")
