"""`replay --topics`: a subset of a bag's topics (docs/reliability.md "Numbers at the boundary",
docs/interface.md).

The estimator needs the odometry (/train/position: chainage and speed for every stamp's track
look-up) and at least one measurement topic. A subset without them is refused in one line
naming what is needed (exit 2, nothing written); a subset with them runs on either engine,
ends, and gives one estimate per odometry stamp, the left-out sensors named in a note.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from conftest import INSTALL_LIB

from rail_adhesion.cli.main import main
from rail_adhesion.io.bag import BagReader

REPO = Path(__file__).resolve().parents[1]
BAG = REPO / "bags" / "dry_curve"
POSITION, WHEELSET, BOGIE, SUSPENSION = ("/train/position", "/wheelset/imu", "/bogie/imu",
                                         "/suspension/deflection")
LIMIT_S = 300  # a case that takes longer is a hang


def _cli(capsys, *argv) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("engine", ["ros", "offline"])
@pytest.mark.parametrize("subset", [
    [WHEELSET, BOGIE, SUSPENSION],  # no odometry: no stamp can be placed on the track
    [POSITION],  # odometry alone: nothing to estimate from
    [POSITION, "/sim/ground_truth"],
], ids=["no_position", "position_only", "no_measurement"])
def test_a_subset_without_the_estimators_inputs_is_refused(tmp_path, capsys, engine, subset):
    out = tmp_path / "out"
    code, stdout, err = _cli(capsys, "replay", BAG, "--out", out, "--engine", engine,
                             "--topics", *subset)
    assert code == 2, err[-600:]
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and len(lines[0]) <= 300 and "Traceback" not in err
    assert f"needs {POSITION} and at least one of {WHEELSET}, {BOGIE}, {SUSPENSION}" in lines[0]
    assert not out.exists() and not stdout


def _assert_replayed(out: Path, subset: list[str]) -> None:
    source = BagReader(BAG).message_counts
    counts = BagReader(out).message_counts
    for topic in subset:  # each replayed whole
        assert counts[topic] == source[topic], topic
    assert not {BOGIE, "/sim/ground_truth"} & set(counts)  # left out: not replayed
    # one estimate per odometry stamp, as from the whole bag (every stamp has its position)
    assert counts["/adhesion/creep_forces"] == source[POSITION]
    assert counts["/adhesion/state"] > 0


SUBSET = [POSITION, WHEELSET, SUSPENSION]  # without the bogie IMU


@pytest.mark.ros
def test_a_subset_the_estimator_can_run_on_replays_through_the_ros_graph(tmp_path):
    out = tmp_path / "out"
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "replay", str(BAG), "--out",
                             str(out), "--topics", *SUBSET], capture_output=True, text=True,
                            timeout=LIMIT_S)
    assert result.returncode == 0, result.stderr[-2000:]
    assert f"note: without {BOGIE}" in result.stderr
    assert "Traceback" not in result.stderr
    _assert_replayed(out, SUBSET)


def test_a_subset_the_estimator_can_run_on_replays_offline(tmp_path, capsys):
    out = tmp_path / "out"
    code, _, err = _cli(capsys, "replay", BAG, "--out", out, "--engine", "offline",
                        "--topics", *SUBSET)
    assert code == 0, err[-2000:]
    assert f"note: without {BOGIE}" in err
    _assert_replayed(out, SUBSET)
