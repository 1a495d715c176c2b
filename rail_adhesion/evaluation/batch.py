"""Batch runs for ``rail-adhesion evaluate``: scenarios × seeds through the offline engine.

Each run (one scenario file, one seed index k) is self-contained: it rebuilds the scenario with
seed = the file's ``seed`` + k (every random draw — irregularity, sensor noise, sensor biases —
derives from it), runs it on the streamed engine
(:func:`rail_adhesion.pipeline.stream.run_stream`: memory flat in the route's length) into its
bag, its scores accumulated as it goes (:mod:`rail_adhesion.evaluation.stream_scores`), writes
its plots with :func:`rail_adhesion.reporting.report.write_report` into
``OUT/runs/<name>__seed<seed>/``, and returns the scores of
:mod:`rail_adhesion.evaluation.detection`, the per-segment force scores of
:mod:`rail_adhesion.evaluation.force_summary` and, with a speed profile, the braking measures
of :mod:`rail_adhesion.evaluation.braking` as plain data. A run whose track inputs are not
the database's (``--track-source``: map matching, the on-board profile read the whole run)
goes through the whole-run engine (:func:`rail_adhesion.pipeline.engine.run_offline`,
:func:`rail_adhesion.pipeline.recording.record_pipeline`). The result of a run depends
on its inputs only, so the local process pool and a Dask distributed cluster produce the same
metrics (the aggregation sorts the runs by scenario and seed, not by completion order).

The same executors run the offline replay of many bags (``replay --engine offline``,
:class:`ReplayTask`, :func:`replay_one`): each bag one task, a failed bag reported as its
result so that the others finish.

Executors (:func:`map_tasks`): local processes
(:class:`concurrent.futures.ProcessPoolExecutor`, ``workers`` processes) by default; with
``scheduler="tcp://HOST:PORT"`` the runs are submitted to that Dask distributed scheduler
(``dask.distributed.Client``). The workers must import ``rail_adhesion`` and see ``OUT`` at
the same path (one machine, or a shared file system).
"""

from __future__ import annotations

import copy
import os
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from rail_adhesion.config import load_yaml
from rail_adhesion.estimation.track_matching import load_track_match_config
from rail_adhesion.evaluation.braking import braking_scores_of_run
from rail_adhesion.evaluation.detection import score_run
from rail_adhesion.evaluation.force_summary import force_scores
from rail_adhesion.evaluation.stream_scores import StreamScorer
from rail_adhesion.io.bag import extract_scenario
from rail_adhesion.pipeline.engine import run_offline
from rail_adhesion.pipeline.recording import record_pipeline
from rail_adhesion.pipeline.replay import replay_bag
from rail_adhesion.pipeline.stream import run_stream
from rail_adhesion.reporting.report import write_report
from rail_adhesion.scenario.loader import ScenarioError, load_scenario, scenario_from_dict

__all__ = ["ReplayTask", "RunTask", "make_tasks", "map_tasks", "replay_one", "run_batch",
           "run_one", "scenario_with_seed"]

#: matplotlib's pyplot state is per process: threads of one Dask worker (processes=False)
#: must not plot at the same time.
_PLOT_LOCK = threading.Lock()


@dataclass(frozen=True)
class RunTask:
    """One run: a scenario file and its seed index (seed = file seed + ``seed_index``)."""

    scenario_path: str
    seed_index: int
    out_dir: str
    plots: bool = True
    track_source: str | None = None  # None: config/track_matching.yaml's


def scenario_with_seed(path: str | Path, seed_index: int):
    """The scenario of ``path`` with ``seed`` replaced by its own seed + ``seed_index``."""
    import dataclasses


    path = Path(path)
    data = load_yaml(path, ScenarioError)
    if isinstance(data, dict):
        data = copy.deepcopy(data)
        data["seed"] = int(data.get("seed", 0)) + int(seed_index)
    scenario = scenario_from_dict(data, base_dir=path.parent, source=path.name)
    return dataclasses.replace(scenario, source_path=path)


def run_directory_name(scenario) -> str:
    return f"{scenario.name}__seed{scenario.seed}"


def run_one(task: RunTask) -> dict:
    """Simulate, estimate, detect, record and score one run (see module docstring).

    Returns ``{"run": <scores>, "seconds": <wall time>}``; the scores are deterministic."""

    t0 = time.perf_counter()
    scenario = scenario_with_seed(task.scenario_path, task.seed_index)
    bag_dir = Path(task.out_dir) / "runs" / run_directory_name(scenario)
    if bag_dir.exists():
        import shutil

        shutil.rmtree(bag_dir)
    source = task.track_source or load_track_match_config().source
    if source == "database":  # streamed: memory flat in the route's length
        scorer = StreamScorer()
        run_stream(scenario, bag_dir, observer=scorer)
        scores = scorer.scores()
    else:  # map matching and the on-board profile read the whole run
        scores = _whole_run_scores(scenario, bag_dir, source)
    if task.plots:
        with _PLOT_LOCK:
            write_report(bag_dir)
    scores["scenario_file"] = Path(task.scenario_path).name
    scores["seed_index"] = task.seed_index
    scores["bag"] = str(bag_dir.relative_to(task.out_dir))
    return {"run": scores, "seconds": time.perf_counter() - t0}


