"""Fault injection: corrupted sensor streams, bad configurations and bad bags (docs/reliability.md).

The expected fault counts come from what each case injects, not from the guard's output. Every
generated case is counted; the last test states the totals (cases, crashes, non-finite
outputs) and requires at least 100 cases, no crash and no non-finite output.
"""

from __future__ import annotations

import math
import random
import textwrap

import numpy as np
import pytest
from conftest import sensor_publishers, sensor_ros_message

from rail_adhesion.config import ConfigError
from rail_adhesion.estimation.faults import (
    BOGIE_IMU,
    DEFLECTION,
    POSITION,
    WHEELSET_IMU,
    FaultConfig,
    SensorGuard,
    fault_config_from_dict,
    load_fault_config,
)
from rail_adhesion.pipeline.stages import EstimatorStage, SensorMessage

RATE_HZ = 100
SCENARIO = textwrap.dedent(f"""\
    name: fault_test
    seed: 5
    speed_mps: 20.0
    track:
      sections:
        - {{kind: straight, length_m: 20}}
        - {{kind: transition, length_m: 20}}
        - {{kind: curve, length_m: 60, radius_m: 500, cant_mm: 80, direction: left}}
      irregularity: {{kind: psd, level: low}}
    adhesion: {{default: dry}}
    sensors: {{rate_hz: {RATE_HZ}, noise_scale: 1.0}}
    """)
DT_NS = 1_000_000_000 // RATE_HZ
TALLY = {"cases": 0, "crashes": 0, "nonfinite_outputs": 0}


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    from rail_adhesion.scenario.loader import load_scenario

    path = tmp_path_factory.mktemp("faults") / "fault_test.yaml"
    path.write_text(SCENARIO)
    return load_scenario(path)


@pytest.fixture(scope="module")
def clean(scenario):
    """The scenario's sensor stream as time-ordered message groups."""
    from rail_adhesion.pipeline.engine import sensor_messages, simulate

    return [list(g) for g in sensor_messages(simulate(scenario))]


def _stage(scenario, **changes):
    import dataclasses

    faults = dataclasses.replace(load_fault_config(), **changes) if changes else None
    return EstimatorStage(scenario.vehicle, scenario.track, None, scenario.sensors.rate_hz,
                          faults=faults)


def _finite(e) -> bool:
    return (all(math.isfinite(v) for v in (e.chainage_m, e.lateral_force_n, e.yaw_moment_nm,
                                           e.creepage_lateral, e.creepage_longitudinal_left))
            and np.isfinite(e.force_covariance).all() and np.isfinite(e.state).all()
            and np.isfinite(e.state_variance).all())


def _run(stage, messages):
    """Feed a flat message list; (estimates, crashed, non-finite count), tallied."""
    TALLY["cases"] += 1
    outs = []
    try:
        for m in messages:
            e = stage.feed(m)
            if e is not None:
                outs.append(e)
    except Exception:
        TALLY["crashes"] += 1
        raise
    bad = sum(not _finite(e) for e in outs)
    TALLY["nonfinite_outputs"] += bad
    return outs, bad


def _flat(groups):
    return [m for g in groups for m in g]


def _replace(m, **kw):
    return SensorMessage(kw.get("kind", m.kind), kw.get("t_ns", m.t_ns), kw.get("a", m.a),
                         kw.get("b", m.b))


# -- the guard alone ----------------------------------------------------------------------

