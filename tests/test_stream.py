"""The offline engine in parts (pipeline/stream.py) against the whole-run engine: the same
numbers bit for bit, whatever the part size; the summary from what the run accumulated equals
the one read back from the bag."""

from __future__ import annotations

import itertools
import textwrap
from dataclasses import fields

import numpy as np
import pytest

from rail_adhesion.detection.detector import PartDetector, detect_batch
from rail_adhesion.pipeline.engine import EstimateRecord, detect, estimate, run_offline, simulate
from rail_adhesion.pipeline.stream import run_stream
from rail_adhesion.reporting.summary import print_run_summary, print_summary
from rail_adhesion.scenario.loader import load_scenario

# a curve, its transitions, a low patch and a wet patch: every stage has something to do
ROUTE = textwrap.dedent("""\
    name: stream_route
    seed: 7
    speed_mps: 30.0
    track:
      geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
      sections:
        - {kind: straight, length_m: 650}
        - {kind: transition, length_m: 80}
        - {kind: curve, length_m: 300, radius_m: 800, cant_mm: 120, direction: right}
        - {kind: transition, length_m: 80}
        - {kind: straight, length_m: 200}
      irregularity: {kind: psd, level: low}
    adhesion:
      default: dry
      patches:
        - {start_m: 420, end_m: 520, condition: low}
        - {start_m: 800, end_m: 900, condition: wet}
    sensors: {rate_hz: 500, noise_scale: 1.0}
    """)

COLUMNS = ("t_ns", "chainage_m", "lateral_force_n", "yaw_moment_nm", "force_covariance",
           "creepage_lateral", "creepage_longitudinal_left", "state", "state_variance", "nis",
           "nis_dof", "response_log_likelihood", "response_nis", "calibrated")


@pytest.fixture(scope="module")
def route(tmp_path_factory):
    path = tmp_path_factory.mktemp("stream") / "route.yaml"
    path.write_text(ROUTE)
    return path


@pytest.fixture(scope="module")
def whole(route):
    return run_offline(load_scenario(route))


def _stream_parts(route, part_samples, **kwargs):
    parts = []
    result = run_stream(load_scenario(route), None, part_samples=part_samples,
                        on_part=lambda _sim, record: parts.append(record), **kwargs)
    return result, parts


def _assert_same_estimates(reference: EstimateRecord, parts: list, skip=()) -> None:
    for name in COLUMNS:
        if name in skip:
            continue
        a = getattr(reference, name)
        b = np.concatenate([getattr(p, name) for p in parts])
        assert a.shape == b.shape, name
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name


