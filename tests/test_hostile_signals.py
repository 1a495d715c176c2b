"""Fault injection, family 5: signals to a running ``rail-adhesion`` (docs/reliability.md).

SIGINT or SIGTERM to ``run`` (offline engine, ROS engine in one process, ROS engine with a
process per node) and to ``replay`` must leave a complete bag that an independent reader
(``rosbags``) opens, with one line on stderr and no traceback. SIGKILL of one node process of
``run --processes`` must end the run within a stated time (:data:`END_WITHIN_S`), naming the
lost node, and still leave a complete bag (the others are interrupted cleanly).
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
from conftest import INSTALL_LIB

pytestmark = pytest.mark.ros

CLI = str(INSTALL_LIB / "rail-adhesion")
REPO = Path(__file__).resolve().parents[1]
SCENARIO = REPO / "config" / "scenarios" / "default.yaml"
BAG = REPO / "bags" / "dry_curve"
END_WITHIN_S = 60.0  # after the signal (docs/reliability.md): the bag closed, the run over
START_LIMIT_S = 180.0


def _start(args: list[str]) -> subprocess.Popen:
    return subprocess.Popen([CLI, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)


def _wait_for_recording(proc: subprocess.Popen, out: Path) -> None:
    """Until the bag's MCAP file has grown past its first chunk (the run is under way)."""
    deadline = time.monotonic() + START_LIMIT_S
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        files = list(out.glob("*.mcap")) if out.is_dir() else []
        if files and files[0].stat().st_size > 300_000:
            return
        time.sleep(0.2)
    pytest.fail("the run did not start recording in time")


def _finish(proc: subprocess.Popen, out: Path | None = None) -> tuple[int, str, str]:
    try:
        stdout, stderr = proc.communicate(timeout=END_WITHIN_S)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        if out is not None:  # the node processes of --processes run in sessions of their own
            subprocess.run(["pkill", "-9", "-f", str(out)], check=False)
        proc.communicate()
        pytest.fail(f"still running {END_WITHIN_S:.0f} s after the signal (a hang)")
    return proc.returncode, stdout, stderr


def _assert_complete_bag(out: Path) -> int:
    from rosbags.rosbag2 import Reader

    assert (out / "metadata.yaml").is_file()
    with Reader(out) as reader:  # independent reader: metadata.yaml and the MCAP summary
        return reader.message_count


RUNS = {
    "run_offline": ["run", str(SCENARIO), "--engine", "offline"],
    "run_ros": ["run", str(SCENARIO), "--engine", "ros"],
    "run_ros_processes": ["run", str(SCENARIO), "--engine", "ros", "--processes"],
    "replay": ["replay", str(BAG)],
}


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("verb", sorted(RUNS))
def test_interrupt_leaves_a_complete_bag(tmp_path, verb, sig):
    out = tmp_path / "out"
    proc = _start([*RUNS[verb], "--out", str(out)])
    if verb == "run_offline":
        time.sleep(3.0)  # in simulation or recording: either way a complete bag
    else:
        _wait_for_recording(proc, out)
    proc.send_signal(sig)
    code, stdout, stderr = _finish(proc, out)
    assert "Traceback" not in stderr
    finished = "simulated in" in stdout or "replayed" in stdout
    if code == 0 or (code == -sig and finished):  # it had finished on its own (a signal
        _assert_complete_bag(out)  # after its work, at exit, takes its default action)
        return
    assert code == 130, stderr[-2000:]
    last = stderr.strip().splitlines()[-1]
    if last.endswith("interrupted while starting (nothing written)"):
        assert not out.exists()  # before any work: nothing to complete
        return
    if last.endswith("interrupted (nothing written)"):  # before the first record (a loaded
        assert not any(out.iterdir())  # machine's start-up outlasts the 3 s): nothing to complete
        return
    assert last.endswith("interrupted")
    _assert_complete_bag(out)


def _children(pid: int) -> dict[str, int]:
    """The node processes of a ``run --processes`` (name → pid)."""
    found = {}
    for task in Path(f"/proc/{pid}/task").iterdir():
        for child in (task / "children").read_text().split():
            cmdline = Path(f"/proc/{child}/cmdline").read_bytes().split(b"\0")
            for arg in cmdline[:2]:  # the interpreter, then the node's script
                found[Path(arg.decode()).name] = int(child)
    return found


@pytest.mark.parametrize("node", ["simulator", "estimator", "detector"])
def test_sigkill_of_a_node_ends_the_run_and_names_it(tmp_path, node):
    out = tmp_path / "out"
    proc = _start([*RUNS["run_ros_processes"], "--out", str(out)])
    _wait_for_recording(proc, out)
    os.kill(_children(proc.pid)[node], signal.SIGKILL)
    code, _, stderr = _finish(proc)
    assert "Traceback" not in stderr
    assert code == 1, stderr[-2000:]
    assert f"{node} exited with code -9" in stderr.strip().splitlines()[-1]
    _assert_complete_bag(out)  # the recorder was interrupted cleanly: what it had is kept


def test_finalizer_failure_is_one_line_while_running_and_quiet_after():
    """An object left half-built by an interrupt fails in its finalizer: one line (no
    traceback) while the verb runs, nothing once it has ended."""
    import io
    import sys

    from rail_adhesion.cli import main as cli_main

    class HalfBuilt:
        def __del__(self):
            raise AttributeError("no attribute '_ptr'")

    before, err = sys.unraisablehook, io.StringIO()
    real_stderr, sys.stderr = sys.stderr, err
    try:
        ended = cli_main._quiet_finalizers("replay")
        HalfBuilt()  # collected at once: its finalizer's exception is unraisable
        running = err.getvalue()
        ended.set()
        HalfBuilt()
    finally:
        sys.stderr, sys.unraisablehook = real_stderr, before
    assert running.count("\n") == 1 and "Traceback" not in running
    assert "AttributeError: no attribute '_ptr'" in running
    assert err.getvalue() == running  # nothing more after the end
