"""The offline engine's batch estimator path gives the numbers of the message-by-message path
(the ROS node's code path), bit for bit, in ``mode: steady_state`` and ``mode: sampled_data``:
both run the one compiled per-stamp step."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rail_adhesion.config import default_config_dir, load_yaml
from rail_adhesion.estimation.estimator import load_estimator_config
from rail_adhesion.estimation.positioning import load_positioning_config
from rail_adhesion.pipeline import engine
from rail_adhesion.scenario.loader import load_scenario, scenario_from_dict


@pytest.fixture(scope="module")
def steady_runs():
    scenario = load_scenario()  # the default scenario: curve, transitions, a Low patch
    sim = engine.simulate(scenario)
    cfg = load_estimator_config().with_changes(mode="steady_state")
    batch = engine.estimate(sim, cfg)
    per_sample = engine.estimate(sim, cfg, batch=False)
    return sim, cfg, batch, per_sample


@pytest.fixture(scope="module")
def positioned_run():
    """The default scenario with an odometry 1.2 % short and GNSS fixes of 3 m noise: the
    detector's outputs are placed by the train's position (docs/estimator.md §7.14)."""
    data = load_yaml(default_config_dir() / "scenarios" / "default.yaml")
    data["positioning"] = {"odometry_scale_error": -0.012, "gnss_noise_m": 3.0}
    sim = engine.simulate(scenario_from_dict(data, base_dir=default_config_dir() / "scenarios"))
    return sim, engine.estimate(sim)


def _close(a, b, scale_floor: float, rel: float = 1e-9) -> None:
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    both_nan = np.isnan(a) & np.isnan(b)
    scale = max(float(np.nanmax(np.abs(b))), scale_floor)
    diff = np.where(both_nan, 0.0, np.abs(a - b))
    assert float(np.max(diff)) <= rel * scale


def test_batch_path_is_used_and_equals_the_message_path(steady_runs):
    sim, _, batch, per = steady_runs
    # the batch path builds its estimates in one go: every one has the deflection message's
    # sensor name, as the message path's last estimate of each stamp has
    assert len(batch.estimates) == len(per.estimates) == len(sim.truth)
    _same_run(batch, per)
    # the batch record's columns are its own estimates' fields
    rebuilt = engine.EstimateRecord.from_estimates(batch.t_ns.tolist(), batch.estimates)
    for f in dataclasses.fields(engine.EstimateRecord):
        if not f.name.startswith("_"):
            np.testing.assert_array_equal(getattr(batch, f.name), getattr(rebuilt, f.name),
                                          f.name)


def test_batch_record_builds_single_estimates_as_the_whole_list(steady_runs):
    """``estimate_at`` (one object, the others never built) gives the object ``estimates``
    holds at that index."""
    sim, cfg, _, _ = steady_runs
    fresh = engine.estimate(sim, cfg)
    picks = [0, 1, len(fresh) // 2, len(fresh) - 1]
    singles = [fresh.estimate_at(k) for k in picks]
    assert fresh._estimates is None  # nothing else was built
    for k, one in zip(picks, singles, strict=True):
        whole = fresh.estimates[k]
        for f in dataclasses.fields(one):
            a, b = getattr(one, f.name), getattr(whole, f.name)
            if isinstance(a, np.ndarray):
                np.testing.assert_array_equal(a, b, f.name)
            else:
                assert repr(a) == repr(b), f.name


@pytest.mark.parametrize("which", ["batch", "per_sample"])
def test_whole_record_detection_equals_the_node_path(steady_runs, which):
    """``engine.detect`` (the record at once) gives exactly what the detector node's stage
    gives one estimate at a time — same outputs, same floats, same order."""
    sim, _, batch, per = steady_runs
    record = batch if which == "batch" else per
    whole = engine.detect(sim, record)
    streamed = engine.detect_per_estimate(sim, record)
    assert len(whole) == len(streamed) > 10
    for a, b in zip(whole, streamed, strict=True):
        assert type(a) is type(b)
        assert repr(a) == repr(b)  # floats bit for bit (repr also matches NaN fields)


def test_placed_outputs_of_the_whole_record_equal_the_node_paths(positioned_run):
    """With fixes the whole record's outputs (readings fed up to each output's stamp) are the
    node stage's (each output held until its stamp's reading is in), bit for bit; and they are
    placed: an event starts elsewhere than on the odometry's chainage."""
    sim, record = positioned_run
    whole = engine.detect(sim, record)
    streamed = engine.detect_per_estimate(sim, record)
    assert len(whole) == len(streamed) > 10
    for a, b in zip(whole, streamed, strict=True):
        assert repr(a) == repr(b)
    sim.positioning = dataclasses.replace(load_positioning_config(), enabled=False)
    try:
        odometry = engine.detect(sim, record)
    finally:
        sim.positioning = None
    starts = [e.start_chainage_m for e in whole if isinstance(e, engine.AdhesionEvent)]
    odo_starts = [e.start_chainage_m for e in odometry if isinstance(e, engine.AdhesionEvent)]
    assert len(starts) == len(odo_starts) > 0
    # the patch lies ≈ 500 m in: the odometry 6 m short there, the placement within 3 m
    assert all(abs(a - b) > 2.0 for a, b in zip(starts, odo_starts, strict=True))


