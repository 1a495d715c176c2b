"""The ROS engine: simulator, estimator, detector and recorder as nodes of a real ROS 2 graph.

In one process (one executor, the default) or as separate node processes (``processes=True``,
started like ``ros2 run`` would from the install tree). Either way the recorder closes the bag
once every producer has finished and all their messages have arrived.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from rail_adhesion.config import default_config_dir
from rail_adhesion.io import topics as t
from rail_adhesion.io.bag import BagError, BagReader
from rail_adhesion.ros.spin import make_executor, ros_environment, spin_until


def run_pipeline(scenario_path: str | None, out_dir: str | Path, *, pace: str = "max",
                 real_time_factor: float = 1.0, processes: bool = False,
                 timeout_s: float = 3600.0,
                 progress: Callable[[float], None] | None = None,
                 track_source: str = "database") -> dict:
    """Run the four-node pipeline on a scenario into the bag ``out_dir``; returns a summary.
    ``track_source`` "matched" or "on_board" (``--no-track-database``): the on-board track is
    the profile of the whole recorded stream, as the offline engine builds it from the whole
    run, so the run is recorded first and then replayed on that track (:func:`run_replay`)."""
    if not scenario_path:
        scenario_path = default_config_dir() / "scenarios" / "default.yaml"
    scenario = str(Path(scenario_path).resolve())
    out = str(Path(out_dir).resolve())
    if track_source != "database":
        return _run_on_board(scenario, out, pace, real_time_factor, processes, timeout_s,
                             progress, track_source)
    if processes:
        return _run_processes(scenario, out, pace, real_time_factor, timeout_s)
    return _run_in_process(scenario, out, pace, real_time_factor, timeout_s, progress)


def _run_on_board(scenario: str, out: str, pace: str, real_time_factor: float,
                  processes: bool, timeout_s: float, progress, track_source: str) -> dict:
    """:func:`run_pipeline` with the on-board track: the run into a scratch bag, then its
    replay on the on-board track of its readings into ``out`` (the replayed topics: the
    sensors, the fix, the ground truth and the load-weigh signal)."""
    half = None if progress is None else (lambda f: progress(0.5 * f))
    with tempfile.TemporaryDirectory(prefix="rail_adhesion_run_") as tmp:
        first = Path(tmp) / "recorded"
        run_pipeline(scenario, first, pace=pace, real_time_factor=real_time_factor,
                     processes=processes, timeout_s=timeout_s, progress=half)
        summary = run_replay(first, out, scenario, timeout_s=timeout_s,
                             track_source=track_source,
                             progress=None if progress is None
                             else (lambda f: progress(0.5 + 0.5 * f)))
    return {**summary, "track_source": track_source}


class _Graph:
    """Nodes of one run on one executor in a fresh rclpy context; always cleaned up."""

    def __init__(self) -> None:
        ros_environment()
        import rclpy

        self._rclpy = rclpy
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.nodes: list = []

    def __enter__(self) -> _Graph:
        return self

    def add(self, node):
        self.nodes.append(node)
        return node

    def spin(self, producer, recorder, total: int, timeout_s: float, progress) -> float:
        """Spin until the recorder has closed its bag; progress = producer.published / total.
        Returns the seconds it took."""

        executor = make_executor(self.context)
        for node in self.nodes:
            executor.add_node(node)
        start = time.monotonic()
        last = [-1.0]

        def finished() -> bool:
            if progress is not None and total:
                fraction = producer.published / total
                if fraction - last[0] >= 0.02:
                    last[0] = fraction
                    progress(min(fraction, 0.999))
            return recorder.done or (producer.done and not producer.running)

        try:
            spin_until(executor, recorder, finished, timeout_s)
        finally:
            for node in self.nodes:
                executor.remove_node(node)
            executor.shutdown()
        if not recorder.done:
            if producer.done and not producer.running:
                raise RuntimeError(f"{producer.get_name()} gave up waiting for its consumers")
            raise TimeoutError(f"the run did not finish within {timeout_s:.0f} s")
        if progress is not None:
            progress(1.0)
        return time.monotonic() - start

    def __exit__(self, *exc_info) -> None:
        for node in self.nodes:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        if self.context.ok():
            self._rclpy.shutdown(context=self.context)


def _run_in_process(scenario: str, out: str, pace: str, real_time_factor: float,
                    timeout_s: float, progress) -> dict:
    from rail_adhesion.ros.nodes.detector import DetectorNode  # deferred: rclpy
    from rail_adhesion.ros.nodes.estimator import EstimatorNode  # deferred: rclpy
    from rail_adhesion.ros.nodes.recorder import RecorderNode  # deferred: rclpy
    from rail_adhesion.ros.nodes.simulator import SimulatorNode  # deferred: rclpy

    with _Graph() as graph:
        ctx = graph.context
        sim = graph.add(SimulatorNode(ctx, {"scenario": scenario, "pace": pace,
                                            "real_time_factor": float(real_time_factor)}))
        est = graph.add(EstimatorNode(ctx, {"scenario": scenario}))
        graph.add(DetectorNode(ctx, {"scenario": scenario}))
        rec = graph.add(RecorderNode(ctx, {"output": out, "scenario": scenario}))
        seconds = graph.spin(sim, rec, sim.sim.n_samples, timeout_s, progress)
        return {"samples": sim.published,
                "estimates": est.reporter.counts.get("/adhesion/creep_forces", 0),
                "recorded": rec.bag.message_count, "seconds": seconds}


def install_lib() -> Path:
    """Where the node executables are installed (``<prefix>/lib/rail_adhesion``)."""
    from ament_index_python.packages import get_package_prefix

    return Path(get_package_prefix("rail_adhesion")) / "lib" / "rail_adhesion"


def _die_with_parent() -> None:
    """In the child, before exec: SIGTERM when the parent dies, however it dies (Linux
    prctl PR_SET_PDEATHSIG), so no node process outlives an interrupted run."""
    import ctypes

    pr_set_pdeathsig = 1
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(pr_set_pdeathsig, signal.SIGTERM)


def _run_processes(scenario: str, out: str, pace: str, real_time_factor: float,
                   timeout_s: float) -> dict:
    ros_environment()
    lib = install_lib()
    env = os.environ.copy()
    commands = {
        "recorder": ["-p", f"output:={out}", "-p", f"scenario:={scenario}"],
        "estimator": ["-p", f"scenario:={scenario}"],
        "detector": ["-p", f"scenario:={scenario}"],
        "simulator": ["-p", f"scenario:={scenario}", "-p", f"pace:={pace}",
                      "-p", f"real_time_factor:={float(real_time_factor)}"],
    }
    procs: dict[str, subprocess.Popen] = {}
    start = time.monotonic()
    try:
        for name, params in commands.items():
            procs[name] = subprocess.Popen([str(lib / name), "--ros-args", *params], env=env,
                                           stdout=sys.stderr, stderr=sys.stderr,
                                           preexec_fn=_die_with_parent)
        deadline = time.monotonic() + timeout_s
        simulator_gone = None
        while procs["recorder"].poll() is None:
            for name, proc in procs.items():
                if name != "recorder" and proc.poll() not in (None, 0):
                    raise RuntimeError(f"{name} exited with code {proc.returncode}")
            if procs["simulator"].poll() is not None and simulator_gone is None:
                simulator_gone = time.monotonic()
            if simulator_gone is not None and time.monotonic() - simulator_gone > 30:
                raise RuntimeError("the simulator finished but the recorder did not complete")
            if time.monotonic() > deadline:
                raise TimeoutError(f"pipeline did not finish within {timeout_s:.0f} s")
            time.sleep(0.1)
        if procs["recorder"].returncode != 0:
            raise RuntimeError(f"recorder exited with code {procs['recorder'].returncode}")
        procs["simulator"].wait(timeout=60)
    finally:
        for proc in procs.values():
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
        for proc in procs.values():
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
    return {"seconds": time.monotonic() - start}


def run_replay(bag: str | Path, out_dir: str | Path, scenario_path: str | Path, *,
               rate: float = 0.0, topics: list[str] | None = None,
               start_offset_s: float = 0.0, timeout_s: float = 3600.0,
               progress: Callable[[float], None] | None = None,
               track_source: str = "database") -> dict:
    """Replay a bag's sensor topics through estimator and detector into a new bag.
    ``track_source`` "matched" or "on_board" (``--no-track-database``): the estimator and the
    detector read κ and θ_c from the on-board estimate of the bag's own readings (ros/track.py),
    the estimator publishes /track/estimate."""
    from rail_adhesion.ros.nodes.detector import DetectorNode  # deferred: rclpy
    from rail_adhesion.ros.nodes.estimator import EstimatorNode  # deferred: rclpy
    from rail_adhesion.ros.nodes.recorder import RecorderNode  # deferred: rclpy
    from rail_adhesion.ros.nodes.replay import ReplayNode  # deferred: rclpy

    reader = BagReader(bag)
    wanted = topics or [x.name for x in t.REPLAYED_TOPICS]
    missing = [x.name for x in t.SENSOR_TOPICS if x.name in wanted and x.name not in reader.topics]
    if missing:
        raise BagError(f"{bag}: no {', '.join(missing)} to replay")
    recorded = [x for x in wanted if x in reader.topics]
    total = sum(reader.message_counts.get(x, 0) for x in recorded)
    scenario = str(Path(scenario_path).resolve())
    track = {"track_source": track_source, "track_bag": str(Path(bag).resolve()),
             "track_start_offset_s": float(start_offset_s)} if track_source != "database" else {}
    outputs = (*t.ESTIMATE_TOPICS, t.IDENTIFICATION, *((t.TRACK_ESTIMATE,) if track else ()),
               t.DIAGNOSTICS)
    with _Graph() as graph:
        ctx = graph.context
        player = graph.add(ReplayNode(ctx, {
            "bag": str(Path(bag).resolve()), "rate": float(rate), "topics": recorded,
            "start_offset_s": float(start_offset_s)}))
        graph.add(EstimatorNode(ctx, {"scenario": scenario, "producers": ["replay"], **track}))
        graph.add(DetectorNode(ctx, {"scenario": scenario, **track}))
        rec = graph.add(RecorderNode(ctx, {
            "output": str(Path(out_dir).resolve()), "scenario": scenario,
            "topics": [*recorded, *(x.name for x in outputs)],
            "producers": ["replay", "estimator", "detector"]}))
        seconds = graph.spin(player, rec, total, timeout_s, progress)
        return {"replayed": player.published, "recorded": rec.bag.message_count,
                "seconds": seconds}
