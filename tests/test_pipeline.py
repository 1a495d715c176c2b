"""The reorder buffer puts independently arriving topics back into (stamp, kind) order."""

from __future__ import annotations

import random

from rail_adhesion.pipeline.stages import (
    BOGIE_IMU,
    DEFLECTION,
    POSITION,
    WHEELSET_IMU,
    ReorderBuffer,
    SensorMessage,
)

KINDS = (POSITION, WHEELSET_IMU, BOGIE_IMU, DEFLECTION)
STEP = 2_000_000  # 500 Hz


def _interleaved(n: int, seed: int) -> list[SensorMessage]:
    """Per-topic FIFO streams merged in a random order (what four subscriptions deliver)."""
    rng = random.Random(seed)
    queues = {k: [SensorMessage(k, t * STEP, float(t), float(k)) for t in range(n)] for k in KINDS}
    out = []
    while any(queues.values()):
        kind = rng.choice([k for k, q in queues.items() if q])
        out.append(queues[kind].pop(0))
    return out


def test_any_fifo_interleaving_comes_out_in_stamp_then_kind_order():
    expected = [(t * STEP, k) for t in range(300) for k in KINDS]
    for seed in range(5):
        for complete in (None, KINDS):
            buffer = ReorderBuffer(window_ns=50 * STEP, complete_kinds=complete)
            released = [m for msg in _interleaved(300, seed) for m in buffer.push(msg)]
            released += list(buffer.flush())
            assert [(m.t_ns, m.kind) for m in released] == expected
            assert buffer.late == 0


def test_a_complete_stamp_is_released_at_once_without_waiting_for_the_window():
    buffer = ReorderBuffer(window_ns=10**12, complete_kinds=KINDS)
    out = []
    for kind in reversed(KINDS):
        out += list(buffer.push(SensorMessage(kind, 0, 0.0, 0.0)))
    assert [m.kind for m in out] == list(KINDS)
    assert len(buffer) == 0


def test_a_silent_sensor_delays_the_others_by_the_window_only():
    buffer = ReorderBuffer(window_ns=5 * STEP, complete_kinds=KINDS)
    released = []
    for t in range(20):  # the bogie IMU has dropped out
        for kind in (POSITION, WHEELSET_IMU, DEFLECTION):
            released += [(m.t_ns // STEP, m.kind) for m in
                         buffer.push(SensorMessage(kind, t * STEP, 0.0, 0.0))]
    assert released[-1][0] == 19 - 5  # held for the window, then released in order
    assert released == sorted(released)


def test_a_message_older_than_what_was_released_is_counted_late():
    buffer = ReorderBuffer(window_ns=0)
    list(buffer.push(SensorMessage(POSITION, 10 * STEP, 0.0, 0.0)))
    assert list(buffer.push(SensorMessage(POSITION, 5 * STEP, 0.0, 0.0))) == []
    assert buffer.late == 1


def _held_up(n: int, held: range) -> list[SensorMessage]:
    """Each stamp's four topics in order, except the deflection of the ``held`` stamps: it
    arrives after everything else (a topic held back in transport, in order within itself)."""
    out, late = [], []
    for t in range(n):
        for kind in KINDS:
            message = SensorMessage(kind, t * STEP, float(t), float(kind))
            (late if kind == DEFLECTION and (t in held or late) else out).append(message)
    return out + late


def test_a_topic_the_producer_still_sends_is_waited_for_past_the_window():
    """The producer's word (every kind reported, some still on its way) replaces the window:
    the held-up topic's stamps come out whole and in order, none late. With the window alone
    the others overtake it and its messages are lost as late."""
    expected = [(t * STEP, k) for t in range(100) for k in KINDS]
    waited = ReorderBuffer(window_ns=4 * STEP, complete_kinds=KINDS)
    assert waited.confirm(dict.fromkeys(KINDS)) == []  # all reported, nothing confirmed yet
    released = [m for msg in _held_up(100, range(20, 60)) for m in waited.push(msg)]
    assert [(m.t_ns, m.kind) for m in released] == expected and waited.late == 0
    windowed = ReorderBuffer(window_ns=4 * STEP, complete_kinds=KINDS)
    for msg in _held_up(100, range(20, 60)):
        windowed.push(msg)
    assert windowed.late == 75  # the deflection of stamps 20–94: overtaken


def test_a_kind_the_producer_has_sent_no_more_of_is_released_up_to_its_stamp():
    """The bogie IMU stopped after stamp 9; the producer's count (all its bogie messages
    arrived) up to stamp 29 releases the other kinds' stamps up to 29 at once, not by the
    window, and nothing after it."""
    buffer = ReorderBuffer(window_ns=50 * STEP, complete_kinds=KINDS)
    buffer.confirm(dict.fromkeys(KINDS))
    released = []
    for t in range(40):
        for kind in KINDS:
            if kind != BOGIE_IMU or t < 10:
                released += buffer.push(SensorMessage(kind, t * STEP, 0.0, 0.0))
    assert max(m.t_ns for m in released) == 9 * STEP
    released += buffer.confirm({BOGIE_IMU: 30 * STEP - 1})
    assert max(m.t_ns for m in released) == 29 * STEP
    assert [(m.t_ns, m.kind) for m in released] == sorted((m.t_ns, m.kind) for m in released)


def test_given_up_waiting_the_window_releases():
    buffer = ReorderBuffer(window_ns=5 * STEP, complete_kinds=KINDS)
    buffer.confirm(dict.fromkeys(KINDS))
    for msg in _held_up(30, range(10, 30)):
        if msg.kind != DEFLECTION or msg.t_ns < 10 * STEP:
            buffer.push(msg)
    out = buffer.release_by_window()
    assert [m.t_ns // STEP for m in out] == [t for t in range(10, 25) for _ in range(3)]