def test_batch_path_gives_the_same_detections(steady_runs):
    """Same window classes and events (numbers to rounding: the filter outputs differ in the
    last bits, sums of them by ~1e-13 relative)."""
    from rail_adhesion.detection.detector import AdhesionEvent, AdhesionState

    sim, _, batch, per = steady_runs
    out_b, out_p = engine.detect(sim, batch), engine.detect(sim, per)
    assert [type(o) for o in out_b] == [type(o) for o in out_p]
    events = 0
    for ob, op in zip(out_b, out_p, strict=True):
        if isinstance(ob, AdhesionState):
            assert (ob.condition, ob.chainage_m, ob.flange_contact) == (
                op.condition, op.chainage_m, op.flange_contact)
            assert np.allclose(ob.probabilities, op.probabilities, rtol=1e-6, atol=1e-9)
        else:
            assert isinstance(ob, AdhesionEvent)
            events += 1
            assert (ob.event_id, ob.status, ob.condition) == (op.event_id, op.status,
                                                               op.condition)
            assert math.isclose(ob.start_chainage_m, op.start_chainage_m, abs_tol=1e-6)
            assert math.isclose(ob.end_chainage_m, op.end_chainage_m, abs_tol=1e-6)
    assert events > 0  # the default scenario's Low patch is found by both


@pytest.mark.parametrize("mode, sensor, value", [
    ("steady_state", "wheelset_gyro", math.nan),
    ("sampled_data", "suspension_yaw_deflection", math.inf)])
