"""The estimator's stamp on the fast backend: one compiled call per time stamp.

:class:`CompiledStamp` turns one stamp's readings into arrays — the readings in message order
and a :class:`StampLayout` of what each is (filter row, auto-zero index, D term, response-bank
column), made once per message shape — runs :func:`rail_adhesion.estimation.stamp_kernel.stamp`
(the track inputs now and for the predict, the pseudo-reading, auto-zero, z − D u, the
filter's step, the response bank's step, the estimate's numbers) on named records whose arrays
are made once and filled in place, held in one
:class:`~rail_adhesion.estimation.stamp_kernel.StampContext` (made anew when a record is
replaced) and called through :class:`~rail_adhesion.estimation.direct_call.DirectCall`, and
builds the
:class:`~rail_adhesion.estimation.records.CreepForceEstimate` from the numbers
(:func:`~rail_adhesion.estimation.records.make_estimate`).

What it knows of its estimator is one :class:`StampModel`, made by
:class:`~rail_adhesion.estimation.estimator.CreepForceEstimator` (its filter, blocks,
calibrator, discretisation, track table and output scales); the estimator keeps the clock, the
counters and the response bank's collection of readings, and calls :meth:`CompiledStamp.run`
once per stamp (its clock's numbers in, the estimate out; no record in between). The
track look-up is in the kernel when the track is a table (``StampModel.track``), else the
estimator gives the inputs (:class:`GivenInputs`). The reference backend (filterpy) runs the
same stamp through the estimator's Python path.
"""

from __future__ import annotations

import functools
import math
import operator
import struct
from collections.abc import Callable, Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np

from rail_adhesion.estimation import stamp_kernel as sk
from rail_adhesion.estimation.direct_call import DirectCall
from rail_adhesion.estimation.model import N_STATE, PSI, PSID, YD, Y, creepages
from rail_adhesion.estimation.records import CreepForceEstimate, Health, TrackInputs, make_estimate
from rail_adhesion.estimation.response_bank import BANK_SENSORS

__all__ = ["CompiledStamp", "GivenInputs", "StampLayout", "StampModel"]

_MAX_LAYOUTS = 64  # distinct message shapes kept (a stream has a handful)


class StampModel(NamedTuple):
    """What the compiled stamp is told of its estimator, once.

    ``blocks``: per enabled block, (filter row, whether z − D u has the gyro's −cos θ_c Vκ
    term, the constant D row or None); ``pseudo_block`` the pseudo-measurement's row and D
    (row −1: none); ``pseudo_lateral``: (a r0, λ) of its reading a r0 κ/λ; ``scales`` the
    states' scales, ``force_scale_sq`` the force covariance's (2 × 2), ``rate_rows`` the
    force-rate states (None: none); ``track`` the track as a
    :class:`~rail_adhesion.estimation.track_inputs.TrackLookup` (None: the estimator gives
    the inputs) and ``gravity_mps2``; ``model`` the augmented model (creepages) and
    ``min_speed_mps`` below which they are NaN; the filter, calibrator, discretisation and
    response bank (or None) it works on."""

    filter: Any
    sensors: tuple[str, ...]
    blocks: Mapping[str, tuple[int, bool, tuple | None]]
    pseudo_block: tuple[int, bool, tuple | None]
    pseudo_lateral: tuple[float, float]
    scales: np.ndarray
    force_scale_sq: np.ndarray
    rate_rows: tuple[int | None, int | None]
    track: Any
    gravity_mps2: float
    model: Any
    min_speed_mps: float
    calibration: Any
    discretisation: Any
    response_bank: Any


class StampLayout(NamedTuple):
    """What the readings of one message shape are: their names in order, the estimate's
    ``sensor`` (the last non-empty message's names joined, None without any reading) and
    that message's reading count, whether the readings are exactly the response bank's blocks;
    the kernel's :class:`~rail_adhesion.estimation.stamp_kernel.StampReadings`; ``fill(*z)``
    writes a stamp's readings into them (:func:`_filler`)."""

    names: tuple[str, ...]
    sensor: str | None
    last: int
    bank: bool
    readings: sk.StampReadings
    fill: Callable[..., None]


