"""The estimator node's cost per time stamp in source trees, measured alternately
(docs/performance.md, "The estimator node's stamp against the tree before the restructuring").

    . scripts/env.sh && python -m benchmarks.stamp_cost BASE_TREE TREE [TREE ...]
    python -m benchmarks.stamp_cost BASE_TREE . --rounds 5 --stamps 5000 --passes 9
    python -m benchmarks.stamp_cost BASE_TREE . --features base   # like for like

Every tree reads the same stream: the first ``--stamps`` stamps of the benchmark route
(:func:`benchmarks.scenarios.route_scenario`, 500 Hz), simulated once in this script's tree and
saved, fed to a fresh ``EstimatorStage`` per pass through ``feed_stamp`` — the call the
estimator node makes for a stamp whose four topics came in order. Each tree runs in a process
of its own (its own package on the path, its own compiled cache), all of a round's processes
at once, taking turns block by block (``_BLOCK_STAMPS`` stamps, ≈ 1.5 ms; the order alternating
from block to block), so that every change of the machine's load or clock falls on all trees
alike. A block's cost is its CPU time (``time.process_time_ns``); a tree's figure of a round
is the sum over the blocks of each block's fastest of ``--passes`` passes, after two untimed
warm-up passes; before each pass the objects made so far are frozen for the garbage
collector and no estimate is kept beyond the next stamp (docs/performance.md, "Measuring the
stamp"). Reports each round, each tree's best and median, and for each tree after the first
the ratio to BASE_TREE: of the medians, and the median of the per-round ratios.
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
_OWN_TREE = Path(__file__).resolve().parents[1]  # simulates the stream (the current layout)
_BLOCK_STAMPS = 50  # stamps timed together (≈ 1.5 ms, less than a time slice under load)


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


class _Feeder:
    """A tree's side of a measurement: fresh ``EstimatorStage`` passes over the saved stamps
    in blocks of ``_BLOCK_STAMPS``, each block timed in CPU time."""

    def __init__(self, scenario_path: str, inputs_path: str, features: str) -> None:
        import numpy as np

        estimator_stage, load_scenario = _stage_class()
        self._scenario = load_scenario(scenario_path)
        self._stage_class, self._features = estimator_stage, features
        data = np.load(inputs_path)
        stamps = [(t, [tuple(r) for r in rows]) for t, rows in
                  zip(data["t_ns"].tolist(), data["readings"].tolist(), strict=True)]
        self.blocks = [stamps[i:i + _BLOCK_STAMPS] for i in range(0, len(stamps), _BLOCK_STAMPS)]
        self._speed_mps = stamps[0][1][0][1]
        self._feed = None
        self.estimates = 0

    def new_pass(self) -> None:
        """A fresh stage; the objects made so far frozen (the cyclic garbage collector no
        longer scans them, as it seldom scans a long-running node's start-up objects)."""
        import gc

        sc = self._scenario
        stage = self._stage_class(sc.vehicle, getattr(sc, "database_track", sc.track),
                                  rate_hz=sc.sensors.rate_hz, **_stage_options(self._features))
        stage.prepare(self._speed_mps)
        self._feed, self.estimates = stage.feed_stamp, 0
        gc.collect()
        gc.freeze()

    def block(self, j: int) -> int:
        """CPU time [ns] of block ``j``; each estimate is dropped when the next stamp comes,
        as the node does."""
        import time

        feed, estimates = self._feed, 0
        t0 = time.process_time_ns()
        for t_ns, readings in self.blocks[j]:
            estimates += feed(t_ns, readings) is not None
        elapsed = time.process_time_ns() - t0
        self.estimates += estimates
        return elapsed


def _serve(scenario_path: str, inputs_path: str, features: str) -> None:
    """The child's loop: after ``_WARM_PASSES`` untimed passes, "ready"; then per line of
    stdin "pass" (a fresh stage) or "block J" (its CPU time [ns] back) until "end" (the last
    pass's estimate count back)."""
    feeder = _Feeder(scenario_path, inputs_path, features)
    for _ in range(_WARM_PASSES):
        feeder.new_pass()
        for j in range(len(feeder.blocks)):
            feeder.block(j)
    print(f"ready {len(feeder.blocks)}", flush=True)
    for line in sys.stdin:
        verb, *arg = line.split()
        if verb == "pass":
            feeder.new_pass()
            print("ok", flush=True)
        elif verb == "block":
            print(feeder.block(int(arg[0])), flush=True)
        else:
            print(feeder.estimates, flush=True)
            return


def _child_env(tree: Path) -> dict:
    """The environment of a child in ``tree``: its package first on the path (the script's
    own directory holds no package, so ``rail_adhesion`` is the tree's)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tree), env.get("PYTHONPATH", "")])
    env["PYTHONHASHSEED"] = "0"  # the same dict and set layouts in every process
    return env


def _child(tree: Path, *args: str) -> None:
    """``python benchmarks/stamp_cost.py --child ARGS`` in ``tree``, to its end."""
    proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", *args],
                          cwd=tree, env=_child_env(tree), capture_output=True, text=True,
                          check=False)
    if proc.returncode != 0:
        raise SystemExit(f"stamp_cost: {args[0]} in {tree} failed: "
                         f"{proc.stderr.strip().splitlines()[-1:]}")


def _ask(proc: subprocess.Popen, line: str | None) -> str:
    """Send ``line`` (None: nothing) to a server process and return its answer."""
    if line is not None:
        proc.stdin.write(line + "\n")
        proc.stdin.flush()
    answer = proc.stdout.readline()
    if not answer:
        raise SystemExit(f"stamp_cost: the measurement in {proc.args[-1]} stopped: "
                         f"{proc.stderr.read().strip().splitlines()[-1:]}")
    return answer.strip()


def _round(trees: list[Path], order: list[int], scenario: str, inputs: str, stamps: int,
           passes: int, features: str) -> list[dict]:
    """One round: a server process per tree (started in ``order``), the trees taking turns
    block by block (the order alternating), ``passes`` passes; per tree the sum over the
    blocks of each block's fastest pass, µs a stamp."""
    script = str(Path(__file__).resolve())
    procs = {i: subprocess.Popen(
        [sys.executable, script, "--child", "serve", scenario, inputs, features, str(trees[i])],
        cwd=trees[i], env=_child_env(trees[i]), stdin=subprocess.PIPE, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True) for i in order}
    try:
        (n_blocks,) = {int(_ask(procs[i], None).split()[1]) for i in order}
        times = {i: [[] for _ in range(n_blocks)] for i in order}
        for _ in range(passes):
            for i in order:
                _ask(procs[i], "pass")
            for j in range(n_blocks):
                for i in (order if j % 2 == 0 else order[::-1]):
                    times[i][j].append(int(_ask(procs[i], f"block {j}")))
        estimates = {i: int(_ask(procs[i], "end")) for i in order}
    finally:
        for proc in procs.values():
            proc.kill()
            proc.wait()
    us = 1e-3 / stamps
    return [{"best_us": us * sum(min(b) for b in times[i]),
             "passes_us": [us * sum(b[k] for b in times[i]) for k in range(passes)],
             "estimates": estimates[i]} for i in range(len(trees))]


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
    ap.add_argument("--passes", type=int, default=9)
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
        _child(_OWN_TREE, "simulate", scenario, str(args.stamps), inputs)
        rounds = []
        for k in range(args.rounds):
            order = [*range(len(trees))][k % len(trees):] + [*range(len(trees))][:k % len(trees)]
            per_tree = _round(trees, order, scenario, inputs, args.stamps, args.passes,
                              args.features)
            result = dict(zip(names, per_tree, strict=True))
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
    else:
        _serve(*rest[:3])
    return 0


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        sys.exit(_child_main(sys.argv[2:]))
    sys.exit(main())