def test_clean_stream_is_untouched_bit_for_bit(scenario, clean):
    """Through the stage (with its guard) = the filter fed directly."""
    from rail_adhesion.estimation.estimator import CreepForceEstimator

    stage = _stage(scenario)
    outs, bad = _run(stage, _flat(clean))
    est = CreepForceEstimator(scenario.vehicle, None, scenario.track, sensor_rates_hz={
        n: float(RATE_HZ) for n in stage.estimator.sensors if n != "lateral_pseudo"})
    names = {WHEELSET_IMU: ("wheelset_gyro", "wheelset_accelerometer"),
             BOGIE_IMU: (None, "bogie_accelerometer"),
             DEFLECTION: ("suspension_lateral_deflection", "suspension_yaw_deflection")}
    ref = []
    for g in clean:
        pos = g[0]
        assert pos.kind == POSITION
        for m in g[1:]:
            readings = {n: v for n, v in zip(names[m.kind], (m.a, m.b), strict=True)
                        if n in est.sensors}
            e = est.process_many(readings, m.t_ns * 1e-9, pos.a, pos.b)
            if e is not None:
                ref.append(e)
    assert bad == 0 and stage.guard.total == 0
    assert len(outs) == len(ref) > 100
    assert all(a.lateral_force_n == b.lateral_force_n and a.yaw_moment_nm == b.yaw_moment_nm
               and np.array_equal(a.force_covariance, b.force_covariance)
               for a, b in zip(outs, ref, strict=True))


def test_guard_kinds_one_by_one():
    cfg = FaultConfig(gap_timeout_s=0.25, time_jump_s=0.5, restart_after_gap_s=5.0,
                      stuck_duration_s=0.1, stuck_min_samples=5,
                      ranges={"wheelset_gyro_radps": (-5.0, 5.0)})
    g = SensorGuard(cfg)
    ms = 10_000_000
    assert g.check(WHEELSET_IMU, 0, 0.1, 0.2).accept
    v = g.check(WHEELSET_IMU, 1 * ms, math.nan, 0.2)
    assert v.accept and v.valid == (False, True) and g.counts["non_finite"] == 1
    v = g.check(WHEELSET_IMU, 2 * ms, 7.0, 0.2)
    assert v.valid == (False, True) and g.counts["out_of_range"] == 1
    assert not g.check(WHEELSET_IMU, 2 * ms, 0.1, 0.2).accept  # same stamp
    assert g.counts["duplicate"] == 1
    assert not g.check(WHEELSET_IMU, 1 * ms, 0.1, 0.2).accept
    assert g.counts["out_of_order"] == 1
    assert g.check(WHEELSET_IMU, 300 * ms, 0.1, 0.21).accept  # 298 ms silence > 250 ms
    assert g.counts["gap"] == 1
    for k in range(1, 20):  # identical readings for 190 ms, 19 messages
        v = g.check(WHEELSET_IMU, (300 + 10 * k) * ms, 0.3, 0.3)
    assert g.counts["stuck"] == 1 and v.valid == (False, False) and g.stuck_topics()
    assert g.check(WHEELSET_IMU, 600 * ms, 0.31, 0.3).valid == (True, True)  # moves again
    assert not g.stuck_topics()
    v = g.check(WHEELSET_IMU, 0, 0.1, 0.2)  # 600 ms back: bag loop
    assert v.restart and g.counts["time_jump"] == 1
    assert g.check(WHEELSET_IMU, 6 * 10**9, 0.1, 0.2).restart  # 6 s forward: restart too
    assert g.counts["time_jump"] == 2 and g.level() >= 1


def _stream_columns(groups):
    """(stamps, kind → (a, b)) of message groups with one message per kind per stamp."""
    t_ns = [g[0].t_ns for g in groups]
    cols = {}
    for m in groups[0]:
        cols[m.kind] = ([g[m.kind].a for g in groups], [g[m.kind].b for g in groups])
    return t_ns, cols


def _all_clean(cfg, groups) -> bool:
    g = SensorGuard(cfg)
    clean_verdicts = True
    for group in groups:
        for m in group:
            v = g.check(m.kind, m.t_ns, m.a, m.b)
            clean_verdicts &= v.accept and not v.restart and not v.faults and all(v.valid)
    return clean_verdicts


