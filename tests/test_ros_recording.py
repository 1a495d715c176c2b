"""What the ROS engine's bag holds besides the pipeline's own topics: /train/fix beside
/train/position, and /diagnostics with identifier keys — read with an independent reader."""

from __future__ import annotations

import subprocess
import textwrap

import pytest
from conftest import INSTALL_LIB

pytestmark = pytest.mark.ros

SHORT = textwrap.dedent("""\
    name: ros_fix_check
    seed: 5
    speed_mps: 25.0
    track:
      geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
      sections:
        - {kind: straight, length_m: 60}
      irregularity: {kind: none}
    adhesion: {default: dry}
    sensors: {rate_hz: 100, noise_scale: 1.0}
    """)


def test_ros_run_records_fix_and_diagnostics(tmp_path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    scenario = tmp_path / "s.yaml"
    scenario.write_text(SHORT)
    out = tmp_path / "bag"
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "run", str(scenario),
                             "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    with AnyReader([out], default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        conns = {c.topic: c for c in reader.connections}
        counts = {c.topic: c.msgcount for c in reader.connections}

        def read(topic):
            c = conns[topic]
            return [reader.deserialize(raw, c.msgtype) for _, _, raw in reader.messages([c])]

        fixes, positions, diagnostics = (read("/train/fix"), read("/train/position"),
                                         read("/diagnostics"))
    assert counts["/train/fix"] == counts["/train/position"] == 1 + round(60 / 25 * 100)
    assert [(f.latitude, f.longitude) for f in fixes] == [
        (p.latitude_deg, p.longitude_deg) for p in positions]
    names = {s.name for a in diagnostics for s in a.status}
    assert {"rail_adhesion/simulator", "rail_adhesion/estimator"} <= names
    keys = {v.key for a in diagnostics for s in a.status for v in s.values}
    assert keys and not [k for k in keys if " " in k], keys