def _filler(array: np.ndarray) -> Callable[..., None]:
    """``fill(*numbers)`` writes the numbers into the whole of ``array`` (float64 or int64,
    contiguous), bit for bit: packing them into its buffer costs a third of assigning a
    tuple to a slice, which first makes an array of it."""
    code = "d" if array.dtype == np.float64 else "q"
    return functools.partial(struct.Struct(f"{array.size}{code}").pack_into, memoryview(array),
                             0)


class GivenInputs(NamedTuple):
    """The inputs of a stamp worked out by the estimator (a track that is not a table): the
    effective inputs now, the predict's (None: no predict), the pseudo-measurement's (block
    row, reading) (row −1: none)."""

    now: TrackInputs
    mid: TrackInputs | None
    pseudo: tuple[int, float]


def _track_table(model: StampModel) -> sk.TrackTable | None:
    """The kernel's :class:`~rail_adhesion.estimation.stamp_kernel.TrackTable` (None: no
    table)."""
    _, cos_cant, d_row = model.pseudo_block
    constants = np.zeros(sk.N_CONSTANTS)
    constants[sk.K_GRAVITY] = model.gravity_mps2
    constants[sk.K_AR0], constants[sk.K_CONICITY] = model.pseudo_lateral
    constants[sk.K_PSEUDO_D] = sk.D_GYRO if cos_cant else (sk.D_ROW if d_row else sk.D_NONE)
    constants[sk.K_PSEUDO_ROW:sk.K_PSEUDO_ROW + 3] = d_row or (0.0, 0.0, 0.0)
    m = model.model  # the creepages' constants, as model.creepages forms them
    constants[sk.K_HALF_SPACING] = m.half_spacing_m
    constants[sk.K_ROLLING_RADIUS] = m.rolling_radius_m
    constants[sk.K_ROLL_FACTOR] = 1.0 + m.rolling_radius_m * m.roll_per_m
    constants[sk.K_MIN_SPEED] = model.min_speed_mps
    if model.track is None:
        return None
    bp, k0, dk, t0, dt = model.track.arrays
    constants[sk.K_LENGTH] = model.track.length_m
    return sk.TrackTable(bp, np.ascontiguousarray(bp[1:-1]), k0, dk, t0, dt, constants)