@pytest.mark.parametrize("part_samples", [997, 4096])
def test_a_route_in_parts_equals_the_whole_run(route, whole, part_samples):
    # 997: parts that split the simulator's chunks, the detector's bins and the auto-zero's
    # zones anywhere; the whole run is the reference engine (run_offline)
    result, parts = _stream_parts(route, part_samples)
    assert not result.message_path
    assert len(parts) == -(-len(whole.simulation.truth) // part_samples)
    _assert_same_estimates(whole.estimates, parts)
    assert repr(result.detections) == repr(whole.detections)
    assert result.events  # the low patch is found, so the comparison covers events
    assert result.samples == result.estimates == len(whole.simulation.truth)


def test_the_message_path_in_parts_equals_the_whole_run(route):
    # the estimator node's path over the whole run is the reference here (its response bank
    # steps sample by sample, the batch path's in vectorised products: ≤ 1e-9 apart)
    scenario = load_scenario(route)
    sim = simulate(scenario)
    reference = estimate(sim, batch=False)
    result, parts = _stream_parts(route, 1500, batch=False)
    assert result.message_path
    _assert_same_estimates(reference, parts)
    assert repr(result.detections) == repr(detect(sim, reference))


def test_summary_from_the_stream_equals_the_one_read_from_the_bag(route, tmp_path, capsys):
    bag = tmp_path / "bag"
    result = run_stream(load_scenario(route), bag, part_samples=2500)
    print_run_summary(bag, result)
    streamed = capsys.readouterr().out
    print_summary(bag)
    assert streamed == capsys.readouterr().out
    assert "estimate RMS error on curve" in streamed and "low-adhesion events: " in streamed


def test_part_detector_keeps_the_stream_rule_for_samples_that_go_back(route):
    # chainage that steps back now and then (rejected), split at arbitrary points: the
    # outputs and the rejected count equal the whole record's
    scenario = load_scenario(route)
    vehicle, track = scenario.vehicle, scenario.track
    rng = np.random.default_rng(4)
    n = 12000
    x = np.cumsum(np.full(n, 0.03))
    x[rng.choice(n, 40, replace=False)] -= 0.5
    t = np.arange(n) / 500.0
    f_y = rng.normal(0, 2e3, n)
    m_z = rng.normal(0, 1e3, n)
    s_y = rng.normal(0, 1e-3, n)
    s_x = rng.normal(0, 1e-4, n)
    cov = np.tile(np.diag([1e4, 1e4]), (n, 1, 1))
    ll = np.full((n, 4), np.nan)
    q = np.full((n, 4), np.nan)
    reference = detect_batch(vehicle, track, None, t, x, f_y, m_z, s_y, s_x, cov,
                             response_log_likelihood=ll, response_nis=q)
    det = PartDetector(vehicle, track)
    out = []
    cuts = [0, 1, 777, 778, 5000, 9001, n]
    for lo, hi in itertools.pairwise(cuts):
        out += det.add(*(a[lo:hi] for a in (t, x, f_y, m_z, s_y, s_x, cov, ll, q)))
    out += det.finish()
    assert len(reference) > 10
    assert repr(out) == repr(reference)
    assert det.detector.rejected_samples == 40


def test_a_route_with_a_wrong_database_and_positioning_errors_streams_as_the_whole_run(
        tmp_path):
    # the estimator and the detector get the database track and the reported position in
    # both engines, the simulator the true track and contact
    mismatch = textwrap.dedent("""\
        truth: {creep_coefficient_scale: 0.8}
        track_database: {radius_scale: 1.08, cant_offset_mm: 10, chainage_offset_m: 15}
        positioning: {odometry_scale_error: 0.01, gnss_noise_m: 3.0}
        """)
    path = tmp_path / "mismatch.yaml"
    path.write_text(ROUTE + mismatch)
    whole = run_offline(load_scenario(path))
    plain = run_offline(load_scenario(_write(tmp_path / "plain.yaml", ROUTE)))
    # the mismatch reaches the estimates (else this test would compare nothing new)
    assert not np.array_equal(whole.estimates.lateral_force_n, plain.estimates.lateral_force_n)
    result, parts = _stream_parts(path, 997)
    _assert_same_estimates(whole.estimates, parts)
    assert repr(result.detections) == repr(whole.detections)


def _write(path, text):
    path.write_text(text)
    return path


def test_a_speed_profile_streams_as_the_whole_run(tmp_path):
    # braking through a Low patch (wheel slide, WSP) and on: the longitudinal sensors' noise
    # streams, the estimator and the detector go on across parts as over the whole run
    text = ROUTE.replace("speed_mps: 30.0\n", textwrap.dedent("""\
        speed_profile:
          - {chainage_m: 0, speed_mps: 30}
          - {chainage_m: 500, speed_mps: 30}
          - {chainage_m: 900, speed_mps: 18}
        """))
    path = _write(tmp_path / "profile.yaml", text)
    whole = run_offline(load_scenario(path))
    assert "axle_tacho" in whole.simulation.readings
    result, parts = _stream_parts(path, 997)
    # The filter's numbers bit for bit. The response bank steps in vectorised products over a
    # stretch at one speed model and sample by sample where the speed leaves it: over the whole
    # run the speed changes, so the whole record goes sample by sample, while the parts at
    # constant speed go vectorised — the two agree to 1e-9 (as on the message path).
    bank = ("response_log_likelihood", "response_nis")
    _assert_same_estimates(whole.estimates, parts, skip=bank)
    for name in bank:
        a = getattr(whole.estimates, name)
        b = np.concatenate([getattr(p, name) for p in parts])
        np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-9, equal_nan=True)
    assert len(result.detections) == len(whole.detections)
    for x, y in zip(result.detections, whole.detections, strict=True):
        assert type(x) is type(y)
        for f in fields(x):  # classes, kinds, counts equal; what the bank's numbers give to 1e-9
            a, b = getattr(x, f.name), getattr(y, f.name)
            if isinstance(a, str | bool | int) or a is None:
                assert a == b, f.name
            else:
                np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12, err_msg=f.name)


class _ReadableRecorder:
    """The recording of a part with the readable encoders (per-topic rows, then records)."""

    def __init__(self, bag) -> None:
        self.bag = bag

    def encode_simulation(self, part, t_ns):
        return part

    def write_encoded(self, part, t_ns) -> None:
        from rail_adhesion.io import topics
        from rail_adhesion.pipeline.recording import simulation_rows

        rows = simulation_rows(part, t_ns)
        names = [topics.WHEELSET_IMU.name, topics.BOGIE_IMU.name, topics.SUSPENSION.name,
                 topics.POSITION.name, topics.FIX.name, topics.GROUND_TRUTH.name]
        assert list(rows) == names
        self.bag.write_rows(names, t_ns, [rows[name] for name in names])

    def estimates(self, record) -> None:
        from rail_adhesion.pipeline.recording import write_estimates

        write_estimates(self.bag, record)


def test_the_part_recorder_writes_the_bag_of_the_readable_encoders(route, tmp_path,
                                                                   monkeypatch):
    """Columns encoded straight into the chunks' records, with layouts reused from part to
    part, and the chunks written on a second thread: the same file, byte for byte, as each
    topic's rows encoded on their own (recording.simulation_rows, write_estimates)."""
    import rail_adhesion.pipeline.stream as stream

    run_stream(load_scenario(route), tmp_path / "a" / "bag", part_samples=997, background=True)
    monkeypatch.setattr(stream, "PartRecorder", _ReadableRecorder)
    run_stream(load_scenario(route), tmp_path / "b" / "bag", part_samples=997)
    for name in ("bag_0.mcap", "metadata.yaml"):
        a = (tmp_path / "a" / "bag" / name).read_bytes()
        assert a == (tmp_path / "b" / "bag" / name).read_bytes(), name


def test_a_run_stopped_while_its_estimator_is_built_leaves_no_thread_behind(route, tmp_path,
                                                                           monkeypatch):
    """The part made ahead on the second thread is waited for whatever stops the run (an
    interrupt at start-up, here an error building the estimator): no thread is left that
    would keep the process from exiting."""
    import threading

    import rail_adhesion.pipeline.stream as stream

    def fail(*args, **kwargs):
        raise RuntimeError("no estimator")

    monkeypatch.setattr(stream, "EstimatorStage", fail)
    with pytest.raises(RuntimeError, match="no estimator"):
        run_stream(load_scenario(route), tmp_path / "bag", background=True)
    assert not [t for t in threading.enumerate() if t.name.startswith("simulator")]
