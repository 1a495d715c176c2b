"""The estimator node's cost per time stamp in source trees, measured alternately
(docs/performance.md, "The estimator node's stamp against the tree before the restructuring").

    . scripts/env.sh && python -m benchmarks.stamp_cost BASE_TREE TREE [TREE ...]
    python -m benchmarks.stamp_cost BASE_TREE . --rounds 5 --stamps 5000 --passes 5
    python -m benchmarks.stamp_cost BASE_TREE . --features base   # like for like

Every tree reads the same stream: the first ``--stamps`` stamps of the benchmark route
(:func:`benchmarks.scenarios.route_scenario`, 500 Hz), simulated once in the last tree and
saved, fed to a fresh ``EstimatorStage`` per pass through ``feed_stamp`` — the call the
estimator node makes for a stamp whose four topics came in order. Each measurement is a fresh
process of one tree (its own package on the path, its own compiled cache): CPU time
(``time.process_time``, so that other jobs on a shared machine weigh less than on the wall
clock), best of ``--passes`` passes after one untimed warm-up pass. The trees take turns, in
an order that rotates from round to round, so that a change of the machine's load falls on
all of them. Reports each round, each tree's best and median, and for each tree after the
first the ratio to BASE_TREE: of the medians, and the median of the per-round ratios.
Asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

_WARM_PASSES = 2  # untimed passes first: compiled code loaded, caches and branch history warm
_BLOCK_STAMPS = 250  # stamps timed together (≈ 10 ms)


def _stage_class():
    """``EstimatorStage`` and ``load_scenario`` of the tree on the path (the package layout
    after the restructuring, or the flat one before it)."""
    try:
        from rail_adhesion.pipeline.stages import EstimatorStage
        from rail_adhesion.scenario.loader import load_scenario
    except ImportError:
        from rail_adhesion.pipeline import EstimatorStage
        from rail_adhesion.scenario import load_scenario
    return EstimatorStage, load_scenario


def _simulate(scenario_path: str, stamps: int, out_path: str) -> None:
    """The first ``stamps`` stamps of the route's sensor messages → ``out_path`` (npz:
    stamps [ns] and the (a, b) readings of the four topics, canonical order)."""
    import numpy as np

    from rail_adhesion.pipeline import engine
    from rail_adhesion.scenario.loader import load_scenario

    run = engine.simulate(load_scenario(scenario_path))
    t_ns, readings = [], []
    for group in engine.sensor_messages(run):
        t_ns.append(group[0].t_ns)
        readings.append([(m.a, m.b) for m in group])
        if len(t_ns) == stamps:
            break
    np.savez(out_path, t_ns=np.array(t_ns, dtype=np.int64), readings=np.array(readings))


def _stage_options(features: str) -> dict:
    """Keyword arguments of ``EstimatorStage`` for ``features``: "all" (the packaged
    configuration) or "base" (what the tree before the restructuring did: no on-line
    identification, no cant-deficiency error state; the options a tree lacks are left out)."""
    if features == "all":
        return {}
    options: dict = {}
    try:
        from rail_adhesion.estimation.identification import IdentificationConfig
        options["identification"] = IdentificationConfig(enabled=False)
    except ImportError:
        pass
    try:
        from rail_adhesion.estimation.settings import load_estimator_config
        config = load_estimator_config()
        if hasattr(config.force_model, "cant_deficiency_error"):
            options["config"] = config.with_changes(force_model={"cant_deficiency_error": False})
    except ImportError:
        pass
    return options


def _measure(scenario_path: str, inputs_path: str, passes: int, features: str = "all") -> dict:
    """The CPU time a stamp of ``passes`` passes (after ``_WARM_PASSES`` untimed ones) over
    the saved stamps: each pass timed in blocks of ``_BLOCK_STAMPS``, ``best_us`` the sum over
    the blocks of each block's fastest pass (what a pass costs without the interruptions that
    other jobs cause, which seldom fall on the same block twice). Before each pass the objects
    made so far are frozen (the cyclic garbage collector no longer scans them, as it seldom
    scans a long-running node's start-up objects); each estimate is dropped when the next
    stamp comes, as the node does."""
    import gc
    import time

    import numpy as np

    estimator_stage, load_scenario = _stage_class()
    scenario = load_scenario(scenario_path)
    track = getattr(scenario, "database_track", scenario.track)
    data = np.load(inputs_path)
    stamps = [(t, [tuple(r) for r in rows])
              for t, rows in zip(data["t_ns"].tolist(), data["readings"].tolist(), strict=True)]
    blocks = [stamps[i:i + _BLOCK_STAMPS] for i in range(0, len(stamps), _BLOCK_STAMPS)]
    speed_mps = stamps[0][1][0][1]
    clock = time.process_time_ns
    passes_ns, estimates = [], 0
    for k in range(passes + _WARM_PASSES):
        stage = estimator_stage(scenario.vehicle, track, rate_hz=scenario.sensors.rate_hz,
                                **_stage_options(features))
        stage.prepare(speed_mps)
        feed = stage.feed_stamp
        block_ns, estimates = [], 0
        gc.collect()
        gc.freeze()  # what exists now is never scanned again
        for block in blocks:
            t0 = clock()
            for t_ns, readings in block:
                estimates += feed(t_ns, readings) is not None
            block_ns.append(clock() - t0)
        gc.unfreeze()
        if k >= _WARM_PASSES:
            passes_ns.append(block_ns)
    best_ns = sum(min(column) for column in zip(*passes_ns, strict=True))
    return {"best_us": 1e-3 * best_ns / len(stamps),
            "passes_us": [1e-3 * sum(p) / len(stamps) for p in passes_ns],
            "estimates": estimates}


def _child(tree: Path, *args: str) -> dict:
    """``python benchmarks/stamp_cost.py --child ARGS`` with ``tree``'s package first on the
    path (the script's own directory holds no package, so ``rail_adhesion`` is the tree's)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tree), env.get("PYTHONPATH", "")])
    env["PYTHONHASHSEED"] = "0"  # the same dict and set layouts in every process
    proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", *args],
                          cwd=tree, env=env, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise SystemExit(f"stamp_cost: the measurement in {tree} failed: "
                         f"{proc.stderr.strip().splitlines()[-1:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _report(names: list[str], rounds: list) -> dict:
    """Per tree best and median µs a stamp, and the ratios to the first tree."""
    summary: dict = {}
    for name in names:
        bests = [r[name]["best_us"] for r in rounds]
        summary[name] = {"best_us": min(bests), "median_us": statistics.median(bests),
                         "rounds_us": bests}
    base = names[0]
    for name in names[1:]:
        ratios = [r[name]["best_us"] / r[base]["best_us"] for r in rounds]
        summary[name].update(ratio_of_medians=summary[name]["median_us"]
                             / summary[base]["median_us"],
                             ratio_median_per_round=statistics.median(ratios),
                             ratios_per_round=ratios)
    return summary


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base", type=Path, help="the tree measured against (e.g. before a change)")
    ap.add_argument("trees", type=Path, nargs="+", help="the trees measured")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--stamps", type=int, default=5000)
    ap.add_argument("--passes", type=int, default=5)
    ap.add_argument("--json", type=Path, help="also write the figures here")
    ap.add_argument("--features", choices=("all", "base"), default="all",
                    help="base: every tree without the features added after the restructuring "
                         "(on-line identification, the cant-deficiency error state)")
    args = ap.parse_args(argv)
    from benchmarks.scenarios import route_scenario  # not on the path of a child process

    trees = [p.resolve() for p in (args.base, *args.trees)]
    names = [f"{k}:{p.name}" for k, p in enumerate(trees)]
    for tree in trees:
        if not (tree / "rail_adhesion" / "__init__.py").is_file():
            print(f"stamp_cost: {tree} holds no rail_adhesion package", file=sys.stderr)
            return 2
    with tempfile.TemporaryDirectory() as tmp:
        scenario = str(route_scenario(2.0, 500.0, Path(tmp) / "route.yaml"))
        inputs = str(Path(tmp) / "stamps.npz")
        _child(trees[-1], "simulate", scenario, str(args.stamps), inputs)
        rounds = []
        for k in range(args.rounds):
            order = [*range(len(trees))][k % len(trees):] + [*range(len(trees))][:k % len(trees)]
            result = {names[i]: _child(trees[i], "measure", scenario, inputs, str(args.passes),
                                       args.features) for i in order}
            rounds.append(result)
            print(f"round {k + 1}/{args.rounds}: " + ", ".join(
                f"{n} {result[n]['best_us']:.1f}" for n in names) + " µs a stamp", flush=True)
    summary = _report(names, rounds)
    for name in names:
        s = summary[name]
        line = f"{name}: median {s['median_us']:.1f} µs a stamp (best {s['best_us']:.1f})"
        if "ratio_of_medians" in s:
            line += (f"; / {names[0]}: {s['ratio_of_medians']:.3f} of the medians, "
                     f"{s['ratio_median_per_round']:.3f} median per round")
        print(line)
    if args.json is not None:
        args.json.write_text(json.dumps({"trees": [str(t) for t in trees], **summary},
                                        indent=2))
    return 0


def _child_main(args: list[str]) -> int:
    verb, *rest = args
    if verb == "simulate":
        _simulate(rest[0], int(rest[1]), rest[2])
        print("{}")
    else:
        print(json.dumps(_measure(rest[0], rest[1], int(rest[2]), *rest[3:])))
    return 0


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        sys.exit(_child_main(sys.argv[2:]))
    sys.exit(main())