def test_batch_path_falls_back_on_a_faulty_stream(steady_runs, mode, sensor, value):
    """A reading the fault guard refuses: the batch path declines, the message path runs."""
    sim = steady_runs[0]
    cfg = load_estimator_config().with_changes(mode=mode)
    readings = dict(sim.readings)
    bad = readings[sensor].copy()
    bad[len(bad) // 2] = value
    readings[sensor] = bad
    faulty = engine.SimulationRun(sim.scenario, sim.truth, readings, sim.sensor_variances)
    out = engine.estimate(faulty, cfg)
    assert out._build is None  # the message path ran
    expected = engine.estimate(faulty, cfg, batch=False)
    np.testing.assert_array_equal(out.lateral_force_n, expected.lateral_force_n)
    assert len(out.estimates) == len(expected.estimates)


# -- sampled_data (the default mode): the compiled whole-run filter ---------------------------

@pytest.fixture(scope="module")
def sampled_runs(steady_runs):
    sim = steady_runs[0]
    cfg = load_estimator_config()
    assert cfg.mode == "sampled_data"
    return sim, cfg, engine.estimate(sim, cfg), engine.estimate(sim, cfg, batch=False)


def _same_run(batch, per):
    """Batch record = message-path record: every counter of every estimate equal, and the
    filter's numbers bit for bit (both paths run the compiled step, kalman_kernel.filter_stamp);
    the response bank's outputs, batched on their own, to rounding."""
    assert batch._build is not None and per._build is None  # the batch path did run
    for name in ("t_ns", "nis_dof", "chainage_m", "lateral_force_n", "yaw_moment_nm",
                 "creepage_lateral", "creepage_longitudinal_left", "nis", "state",
                 "state_variance", "force_covariance", "calibrated"):
        np.testing.assert_array_equal(getattr(batch, name), getattr(per, name), name)
    _close(batch.response_log_likelihood, per.response_log_likelihood, 10.0)
    _close(batch.response_nis, per.response_nis, 1.0)
    for eb, ep in zip(batch.estimates, per.estimates, strict=True):
        assert (eb.sensor, eb.calibrated, eb.nis_dof, eb.rejected_updates, eb.resets, eb.reset,
                eb.covariance_repairs, eb.nonfinite_readings) == (
            ep.sensor, ep.calibrated, ep.nis_dof, ep.rejected_updates, ep.resets, ep.reset,
            ep.covariance_repairs, ep.nonfinite_readings)
        np.testing.assert_array_equal(eb.innovation, ep.innovation)
        assert eb.sensor_offsets == ep.sensor_offsets


def test_sampled_data_batch_equals_the_message_path(sampled_runs):
    """The default scenario's flange transient makes the gate refuse and release updates:
    the compiled run refuses the same ones and gives the same numbers."""
    _, _, batch, per = sampled_runs
    _same_run(batch, per)
    assert per.estimates[-1].rejected_updates > 100  # the gate did work here


def test_sampled_data_batch_through_divergence_resets(steady_runs):
    """A divergence test tuned to fire (short window, low NIS ratio): the same resets at the
    same samples, the same reset flags on the kept outputs, the same numbers afterwards."""
    import dataclasses

    sim = steady_runs[0]
    base = load_estimator_config()
    cfg = base.with_changes(gating=dataclasses.replace(
        base.gating, divergence_window_updates=40, divergence_nis_ratio=1.2))
    batch, per = engine.estimate(sim, cfg), engine.estimate(sim, cfg, batch=False)
    _same_run(batch, per)
    assert per.estimates[-1].resets >= 3
    assert any(e.reset for e in per.estimates)


def test_a_stamp_as_one_step_equals_its_messages_one_by_one(steady_runs):
    """The node hands the stage a stamp's messages together (feed_stamp / feed_group: one call
    of the filter's step); on a stream with faults every so often — a NaN gyro reading, a
    missing suspended-mass IMU message — and divergence resets, that gives exactly the numbers
    (bit for bit) and counters of feeding the same messages one at a time."""
    from rail_adhesion.pipeline.stages import EstimatorStage

    sim = steady_runs[0]
    scenario = load_scenario()
    base = load_estimator_config()
    cfg = base.with_changes(gating=dataclasses.replace(
        base.gating, divergence_window_updates=40, divergence_nis_ratio=1.2))
    stream = []
    for k, group in enumerate(engine.sensor_messages(sim)):
        if k % 97 == 50:
            group = [group[0], group[1]._replace(a=math.nan), *group[2:]]
        elif k % 211 == 100:
            group = [group[0], group[1], group[3]]
        stream.append(group)
    together, alone = (EstimatorStage(scenario.vehicle, scenario.track, cfg,
                                      scenario.sensors.rate_hz) for _ in range(2))
    flags = [0, 0]
    for group in stream:
        if len(group) == 4:
            a = together.feed_stamp(group[0].t_ns, [(m.a, m.b) for m in group])
        else:
            a = together.feed_group(group)
        outs = [alone.feed(m) for m in group]
        b = outs[-1]
        flags[0] += a.reset
        flags[1] += sum(o.reset for o in outs if o is not None)
        # floats bit for bit (repr also matches NaN fields); a reset is reported on the
        # stamp's one output or on the output of the message that caused it
        assert repr(dataclasses.replace(a, reset=False)) == repr(
            dataclasses.replace(b, reset=False))
    assert b.resets >= 3 and flags[0] == flags[1] == b.resets
    assert b.nonfinite_readings == 0  # the guard dropped the NaN reading
    for name in ("received", "applied", "rejected", "restarts", "errors"):
        assert getattr(together, name) == getattr(alone, name), name
    assert together.guard.counts == alone.guard.counts