def test_vectorised_predicate_agrees_with_the_per_message_check(clean):
    """accepts_unchanged (the offline batch path's test) is True exactly when check() gives a
    clean verdict for every message: on the clean stream and on one fault of each kind."""
    cfg = FaultConfig(gap_timeout_s=0.25, time_jump_s=0.5, restart_after_gap_s=5.0,
                      stuck_duration_s=0.1, stuck_min_samples=5,
                      ranges={"wheelset_gyro_radps": (-5.0, 5.0)})
    base = [sorted(g, key=lambda m: m.kind) for g in clean]

    def varied(fn):
        groups = [list(g) for g in base]
        fn(groups)
        return groups

    def set_value(k, kind, **kw):
        return lambda gs: gs[k].__setitem__(kind, _replace(gs[k][kind], **kw))

    def shift_from(k, dt_ns):
        def fn(gs):
            for j in range(k, len(gs)):
                gs[j] = [_replace(m, t_ns=m.t_ns + dt_ns) for m in gs[j]]
        return fn

    def stuck(k, kind, n):
        def fn(gs):
            for j in range(k, k + n):
                gs[j][kind] = _replace(gs[j][kind], a=0.5, b=0.25)
        return fn

    cases = {
        "clean": lambda gs: None,
        "non_finite": set_value(30, DEFLECTION, b=math.nan),
        "out_of_range": set_value(40, WHEELSET_IMU, a=9.0),
        "duplicate stamp": lambda gs: gs.__setitem__(
            51, [_replace(m, t_ns=gs[50][0].t_ns) for m in gs[51]]),
        "gap": shift_from(60, 300_000_000),
        "stuck": stuck(70, BOGIE_IMU, 15),
        "repeat shorter than stuck": stuck(70, BOGIE_IMU, 4),
    }
    for name, fn in cases.items():
        groups = varied(fn)
        expected = _all_clean(cfg, groups)
        t_ns, cols = _stream_columns(groups)
        assert SensorGuard(cfg).accepts_unchanged(t_ns, cols) is expected, name
        assert expected == (name in ("clean", "repeat shorter than stuck")), name
    used = SensorGuard(cfg)
    used.check(POSITION, 0, 0.0, 20.0)
    assert not used.accepts_unchanged(*_stream_columns(base))  # only from a fresh guard


class _RuleByRule(SensorGuard):
    """The guard without its shortcut for the common case: every rule in turn."""

    def check(self, kind, t_ns, a, b):
        return self._check(kind, t_ns, a, b) if self.config.enabled else super().check(
            kind, t_ns, a, b)


def test_the_common_case_shortcut_decides_as_the_rules_do():
    """check() decides the common case at once (and skips the silent-topic scan while no
    topic can be in a new gap); on random streams of every fault kind — topics starting
    late with older stamps, falling silent and resuming, duplicates, reordering, time jumps,
    NaN, out-of-range and repeated values — it gives the verdicts, counts and silent/stuck
    topics of taking every rule in turn."""
    cfg = FaultConfig(gap_timeout_s=0.05, time_jump_s=0.2, restart_after_gap_s=1.0,
                      stuck_duration_s=0.03, stuck_min_samples=4,
                      ranges={"wheelset_gyro_radps": (-5.0, 5.0)})
    step = 10_000_000
    for seed in range(40):
        rng = random.Random(seed)
        fast, rules = SensorGuard(cfg), _RuleByRule(cfg)
        t = {k: rng.randrange(0, 5) * step for k in (POSITION, WHEELSET_IMU, BOGIE_IMU,
                                                      DEFLECTION)}
        silent = set()
        for _ in range(400):
            kind = rng.choice(list(t))
            r = rng.random()
            if r < 0.02:
                t[kind] += rng.choice((-1, 1)) * rng.randrange(20, 120) * step  # jump
            elif r < 0.05:
                silent ^= {kind}  # falls silent / resumes
            elif r >= 0.08:
                t[kind] += rng.choice((step, step, step, 0, 2 * step, -step))
            if kind in silent:
                continue
            a = rng.choice((0.1, 0.1, 0.2, 7.0, math.nan, math.inf)) if rng.random() < 0.1 \
                else (0.5 if rng.random() < 0.3 else rng.random())
            b = 0.25 if a == 0.5 else rng.random()
            assert fast.check(kind, t[kind], a, b) == rules.check(kind, t[kind], a, b), seed
            assert fast.counts == rules.counts, seed
            assert fast.silent_topics() == rules.silent_topics(), seed
            assert fast.stuck_topics() == rules.stuck_topics(), seed
        assert sum(fast.counts.values()) > 10


