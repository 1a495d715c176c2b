"""Shared plumbing of the node executables: environment, init, spin and clean shutdown."""

from __future__ import annotations

import os
import signal
import sys
from collections.abc import Callable, Sequence


def ros_environment() -> None:
    """Keep DDS discovery on this machine unless the caller chose otherwise.

    Kilted ignores ROS_LOCALHOST_ONLY; ROS_AUTOMATIC_DISCOVERY_RANGE is read by rcl at init, so it
    must be in the environment before rclpy.init().
    """
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")


def spin_node(make_node: Callable[[], object], args: Sequence[str] | None = None) -> int:
    """Init rclpy, build the node, spin until SIGINT/SIGTERM or until the node asks to stop.

    A node may set ``node.done = True`` to end the spin (e.g. the simulator at the end of the
    route). Returns the process exit code.
    """
    ros_environment()
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    argv = list(sys.argv if args is None else args)
    context = rclpy.Context()
    rclpy.init(args=argv, context=context)
    stop = {"requested": False}

    def request_stop(signum, frame):
        stop["requested"] = True

    signal.signal(signal.SIGTERM, request_stop)
    signal.signal(signal.SIGINT, request_stop)
    executor = SingleThreadedExecutor(context=context)
    node = None
    try:
        node = make_node(context)
        executor.add_node(node)
        while rclpy.ok(context=context) and not stop["requested"]:
            executor.spin_once(timeout_sec=0.1)
            if getattr(node, "done", False):
                break
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            executor.remove_node(node)
            node.destroy_node()
        executor.shutdown()
        if context.ok():
            rclpy.shutdown(context=context)
    return 0
