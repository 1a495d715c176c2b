"""The estimator's stamp on the fast backend: one compiled call per time stamp.

:class:`CompiledStamp` turns one stamp's messages into arrays — the readings in message order
and a :class:`StampLayout` of what each is (filter row, auto-zero index, D term, response-bank
column), made once per set of blocks — runs :func:`rail_adhesion.estimation.stamp_kernel.stamp`
(auto-zero, z − D u, the filter's step, the response bank's step, the estimate's numbers) on
named records whose arrays are made once and filled in place, called through
:class:`~rail_adhesion.estimation.direct_call.DirectCall`, and builds the
:class:`~rail_adhesion.estimation.records.CreepForceEstimate` from the numbers
(:func:`~rail_adhesion.estimation.records.make_estimate`). The clock, the track inputs and the
pseudo-reading stay with :class:`~rail_adhesion.estimation.estimator.CreepForceEstimator`,
which calls :meth:`CompiledStamp.run` from ``_process``; the reference backend (filterpy) runs
the same stamp through the estimator's Python path.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import NamedTuple

import numpy as np

from rail_adhesion.estimation import stamp_kernel as sk
from rail_adhesion.estimation.direct_call import DirectCall
from rail_adhesion.estimation.model import N_STATE, PSI, PSID, YD, Y, creepages
from rail_adhesion.estimation.records import CreepForceEstimate, Health, TrackInputs, make_estimate
from rail_adhesion.estimation.response_bank import BANK_SENSORS

__all__ = ["CompiledStamp", "StampLayout"]

_MAX_LAYOUTS = 64  # distinct message shapes kept (a stream has a handful)
_NO_INPUTS = (0.0, 0.0, 0.0)  # the inputs of no predict


class StampLayout(NamedTuple):
    """What the readings of one message shape are: their names in order, the estimate's
    ``sensor`` (the last non-empty message's names joined, None without any reading) and
    that message's reading count, whether the readings are exactly the response bank's blocks;
    the kernel's :class:`~rail_adhesion.estimation.stamp_kernel.StampReadings`."""

    names: tuple[str, ...]
    sensor: str | None
    last: int
    bank: bool
    readings: sk.StampReadings


class CompiledStamp:
    """The compiled stamp of one :class:`~rail_adhesion.estimation.estimator.
    CreepForceEstimator` (``backend: numpy``)."""

    def __init__(self, est) -> None:
        if sk.OUT_VAR - sk.OUT_STATE != N_STATE:
            raise ValueError("stamp_kernel's output holds the public state of N_STATE")
        self.est = est
        self._call = DirectCall(sk.stamp)
        self._layouts: dict[tuple, StampLayout] = {}
        self._steps: dict[int, tuple[object, sk.Step]] = {}
        rate_rows = np.array([-1 if i is None else i for i in est._out_rate], dtype=np.int64)
        self._scales = sk.OutputScales(np.array(est._scales, dtype=np.float64),
                                       np.array(np.ravel(est._force_scale_sq), dtype=np.float64),
                                       rate_rows)
        bank = est.response_bank
        self._conditions = np.array(bank.condition_index if bank is not None else (0, 0, 0, 0),
                                    dtype=np.int64)
        self._no_bank = sk.BankStep(np.zeros((1, 1)), np.zeros(1), np.zeros(1), np.zeros((2, 1)),
                                    self._conditions)
        self._bank: sk.BankStep = self._no_bank
        self._zero: sk.AutoZero | None = None
        self._values = np.zeros(sk.N_VALUES)
        self._counts = np.zeros(sk.N_COUNTS, dtype=np.int64)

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
        est = self.est
        names = tuple(name for message in key for name in message)
        for name in names:
            if name not in est._block:
                raise KeyError(f"sensor {name!r} is not enabled "
                               f"(enabled: {', '.join(est.sensors)})")
        last = next((m for m in reversed(key) if m), None)
        bank = len(set(names)) == len(names) and set(BANK_SENSORS) <= set(names)
        zeroed = est.calibration.index
        layout = np.array([
            [est._index[s] for s in names], [zeroed.get(s, -1) for s in names],
            [sk.D_GYRO if est._block[s][1] else (sk.D_ROW if est._block[s][2] else sk.D_NONE)
             for s in names],
            [BANK_SENSORS.index(s) if bank and s in BANK_SENSORS else -1 for s in names]],
            dtype=np.int64).reshape(4, len(names))
        d_rows = np.array([est._block[s][2] or (0.0, 0.0, 0.0) for s in names],
                          dtype=np.float64).reshape(len(names), 3)
        m = len(names)
        readings = sk.StampReadings(layout, d_rows, np.zeros(m), np.empty(sk.out_size(m)))
        return StampLayout(names, "+".join(last) if last else None, len(last or ()), bank,
                           readings)

    # -- the kernel's records (made when their arrays are replaced, else the same objects) ---
    def _step(self, d) -> sk.Step:
        """The :class:`~rail_adhesion.estimation.stamp_kernel.Step` of a discretisation."""
        held = self._steps.get(id(d))
        if held is None or held[0] is not d:
            if len(self._steps) >= _MAX_LAYOUTS:
                self._steps.clear()
            held = self._steps[id(d)] = (d, sk.Step(d.phi, d.gamma, d.qd))
        return held[1]

    def _auto_zero(self) -> sk.AutoZero:
        cal, rec = self.est.calibration, self._zero
        if rec is None or rec.table is not cal.table or rec.hint is not cal.zone_hint:
            rec = self._zero = sk.AutoZero(cal.zone_bounds, cal.zone_hint, cal.table,
                                           np.array((cal.max_gap_s, cal.decay_per_m)))
        return rec

    def _bank_step(self, stepping) -> sk.BankStep:
        if stepping is None:
            return self._no_bank
        bank, rec = self.est.response_bank, self._bank
        if (rec.fused is not stepping.fused or rec.x is not bank.state
                or rec.log_det is not stepping.log_det or rec.llq is not bank.step_arrays):
            rec = self._bank = sk.BankStep(stepping.fused, bank.state, stepping.log_det,
                                           bank.step_arrays, self._conditions)
        return rec

    def warm(self, d, inputs: TrackInputs) -> None:
        """Load the compiled stamp (a predict step with Φ̃, Γ̃, Q̃_d of ``d`` at ``inputs``), on
        scratch copies of the filter and the auto-zero (the state is not changed)."""
        est = self.est
        f = est.filter
        scratch = type(f)(f.x.size, f.gate, f.blocks)
        scratch.install(f.x, f.p)
        zero = self._auto_zero()
        zero = sk.AutoZero(zero.zones, zero.hint.copy(), zero.table.copy(), zero.limits)
        names = [s for s in est.sensors if s != "lateral_pseudo"]
        lay = self.layout([dict.fromkeys(names, 0.0)])
        values = np.array((0.0, 0.0, inputs.speed_mps, *inputs[:5], 0.0, *inputs[:3]))
        counts = np.array((1, -1, 0, lay.last), dtype=np.int64)
        self._call(scratch.state(), f.gate, f.blocks, scratch.work, self._step(d),
                   lay.readings, zero, self._no_bank, self._scales, values, counts)

    def run(self, messages: Sequence[Mapping[str, float]], t_s: float, chainage_m: float,
            speed_mps: float, inputs: TrackInputs, dt_s: float, mid: TrackInputs | None,
            pseudo: tuple[int, float], bank: bool) -> CreepForceEstimate | None:
        """The stamp (``CreepForceEstimator._process`` after the clock): ``inputs`` the
        effective inputs now, a predict over ``dt_s`` at ``mid`` (none for Δt ≤ 0 or no
        inputs), ``pseudo`` (row, reading) of the pseudo-measurement (row −1: none); the
        response bank steps when ``bank``."""
        est = self.est
        lay = self._layouts.get(tuple([tuple(m) for m in messages])) or self.layout(messages)
        rd = lay.readings
        rd.z[:] = [v for m in messages for v in m.values()]
        steps, d, u = 0, est._no_predict, _NO_INPUTS
        if mid is not None and dt_s > 0.0:
            steps, d = est.discretisation.steps(dt_s)
            u = est._effective(mid)[:3]
        rb = est.response_bank if bank else None
        stepping = None
        if rb is not None and lay.bank and (est._bank_t != t_s or not est._bank_z):
            stepping = rb.stepping(t_s, inputs.speed_mps)
        self._values[:] = (t_s, chainage_m, speed_mps, *inputs[:5], pseudo[1], *u)
        self._counts[:] = (steps, pseudo[0], stepping is not None, lay.last)
        f = est.filter
        self._call(f.state(), f.gate, f.blocks, f.work, self._step(d), rd, self._auto_zero(),
                   self._bank_step(stepping), self._scales, self._values, self._counts)
        o = rd.out.copy()
        v = o.tolist()
        est.nonfinite_readings += int(v[sk.OUT_NONFINITE])
        if lay.sensor is None:
            return None
        est.published_finite = v[sk.OUT_FINITE] == 1.0
        response = None
        if stepping is not None:
            est._bank_t, est._bank_z = t_s, {}
            if v[sk.OUT_BANK] < 0.0:  # a non-finite reading: the bank restarts (its update)
                rb.reset()
            elif rb.stepped(t_s):
                response = (tuple(v[sk.OUT_LL:sk.OUT_Q]), tuple(v[sk.OUT_Q:sk.OUT_READINGS]))
        elif rb is not None:
            m = len(lay.names)
            corrected = v[sk.OUT_READINGS + m:sk.OUT_READINGS + 2 * m]
            response = est._bank_step(t_s, lay.names, corrected, inputs)
        return self._estimate(o, v, lay, t_s, chainage_m, inputs, response)

    def _estimate(self, o, v, lay: StampLayout, t_s, chainage_m, inputs: TrackInputs,
                  response) -> CreepForceEstimate:
        """The estimate from the kernel's numbers (``o`` and its list ``v``)."""
        est = self.est
        speed = inputs.speed_mps
        s = (math.nan, math.nan)
        if speed >= est.config.min_speed_mps:
            s = creepages(est.model, v[Y], v[YD], v[PSI], v[PSID], speed,
                          inputs.curvature_per_m)
        c = sk.OUT_COUNTS
        health = Health(int(v[c]), int(v[c + 1]), est.nonfinite_readings, int(v[c + 2]),
                        v[c + 3] > 0.0)
        m = len(lay.names)
        nu = o[sk.OUT_READINGS + m - lay.last:sk.OUT_READINGS + m]
        cal = est.calibration
        return make_estimate(t_s, chainage_m, lay.sensor, o[sk.OUT_STATE:sk.OUT_VAR],
                             o[sk.OUT_VAR:sk.OUT_FORCE_COV],
                             o[sk.OUT_FORCE_COV:sk.OUT_RATE].reshape(2, 2), s,
                             (v[sk.OUT_RATE], v[sk.OUT_RATE + 1]), nu, v[sk.OUT_NIS],
                             int(v[sk.OUT_DOF]), health,
                             cal.calibrated_at(v[sk.OUT_CAL_LENGTH]), cal.offsets, response)