def test_whole_stamp_check_decides_as_four_checks():
    """check_whole() decides a whole stamp (four topics, one stamp) at once or leaves the
    guard untouched; on random streams of whole stamps with gaps, time jumps, duplicates,
    NaN, out-of-range and repeated values, its verdicts (or, where it declines, check() on
    each message) give the verdicts, counts and topic states of check() message by
    message, and it decides most stamps itself."""
    cfg = FaultConfig(gap_timeout_s=0.05, time_jump_s=0.2, restart_after_gap_s=1.0,
                      stuck_duration_s=0.03, stuck_min_samples=4,
                      ranges={"wheelset_gyro_radps": (-5.0, 5.0)})
    step = 10_000_000
    decided = 0
    for seed in range(20):
        rng = random.Random(seed)
        whole, single = SensorGuard(cfg), SensorGuard(cfg)
        t = 0
        for _ in range(300):
            r = rng.random()
            t += (rng.randrange(6, 120) * step * rng.choice((-1, 1)) if r < 0.03
                  else 0 if r < 0.06 else step)
            group = []
            for kind in (POSITION, WHEELSET_IMU, BOGIE_IMU, DEFLECTION):
                a = (rng.choice((7.0, math.nan, math.inf)) if rng.random() < 0.03
                     else 0.5 if rng.random() < 0.3 else rng.random())
                group.append(SensorMessage(kind, t, a, 0.25 if a == 0.5 else rng.random()))
            verdicts = whole.check_whole(t, [(m.a, m.b) for m in group])
            if verdicts is None:
                verdicts = [whole.check(m.kind, m.t_ns, m.a, m.b) for m in group]
            else:
                verdicts = list(verdicts)
                decided += 1
            assert verdicts == [single.check(m.kind, m.t_ns, m.a, m.b) for m in group], seed
            assert whole.counts == single.counts, seed
            assert whole.newest_ns == single.newest_ns, seed
            assert whole._topics == single._topics, seed
            assert whole._quiet_since_ns == single._quiet_since_ns, seed
    assert decided > 3000


def test_position_gap_opens_on_the_other_topics():
    g = SensorGuard(FaultConfig(gap_timeout_s=0.25))
    g.check(POSITION, 0, 0.0, 20.0)
    g.check(DEFLECTION, 0, 0.0, 0.0)
    for k in range(1, 40):  # the odometry stops after t = 0
        g.check(DEFLECTION, k * 10_000_000, 1e-4 * k, 0.0)
    assert g.silent_topics() == ["position"] and g.by_topic["position"]["gap"] == 1
    assert g.level() == 2
    assert g.position_stale(390_000_000) == pytest.approx(0.39)


@pytest.mark.parametrize("change, key", [
    ({"gap_timeout_s": -1}, "fault_detection.gap_timeout_s"),
    ({"gap_timeout_s": "x"}, "fault_detection.gap_timeout_s"),
    ({"time_jump_s": math.inf}, "fault_detection.time_jump_s"),
    ({"restart_after_gap_s": 0.1}, "fault_detection.restart_after_gap_s"),
    ({"stuck_min_samples": 1}, "fault_detection.stuck_min_samples"),
    ({"stuck_min_samples": 2.5}, "fault_detection.stuck_min_samples"),
    ({"enabled": "yes"}, "fault_detection.enabled"),
    ({"ranges": {"speed_mps": [5, 1]}}, "fault_detection.ranges.speed_mps"),
    ({"ranges": {"speed_mps": [0]}}, "fault_detection.ranges.speed_mps"),
    ({"ranges": {"warp_factor": [0, 1]}}, "fault_detection.ranges.warp_factor"),
    ({"ranges": {"speed_mps": [0, math.nan]}}, "fault_detection.ranges.speed_mps"),
    ({"extra": 1}, "fault_detection.extra"),
])
def test_bad_fault_config_names_the_key(change, key):
    import yaml

    from rail_adhesion.config import default_config_dir

    d = yaml.safe_load((default_config_dir() / "faults.yaml").read_text())
    section = d["estimator"]["ros__parameters"]["fault_detection"]
    section.update(change)
    TALLY["cases"] += 1
    with pytest.raises(ConfigError) as info:
        fault_config_from_dict(section)
    assert key in str(info.value) and "\n" not in str(info.value)


