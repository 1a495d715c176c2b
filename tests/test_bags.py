"""The recorded runs shipped in bags/ open with an independent reader and replay as recorded.

If the estimator or the detector changes, re-record them with scripts/make_bags.sh: the replay
test below then holds again (it checks that replaying the bag reproduces its estimates).
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import INSTALL_LIB, REPO_ROOT

from rail_adhesion.io.bag import BagReader, read_run_info

pytestmark = pytest.mark.ros

BAGS = sorted(p for p in (REPO_ROOT / "bags").iterdir() if (p / "metadata.yaml").is_file())


def test_there_are_two_shipped_bags():
    assert [p.name for p in BAGS] == ["dry_curve", "low_patch"]


@pytest.mark.parametrize("bag", BAGS, ids=lambda p: p.name)
def test_shipped_bag_opens_with_rosbags_and_carries_its_scenario(bag: Path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    n = counts["/wheelset/imu"]
    assert n > 1000
    for topic in ("/bogie/imu", "/suspension/deflection", "/train/position",
                  "/sim/ground_truth", "/adhesion/creep_forces"):
        assert counts[topic] == n, topic
    assert read_run_info(bag)["scenario_name"] == bag.name


def test_replaying_a_shipped_bag_reproduces_its_estimates(tmp_path):
    bag = REPO_ROOT / "bags" / "dry_curve"
    out = tmp_path / "replayed"
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "replay", str(bag),
                             "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]

    def forces(path):
        return np.array([(m.lateral_force_n, m.yaw_moment_nm) for _, _, m in
                         BagReader(path).messages(["/adhesion/creep_forces"])])

    replayed, recorded = forces(out), forces(bag)
    assert replayed.shape == recorded.shape
    scale = np.abs(recorded).max(axis=0)
    assert np.max(np.abs(replayed - recorded) / scale) <= 1e-9
