"""The node executables are installed where `ros2 run` looks, and each joins a real graph."""

from __future__ import annotations

import os
import subprocess
import time

import pytest
from conftest import INSTALL_LIB, NODE_EXECUTABLES

pytestmark = pytest.mark.ros


@pytest.mark.parametrize("name", (*NODE_EXECUTABLES, "rail-adhesion"))
def test_executable_installed(name):
    path = INSTALL_LIB / name
    assert path.is_file(), f"{path} missing: run make setup"
    assert os.access(path, os.X_OK)
    first_line = path.read_text().splitlines()[0]
    assert first_line.startswith("#!") and ".venv" in first_line


@pytest.fixture
def small_bag(tmp_path):
    from sensor_msgs.msg import Imu

    from rail_adhesion.io.bag import BagWriter

    with BagWriter(tmp_path / "small") as bag:
        bag.write_message("/wheelset/imu", 1_000_000, Imu())
    return tmp_path / "small"


def _args(name, tmp_path, small_bag):
    if name in ("recorder", "container"):  # the container hosts a recorder by default
        return ["--ros-args", "-p", f"output:={tmp_path / 'rec'}"]
    if name == "replay":
        return ["--ros-args", "-p", f"bag:={small_bag}"]
    return []


@pytest.mark.parametrize("name", NODE_EXECUTABLES)
def test_node_joins_graph_and_stops_cleanly(ros_graph, node_process, tmp_path, small_bag, name):
    observer = ros_graph.node(f"observer_{name}")
    proc = node_process(name, *_args(name, tmp_path, small_bag))
    joined = ros_graph.wait_for_node(observer, name, timeout_s=30.0)
    code, output = proc.stop()
    assert joined, f"{name} never appeared in the graph; output:\n{output}"
    assert code == 0, f"{name} exited {code}; output:\n{output}"


@pytest.mark.parametrize(
    "name, args, needle",
    [
        ("recorder", [], "output"),
        ("replay", ["-p", "bag:=/nonexistent/bag"], "no such bag"),
        ("simulator", ["-p", "pace:=warp"], "pace"),
        ("simulator", ["-p", "scenario:=/nonexistent.yaml"], "nonexistent"),
        ("estimator", ["-p", "mode:=fastest"], "mode"),
        ("detector", ["-p", "window_length_m:=-3.0"], "window_length_m"),
        ("detector", ["-p", "niceness:=25"], "niceness"),
        ("container", ["-p", "nodes:=[estimator,planner]"], "nodes"),
    ],
)
def test_invalid_parameters_refused_with_reason(name, args, needle):
    result = subprocess.run([str(INSTALL_LIB / name), "--ros-args", *args], capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    assert needle in result.stderr
    assert "Traceback" not in result.stderr


def _nice(pid: int) -> int:
    """The nice value of a running process (field 19 of /proc/<pid>/stat)."""
    stat = open(f"/proc/{pid}/stat").read()
    return int(stat[stat.rindex(")") + 2:].split()[16])


@pytest.mark.parametrize("name, niceness", [("detector", None), ("recorder", 3),
                                            ("estimator", None)])
def test_nodes_off_the_latency_path_lower_their_priority(ros_graph, node_process, tmp_path,
                                                        small_bag, name, niceness):
    """The recorder and the detector run at their ``niceness`` parameter (default 10) above
    the nice value they were started with; the estimator keeps it."""
    args = _args(name, tmp_path, small_bag) or ["--ros-args"]
    if niceness is not None:
        args += ["-p", f"niceness:={niceness}"]
    observer = ros_graph.node(f"observer_nice_{name}")
    proc = node_process(name, *args)
    joined = ros_graph.wait_for_node(observer, name, timeout_s=30.0)
    # nice values saturate at 19 (a suite run under nice already has some)
    expected = min(19, _nice(os.getpid()) + {"detector": 10, "recorder": niceness,
                                             "estimator": 0}[name])
    # the priority changes once the node is set up (it joins the graph before): wait for it
    deadline = time.monotonic() + (10.0 if expected != _nice(os.getpid()) else 2.0)
    nice = None
    while time.monotonic() < deadline and proc.process.poll() is None:
        nice = _nice(proc.process.pid)
        if nice != _nice(os.getpid()):
            break
        time.sleep(0.1)
    code, output = proc.stop()
    assert joined and code == 0, output
    assert nice == expected


@pytest.mark.parametrize("name", ("simulator", "estimator", "detector", "recorder", "replay"))
def test_node_starts_with_its_own_params_file(ros_graph, node_process, tmp_path, small_bag,
                                              name):
    """`--params-file config/<node>.yaml`: rcl's parser reads the file (null as "null")."""
    from conftest import REPO_ROOT

    observer = ros_graph.node(f"observer_file_{name}")
    extra = _args(name, tmp_path, small_bag)[1:]  # the required values the file leaves empty
    proc = node_process(name, "--ros-args", "--params-file",
                        str(REPO_ROOT / "config" / f"{name}.yaml"), *extra)
    joined = ros_graph.wait_for_node(observer, name, timeout_s=30.0)
    code, output = proc.stop()
    assert joined, f"{name} never appeared in the graph; output:\n{output}"
    assert code == 0, f"{name} exited {code}; output:\n{output}"