def test_missing_fault_config_key():
    d = {"enabled": True}
    with pytest.raises(ConfigError, match="missing required key"):
        fault_config_from_dict(d)


# -- generated corrupted streams into the stage ------------------------------------------------

KINDS = {WHEELSET_IMU: "wheelset_imu", BOGIE_IMU: "bogie_imu", DEFLECTION: "deflection",
         POSITION: "position"}


def _inject(clean, case: int):
    """Case ``case``: (corrupted flat stream, {(topic or None, fault): expected count or
    minimum}, restarts expected)."""
    rng = random.Random(case)
    n = len(clean)
    kind = rng.choice(list(KINDS))
    fault = ["non_finite", "out_of_range", "duplicate", "out_of_order", "gap", "time_jump",
             "stuck", "forward_jump", "mixed"][case % 9]
    groups = [list(g) for g in clean]
    expect: dict = {}
    restarts = 0
    idx = {g[0].t_ns: i for i, g in enumerate(groups)}

    def at(k, kd):
        return next(j for j, m in enumerate(groups[k]) if m.kind == kd)

    if fault == "non_finite":
        ks = rng.sample(range(5, n), rng.randint(1, 8))
        for k in ks:
            j = at(k, kind)
            bad = rng.choice([math.nan, math.inf, -math.inf])
            field = "a" if kind == POSITION else rng.choice("ab")
            groups[k][j] = _replace(groups[k][j], **{field: bad})
        expect[(KINDS[kind], "non_finite")] = len(ks)
    elif fault == "out_of_range":
        ks = rng.sample(range(5, n), rng.randint(1, 8))
        value = {POSITION: (-5e7, -50.0), WHEELSET_IMU: (40.0, 1e4), BOGIE_IMU: (40.0, 900.0),
                 DEFLECTION: (0.5, 3.0)}[kind]
        for k in ks:
            j = at(k, kind)
            field = rng.choice("ab")
            groups[k][j] = _replace(groups[k][j], **{field: value["ab".index(field)]})
        expect[(KINDS[kind], "out_of_range")] = len(ks)
    elif fault == "duplicate":
        ks = rng.sample(range(1, n), rng.randint(1, 6))
        for k in ks:
            j = at(k, kind)
            groups[k].insert(j + 1, groups[k][j])
        expect[(KINDS[kind], "duplicate")] = len(ks)
    elif fault == "out_of_order":
        k = rng.randrange(5, n - 2)
        j0, j1 = at(k, kind), at(k + 1, kind)
        m0 = groups[k].pop(j0)
        groups[k + 1].insert(j1 + 1, m0)  # arrives after its successor
        expect[(KINDS[kind], "out_of_order")] = 1
    elif fault == "gap":
        length = rng.randint(30, 120)  # 0.3-1.2 s > gap_timeout_s
        k = rng.randrange(10, n - length - 5)
        for i in range(k, k + length):
            groups[i] = [m for m in groups[i] if m.kind != kind]
        expect[(KINDS[kind], "gap")] = 1
    elif fault in ("time_jump", "forward_jump"):
        k = rng.randrange(n // 3, n - 5)
        if fault == "time_jump":  # the bag loops back to its start
            groups = groups[:k] + [list(g) for g in clean]
        else:  # everything 10 s later
            shift = 10 * 10**9
            groups = groups[:k] + [[_replace(m, t_ns=m.t_ns + shift) for m in g]
                                   for g in groups[k:]]
        expect[(None, "time_jump")] = 1
        restarts = 1
    elif fault == "stuck":
        k = rng.randrange(5, n // 2)
        length = rng.randint(150, 250)  # 1.5-2.5 s identical
        if kind == POSITION:
            kind = DEFLECTION
        j = at(k, kind)
        frozen = groups[k][j]
        for i in range(k, min(n, k + length)):
            jj = at(i, kind)
            groups[i][jj] = _replace(frozen, t_ns=groups[i][jj].t_ns)
        expect[(KINDS[kind], "stuck")] = 1
    else:  # mixed: NaNs everywhere, duplicates, and a gap
        for _ in range(10):
            k = rng.randrange(1, n)
            j = rng.randrange(len(groups[k]))
            groups[k][j] = _replace(groups[k][j], b=math.nan)
        k = rng.randrange(10, n - 60)
        for i in range(k, k + 50):
            groups[i] = [m for m in groups[i] if m.kind != WHEELSET_IMU]
        expect[(None, "non_finite")] = -1  # at least one
        expect[("wheelset_imu", "gap")] = 1
    del idx
    return _flat(groups), expect, restarts


@pytest.mark.parametrize("case", range(108))
def test_corrupted_stream(scenario, clean, case):
    stream, expect, restarts = _inject(clean, case)
    stage = _stage(scenario)
    outs, bad = _run(stage, stream)
    assert bad == 0, "non-finite estimate"
    assert len(outs) > len(clean) // 2  # the filter goes on with the other sensors
    g = stage.guard
    for (topic, fault), count in expect.items():
        got = g.counts[fault] if topic is None else g.by_topic[topic][fault]
        if count < 0:
            assert got >= 1, (topic, fault)
        else:
            assert got == count, (topic, fault, g.summary())
    assert stage.restarts == restarts
    p = stage.estimator.covariance
    d = np.sqrt(np.diag(p))
    corr = p / np.outer(d, d)  # scale-free: the states span 11 decades in physical units
    assert np.allclose(p, p.T) and (d > 0).all() and np.linalg.eigvalsh(corr).min() > -1e-9


def test_corrupted_stream_estimate_recovers(scenario, clean):
    """After a burst of NaN readings the estimate rejoins the clean run's: the faulty
    readings were dropped, not smeared into the state."""
    ref, _ = _run(_stage(scenario), _flat(clean))
    groups = [list(g) for g in clean]
    for k in range(100, 110):
        groups[k] = [_replace(m, a=math.nan, b=math.nan) if m.kind == WHEELSET_IMU else m
                     for m in groups[k]]
    outs, _ = _run(_stage(scenario), _flat(groups))
    # the ten wheelset IMU messages give no estimate; every other message still does
    assert len(outs) == len(ref) - 10
    scale = np.std([e.lateral_force_n for e in ref]) + 1.0
    assert abs(outs[-1].lateral_force_n - ref[-1].lateral_force_n) < 0.05 * scale


# -- the estimator node on a real graph ---------------------------------------------------------

@pytest.mark.ros
@pytest.mark.parametrize("fault", ["non_finite", "time_jump", "duplicate_and_gap"])
def test_estimator_node_under_faults(ros_graph, scenario, clean, fault):
    from diagnostic_msgs.msg import DiagnosticArray
    from rail_adhesion_msgs.msg import (
        CreepForceEstimate,
        StreamStatus,
    )

    from rail_adhesion.ros.nodes import estimator
    from rail_adhesion.ros.qos import qos_profile

    # a wide reorder window: under load one topic may be delivered well behind the others,
    # and only the injected faults are to be counted here
    node = ros_graph.add(estimator.EstimatorNode(ros_graph.context, {
        "scenario": str(scenario.source_path), "reorder_window_s": 0.5}))
    tester = ros_graph.node("fault_tester")
    pubs = sensor_publishers(tester)
    status = tester.create_publisher(StreamStatus, "/pipeline/status", qos_profile("status"))
    got, diags = [], []
    tester.create_subscription(CreepForceEstimate, "/adhesion/creep_forces", got.append,
                               qos_profile("stream"))
    tester.create_subscription(DiagnosticArray, "/diagnostics", diags.append,
                               qos_profile("stream"))
    for pub in pubs.values():
        assert ros_graph.wait_for_subscribers(pub)
    groups = [list(g) for g in clean[:200]]
    if fault == "non_finite":
        for k in range(50, 60):
            groups[k] = [_replace(m, b=math.inf) if m.kind == BOGIE_IMU else
                         _replace(m, a=math.nan) if m.kind == WHEELSET_IMU else m
                         for m in groups[k]]
    elif fault == "time_jump":
        groups = groups + [list(g) for g in clean[:100]]
    else:
        for k in range(40, 80):
            groups[k] = [m for m in groups[k] if m.kind != DEFLECTION]
        groups[100] = groups[100] + [m for m in groups[100] if m.kind == WHEELSET_IMU]
    TALLY["cases"] += 1
    sent = dict.fromkeys(pubs, 0)
    for i, g in enumerate(groups):
        for m in g:
            pubs[m.kind].publish(sensor_ros_message(m, scenario.track))
            sent[m.kind] += 1
        if i % 20 == 0:
            ros_graph.spin_until(lambda: False, timeout_s=0.05)
    names = {POSITION: "/train/position", WHEELSET_IMU: "/wheelset/imu",
             BOGIE_IMU: "/bogie/imu", DEFLECTION: "/suspension/deflection"}
    done = StreamStatus(node="simulator", finished=True, topics=[names[k] for k in sent],
                        counts=[sent[k] for k in sent])
    status.publish(done)
    assert ros_graph.spin_until(lambda: node.finished, timeout_s=30)
    ros_graph.spin_until(lambda: False, timeout_s=0.3)
    values = np.array([(m.lateral_force_n, m.yaw_moment_nm, *m.covariance, *m.state,
                        m.creepage_y, m.creepage_x_left) for m in got])
    TALLY["nonfinite_outputs"] += int((~np.isfinite(values)).any(axis=1).sum())
    assert len(got) > 100 and np.isfinite(values).all()
    ours = [s for a in diags for s in a.status if s.name == "rail_adhesion/estimator"]
    assert ours, "no diagnostics"
    last = ours[-1]
    kv = {v.key: v.value for v in last.values}
    assert last.level[0] >= 1, last.message
    if fault == "non_finite":
        assert int(kv["faults.non_finite"]) == 20
    elif fault == "time_jump":
        assert int(kv["faults.time_jump"]) == 1 and int(kv["restarts"]) == 1
        assert int(kv["late"]) == 0  # the new timeline was not thrown away as late
    else:
        assert int(kv["faults.deflection.gap"]) == 1
        assert int(kv["faults.wheelset_imu.duplicate"]) == 1


def test_estimator_node_rejects_bad_fault_parameters(ros_graph):
    from rail_adhesion.ros.nodes import estimator

    TALLY["cases"] += 1
    with pytest.raises(ValueError, match=r"fault_detection\.gap_timeout_s"):
        estimator.EstimatorNode(ros_graph.context, {"fault_detection.gap_timeout_s": -1.0},
                                name="bad_estimator")


# -- bad configurations and bags through the CLI ------------------------------------------------

GOOD = {"name": "cli_fault", "seed": 1, "speed_mps": 20.0,
        "track": {"sections": [{"kind": "straight", "length_m": 50}],
                  "irregularity": {"kind": "none"}},
        "adhesion": {"default": "dry", "patches": []},
        "sensors": {"rate_hz": 100, "noise_scale": 1.0}}


def _mutations():
    import copy

    def put(path, value):
        d = copy.deepcopy(GOOD)
        node = d
        for k in path[:-1]:
            node = node[k]
        if value is KeyError:
            del node[path[-1]]
        else:
            node[path[-1]] = value
        return d

    cases = [
        (put(["name"], "Bad Name"), "name"),
        (put(["name"], KeyError), "name"),
        (put(["seed"], "seven"), "seed"),
        (put(["speed_mps"], -3.0), "speed_mps"),
        (put(["speed_mps"], float("nan")), "speed_mps"),
        (put(["surprise"], 1), "surprise"),
        (put(["track", "sections"], []), "track.sections"),
        (put(["track", "sections"], [{"kind": "curve", "length_m": 50, "radius_m": 50,
                                      "cant_mm": 0, "direction": "left"}]), "radius_m"),
        (put(["track", "sections"], [{"kind": "straight", "length_m": -5}]), "length_m"),
        (put(["track", "sections"], [{"kind": "loop", "length_m": 5}]), "kind"),
        (put(["adhesion", "default"], "icy"), "adhesion.default"),
        (put(["adhesion", "patches"], [{"start_m": 10, "end_m": 30, "condition": "low"},
                                       {"start_m": 20, "end_m": 40, "condition": "wet"}]),
         "patches"),
        (put(["sensors", "rate_hz"], 0), "sensors.rate_hz"),
        (put(["sensors", "noise_scale"], -1), "sensors.noise_scale"),
        (put(["vehicle"], "no_such_vehicle.yaml"), "vehicle"),
    ]
    return cases


@pytest.mark.parametrize("i", range(len(_mutations())))
def test_bad_scenario_through_the_cli(tmp_path, capsys, i):
    import yaml

    from rail_adhesion.cli.main import main

    data, key = _mutations()[i]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    TALLY["cases"] += 1
    code = main(["run", str(path), "--engine", "offline", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1 and key in err[0], err
    assert not (tmp_path / "o").exists()  # rejected before anything ran


@pytest.mark.parametrize("kind", ["missing", "empty", "random", "truncated", "dir_no_mcap",
                                  "bad_metadata"])
def test_bad_bag_through_the_cli(tmp_path, capsys, kind):
    from sensor_msgs.msg import Imu

    from rail_adhesion.cli.main import main
    from rail_adhesion.io.bag import BagWriter

    bag = tmp_path / "bag"
    if kind == "empty":
        bag.mkdir()
        (bag / "bag_0.mcap").write_bytes(b"")
    elif kind == "random":
        bag.mkdir()
        (bag / "bag_0.mcap").write_bytes(random.Random(1).randbytes(4096))
    elif kind == "dir_no_mcap":
        bag.mkdir()
    elif kind in ("truncated", "bad_metadata"):
        with BagWriter(bag) as w:
            for k in range(100):
                w.write_message("/wheelset/imu", k * DT_NS, Imu())
        f = next(bag.glob("*.mcap"))
        if kind == "truncated":
            f.write_bytes(f.read_bytes()[: f.stat().st_size // 2])
        else:
            (bag / "metadata.yaml").write_text("[this is: not, rosbag2")
    TALLY["cases"] += 1
    for verb in (["replay", str(bag), "--out", str(tmp_path / "o")], ["reindex", str(bag)]):
        code = main(verb)
        err = capsys.readouterr().err.strip().splitlines()
        if kind == "truncated" and verb[0] == "reindex":
            assert code == 0  # the recoverable part is recovered
            continue
        assert code == 2, (verb, err)
        assert len(err) == 1, err
        if kind == "truncated":
            assert "reindex" in err[0]


def test_cli_subprocess_has_no_traceback(tmp_path):
    import subprocess

    from conftest import INSTALL_LIB

    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nseed: [\n")
    TALLY["cases"] += 1
    for args in (["run", str(bad), "--engine", "offline", "--out", str(tmp_path / "o")],
                 ["replay", str(tmp_path / "nothing"), "--out", str(tmp_path / "o2")]):
        r = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), *args], capture_output=True,
                           text=True, timeout=120)
        assert r.returncode == 2 and "Traceback" not in r.stderr
        assert len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_fault_injection_totals():
    """The suite's count (reported in docs/reliability.md): >= 100 cases, 0 crashes, 0 NaN."""
    print(f"\nfault injection: {TALLY['cases']} cases, {TALLY['crashes']} crashes, "
          f"{TALLY['nonfinite_outputs']} non-finite outputs")
    assert TALLY["cases"] >= 100
    assert TALLY["crashes"] == 0 and TALLY["nonfinite_outputs"] == 0
