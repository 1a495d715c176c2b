"""The compiled filter loop alone on fixed recorded inputs (docs/performance.md, "Sixth pass:
the filter's arithmetic").

    . scripts/env.sh && python -m benchmarks.filter_kernel record /tmp/filter_inputs.npz
    python benchmarks/filter_kernel.py time /tmp/filter_inputs.npz --out /tmp/a.npz
    PYTHONPATH=OTHER_TREE python benchmarks/filter_kernel.py time /tmp/filter_inputs.npz
    python benchmarks/filter_kernel.py compare /tmp/a.npz /tmp/b.npz

``record`` runs the streamed engine on the benchmark route (:func:`benchmarks.scenarios.
route_scenario`, 500 Hz, ``--km`` long) and keeps what the estimator hands the compiled loop
(``kalman_kernel.run_stamps``) for each part: the filter's state before the part, its gate
settings and blocks, Φ̃, Γ̃, Q̃_d and the part's readings. ``time`` replays every part from its
recorded state ``--repeats`` times in the tree on the path (run as a file, the package comes
from ``PYTHONPATH``, so another checkout's source tree can be timed on the same inputs) and
prints the CPU time (``time.process_time``) per sample of the fastest and the median repeat,
after one untimed repeat; ``--out`` keeps the last repeat's outputs, ``compare`` prints the
largest difference of two such files relative to each array's largest magnitude. Asserts
nothing.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

_STATE = ("x", "p", "tally", "consecutive", "released")
_RUN = ("u_mid", "rows", "z_eff", "due", "z_pseudo")


def record(path: Path, km: float) -> int:
    """Every compiled run of the route's estimator, its inputs and the state before it."""
    from benchmarks.scenarios import route_scenario
    from rail_adhesion.estimation import kalman_kernel as kk
    from rail_adhesion.pipeline.stream import run_stream
    from rail_adhesion.scenario.loader import load_scenario

    parts: list[dict] = []
    run = kk.FastFilter.run

    def recording(self, step, u_mid, rows, z_eff, due, z_pseudo, pseudo_row, lead=0):
        part = {name: np.array(getattr(self, name)) for name in _STATE}
        part.update(zip(_RUN, (np.asarray(a) for a in (u_mid, rows, z_eff, due, z_pseudo)),
                        strict=True))
        part.update(phi=step.phi, gamma=step.gamma, qd=step.qd, c=self.blocks.c,
                    r=self.blocks.r, gain=self.blocks.gain, s=self.blocks.s,
                    p_reset=self.gate.p_reset, var_limit=self.gate.var_limit,
                    gate=np.array(self.gate[2:], dtype=np.float64),
                    ints=np.array([pseudo_row, lead]))
        parts.append(part)
        return run(self, step, u_mid, rows, z_eff, due, z_pseudo, pseudo_row, lead)

    kk.FastFilter.run = recording
    try:
        scenario = load_scenario(route_scenario(km, 500.0, path.with_suffix(".yaml")))
        run_stream(scenario, None)
    finally:
        kk.FastFilter.run = run
    np.savez(path, **{f"{i}.{k}": v for i, part in enumerate(parts) for k, v in part.items()})
    n = sum(part["z_eff"].shape[0] for part in parts)
    print(f"{len(parts)} parts, {n} samples, {parts[0]['x'].size} states -> {path}")
    return 0


def _parts(path: Path) -> list[dict]:
    data = np.load(path)
    parts: dict[int, dict] = {}
    for key in data.files:
        i, name = key.split(".", 1)
        parts.setdefault(int(i), {})[name] = data[key]
    return [parts[i] for i in sorted(parts)]


def _records(kk, part: dict):
    """The tree's Gate, Blocks and Predict of a part (with the zero patterns when it has
    them)."""
    g = part["gate"]
    gate = kk.Gate(part["p_reset"], part["var_limit"], int(g[0]), int(g[1]), bool(g[2]),
                   float(g[3]), int(g[4]), int(g[5]), float(g[6]), int(g[7]), bool(g[8]),
                   int(g[9]))
    blocks = [part["c"], part["r"], part["gain"], part["s"]]
    step = [part["phi"], part["gamma"], part["qd"], np.zeros(part["gamma"].shape[1]), 1]
    if "nz" in kk.Predict._fields:
        from rail_adhesion.estimation.discrete import nonzero_pattern

        blocks.append(nonzero_pattern(part["c"]))
        step.append(nonzero_pattern(part["phi"]))
    return gate, kk.Blocks(*blocks), kk.Predict(*step)


def _replay(kk, parts: list[dict]) -> tuple[float, list]:
    """Every part from its recorded state: CPU seconds inside the compiled runs, outputs."""
    cpu, outs = 0.0, []
    for part in parts:
        gate, blocks, step = _records(kk, part)
        f = kk.FastFilter(part["x"].size, gate, blocks)
        f.x, f.p = part["x"].copy(), part["p"].copy()
        f.tally, f.consecutive, f.released = (part[k].copy() for k in _STATE[2:])
        pseudo_row, lead = (int(v) for v in part["ints"])
        t0 = time.process_time()
        out = f.run(step, *(part[k] for k in _RUN), pseudo_row, lead)
        cpu += time.process_time() - t0
        outs.append((out, f.p.copy()))
    return cpu, outs


def time_tree(path: Path, repeats: int, out: Path | None) -> int:
    from rail_adhesion.estimation import kalman_kernel as kk

    parts = _parts(path)
    n = sum(part["z_eff"].shape[0] for part in parts)
    _replay(kk, parts)  # loads the compiled loop
    times = []
    for _ in range(repeats):
        cpu, outs = _replay(kk, parts)
        times.append(cpu)
    print(f"{kk.__file__}: {n} samples, CPU per sample fastest {1e6 * min(times) / n:.3f} us, "
          f"median {1e6 * statistics.median(times) / n:.3f} us ({repeats} repeats)")
    if out is not None:
        np.savez(out, **{f"{i}.{k}": getattr(o, k) for i, (o, _) in enumerate(outs)
                         for k in o._fields}, **{f"{i}.p_end": p for i, (_, p) in enumerate(outs)})
    return 0


def compare(a_path: Path, b_path: Path) -> int:
    a, b = np.load(a_path), np.load(b_path)
    worst, differ = 0.0, 0
    for key in b.files:
        x, y = a[key], b[key]
        if x.dtype.kind != "f":
            differ += int(not np.array_equal(x, y))
            continue
        if np.array_equal(x, y, equal_nan=True):
            continue
        differ += 1
        ok = np.isfinite(y)
        scale = float(np.abs(y[ok]).max()) if ok.any() else 1.0
        worst = max(worst, float(np.nanmax(np.abs(x - y))) / (scale or 1.0))
    print("identical" if differ == 0 else
          f"{differ} arrays differ, largest relative difference {worst:.3e}")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="verb", required=True)
    r = sub.add_parser("record")
    r.add_argument("file", type=Path)
    r.add_argument("--km", type=float, default=2.0)
    t = sub.add_parser("time")
    t.add_argument("file", type=Path)
    t.add_argument("--repeats", type=int, default=7)
    t.add_argument("--out", type=Path)
    c = sub.add_parser("compare")
    c.add_argument("a", type=Path)
    c.add_argument("b", type=Path)
    args = parser.parse_args(argv)
    if args.verb == "record":
        return record(args.file, args.km)
    if args.verb == "time":
        return time_tree(args.file, args.repeats, args.out)
    return compare(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
