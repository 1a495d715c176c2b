"""Batch runs for ``rail-adhesion evaluate``: scenarios × seeds through the offline engine.

Each run (one scenario file, one seed index k) is self-contained: it rebuilds the scenario with
seed = the file's ``seed`` + k (every random draw — irregularity, sensor noise, sensor biases —
derives from it), runs :func:`rail_adhesion.pipeline.engine.run_offline`, writes its bag with
:func:`rail_adhesion.pipeline.recording.record_pipeline` and its plots with
:func:`rail_adhesion.reporting.report.write_report` into ``OUT/runs/<name>__seed<seed>/``, and
returns the
scores of :mod:`rail_adhesion.evaluation.detection` and the per-segment force scores of
:mod:`rail_adhesion.evaluation.force_summary` as plain data. The result of a run depends
on its inputs only, so the local process pool and a Dask distributed cluster produce the same
metrics (the aggregation sorts the runs by scenario and seed, not by completion order).

Executors: local processes (:class:`concurrent.futures.ProcessPoolExecutor`, ``workers``
processes) by default; with ``scheduler="tcp://HOST:PORT"`` the runs are submitted to that Dask
distributed scheduler (``dask.distributed.Client``). The workers must import ``rail_adhesion``
and see ``OUT`` at the same path (one machine, or a shared file system).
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
from rail_adhesion.evaluation.detection import score_run
from rail_adhesion.evaluation.force_summary import force_scores
from rail_adhesion.pipeline.engine import run_offline
from rail_adhesion.pipeline.recording import record_pipeline
from rail_adhesion.reporting.report import write_report
from rail_adhesion.scenario.loader import ScenarioError, scenario_from_dict

__all__ = ["RunTask", "make_tasks", "run_batch", "run_one", "scenario_with_seed"]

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
    result = run_offline(scenario, track_source=task.track_source)
    bag_dir = Path(task.out_dir) / "runs" / run_directory_name(scenario)
    if bag_dir.exists():
        import shutil

        shutil.rmtree(bag_dir)
    record_pipeline(bag_dir, result)
    if task.plots:

        with _PLOT_LOCK:
            write_report(bag_dir)
    scores = score_run(result)
    scores["forces"] = force_scores(result)
    scores["scenario_file"] = Path(task.scenario_path).name
    scores["seed_index"] = task.seed_index
    scores["bag"] = str(bag_dir.relative_to(task.out_dir))
    return {"run": scores, "seconds": time.perf_counter() - t0}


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
    if not tasks:
        return []
    n = len(tasks)
    outputs: list[dict | None] = [None] * n
    if scheduler is not None:
        from dask.distributed import Client, as_completed

        with Client(scheduler) as client:
            futures = client.map(run_one, list(tasks), pure=False)
            index = {f.key: i for i, f in enumerate(futures)}
            for done, fut in enumerate(as_completed(futures), 1):
                out = fut.result()
                outputs[index[fut.key]] = out
                if progress is not None:
                    progress(done, n, out)
        return [o for o in outputs if o is not None]
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures import as_completed as cf_completed

    workers = workers or max(1, min(n, os.cpu_count() or 1))
    if workers == 1:
        for i, t in enumerate(tasks):
            outputs[i] = run_one(t)
            if progress is not None:
                progress(i + 1, n, outputs[i])
        return [o for o in outputs if o is not None]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futs = {pool.submit(run_one, t): i for i, t in enumerate(tasks)}
        try:
            for done, fut in enumerate(cf_completed(futs), 1):
                outputs[futs[fut]] = fut.result()
                if progress is not None:
                    progress(done, n, outputs[futs[fut]])
        except BaseException:
            for f in futs:
                f.cancel()
            raise
    return [o for o in outputs if o is not None]
