"""The node executables are installed where `ros2 run` looks, and each joins a real graph."""

from __future__ import annotations

import os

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


@pytest.mark.parametrize("name", NODE_EXECUTABLES)
def test_node_joins_graph_and_stops_cleanly(ros_graph, node_process, name):
    observer = ros_graph.node(f"observer_{name}")
    proc = node_process(name)
    joined = ros_graph.wait_for_node(observer, name, timeout_s=30.0)
    code, output = proc.stop()
    assert joined, f"{name} never appeared in the graph; output:\n{output}"
    assert code == 0, f"{name} exited {code}; output:\n{output}"
