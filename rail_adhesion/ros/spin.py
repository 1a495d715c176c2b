"""Running nodes: the ROS environment, the executor, spinning until a condition, and the
entry point of a node executable (init, build, spin, close on every exit path).

Imported by the ROS engine, which the offline path imports too: rclpy is imported by the
functions that start it (≈ 0.23 s), not with this module.
"""

from __future__ import annotations

import gc
import os
import signal
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path


def ros_environment() -> None:
    """Keep DDS discovery on this machine unless the caller chose otherwise.

    Kilted ignores ROS_LOCALHOST_ONLY; ROS_AUTOMATIC_DISCOVERY_RANGE is read by rcl at init, so it
    must be in the environment before rclpy.init().
    """
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")


def apply_niceness(node) -> None:
    """Lower this process's priority by the node's ``niceness`` parameter, if it has one
    (:data:`rail_adhesion.ros.params.NICENESS_PARAMETER`); raises ValueError outside 0..19."""
    if not node.has_parameter("niceness"):
        return
    value = node.get_parameter("niceness").value
    if not isinstance(value, int) or isinstance(value, bool) or not 0 <= value <= 19:
        raise ValueError(f"parameter niceness: an integer in 0..19 (got {value!r})")
    if value:
        os.nice(value)


def make_executor(context):
    """The fastest executor rclpy offers here (EventsExecutor), else the single-threaded one."""
    try:
        from rclpy.experimental import EventsExecutor

        return EventsExecutor(context=context)
    except Exception:  # pragma: no cover - depends on the rclpy build
        from rclpy.executors import SingleThreadedExecutor

        return SingleThreadedExecutor(context=context)


def spin_until(executor, node, done: Callable[[], bool], timeout_s: float | None = None,
               period_s: float = 0.05) -> bool:
    """Spin ``executor`` in its own loop until ``done()`` (checked by a timer on ``node`` every
    ``period_s``) or the timeout; True if ``done()`` was met.

    The executor's own loop, not ``spin_once`` calls from Python: the EventsExecutor then
    dispatches every message in C++, which leaves only the callbacks themselves in Python (a
    ``spin_once`` round trip costs a few µs per message, at eleven deliveries per sample).
    ``done()`` must not raise; Python signal handlers run at the latest at its next check.
    """
    from rclpy.task import Future

    finished = Future()
    deadline = None if timeout_s is None else time.monotonic() + timeout_s

    def check() -> None:
        if finished.done():
            return
        if done():
            finished.set_result(True)
        elif deadline is not None and time.monotonic() > deadline:
            finished.set_result(False)

    timer = node.create_timer(period_s, check)
    try:
        check()
        while not finished.done() and node.context.ok():
            # returns as soon as the check completes the future (the experimental
            # EventsExecutor never returns without a timeout, so a long finite one)
            executor.spin_until_future_complete(finished, timeout_sec=3600.0)
    finally:
        node.destroy_timer(timer)
    return bool(finished.done() and finished.result())


def spin_nodes(context, nodes: Sequence, until: Callable[[], bool] | None = None,
               timeout_s: float | None = None) -> bool:
    """Spin ``nodes`` on one executor until ``until()`` (or every node's ``done``), a signal,
    or the timeout. Returns True if the stop condition was met."""
    import rclpy

    executor = make_executor(context)
    for node in nodes:
        executor.add_node(node)
    stop = {"signal": False}

    def on_signal(signum, frame):
        stop["signal"] = True

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    reached = {"done": False}
    done = until or (lambda: all(getattr(n, "done", False) for n in nodes))

    def finished() -> bool:
        if stop["signal"] or not rclpy.ok(context=context):
            return True
        reached["done"] = bool(done())
        return reached["done"]

    try:
        spin_until(executor, nodes[0], finished, timeout_s)
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        for node in nodes:
            executor.remove_node(node)
        executor.shutdown()
    return reached["done"]


def spin_node(node_class: Callable, args: Sequence[str] | None = None) -> int:
    """Entry point of a node executable: init, build the node (``node_class(context)``), spin
    until SIGINT/SIGTERM or until the node sets ``done``; ``node.close()`` runs on every exit
    path."""

    def build(context, nodes: list) -> None:
        nodes.append(node_class(context))
        apply_niceness(nodes[0])  # the node's own process only

    return run_nodes(build, args)


def run_nodes(build: Callable, args: Sequence[str] | None = None) -> int:
    """Init rclpy with ``args`` (default ``sys.argv``); ``build(context, nodes)`` appends the
    nodes it makes to ``nodes`` and returns the stop condition (None: every node's
    ``done``); spin them on one executor until it holds or SIGINT/SIGTERM. Each node's
    ``close()`` runs on every exit path, in reverse order. A ValueError from ``build``
    (invalid parameter or configuration) is reported in one line, exit code 2."""
    ros_environment()
    import rclpy

    argv = list(sys.argv if args is None else args)
    context = rclpy.Context()
    rclpy.init(args=argv, context=context)
    nodes: list = []
    # a signal during the set-up is noted and acted on once it is done: raised as
    # KeyboardInterrupt it could land in a ctypes callback (numba loading compiled code),
    # which swallows it, and the node would then run on
    stopped = {"signal": False}

    def on_signal(signum, frame):
        stopped["signal"] = True

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        try:
            until = build(context, nodes)
        except ValueError as exc:  # invalid parameter or configuration: say why, exit 2
            print(f"{Path(argv[0]).name}: {exc}", file=sys.stderr)
            return 2
        # what the set-up allocated (configs, tracks, models, imports) will live as long as
        # the nodes: keep it out of the cyclic collector, whose full passes over it would
        # otherwise pause the stream now and then (no collection first: the producers may
        # already be sending)
        gc.freeze()
        # "ready" per node: for the operator, and the process's first log line costs ≈ 10 ms
        # (the logging's own set-up) — here, not at a node's first event mid-stream
        for node in nodes:
            node.get_logger().info("ready")
        if not stopped["signal"]:
            done = until or (lambda: all(getattr(n, "done", False) for n in nodes))
            spin_nodes(context, nodes, lambda: stopped["signal"] or done())
    except KeyboardInterrupt:
        pass
    finally:
        # closing (the recorder's bag: summary, metadata.yaml) under this process's own
        # handlers: a signal meanwhile must not cut it short with a KeyboardInterrupt
        for node in reversed(nodes):
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        if context.ok():
            rclpy.shutdown(context=context)
        for s, handler in previous.items():
            signal.signal(s, handler)
    return 0
