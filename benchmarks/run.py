"""Performance benchmarks of the offline and ROS engines (docs/performance.md).

    . scripts/env.sh && python -m benchmarks.run            # default: about 10 minutes
    python -m benchmarks.run --quick                        # shorter routes, about 1.5 minutes
    python -m benchmarks.run --only offline estimator       # some sections

Every section runs in a fresh interpreter (so its peak RSS is its own) and reports ratios
measured in the same run (engine against its ceiling); timings are the best of ``--repeats``.
Not part of the test suite: it asserts nothing, it prints a table (and ``--json`` writes it).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from benchmarks.scenarios import route_scenario, short_scenario

SECTIONS = ("stream", "stream_rss", "evaluate_rss", "fleet", "offline", "offline_steady",
            "estimator", "ros_ceiling", "ros_fanout", "ros_engine", "live")

def _peak_rss_mb() -> dict:
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
    return {"peak_rss_mb": round(own, 1), "peak_rss_children_mb": round(children, 1)}


# -- sections (each runs in its own interpreter) -----------------------------------------------

def _offline_pass(scenario, work: Path, estimator_config, tag: str):
    """One offline run with the full bag: (stage → seconds, the PipelineRun's parts)."""
    from rail_adhesion.pipeline import engine
    from rail_adhesion.pipeline.recording import record_pipeline

    t = {}
    t0 = time.perf_counter()
    sim = engine.simulate(scenario)
    t["simulator"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    est = engine.estimate(sim, estimator_config)
    t["estimator"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    det = engine.detect(sim, est)
    t["detector"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    record_pipeline(work / f"bag_{tag}", engine.PipelineRun(sim, est, det))
    t["recording"] = time.perf_counter() - t0
    t["total"] = sum(t.values())
    return t, len(sim.truth)


def _rates(t: dict, n: int, sim_s: float) -> dict:
    return {"seconds": t, "rtf": {k: sim_s / v for k, v in t.items()},
            "us_per_sample": {k: 1e6 * v / n for k, v in t.items()}}


def bench_offline(args, work: Path) -> dict:
    """Offline engine on the route at 500 Hz with the full bag, default estimator config
    (sampled_data: engine.estimate takes the compiled batch path), in a fresh interpreter:
    the first run ("cold": it loads numba's compiled loops, rclpy's serialisation and the
    configs) and a second one in the same process, on the scenario loaded afresh ("warm":
    what each further scenario of an evaluation costs)."""
    return _offline_cold_warm(args, work, None)


def bench_offline_steady(args, work: Path) -> dict:
    """The same with the estimator in ``mode: steady_state`` (its constant-gain batch path)."""
    from rail_adhesion.estimation.estimator import load_estimator_config

    return _offline_cold_warm(args, work, load_estimator_config().with_changes(
        mode="steady_state"))


def _offline_cold_warm(args, work: Path, estimator_config) -> dict:
    from rail_adhesion.scenario.loader import load_scenario

    path = route_scenario(args.route_km, 500.0, work / "route.yaml")
    scenario = load_scenario(path)
    cold, n = _offline_pass(scenario, work, estimator_config, "cold")
    # a scenario loaded afresh: its track builds its tables again, as a new scenario's would
    warm, _ = _offline_pass(load_scenario(path), work, estimator_config, "warm")
    sim_s = n / scenario.sensors.rate_hz
    return {"route_km": scenario.track.length_m / 1000.0, "samples": n, "sim_seconds": sim_s,
            "cold": _rates(cold, n, sim_s), "warm": _rates(warm, n, sim_s)}


def bench_estimator(args, work: Path) -> dict:
    """Estimator stage cost per sample (message path; the offline batch path too) against
    filterpy predict/update on the same model."""
    import numpy as np
    from filterpy.kalman import KalmanFilter

    from rail_adhesion.pipeline import engine
    from rail_adhesion.pipeline.stages import EstimatorStage
    from rail_adhesion.scenario.loader import load_scenario

    scenario = load_scenario(route_scenario(2.0, 500.0, work / "route.yaml"))
    sim = engine.simulate(scenario)
    n = min(len(sim.truth), args.estimator_samples)
    sim.truth = sim.truth.__class__(**{k: v[:n] for k, v in vars(sim.truth).items()})
    sim.readings = {k: v[:n] for k, v in sim.readings.items()}
    # the message path (what the estimator node does per sample) and the offline engine's
    # compiled batch path, same run
    best_est = best_batch = math.inf
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        engine.estimate(sim, batch=False)
        best_est = min(best_est, time.perf_counter() - t0)
        t0 = time.perf_counter()
        engine.estimate(sim)
        best_batch = min(best_batch, time.perf_counter() - t0)
    # The same model through filterpy: one predict (Φ, Γ, Q_d of the filter's own sample
    # interval) and one scalar update per measurement block the stage applies per sample.
    est = EstimatorStage(scenario.vehicle, scenario.track, None, scenario.sensors.rate_hz
                         ).estimator
    d = est.discrete(1.0 / scenario.sensors.rate_hz)
    names = [s for s in ("wheelset_gyro", "wheelset_accelerometer", "bogie_accelerometer",
                         "suspension_lateral_deflection", "suspension_yaw_deflection")
             if s in est._c_s]
    rows = [(np.asarray(est._c_s[s], float).reshape(1, -1), np.array([[est._rd[s]]]))
            for s in names]
    dim = d.phi.shape[0]
    kf = KalmanFilter(dim_x=dim, dim_z=1, dim_u=d.gamma.shape[1])
    kf.F, kf.B, kf.Q = d.phi, d.gamma, d.qd
    u = np.zeros((d.gamma.shape[1], 1))
    z = np.array([[0.0]])
    best_fp = math.inf
    for _ in range(args.repeats):
        kf.x = np.zeros((dim, 1))
        kf.P = np.eye(dim)
        t0 = time.perf_counter()
        for _k in range(n):
            kf.predict(u=u)
            for h, r in rows:
                kf.update(z, R=r, H=h)
        best_fp = min(best_fp, time.perf_counter() - t0)
    # What a steady-state filter costs per sample when vectorised over samples: the constant
    # gain turns the filter into a linear recursion x_{k+1} = A x_k + B z_k; its cost here is
    # the recursion as one matrix product per sample on precomputed inputs (numpy, no objects).
    a_mat = d.phi  # (I − K H)Φ in a real one; the cost does not depend on the values
    b_mat = np.zeros((dim, len(rows)))
    zs = np.zeros((n, len(rows)))
    best_ss = math.inf
    for _ in range(args.repeats):
        x = np.zeros(dim)
        t0 = time.perf_counter()
        drive = zs @ b_mat.T
        for k in range(n):
            x = a_mat @ x + drive[k]
        best_ss = min(best_ss, time.perf_counter() - t0)
    return {"samples": n, "updates_per_sample": len(rows),
            "estimator_us": 1e6 * best_est / n, "estimator_batch_us": 1e6 * best_batch / n,
            "filterpy_us": 1e6 * best_fp / n,
            "steady_state_recursion_us": 1e6 * best_ss / n,
            "ratio_estimator_to_filterpy": best_est / best_fp}


def _imu():
    from sensor_msgs.msg import Imu

    from rail_adhesion.io import messages as rm
    return Imu, rm.imu_message(0, rm.FRAME_WHEELSET, 0.01, 0.2, 1e-6, 1e-3)


def bench_ros_ceiling(args, work: Path) -> dict:
    """Raw rclpy: one publisher, one subscriber of sensor_msgs/Imu (message objects, the usual
    rclpy way), one process, the project's executor and sensor QoS, spun in the executor's
    own loop as the engine is (bursts of 100, sent from the callback); messages delivered per
    second. Also the same with serialised messages on both ends (what the nodes send and
    take), for reference."""
    from rail_adhesion.ros.qos import qos_profile
    from rail_adhesion.ros.spin import ros_environment

    ros_environment()
    import rclpy
    from rclpy.serialization import serialize_message

    imu_cls, msg = _imu()
    out = {"messages": args.ceiling_messages}
    for key, raw in (("messages_per_s", False), ("raw_messages_per_s", True)):
        context = rclpy.Context()
        rclpy.init(context=context)
        node = rclpy.create_node("bench_ceiling", context=context)
        pub = node.create_publisher(imu_cls, "/bench/imu", qos_profile("sensor"))
        data = serialize_message(msg)

        def publish(k: int, pub=pub, raw=raw, data=data) -> None:
            if raw:
                pub.publish(data)
            else:
                msg.header.stamp.nanosec = k
                pub.publish(msg)

        bursts = _Bursts(publish, args.ceiling_messages, 100)
        node.create_subscription(imu_cls, "/bench/imu", bursts.taken, qos_profile("sensor"),
                                 raw=raw)
        out[key] = _timed_bursts(node, context, [pub], bursts, args.repeats)
    return out


class _Bursts:
    """Publishes ``n`` samples (``publish(k)``, k = 0 … n−1, each giving ``per_sample``
    messages) in bursts, from the subscription callbacks themselves: the next burst goes out
    once half of the previous one has been taken (no queue can overflow, no timer paces it)."""

    def __init__(self, publish, n: int, burst: int, per_sample: int = 1) -> None:
        self.publish, self.n, self.burst, self.per_sample = publish, n, burst, per_sample
        self.got = self.sent = 0

    @property
    def done(self) -> bool:
        return self.got >= self.n * self.per_sample

    def start(self) -> None:
        self.got = self.sent = 0
        self._send()

    def taken(self, _msg=None) -> None:
        self.got += 1
        if self.sent < self.n and self.got >= (self.sent - self.burst // 2) * self.per_sample:
            self._send()

    def _send(self) -> None:
        k, self.sent = self.sent, min(self.sent + self.burst, self.n)
        for j in range(k, self.sent):
            self.publish(j)


def _timed_bursts(node, context, pubs, bursts: _Bursts, repeats: int) -> float:
    """Best rate over ``repeats`` runs of ``bursts`` while the executor spins in its own loop
    until every message is in: messages taken per second."""
    import rclpy

    from rail_adhesion.ros.spin import make_executor, spin_until

    executor = make_executor(context)
    executor.add_node(node)
    deadline = time.monotonic() + 10
    while (any(p.get_subscription_count() < 1 for p in pubs)
           and time.monotonic() < deadline):
        executor.spin_once(timeout_sec=0.05)
    best = 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        bursts.start()
        spin_until(executor, node, lambda: bursts.done, timeout_s=60, period_s=0.002)
        best = max(best, bursts.got / (time.perf_counter() - t0))
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown(context=context)
    return best


def bench_ros_fanout(args, work: Path) -> dict:
    """The ROS engine's topic graph with no work in it, taken as the nodes take it: per
    sample one serialised message on each of the five simulator topics and the creep-force
    topic; raw subscriptions: the recorder's on all six, the estimator's four sensor topics,
    the detector's one; one process, the project's executor and QoS, the executor's own loop.
    Recorded messages per second: what any rclpy implementation of this graph can reach on
    this machine (the rest of the engine's time is the nodes' Python)."""
    from rclpy.serialization import serialize_message

    from rail_adhesion.io import topics
    from rail_adhesion.io.bag import message_class
    from rail_adhesion.ros.qos import qos_profile
    from rail_adhesion.ros.spin import ros_environment

    ros_environment()
    import rclpy

    recorded = [*topics.SIMULATOR_TOPICS, topics.CREEP_FORCES]
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node("bench_fanout", context=context)
    n_samples = max(args.ceiling_messages // len(recorded), 100)
    pairs = []

    def publish(_k: int) -> None:
        for pub, data in pairs:
            pub.publish(data)

    bursts = _Bursts(publish, n_samples, 20, per_sample=len(recorded))
    for t in recorded:
        cls = message_class(t.type_name)
        node.create_subscription(cls, t.name, bursts.taken, qos_profile(t.qos), raw=True)
        if t in topics.SENSOR_TOPICS or t is topics.CREEP_FORCES:
            node.create_subscription(cls, t.name, lambda _m: None, qos_profile(t.qos), raw=True)
        pairs.append((node.create_publisher(cls, t.name, qos_profile(t.qos)),
                      serialize_message(cls())))
    pubs = [pub for pub, _ in pairs]
    rate = _timed_bursts(node, context, pubs, bursts, args.repeats)
    return {"samples": n_samples, "recorded_per_sample": len(recorded),
            "deliveries_per_sample": len(pubs) + len(topics.SENSOR_TOPICS) + 1,
            "messages_per_s": rate}


def bench_ros_engine(args, work: Path) -> dict:
    """The ROS engine (four nodes in one process, then as processes) at max pace: recorded
    messages per second, after start-up (discovery) — in one process the best of
    ``--repeats`` runs, as its ceiling is (the machine's load moves single runs by ±20 %)."""
    from rail_adhesion.io.bag import BagReader
    from rail_adhesion.ros.engine import run_pipeline

    scenario = short_scenario(args.ros_seconds, 500.0, work / "short.yaml")
    out = {}
    runs = []
    for k in range(max(args.repeats, 1)):
        marks: list[tuple[float, float]] = []

        def progress(f, marks=marks):
            marks.append((time.monotonic(), f))

        t0 = time.monotonic()
        summary = run_pipeline(str(scenario), work / f"inproc_{k}", progress=progress)
        t1 = time.monotonic()
        started = next((t for t, f in marks if f > 0.0), t0)
        first_f = next((f for _, f in marks if f > 0.0), 0.0)
        recorded = summary["recorded"]
        runs.append({"samples": summary["samples"], "recorded": recorded, "wall_s": t1 - t0,
                     "messages_per_s": recorded * (1.0 - first_f) / max(t1 - started, 1e-9),
                     "messages_per_s_incl_startup": recorded / (t1 - t0)})
    out["in_process"] = max(runs, key=lambda r: r["messages_per_s"])
    out["in_process"]["runs_messages_per_s"] = [r["messages_per_s"] for r in runs]
    if not args.no_processes:
        t0 = time.monotonic()
        run_pipeline(str(scenario), work / "procs", processes=True)
        wall = time.monotonic() - t0
        counts = BagReader(work / "procs").message_counts
        total = sum(counts.values())
        out["processes"] = {"recorded": total, "wall_s": wall,
                            "messages_per_s_incl_startup": total / wall}
    return out


#: the live runs: label → (estimator's reorder window (None: default), ground truth
#: published, layout: "processes" = a process per node, "composed" = the simulator in its own
#: process, the estimator, detector and recorder in one node container)
LIVE_RUNS = {
    "default_window": (None, True, "processes"),
    "window_0": (0.0, True, "processes"),
    "window_0_no_truth": (0.0, False, "processes"),
    "composed": (None, True, "composed"),
    "composed_window_0_no_truth": (0.0, False, "composed"),
}


def bench_live(args, work: Path) -> dict:
    """Live real time at 1 kHz: sensor-to-estimate latency (the time the estimator published
    /adhesion/creep_forces minus the time the simulator published /train/position with the
    same stamp, both stamped by the middleware) and lost samples, for each of
    :data:`LIVE_RUNS`: the estimator's default reorder window or 0; with the simulator's
    ground-truth topic or without (the topic set of an on-board unit, which has no truth); a
    process per node, or the simulator (standing in for the sensors) alone and the rest in one
    node container (``container``)."""
    from rail_adhesion.ros.spin import ros_environment

    ros_environment()
    scenario = short_scenario(args.live_seconds, 1000.0, work / "live.yaml")
    n_expected = 1 + round(args.live_seconds * 1000.0)
    return {label: _live_once(args, work, scenario, n_expected, label, *run)
            for label, run in LIVE_RUNS.items()}


#: the live benchmark's probe node (a consumer of the simulator's stream)
PROBE = "bench_probe"


def _live_once(args, work: Path, scenario: Path, n_expected: int, label: str,
               window: float | None, truth: bool = True, layout: str = "processes") -> dict:
    """One live run (see :func:`bench_live`)."""
    import numpy as np
    import rclpy
    from rail_adhesion_msgs.msg import CreepForceEstimate, TrackPosition

    from rail_adhesion.io.bag import BagReader
    from rail_adhesion.ros.engine import install_lib
    from rail_adhesion.ros.nodes.recorder import header_stamp_ns
    from rail_adhesion.ros.qos import qos_profile
    from rail_adhesion.ros.stream import StreamReporter

    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node(PROBE, context=context)
    sensor_t: dict[int, float] = {}
    est_t: dict[int, float] = {}

    # the middleware's publication stamps (system clock, one machine): when the simulator
    # published the sample's position, when the estimator published its estimate — so neither
    # the probe's own queueing nor its reception counts. The probe takes the messages itself
    # (raw, with their MessageInfo) every 2 ms instead of running an executor: it stays a
    # small load next to the graph it measures. It reports like a consumer (StreamStatus:
    # topics, counts, matched publishers), and the simulator counts it among its consumers:
    # the stream starts only once the probe's readers have matched, so no participant joins
    # the running graph (which disturbs its reliable links for a few hundred ms).
    topics = ("/train/position", "/adhesion/creep_forces")
    subs = [(node.create_subscription(TrackPosition, topics[0], lambda _m: None,
                                      qos_profile("sensor"), raw=True), sensor_t, topics[0]),
            (node.create_subscription(CreepForceEstimate, topics[1], lambda _m: None,
                                      qos_profile("stream"), raw=True), est_t, topics[1])]
    reporter = StreamReporter(node, PROBE, topics, every=100)
    reporter.publish()
    stop = threading.Event()

    def spin():
        last_report = time.monotonic()
        while not stop.is_set():
            for sub, into, topic in subs:
                with sub.handle:
                    taken = sub.handle.take_message(sub.msg_type, True)
                    while taken is not None:
                        data, info = taken
                        t_ns = header_stamp_ns(data)
                        into.setdefault(t_ns, info["source_timestamp"])
                        reporter.count(topic, t_ns)
                        taken = sub.handle.take_message(sub.msg_type, True)
            if time.monotonic() - last_report > 0.02:  # progress and links, for the pacing
                reporter.heartbeat()
                last_report = time.monotonic()
            time.sleep(0.002)  # the stamps are the publishers': the probe may take late

    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    bag = work / f"live_{label}"
    lib = install_lib()
    est_args = ["-p", f"scenario:={scenario}"]
    if window is not None:
        est_args += ["-p", f"reorder_window_s:={window}"]
    commands = {
        "recorder": ["-p", f"output:={bag}", "-p", f"scenario:={scenario}"],
        "estimator": est_args,
        "detector": ["-p", f"scenario:={scenario}"],
        "simulator": ["-p", f"scenario:={scenario}", "-p", "pace:=realtime",
                      "-p", f"publish_truth:={'true' if truth else 'false'}",
                      "-p", f"consumers:=[estimator,detector,recorder,{PROBE}]"],
    }
    if layout == "composed":  # one process for the three, -p applies to each of them
        commands = {"container": [*commands["recorder"], *est_args],
                    "simulator": commands["simulator"]}
    procs = {name: subprocess.Popen([str(lib / name), "--ros-args", *p],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
             for name, p in commands.items()}
    try:
        procs["recorder" if "recorder" in procs else "container"].wait(
            timeout=120 + 3 * args.live_seconds)
    finally:
        for proc in procs.values():
            if proc.poll() is None:
                proc.terminate()
        for proc in procs.values():
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
        stop.set()
        thread.join()
        node.destroy_node()
        rclpy.shutdown(context=context)
    lat = np.array([est_t[k] - sensor_t[k] for k in est_t if k in sensor_t]) * 1e-6
    counts = BagReader(bag).message_counts if (bag / "metadata.yaml").exists() else {}
    recorded_estimates = counts.get("/adhesion/creep_forces", 0)
    return {
        "samples": n_expected,
        "latency_samples": int(lat.size),
        "latency_ms_p50": float(np.percentile(lat, 50)) if lat.size else math.nan,
        "latency_ms_p99": float(np.percentile(lat, 99)) if lat.size else math.nan,
        "latency_ms_max": float(lat.max()) if lat.size else math.nan,
        "lost_sensor_samples": n_expected - counts.get("/train/position", 0),
        "lost_estimates": n_expected - recorded_estimates,
    }


# -- driver ------------------------------------------------------------------------------------

def bench_stream(args, work: Path) -> dict:
    """The streamed offline engine: command, engine, profile, replay (benchmarks/stream.py)."""
    from benchmarks import stream

    return stream.bench_stream(args, work)


def bench_stream_rss(args, work: Path) -> dict:
    """Peak RSS of the command on a route and on one ten times longer (benchmarks/stream.py)."""
    from benchmarks import stream

    return stream.bench_stream_rss(args, work)


def bench_evaluate_rss(args, work: Path) -> dict:
    """Peak RSS of ``evaluate`` on a route and on one five times longer (benchmarks/stream.py)."""
    from benchmarks import stream

    return stream.bench_evaluate_rss(args, work)


def bench_fleet(args, work: Path) -> dict:
    """A fleet replay batch on one and two workers (benchmarks/stream.py)."""
    from benchmarks import stream

    return stream.bench_fleet(args, work)


def _run_section(name: str, args) -> dict:
    cmd = [sys.executable, "-m", "benchmarks.run", "--section", name, *args.passthrough]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("{")]
    if proc.returncode != 0 or not lines:
        return {"error": (proc.stderr or proc.stdout).strip().splitlines()[-1:]}
    return json.loads(lines[-1])


def _fmt(v, spec=".1f") -> str:
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def print_table(res: dict) -> None:
    from benchmarks import stream

    rows = stream.stream_rows(res, _fmt)
    for section, mode in (("offline", "sampled_data, the default"),
                          ("offline_steady", "steady_state")):
        off = res.get(section, {})
        for key, label in (("cold", "first run in a fresh process"),
                           ("warm", "second run, same process")):
            if key not in off:
                continue
            r = off[key]
            rows.append((f"offline ({mode}), {key}", f"{_fmt(r['rtf']['total'])}x",
                         f"{label}; {off['route_km']:.0f} km at 500 Hz, {off['samples']} "
                         f"samples, full bag, {_fmt(r['seconds']['total'], '.2f')} s"))
            for stage in ("simulator", "estimator", "detector", "recording"):
                rows.append((f"  {stage}", f"{_fmt(r['rtf'][stage])}x",
                             f"{_fmt(r['us_per_sample'][stage])} us/sample, "
                             f"{100 * r['seconds'][stage] / r['seconds']['total']:.0f} %"))
        if "peak_rss_mb" in off:
            rows.append(("  peak RSS (both runs)", f"{off['peak_rss_mb']:.0f} MB", ""))
    est = res.get("estimator", {})
    if "estimator_us" in est:
        rows.append(("estimator: cost per sample", f"{_fmt(est['estimator_us'])} us",
                     f"message path (the node's): {est['updates_per_sample']} scalar updates "
                     "+ 1 predict per sample"))
        if "estimator_batch_us" in est:
            rows.append(("  offline batch path (compiled)",
                         f"{_fmt(est['estimator_batch_us'], '.2f')} us", "same run"))
        rows.append(("  filterpy predict/update, same model", f"{_fmt(est['filterpy_us'])} us",
                     f"estimator / filterpy = {_fmt(est['ratio_estimator_to_filterpy'], '.2f')}"))
        ss = _fmt(est["steady_state_recursion_us"], ".2f")
        rows.append(("  steady-state linear recursion", f"{ss} us",
                     "what a batch steady-state path costs per sample"))
    ceil = res.get("ros_ceiling", {})
    eng = res.get("ros_engine", {})
    if "messages_per_s" in ceil:
        rows.append(("ROS: raw rclpy ceiling (1 pub, 1 sub, Imu)",
                     f"{ceil['messages_per_s']:.0f}/s", f"peak RSS {ceil['peak_rss_mb']:.0f} MB"))
        if "raw_messages_per_s" in ceil:
            rows.append(("  the same with serialised messages",
                         f"{ceil['raw_messages_per_s']:.0f}/s",
                         "what the nodes send and take (for reference; the ratios use the row "
                         "above)"))
    fan = res.get("ros_fanout", {})
    if "messages_per_s" in fan:
        ratio = (fan["messages_per_s"] / ceil["messages_per_s"] if "messages_per_s" in ceil
                 else None)
        rows.append(("ROS: the engine's topic graph, no work", f"{fan['messages_per_s']:.0f}/s",
                     f"{_fmt(ratio, '.2f')} of ceiling: {fan['recorded_per_sample']} recorded, "
                     f"{fan['deliveries_per_sample']} deliveries per sample (upper bound)"))
    if "in_process" in eng:
        ip = eng["in_process"]
        ratio = ip["messages_per_s"] / ceil["messages_per_s"] if "messages_per_s" in ceil else None
        spread = ip.get("runs_messages_per_s", [])
        runs = (f" (best of {len(spread)}: {min(spread):.0f}–{max(spread):.0f}/s)"
                if len(spread) > 1 else "")
        rows.append(("ROS engine, one process: recorded msgs", f"{ip['messages_per_s']:.0f}/s",
                     f"{_fmt(ratio, '.2f')} of ceiling{runs}; peak RSS "
                     f"{eng['peak_rss_mb']:.0f} MB"))
        if "processes" in eng:
            pr = eng["processes"]
            ratio = (pr["messages_per_s_incl_startup"] / ceil["messages_per_s"]
                     if "messages_per_s" in ceil else None)
            rows.append(("ROS engine, processes (incl. start-up)",
                         f"{pr['messages_per_s_incl_startup']:.0f}/s",
                         f"{_fmt(ratio, '.2f')} of ceiling; largest process "
                         f"{eng['peak_rss_children_mb']:.0f} MB"))
    live = res.get("live", {})
    for label in LIVE_RUNS:
        if label in live:
            lv = live[label]
            rows.append((f"live 1 kHz ({label.replace('_', ' ')}): latency p50/p99",
                         f"{_fmt(lv['latency_ms_p50'], '.2f')}/{_fmt(lv['latency_ms_p99'], '.2f')}"
                         " ms", f"max {_fmt(lv['latency_ms_max'], '.1f')} ms, lost samples "
                         f"{lv['lost_sensor_samples']}, lost estimates {lv['lost_estimates']}"))
    if "peak_rss_children_mb" in live:
        rows.append(("  live: largest node process", f"{live['peak_rss_children_mb']:.0f} MB", ""))
    for name, r in res.items():
        if "error" in r:
            rows.append((f"{name}: FAILED", "", " ".join(r["error"])[:100]))
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    print(f"| {'measure'.ljust(w0)} | {'value'.ljust(w1)} | notes")
    print(f"| {'-' * w0} | {'-' * w1} | -----")
    for a, b, c in rows:
        print(f"| {a.ljust(w0)} | {b.ljust(w1)} | {c}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--only", nargs="+", choices=SECTIONS, default=list(SECTIONS))
    p.add_argument("--quick", action="store_true", help="shorter routes and runs")
    p.add_argument("--repeats", type=int, default=None,
                   help="best of N (default 3; the offline sections run cold and warm)")
    p.add_argument("--route-km", type=float, default=None, help="offline route (default 10)")
    p.add_argument("--json", type=Path, default=None, help="also write the results here")
    p.add_argument("--no-processes", action="store_true", help="skip the multi-process run")
    p.add_argument("--section", choices=SECTIONS, help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    args.route_km = args.route_km or (2.0 if args.quick else 10.0)
    args.estimator_samples = 5000 if args.quick else 20000
    args.ceiling_messages = 10000 if args.quick else 30000
    args.ros_seconds = 4.0 if args.quick else 10.0
    args.live_seconds = 5.0 if args.quick else 10.0
    if args.section:
        if args.repeats is None:
            args.repeats = 1 if args.section.startswith("offline") else 3
        with tempfile.TemporaryDirectory(prefix="rail_bench_") as tmp:
            result = globals()[f"bench_{args.section}"](args, Path(tmp))
        result.update(_peak_rss_mb())
        print(json.dumps(result))
        return 0
    args.passthrough = ["--route-km", str(args.route_km)]
    args.passthrough += ["--quick"] if args.quick else []
    args.passthrough += ["--no-processes"] if args.no_processes else []
    args.passthrough += ["--repeats", str(args.repeats)] if args.repeats else []
    results = {}
    print(f"machine: {os.cpu_count()} CPUs, {_cpu_model()}; python {sys.version.split()[0]}",
          flush=True)
    for name in args.only:
        t0 = time.monotonic()
        results[name] = _run_section(name, args)
        print(f"  {name}: {time.monotonic() - t0:.0f} s", file=sys.stderr, flush=True)
    print_table(results)
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    return 0


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


if __name__ == "__main__":
    sys.exit(main())