class CompiledStamp:
    """The compiled stamp of one estimator (``backend: numpy``) on its :class:`StampModel`."""

    def __init__(self, model: StampModel) -> None:
        if sk.OUT_VAR - sk.OUT_STATE != N_STATE:
            raise ValueError("stamp_kernel's output holds the public state of N_STATE")
        self.model = model
        self._filter, self._discretisation = model.filter, model.discretisation
        self._pseudo_row = model.pseudo_block[0]
        self._call = DirectCall(sk.stamp_context)
        self._records: tuple = ()  # the records of the context (CONTEXT_FIELDS order)
        self._context: sk.StampContext | None = None
        self._layouts: dict[tuple, StampLayout] = {}
        self._steps: dict[int, tuple[object, sk.Step]] = {}
        rate_rows = np.array([-1 if i is None else i for i in model.rate_rows], dtype=np.int64)
        self._scales = sk.OutputScales(np.array(model.scales, dtype=np.float64),
                                       np.array(np.ravel(model.force_scale_sq),
                                                dtype=np.float64), rate_rows)
        bank = model.response_bank
        self._conditions = np.array(bank.condition_index if bank is not None else (0, 0, 0, 0),
                                    dtype=np.int64)
        self._no_bank = sk.BankStep(np.zeros((1, 1)), np.zeros(1), np.zeros(1), np.zeros((2, 1)),
                                    self._conditions)
        self._bank: sk.BankStep = self._no_bank
        self._zero: sk.AutoZero | None = None
        self._table = _track_table(model)
        #: whether the kernel looks the track up (else the estimator gives the inputs)
        self.looks_up = self._table is not None
        if self._table is None:  # never read (TRACK_GIVEN); typed as a real one
            one = np.zeros(2)
            self._table = sk.TrackTable(one, one[:0], one[:1], one[:1], one[:1], one[:1],
                                        np.zeros(sk.N_CONSTANTS))
        n = model.filter.x.size
        self._no_step = sk.Step(np.zeros((n, n)), np.zeros((n, 3)), np.zeros((n, n)),
                                np.zeros((n, n + 1), dtype=np.int64))
        self._held_offsets: tuple | None = None  # (values, dict, calibrator) of the last stamp
        self._values = np.zeros(sk.N_VALUES)
        self._counts = np.zeros(sk.N_COUNTS, dtype=np.int64)
        self._fill_clock = _filler(self._values[:sk.V_NOW])  # the caller's six numbers
        self._fill_counts = _filler(self._counts)
        #: the last stamp's inputs now, its non-finite readings and whether its estimate is
        #: finite (:meth:`run`)
        self.now: TrackInputs | None = None
        self.nonfinite = 0
        self.finite = False

    def layout(self, messages: Sequence[Mapping[str, float]]) -> StampLayout:
        """The :class:`StampLayout` of a stamp's messages (cached by their names)."""
        key = tuple(tuple(m) for m in messages)
        lay = self._layouts.get(key)
        if lay is None:
            if len(self._layouts) >= _MAX_LAYOUTS:
                self._layouts.pop(next(iter(self._layouts)))
            lay = self._layouts[key] = self._new_layout(key)
        return lay

    def _new_layout(self, key: tuple) -> StampLayout:
        blocks = self.model.blocks
        names = tuple(name for message in key for name in message)
        for name in names:
            if name not in blocks:
                raise KeyError(f"sensor {name!r} is not enabled "
                               f"(enabled: {', '.join(self.model.sensors)})")
        last = next((m for m in reversed(key) if m), None)
        bank = len(set(names)) == len(names) and set(BANK_SENSORS) <= set(names)
        zeroed = self.model.calibration.index
        layout = np.array([
            [blocks[s][0] for s in names], [zeroed.get(s, -1) for s in names],
            [sk.D_GYRO if blocks[s][1] else (sk.D_ROW if blocks[s][2] else sk.D_NONE)
             for s in names],
            [BANK_SENSORS.index(s) if bank and s in BANK_SENSORS else -1 for s in names]],
            dtype=np.int64).reshape(4, len(names))
        d_rows = np.array([blocks[s][2] or (0.0, 0.0, 0.0) for s in names],
                          dtype=np.float64).reshape(len(names), 3)
        m = len(names)
        readings = sk.StampReadings(layout, d_rows, np.zeros(m), np.empty(sk.out_size(m)))
        return StampLayout(names, "+".join(last) if last else None, len(last or ()), bank,
                           readings, _filler(readings.z))

    # -- the kernel's records (made when their arrays are replaced, else the same objects) ---
    def _step(self, d) -> sk.Step:
        """The :class:`~rail_adhesion.estimation.stamp_kernel.Step` of a discretisation."""
        held = self._steps.get(id(d))
        if held is None or held[0] is not d:
            if len(self._steps) >= _MAX_LAYOUTS:
                self._steps.clear()
            held = self._steps[id(d)] = (d, sk.Step(d.phi, d.gamma, d.qd, d.nz))
        return held[1]

    def _auto_zero(self) -> sk.AutoZero:
        cal, rec = self.model.calibration, self._zero
        if rec is None or rec.table is not cal.table or rec.hint is not cal.zone_hint:
            rec = self._zero = sk.AutoZero(cal.zone_bounds, cal.zone_hint, cal.table,
                                           np.array((cal.max_gap_s, cal.decay_per_m)))
        return rec

    def _bank_step(self, stepping) -> sk.BankStep:
        if stepping is None:
            return self._no_bank
        bank, rec = self.model.response_bank, self._bank
        if (rec.fused is not stepping.fused or rec.x is not bank.state
                or rec.log_det is not stepping.log_det or rec.llq is not bank.step_arrays):
            rec = self._bank = sk.BankStep(stepping.fused, bank.state, stepping.log_det,
                                           bank.step_arrays, self._conditions)
        return rec

    def _context_of(self, records: tuple) -> sk.StampContext:
        """The :class:`~rail_adhesion.estimation.stamp_kernel.StampContext` of ``records``: the
        last one while every record is the same object, else a new one."""
        if self._context is None or any(map(operator.is_not, records, self._records)):
            self._context = sk.new_context(*records)
            self._records = records
        return self._context

    def warm(self, d, speed_mps: float) -> None:
        """Load the compiled stamp (a predict step with Φ̃, Γ̃, Q̃_d of ``d``, straight, at
        ``speed_mps``; the track look-up too where the kernel does it), on scratch copies of
        the filter and the auto-zero (the state is not changed)."""
        f = self.model.filter
        scratch = type(f)(f.x.size, f.gate, f.blocks)
        scratch.install(f.x, f.p)
        zero = self._auto_zero()
        zero = sk.AutoZero(zero.zones, zero.hint.copy(), zero.table.copy(), zero.limits)
        names = [s for s in self.model.sensors if s != "lateral_pseudo"]
        lay = self.layout([dict.fromkeys(names, 0.0)])
        values = np.zeros(sk.N_VALUES)
        values[sk.V_SPEED] = speed_mps
        counts = np.array((1, -1, 0, lay.last, sk.TRACK_GIVEN, sk.MID_POINT), dtype=np.int64)
        for track in (sk.TRACK_GIVEN, sk.TRACK_LOOKUP) if self.looks_up else (sk.TRACK_GIVEN,):
            counts[sk.C_TRACK] = track
            sk.stamp_context(sk.new_context(
                scratch.state(), f.gate, f.blocks, scratch.work, self._step(d), lay.readings,
                zero, self._no_bank, self._scales, self._table, values, counts))

    def run(self, lay: StampLayout, z, t_s: float, chainage_m: float, speed_mps: float,
            accel_mps2: float, clock: tuple, same: bool, given: GivenInputs | None, stepping,
            collect, counted: int) -> CreepForceEstimate | None:
        """The stamp of readings ``z`` (in ``lay``'s order) and its estimate (None: no
        reading in ``lay``), in one call from the estimator.

        ``clock`` is ``CreepForceEstimator._clock``'s (Δt of the predict, 0: none; its
        mid-point chainage, None: the inputs now are taken; its speed; whether the
        pseudo-measurement is due); ``same``: the chainage and speed are the last stamp's
        (its inputs now are reused). The inputs are looked up here, or ``given``. The response
        bank steps on ``stepping`` (its hypotheses); without a step here ``collect(t_s,
        names, readings, inputs)`` (None: no bank) gives the bank its auto-zeroed readings and
        returns its response. ``counted``: the estimator's non-finite readings before this
        stamp. Leaves the stamp's inputs now, its non-finite readings and whether the
        estimate is finite in :attr:`now`, :attr:`nonfinite` and :attr:`finite`, for the
        estimator's books."""
        o, v = self._call_kernel(lay, z, t_s, chainage_m, speed_mps, accel_mps2, clock, same,
                                 given, stepping)
        self.now = now = (given.now if given is not None
                          else TrackInputs(*v[sk.OUT_NOW:sk.OUT_CREEPAGE], speed_mps))
        self.nonfinite = nonfinite = int(v[sk.OUT_NONFINITE])
        self.finite = False
        if lay.sensor is None:
            return None
        self.finite = v[sk.OUT_FINITE] == 1.0
        response = None
        if stepping is not None:
            bank = self.model.response_bank
            if v[sk.OUT_BANK] < 0.0:  # a non-finite reading: the bank restarts (its update)
                bank.reset()
            elif bank.stepped(t_s):
                response = tuple(v[sk.OUT_LL:sk.OUT_Q]), tuple(v[sk.OUT_Q:sk.OUT_NOW])
        elif collect is not None:
            m = len(lay.names)
            response = collect(t_s, lay.names, v[sk.OUT_READINGS + m:sk.OUT_READINGS + 2 * m],
                               now)
        return self._estimate(o, v, lay, t_s, chainage_m, counted + nonfinite, response)

    def _call_kernel(self, lay: StampLayout, z, t_s: float, chainage_m: float,
                     speed_mps: float, accel_mps2: float, clock: tuple, same: bool,
                     given: GivenInputs | None, stepping) -> tuple[np.ndarray, list]:
        """:func:`~rail_adhesion.estimation.stamp_kernel.stamp` on the stamp's records
        (:meth:`run`); its output numbers as an array of their own and as a list."""
        lay.fill(*z)
        dt_s, x_mid, v_mid, due = clock
        steps, step = 0, self._no_step
        if dt_s > 0.0:
            steps, d = self._discretisation.steps(dt_s)
            step = self._step(d)
        if given is None:
            self._fill_clock(t_s, chainage_m, speed_mps, x_mid or 0.0, v_mid, accel_mps2)
            self._fill_counts(steps, self._pseudo_row if due else -1, stepping is not None,
                              lay.last, sk.TRACK_LOOKUP_MID if same else sk.TRACK_LOOKUP,
                              sk.MID_NOW if x_mid is None else sk.MID_POINT)
        else:
            u = given.mid[:3] if given.mid is not None and steps else (0.0, 0.0, 0.0)
            self._values[:] = (t_s, chainage_m, speed_mps, 0.0, speed_mps, 0.0,
                               *given.now[:5], given.pseudo[1], *u)
            self._counts[:] = (steps, given.pseudo[0], stepping is not None, lay.last,
                               sk.TRACK_GIVEN, sk.MID_POINT)
        f = self._filter
        self._call(self._context_of((f.state(), f.gate, f.blocks, f.work, step, lay.readings,
                                     self._auto_zero(), self._bank_step(stepping),
                                     self._scales, self._table, self._values, self._counts)))
        o = lay.readings.out.copy()
        return o, o.tolist()

    def _estimate(self, o: np.ndarray, v: list, lay: StampLayout, t_s: float,
                  chainage_m: float, nonfinite_readings: int, response) -> CreepForceEstimate:
        """The estimate from the kernel's numbers (``o``, its list ``v``;
        ``nonfinite_readings``: the estimator's count with this stamp's)."""
        model = self.model
        if self.looks_up:  # the kernel's creepages
            s = (v[sk.OUT_CREEPAGE], v[sk.OUT_CREEPAGE + 1])
        else:
            speed = self.now.speed_mps
            s = (math.nan, math.nan)
            if speed >= model.min_speed_mps:
                s = creepages(model.model, v[Y], v[YD], v[PSI], v[PSID], speed,
                              self.now.curvature_per_m)
        c = sk.OUT_COUNTS
        health = Health(int(v[c]), int(v[c + 1]), nonfinite_readings, int(v[c + 2]),
                        v[c + 3] > 0.0)
        m = len(lay.names)
        cal = model.calibration
        return make_estimate(t_s, chainage_m, lay.sensor, o[sk.OUT_STATE:sk.OUT_VAR],
                             o[sk.OUT_VAR:sk.OUT_FORCE_COV],
                             o[sk.OUT_FORCE_COV:sk.OUT_RATE].reshape(2, 2), s,
                             (v[sk.OUT_RATE], v[sk.OUT_RATE + 1]),
                             o[sk.OUT_READINGS + m - lay.last:sk.OUT_READINGS + m],
                             v[sk.OUT_NIS], int(v[sk.OUT_DOF]), health,
                             cal.calibrated_at(v[sk.OUT_CAL_LENGTH]), self._offsets(cal),
                             response)

    def _offsets(self, cal) -> dict[str, float]:
        """The calibrator's offsets by sensor; the last stamp's dict while they are unchanged
        (outside the zones: most stamps), since no estimate's dict is ever changed."""
        values = cal.table[4].tobytes()  # bit for bit
        held = self._held_offsets
        if held is None or held[0] != values or held[2] is not cal:
            held = self._held_offsets = (values, cal.offsets, cal)
        return held[1]
