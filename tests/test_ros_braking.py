"""A run with a speed profile on a real ROS 2 graph: the estimator node reads the tachometer,
the reference speed and the demand, and the longitudinal channel it publishes, and the
detector's outputs, are the offline engine's."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest
from test_ros_pipeline import _detections, _estimates

from rail_adhesion.io.bag import BagReader

pytestmark = pytest.mark.ros

# 500 m at 200 Hz: coasting at 25 m/s (the reference bias learnt), then 1.0 m/s² to 15 m/s
# through a Low patch (WSP), on a straight
SCENARIO = textwrap.dedent("""\
    name: short_brake_low
    seed: 5
    speed_profile:
      - {chainage_m: 0, speed_mps: 25}
      - {chainage_m: 150, speed_mps: 25}
      - {chainage_m: 350, speed_mps: 15}
    track:
      geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
      sections:
        - {kind: straight, length_m: 420}
      irregularity: {kind: psd, level: low}
    adhesion:
      default: dry
      patches:
        - {start_m: 220, end_m: 300, condition: low}
    sensors: {rate_hz: 200, noise_scale: 1.0}
    """)


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    from rail_adhesion.pipeline.engine import run_offline
    from rail_adhesion.pipeline.recording import record_pipeline
    from rail_adhesion.ros.engine import run_pipeline
    from rail_adhesion.scenario.loader import load_scenario

    path = tmp_path_factory.mktemp("scenario") / "short_brake_low.yaml"
    path.write_text(SCENARIO)
    offline = tmp_path_factory.mktemp("offline") / "bag"
    record_pipeline(offline, run_offline(load_scenario(path)))
    ros = tmp_path_factory.mktemp("ros") / "bag"
    run_pipeline(str(path), ros, timeout_s=600)
    return ros, offline


def test_longitudinal_channel_on_the_ros_graph_equals_offline(bags):
    ros_bag, offline_bag = bags
    ros, offline = _estimates(ros_bag), _estimates(offline_bag)
    assert ros.shape == offline.shape
    counts = BagReader(ros_bag).message_counts
    assert counts["/adhesion/creep_forces"] == counts["/wheelset/tacho"] == ros.shape[0]
    np.testing.assert_array_equal(ros, offline)
    assert np.isfinite(ros[:, 12]).mean() > 0.5  # the force is estimated once moving
    assert (ros[:, 15] == 1.0).any()  # WSP acted in the patch
    (ros_states, ros_events), (off_states, off_events) = _detections(ros_bag), _detections(
        offline_bag)
    np.testing.assert_allclose(ros_states, off_states, rtol=1e-6, atol=1e-9)
    assert ros_events == off_events
