"""Sensor fault detection in front of the creep-force estimator (no ROS imports).

The :class:`SensorGuard` looks at every sensor message before the filter (§7) sees it and
decides, per message and per reading, whether it may be applied. Fault kinds (counted in
:attr:`SensorGuard.counts`, reported by the estimator node on /diagnostics):

``non_finite``
    a reading is NaN or ±inf: that reading is dropped, the message's other readings are kept.
``out_of_range``
    a reading lies outside the sensor's physical range (``fault_detection.ranges``): dropped.
``duplicate``
    a message of a topic with the same stamp as the previous one of that topic: dropped.
``out_of_order``
    a message older than the previous one of its topic (but not by a time jump): dropped — the
    filter cannot go back in time (the node's reorder buffer counts the ``late`` ones it drops).
``gap``
    a topic silent for longer than ``gap_timeout_s`` while the stream goes on: counted once per
    gap; the filter goes on with the other sensors, and the position is dead-reckoned from the
    last speed while the odometry is silent.
``time_jump``
    a stamp older than the newest one seen by more than ``time_jump_s`` (a bag loop, a clock
    reset), or newer by more than ``restart_after_gap_s`` (the whole stream was away so long
    that predicting across the gap is meaningless): the stream restarts — the estimator is reset
    (its public ``reset()``) and the per-topic history cleared.
``stuck``
    a topic whose readings have been bit-identical for ``stuck_duration_s`` (and at least
    ``stuck_min_samples`` messages): its readings are dropped until they change. Real sensors
    always carry noise; a noise-free simulation on straight track can look stuck, so such runs
    set ``stuck_duration_s: 0`` (off).

A clean stream passes through untouched: the guard only removes, never alters, readings, and
it dead-reckons the position only while the odometry is in a gap. Hence a clean stream gives
bit-identical estimates with and without the guard.

Configuration: ``config/faults.yaml`` (section ``estimator: ros__parameters:
fault_detection:``), which the estimator node declares as its ``fault_detection.*``
parameters; :func:`fault_config_from_dict` validates it (one-line :class:`ConfigError` naming
the key).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from rail_adhesion.config import (
    Field,
    Reader,
    boolean,
    default_config_dir,
    integer,
    load_yaml,
    mapping,
    number,
)

# Topic kinds of the sensor stream (the pipeline's stages use these too).
POSITION, WHEELSET_IMU, BOGIE_IMU, DEFLECTION = 0, 1, 2, 3
TOPIC_NAMES = {POSITION: "position", WHEELSET_IMU: "wheelset_imu", BOGIE_IMU: "bogie_imu",
               DEFLECTION: "deflection"}
#: The two readings (a, b) of each topic, as named in ``fault_detection.ranges``.
FIELD_NAMES = {
    POSITION: ("chainage_m", "speed_mps"),
    WHEELSET_IMU: ("wheelset_gyro_radps", "wheelset_accel_mps2"),
    BOGIE_IMU: ("bogie_gyro_radps", "bogie_accel_mps2"),
    DEFLECTION: ("lateral_deflection_m", "yaw_deflection_rad"),
}
FAULT_KINDS = ("non_finite", "out_of_range", "duplicate", "out_of_order", "gap", "time_jump",
               "stuck")

SECTION = "fault_detection"
SOURCE = "config/faults.yaml"


@dataclass(frozen=True)
class FaultConfig:
    """Thresholds of the :class:`SensorGuard` (``fault_detection`` in config/faults.yaml)."""

    enabled: bool = True
    gap_timeout_s: float = 0.25
    time_jump_s: float = 0.5
    restart_after_gap_s: float = 5.0
    stuck_duration_s: float = 1.0
    stuck_min_samples: int = 20
    ranges: dict[str, tuple[float, float]] = field(default_factory=dict)
    source: str = SOURCE


_FIELDS: dict[str, Field] = {
    "enabled": boolean(),
    "gap_timeout_s": number(gt=0.0, unit="s"),
    "time_jump_s": number(gt=0.0, unit="s"),
    "restart_after_gap_s": number(ge=0.0, unit="s"),
    "stuck_duration_s": number(ge=0.0, unit="s"),
    "stuck_min_samples": integer(ge=2),
    "ranges": mapping(),
}


def fault_config_from_dict(d: Any, source: str = SOURCE) -> FaultConfig:
    """Validate a ``fault_detection`` mapping (as written in config/faults.yaml, or the nested
    ``fault_detection.*`` node parameters); unknown or missing keys are errors."""
    rd = Reader(source)
    values = rd.section(d, SECTION, _FIELDS)
    if not values["restart_after_gap_s"] > values["gap_timeout_s"]:
        raise rd.fail(f"{SECTION}.restart_after_gap_s",
                      f"must be > gap_timeout_s ({values['gap_timeout_s']:g})")
    values["ranges"] = _ranges(rd, values["ranges"], f"{SECTION}.ranges")
    return FaultConfig(**values, source=source)


def _ranges(rd: Reader, raw: Mapping[str, Any], key: str) -> dict[str, tuple[float, float]]:
    """``reading: [min, max]`` per reading named in :data:`FIELD_NAMES`, min < max."""
    known = {name for names in FIELD_NAMES.values() for name in names}
    ranges = {}
    for name, pair in raw.items():
        k = f"{key}.{name}"
        if name not in known:
            raise rd.fail(k, f"unknown reading (known: {', '.join(sorted(known))})")
        lo, hi = rd.numbers(pair, k, length=2, finite=False)  # ±inf: unbounded
        if not lo < hi:
            raise rd.fail(k, f"min must be < max (got {list(pair)!r})")
        ranges[name] = (lo, hi)
    return ranges


def load_fault_config(path: str | Path | None = None) -> FaultConfig:
    """The ``estimator: ros__parameters: fault_detection:`` section of a faults file (default:
    the packaged config/faults.yaml)."""
    path = Path(path) if path is not None else default_config_dir() / "faults.yaml"
    source = str(path)
    data = load_yaml(path)
    try:
        section = data["estimator"]["ros__parameters"][SECTION]
    except (KeyError, TypeError):
        raise Reader(source).fail(f"estimator.ros__parameters.{SECTION}",
                                  "missing section") from None
    return fault_config_from_dict(section, source)


@dataclass
class _TopicState:
    last_ns: int | None = None
    last_values: tuple[float, float] | None = None
    same_since_ns: int | None = None
    same_count: int = 0
    stuck: bool = False
    in_gap: bool = False


@dataclass(frozen=True)
class Verdict:
    """What the guard decided for one message.

    ``accept`` false: drop the whole message. ``valid`` gives, per reading (a, b), whether it
    may be applied. ``restart`` true: a time jump — the caller resets the estimator first.
    ``faults`` lists the fault kinds found (also counted).
    """

    accept: bool
    valid: tuple[bool, bool] = (True, True)
    restart: bool = False
    faults: tuple[str, ...] = ()


#: the verdict on a message passed as it is (the same object every time)
CLEAN = Verdict(True)
#: :meth:`SensorGuard.check_whole`'s verdicts on a whole stamp passed as it is
WHOLE_CLEAN = (CLEAN, CLEAN, CLEAN, CLEAN)


class SensorGuard:
    """Per-topic fault checks on a time-ordered stream of sensor messages (see module doc)."""

    def __init__(self, config: FaultConfig | None = None) -> None:
        self.config = config if config is not None else load_fault_config()
        c = self.config
        self._gap_ns = round(c.gap_timeout_s * 1e9)
        self._jump_ns = round(c.time_jump_s * 1e9)
        self._restart_ns = round(c.restart_after_gap_s * 1e9)
        self._stuck_ns = round(c.stuck_duration_s * 1e9)
        self._ranges = {kind: tuple(c.ranges.get(n, (-math.inf, math.inf)) for n in names)
                        for kind, names in FIELD_NAMES.items()}
        # (min a, max a, min b, max b) of each topic in kind order, flat
        self._range_flat = tuple(v for k in TOPIC_NAMES for pair in self._ranges[k] for v in pair)
        self.counts = dict.fromkeys(FAULT_KINDS, 0)
        self.by_topic = {name: dict.fromkeys(FAULT_KINDS, 0) for name in TOPIC_NAMES.values()}
        self.newest_ns: int | None = None
        self.last_fault = ""
        self._topics = {kind: _TopicState() for kind in TOPIC_NAMES}
        self._quiet_since_ns = -(2**63)  # no seen topic outside a gap is silent since before

    # -- bookkeeping ---------------------------------------------------------------------
    def _count(self, kind: int, fault: str, faults: list[str]) -> None:
        self.counts[fault] += 1
        self.by_topic[TOPIC_NAMES[kind]][fault] += 1
        self.last_fault = f"{fault} on {TOPIC_NAMES[kind]}"
        faults.append(fault)

    def restart(self) -> None:
        """Forget every topic's history (after a time jump); the counts are kept."""
        self._topics = {kind: _TopicState() for kind in TOPIC_NAMES}
        self.newest_ns = None
        self._quiet_since_ns = -(2**63)

    @property
    def total(self) -> int:
        return sum(self.counts.values())

    def silent_topics(self) -> list[str]:
        """Topics in a gap now (seen before, silent for longer than the timeout)."""
        return [TOPIC_NAMES[k] for k, s in self._topics.items() if s.in_gap]

    def healthy(self) -> bool:
        """No topic is silent or stuck now."""
        return not any(s.in_gap or s.stuck for s in self._topics.values())

    def stuck_topics(self) -> list[str]:
        return [TOPIC_NAMES[k] for k, s in self._topics.items() if s.stuck]

    def position_stale(self, t_ns: int) -> float | None:
        """Seconds since the last position if the odometry is in a gap at ``t_ns``, else None."""
        s = self._topics[POSITION]
        if s.last_ns is None or t_ns - s.last_ns <= self._gap_ns:
            return None
        return (t_ns - s.last_ns) * 1e-9

    # -- the check -----------------------------------------------------------------------
    def check(self, kind: int, t_ns: int, a: float, b: float) -> Verdict:
        """Decide on one message (kind, stamp [ns], readings a and b)."""
        if not self.config.enabled:
            return CLEAN
        st = self._topics[kind]
        last, newest = st.last_ns, self.newest_ns
        (lo_a, hi_a), (lo_b, hi_b) = self._ranges[kind]
        if (last is not None and newest is not None and not st.in_gap
                and last < t_ns <= last + self._gap_ns
                and newest - self._jump_ns <= t_ns <= newest + self._restart_ns
                and lo_a <= a <= hi_a and lo_b <= b <= hi_b and math.isfinite(a + b)
                and not self._gap_opens(kind, t_ns)):
            # the common case, decided at once: no time jump, in topic order with no gap,
            # both readings finite and in range, no other topic falling silent — what the
            # checks below conclude for it (the stuck test still runs)
            st.last_ns = t_ns
            if t_ns > newest:
                self.newest_ns = t_ns
            if self._stuck_ns > 0 and kind != POSITION:
                faults: list[str] = []
                if self._is_stuck(st, kind, t_ns, (a, b), faults) or faults:
                    return Verdict(False, (False, False), False, tuple(faults))
            return CLEAN
        return self._check(kind, t_ns, a, b)

    def check_whole(self, t_ns: int, readings: Sequence[tuple[float, float]]
                    ) -> Sequence[Verdict] | None:
        """:meth:`check` of each message of a whole stamp (one message per topic at stamp
        ``t_ns``, their (a, b) ``readings`` as tuples in canonical order) when it would take
        the common case on every one — decided for all four at once: the stamp follows the
        newest by no time jump and opens no gap, each topic follows its last message by at
        most the gap timeout, every reading is finite and in range (the stuck test still
        runs) — else None, with nothing changed. Every message passed as it is:
        :data:`WHOLE_CLEAN` (the same object every time)."""
        if not self.config.enabled:
            return WHOLE_CLEAN
        newest, gap = self.newest_ns, self._gap_ns
        if (newest is None or not newest - self._jump_ns <= t_ns <= newest + self._restart_ns
                or t_ns - self._quiet_since_ns > gap):
            return None
        topics = self._topics.values()  # in kind order
        for st in topics:
            last = st.last_ns
            if last is None or st.in_gap or not last < t_ns <= last + gap:
                return None
        (a0, b0), (a1, b1), (a2, b2), (a3, b3) = readings
        r = self._range_flat
        if not (r[0] <= a0 <= r[1] and r[2] <= b0 <= r[3] and r[4] <= a1 <= r[5]
                and r[6] <= b1 <= r[7] and r[8] <= a2 <= r[9] and r[10] <= b2 <= r[11]
                and r[12] <= a3 <= r[13] and r[14] <= b3 <= r[15]
                and math.isfinite(a0 + b0 + a1 + b1 + a2 + b2 + a3 + b3)):
            return None  # (a sum that overflows declines too: the rules decide then)
        if t_ns > newest:
            self.newest_ns = t_ns
        verdicts: Sequence[Verdict] = WHOLE_CLEAN
        stuck_test = self._stuck_ns > 0
        for kind, (st, values) in enumerate(zip(topics, readings, strict=True)):
            st.last_ns = t_ns
            if not stuck_test or kind == POSITION:
                continue
            if values != st.last_values:  # _is_stuck's common case: the readings changed
                st.last_values, st.same_since_ns, st.same_count = values, t_ns, 0
                st.stuck = False
                continue
            faults: list[str] = []
            if self._is_stuck(st, kind, t_ns, values, faults) or faults:
                verdicts = list(verdicts)
                verdicts[kind] = Verdict(False, (False, False), False, tuple(faults))
        return verdicts

    def _gap_opens(self, kind: int, t_ns: int) -> bool:
        """Whether another topic has been silent longer than the timeout at ``t_ns`` and is
        not yet counted in a gap (:meth:`_scan_gaps` would open one). Topics' last stamps
        only grow, so the oldest one found at a scan stays a lower bound: until ``t_ns`` is
        a timeout past it no topic can be in a new gap and nothing is scanned."""
        gap = self._gap_ns
        if t_ns - self._quiet_since_ns <= gap:
            return False
        oldest = None
        for other, s in self._topics.items():
            if s.last_ns is None or s.in_gap:
                continue
            if other != kind and t_ns - s.last_ns > gap:
                return True
            if oldest is None or s.last_ns < oldest:
                oldest = s.last_ns
        if oldest is not None:
            self._quiet_since_ns = oldest
        return False

    def _check(self, kind: int, t_ns: int, a: float, b: float) -> Verdict:
        """:meth:`check`, every rule in turn."""
        faults: list[str] = []
        restart = False
        if self.newest_ns is not None and (t_ns < self.newest_ns - self._jump_ns
                                           or t_ns > self.newest_ns + self._restart_ns):
            self._count(kind, "time_jump", faults)
            self.restart()
            restart = True
        st = self._topics[kind]
        if st.last_ns is not None:
            if t_ns == st.last_ns:
                self._count(kind, "duplicate", faults)
                return Verdict(False, (False, False), restart, tuple(faults))
            if t_ns < st.last_ns:
                self._count(kind, "out_of_order", faults)
                return Verdict(False, (False, False), restart, tuple(faults))
            if t_ns - st.last_ns > self._gap_ns and not st.in_gap:
                self._count(kind, "gap", faults)  # a gap seen only when the topic resumes
        st.in_gap = False
        self._scan_gaps(kind, t_ns, faults)
        st.last_ns = t_ns
        if t_ns < self._quiet_since_ns:  # a first or resumed topic: keep the bound (_gap_opens)
            self._quiet_since_ns = t_ns
        if self.newest_ns is None or t_ns > self.newest_ns:
            self.newest_ns = t_ns
        valid = [True, True]
        bad_value = False
        for i, (v, (lo, hi)) in enumerate(zip((a, b), self._ranges[kind], strict=True)):
            if not math.isfinite(v):
                valid[i] = False
                if "non_finite" not in faults:
                    self._count(kind, "non_finite", faults)
                bad_value = True
            elif not lo <= v <= hi:
                valid[i] = False
                if "out_of_range" not in faults:
                    self._count(kind, "out_of_range", faults)
                bad_value = True
        if not bad_value and self._stuck_ns > 0 and kind != POSITION:
            if self._is_stuck(st, kind, t_ns, (a, b), faults):
                valid = [False, False]
        elif bad_value:
            st.last_values, st.same_count, st.same_since_ns = None, 0, None
        if kind == POSITION and not (valid[0] and valid[1]):
            valid = [False, False]  # chainage and speed are used together (track look-up)
        if not faults and not restart and valid[0] and valid[1]:
            return CLEAN
        return Verdict(any(valid), (valid[0], valid[1]), restart, tuple(faults))

    def accepts_unchanged(self, t_ns: Sequence[int],
                          readings: Mapping[int, tuple[Sequence[float], Sequence[float]]]
                          ) -> bool:
        """Would this (fresh) guard pass every message of a stream as it is?

        The stream: at each stamp of ``t_ns`` one message of every topic kind in ``readings``
        (kind → (a, b) reading arrays), the kinds in increasing order (the pipeline's
        canonical order). True exactly when :meth:`check` would return a clean verdict for
        every one of them — stamps strictly increasing with no step above the gap timeout,
        every reading finite and in range, no stuck run — evaluated on whole arrays. A
        predicate (the guard is not changed); False for a guard that has seen messages."""
        if not self.config.enabled:
            return True
        if self.newest_ns is not None or any(s.last_ns is not None
                                             for s in self._topics.values()):
            return False
        t = np.asarray(t_ns, dtype=np.int64)
        step = np.diff(t)
        if (step <= 0).any() or (step > min(self._gap_ns, self._restart_ns)).any():
            return False
        for kind, (a, b) in readings.items():
            values = np.column_stack([np.asarray(a, dtype=np.float64),
                                      np.asarray(b, dtype=np.float64)])
            if values.shape != (t.size, 2) or not np.isfinite(values).all():
                return False
            for col, (lo, hi) in enumerate(self._ranges[kind]):
                if ((values[:, col] < lo) | (values[:, col] > hi)).any():
                    return False
            if self._stuck_ns > 0 and kind != POSITION and t.size:
                # runs of bit-identical (a, b): stuck once a run has stuck_min_samples
                # messages spanning stuck_duration_s (the _is_stuck rule at the run's end)
                same = (values[1:] == values[:-1]).all(axis=1)
                starts = np.flatnonzero(np.concatenate([[True], ~same]))
                ends = np.concatenate([starts[1:] - 1, [t.size - 1]])
                if ((ends - starts + 1 >= self.config.stuck_min_samples)
                        & (t[ends] - t[starts] >= self._stuck_ns)).any():
                    return False
        return True

    def _is_stuck(self, st: _TopicState, kind: int, t_ns: int, values: tuple[float, float],
                  faults: list[str]) -> bool:
        if values == st.last_values:
            st.same_count += 1
            if (not st.stuck and st.same_count + 1 >= self.config.stuck_min_samples
                    and t_ns - st.same_since_ns >= self._stuck_ns):
                st.stuck = True
                self._count(kind, "stuck", faults)
        else:
            st.last_values, st.same_since_ns, st.same_count = values, t_ns, 0
            st.stuck = False
        return st.stuck

    def _scan_gaps(self, kind: int, t_ns: int, faults: list[str]) -> None:
        """Open a gap on every other topic that has been silent longer than the timeout."""
        for other, s in self._topics.items():
            if (other != kind and s.last_ns is not None and not s.in_gap
                    and t_ns - s.last_ns > self._gap_ns):
                s.in_gap = True
                self.counts["gap"] += 1
                self.by_topic[TOPIC_NAMES[other]]["gap"] += 1
                self.last_fault = f"gap on {TOPIC_NAMES[other]}"
                faults.append("gap")

    def summary(self) -> dict[str, Any]:
        """Counts per fault kind, per topic (non-zero only), and what is wrong now."""
        out: dict[str, Any] = {f"faults.{k}": v for k, v in self.counts.items()}
        for topic, counts in self.by_topic.items():
            for k, v in counts.items():
                if v:
                    out[f"faults.{topic}.{k}"] = v
        out["silent_topics"] = ",".join(self.silent_topics())
        out["stuck_topics"] = ",".join(self.stuck_topics())
        out["last_fault"] = self.last_fault
        return out

    def level(self) -> int:
        """Diagnostic level: 0 OK (no fault ever), 1 WARN (faults were seen, the data in use is
        good), 2 ERROR (a sensor is stuck or silent now)."""
        if not self.healthy():
            return 2
        return 1 if self.total else 0