def _whole_run_scores(scenario, bag_dir: Path, track_source: str) -> dict:
    """The scores of a run through the whole-run engine (its bag recorded)."""
    result = run_offline(scenario, track_source=track_source)
    record_pipeline(bag_dir, result)
    scores = score_run(result)
    scores["forces"] = force_scores(result)
    if scenario.varying_speed:  # the braking measures (evaluation/braking.py)
        scores["braking"] = braking_scores_of_run(result, scores["scored_from_m"])
    return scores


def make_tasks(scenario_paths: Sequence[str | Path], seeds: int, out_dir: str | Path,
               plots: bool = True, track_source: str | None = None) -> list[RunTask]:
    """Every scenario × seed index 0..seeds−1 (scenario-major order)."""
    return [RunTask(str(Path(p).resolve()), k, str(Path(out_dir).resolve()), plots,
                    track_source)
            for p in scenario_paths for k in range(seeds)]


def run_batch(tasks: Sequence[RunTask], workers: int | None = None,
              scheduler: str | None = None,
              progress: Callable[[int, int, dict], None] | None = None) -> list[dict]:
    """Run every task on local processes or on the Dask cluster at ``scheduler``.

    Returns the outputs of :func:`run_one` in task order. ``progress(done, total, output)`` is
    called as runs complete. A failed run raises (its exception, after the others stop)."""
    return map_tasks(run_one, tasks, workers, scheduler, progress)


def map_tasks(fn: Callable, tasks: Sequence, workers: int | None = None,
              scheduler: str | None = None,
              progress: Callable[[int, int, object], None] | None = None) -> list:
    """``fn(task)`` of every task, in task order, on ``workers`` local processes (1: in this
    process; default: one per core, at most one per task) or on the Dask distributed cluster
    at ``scheduler`` (tcp://HOST:PORT); ``progress(done, total, output)`` as each completes.
    ``fn`` must be a module-level function (it is pickled to the workers)."""
    if not tasks:
        return []
    n = len(tasks)
    outputs: list = [None] * n
    if scheduler is not None:
        from dask.distributed import Client, as_completed

        with Client(scheduler) as client:
            futures = client.map(fn, list(tasks), pure=False)
            index = {f.key: i for i, f in enumerate(futures)}
            for done, fut in enumerate(as_completed(futures), 1):
                outputs[index[fut.key]] = out = fut.result()
                if progress is not None:
                    progress(done, n, out)
        return outputs
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures import as_completed as cf_completed

    workers = workers or max(1, min(n, os.cpu_count() or 1))
    if workers == 1:
        for i, t in enumerate(tasks):
            outputs[i] = fn(t)
            if progress is not None:
                progress(i + 1, n, outputs[i])
        return outputs
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futs = {pool.submit(fn, t): i for i, t in enumerate(tasks)}
        try:
            for done, fut in enumerate(cf_completed(futs), 1):
                outputs[futs[fut]] = fut.result()
                if progress is not None:
                    progress(done, n, outputs[futs[fut]])
        except BaseException:
            for f in futs:
                f.cancel()
            raise
    return outputs


@dataclass(frozen=True)
class ReplayTask:
    """One bag to replay offline into ``out_dir``; ``scenario_path`` None: the bag's own."""

    bag: str
    out_dir: str
    scenario_path: str | None = None
    topics: tuple[str, ...] | None = None
    start_offset_s: float = 0.0
    track_source: str = "database"  # track_matching.SOURCES (--no-track-database: on_board)


def replay_one(task: ReplayTask) -> dict:
    """Replay one bag (:func:`rail_adhesion.pipeline.replay.replay_bag`); never raises: a
    failed input comes back as ``{"bag", "error"}`` so that the other inputs finish."""
    import tempfile

    t0, c0 = time.perf_counter(), time.process_time()
    try:
        with tempfile.TemporaryDirectory(prefix="rail_adhesion_replay_") as tmp:
            path = task.scenario_path or extract_scenario(task.bag, tmp)
            if path is None:
                raise ValueError("the bag carries no scenario (track database); give one "
                                 "with --scenario")
            result = replay_bag(task.bag, task.out_dir, load_scenario(path),
                                topics=task.topics, start_offset_s=task.start_offset_s,
                                track_source=task.track_source)
    except Exception as exc:  # reported per input: the batch goes on
        return {"bag": task.bag, "error": f"{type(exc).__name__}: {exc}"}
    return {"bag": task.bag, "out": task.out_dir, "samples": result.samples,
            "estimates": result.estimates, "events": len(result.tally.events),
            "message_path": result.message_path, "tally": result.tally,
            "message_counts": result.message_counts, "seconds": time.perf_counter() - t0,
            "cpu_seconds": time.process_time() - c0}
