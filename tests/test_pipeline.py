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
