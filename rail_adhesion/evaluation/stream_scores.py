"""The scores of ``rail-adhesion evaluate`` accumulated while a run streams
(:func:`rail_adhesion.pipeline.stream.run_stream`), so that memory does not grow with the route.

A run's scores (evaluation/detection.py, force_summary.py, braking.py) read its truth in two
ways, and both are kept small here:

* **Sums over samples** — the force RMS errors per segment (flange contact and settling apart),
  the curve body's RMS of the truth, the Dry / Wet track braked over — are sums of squares
  and counts per segment class, carried from part to part (:class:`ForceTally`,
  :class:`StreamScorer`). Each sum is exact (:class:`ExactSum`), rounded once at the end, as
  the whole-run scores round theirs (``math.fsum``): the same number bit for bit, wherever the
  parts were cut.
* **Look-ups at a few points** — the true chainage at an event's opening time, the time and
  the reported chainage at a patch start, the true chainage of an event start or a window
  end given in reported chainage, a window's truth samples — are answered for exactly the
  keys the run will ask, as the truth passes them: the detector's outputs name the keys, and
  a trail of the latest :data:`TRAIL_M` metres of truth (longer while an event is open)
  holds what the answers need. Each answer is the whole run's ``np.interp`` over the same
  two bracketing samples: where the series rises (time, true chainage) the trail holds the
  bracket; the reported chainage does not rise monotonically, and there the few samples
  around a value's crossings are kept and numpy's search is followed over the run's length
  (:class:`_Crossings`). The same number, bit for bit.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from rail_adhesion.detection.outputs import EVENT_CLOSED, EVENT_OPEN, AdhesionEvent, AdhesionState
from rail_adhesion.evaluation.braking import (
    _DRY_WET,
    BRAKE_DEMAND_N,
    braking_scores_from,
    run_braking_inputs,
)
from rail_adhesion.evaluation.detection import score_detections
from rail_adhesion.evaluation.force_accuracy import (
    DEFAULT_SETTLE_M,
    FLANGE_CASE_FRACTION,
    SEGMENT_NAMES,
)
from rail_adhesion.evaluation.force_summary import finite_or_none

__all__ = ["TRAIL_M", "ExactSum", "ForceTally", "StreamScorer"]

#: truth kept behind the train [m]: a window (20 m) and the position's correction (a few m)
#: with a wide margin; an open event keeps its whole length
TRAIL_M = 300.0
#: a reported value's crossings are taken once the train has reported this much more [m]
#: (its set-backs are below a metre)
CAPTURE_M = 20.0


class ExactSum:
    """A running sum of float64 values held exactly (non-overlapping partials); ``value`` is
    the exact sum rounded once, whatever the order and grouping of the additions."""

    def __init__(self) -> None:
        self._partials: list[float] = []

    def add(self, values) -> None:
        terms = self._partials + np.asarray(values, dtype=float).ravel().tolist()
        out: list[float] = []
        while terms:
            s = math.fsum(terms)  # the exact sum of the terms, rounded once
            if s == 0.0 or not math.isfinite(s):
                if not math.isfinite(s):
                    out = [s]
                break
            out.append(s)
            terms.append(-s)  # what is left: exact, as fsum's partials are
            if len(out) > 40:  # only pathological exponent spreads need more words
                break
        self._partials = out

    @property
    def value(self) -> float:
        return math.fsum(self._partials) if self._partials else 0.0


def _rms(total: ExactSum, n: int) -> float:
    return math.sqrt(total.value / n) if n else math.nan



class ForceTally:
    """:func:`rail_adhesion.evaluation.force_summary.force_scores` of a run fed part by part:
    the rules of :func:`rail_adhesion.evaluation.force_accuracy.evaluate` (settling after a
    segment change, after a flange contact and before calibration; flange samples apart)
    with their state carried across parts, and sums of squares per segment."""

    def __init__(self, settle_m: float = DEFAULT_SETTLE_M) -> None:
        self.settle_m = float(settle_m)
        self.err_sq = {c: (ExactSum(), ExactSum()) for c in SEGMENT_NAMES}  # F_y, M_z
        self.n_scored = dict.fromkeys(SEGMENT_NAMES, 0)
        self.curve_sq = (ExactSum(), ExactSum())  # the truth over the curve body
        self.n_curve = 0
        self.n_curve_flange = 0
        self._starts = [0.0]  # chainage of every segment change so far (the route start first)
        self._last_segment: int | None = None
        self._last_flange_m = -math.inf
        self._n_estimates = 0
        self._carry: tuple | None = None  # estimates stamped after the part's last sample
        self._last_sample: tuple | None = None

    def add(self, truth, record) -> None:
        """A part's truth samples and the estimates stamped in it."""
        t_ns = np.round(truth.t_s * 1e9).astype(np.int64)
        est = (np.asarray(record.t_ns, np.int64), record.lateral_force_n, record.yaw_moment_nm,
               np.asarray(record.calibrated, bool))
        if self._carry is not None:
            est = tuple(np.concatenate([a, b]) for a, b in zip(self._carry, est, strict=True))
        idx = np.searchsorted(t_ns, est[0])  # estimate k belongs to sample idx[k]
        here = idx < t_ns.size  # the rest belong to the next part's first sample
        self._carry = tuple(a[~here] for a in est) if not here.all() else None
        segment = truth.segment.astype(int)
        self._add_changes(segment, truth.chainage_m)
        self._last_sample = (truth.chainage_m[-1:], segment[-1:], truth.lateral_force_n[-1:],
                             truth.yaw_moment_nm[-1:], truth.flange_force_n[-1:])
        k = idx[here]
        self._score(truth.chainage_m[k], segment[k], truth.lateral_force_n[k],
                    truth.yaw_moment_nm[k], truth.flange_force_n[k],
                    *(a[here] for a in est[1:]))

    def finish(self) -> None:
        """Estimates after the run's last sample count at it (the whole run's clip)."""
        if self._carry is not None and self._last_sample is not None and self._carry[0].size:
            n = self._carry[0].size
            x, seg, fy, mz, fl = (np.repeat(a, n) for a in self._last_sample)
            self._score(x, seg, fy, mz, fl, *self._carry[1:])
        self._carry = None

    def _add_changes(self, segment: np.ndarray, chainage_m: np.ndarray) -> None:
        prev = np.concatenate([[segment[0] if self._last_segment is None
                                else self._last_segment], segment[:-1]])
        self._starts += np.asarray(chainage_m)[segment != prev].tolist()
        self._last_segment = int(segment[-1])

    def _score(self, x, seg, fy_true, mz_true, flange, fy_est, mz_est, calibrated) -> None:
        if x.size == 0:
            return
        ef, em = fy_est - fy_true, mz_est - mz_true
        in_flange = np.abs(flange) > 0.0
        starts = np.asarray(self._starts)
        since = x - starts[np.searchsorted(starts, x, side="right") - 1]
        first = np.arange(self._n_estimates, self._n_estimates + x.size) > 0
        settling = ((since < self.settle_m) & first) | ~calibrated
        last_fl = np.maximum.accumulate(np.concatenate(
            [[self._last_flange_m], np.where(in_flange, x, -np.inf)]))
        self._last_flange_m = float(last_fl[-1])
        settling |= ~in_flange & (x - last_fl[1:] < self.settle_m)
        curve = seg == 2
        self.curve_sq[0].add(fy_true[curve] ** 2)
        self.curve_sq[1].add(mz_true[curve] ** 2)
        self.n_curve += int(curve.sum())
        self.n_curve_flange += int(in_flange[curve].sum())
        for code in SEGMENT_NAMES:
            ok = (seg == code) & ~settling & ~in_flange
            self.err_sq[code][0].add(ef[ok] ** 2)
            self.err_sq[code][1].add(em[ok] ** 2)
            self.n_scored[code] += int(ok.sum())
        self._n_estimates += x.size

    def scores(self) -> dict:
        """The plain data of ``force_scores`` (NaN becomes None)."""
        self.finish()
        rms_fy, rms_mz = (_rms(s, self.n_curve) for s in self.curve_sq)
        fraction = self.n_curve_flange / self.n_curve if self.n_curve else 0.0
        segments = {}
        for code, name in SEGMENT_NAMES.items():
            n = self.n_scored[code]
            err_fy, err_mz = (_rms(s, n) for s in self.err_sq[code])
            segments[name] = {"n_scored": n, "norm_err_fy": finite_or_none(err_fy / rms_fy),
                              "norm_err_mz": finite_or_none(err_mz / rms_mz),
                              "rms_err_fy_n": finite_or_none(err_fy),
                              "rms_err_mz_nm": finite_or_none(err_mz)}
        return {"flange_case": bool(fraction > FLANGE_CASE_FRACTION),
                "flange_fraction_curve": float(fraction), "segments": segments}


class _Trail:
    """The latest truth samples: their index in the run, time [s], true chainage [m], the
    chainage the train reported then [m], condition code, braking."""

    FIELDS: ClassVar[tuple[str, ...]] = ("i", "t", "x", "rep", "cond", "brk")

    def __init__(self) -> None:
        self.cols = {k: np.empty(0) for k in self.FIELDS}
        self.trimmed = False  # samples dropped from the front

    def extend(self, cols: dict) -> None:
        self.cols = {k: np.concatenate([self.cols[k], cols[k]]) for k in self.FIELDS}

    def trim(self, keep_from_m: float) -> None:
        x = self.cols["x"]
        drop = min(int(np.searchsorted(x, keep_from_m)), max(x.size - 2, 0))
        if drop > 0:
            self.cols = {k: v[drop:] for k, v in self.cols.items()}
            self.trimmed = True

    def interp(self, key: float, xp: str, fp: str) -> float:
        """``np.interp`` over the trail: the whole run's where ``xp`` rises (time, true
        chainage), once the trail holds the bracket."""
        arr = self.cols[xp]
        if self.trimmed and not key >= arr[0]:
            raise RuntimeError(f"streamed scores: {key} precedes the truth kept "
                               f"({xp} from {arr[0]})")
        return float(np.interp(key, arr, self.cols[fp]))

    def passed(self, key: float, xp: str) -> bool:
        arr = self.cols[xp]
        return bool(arr.size) and bool(arr[-1] > key)


class _Queries:
    """Look-ups over rising columns, answered once the trail holds their bracket: ``kind`` →
    {key: answer}; a key is asked once."""

    #: (argument column, answer column) of each kind of look-up
    KINDS: ClassVar[dict[str, tuple[str, str]]] = {
        "true_x_at": ("t", "x"), "time_at": ("x", "t"), "reported_at": ("x", "rep")}

    def __init__(self) -> None:
        self.answers: dict[str, dict[float, float]] = {k: {} for k in self.KINDS}
        self.pending: dict[str, set[float]] = {k: set() for k in self.KINDS}

    def ask(self, kind: str, key: float) -> None:
        if math.isfinite(key) and key not in self.answers[kind]:
            self.pending[kind].add(key)

    def resolve(self, trail: _Trail, final: bool) -> list[tuple[str, float, float]]:
        """Answer what the trail can answer (everything at the end); the new answers."""
        done = []
        for kind, (xp, fp) in self.KINDS.items():
            for key in [k for k in self.pending[kind] if final or trail.passed(k, xp)]:
                self.answers[kind][key] = value = trail.interp(key, xp, fp)
                self.pending[kind].discard(key)
                done.append((kind, key, value))
        return done

    def get(self, kind: str, key: float) -> float:
        return self.answers[kind][key] if math.isfinite(key) else math.nan


def numpy_search(key: float, value, n: int, guess: int = 0) -> int:
    """numpy's ``binary_search_with_guess`` (what ``np.interp`` brackets a value with) over a
    series of ``n`` values given by ``value(i)``: the bracket j it finds, -1 below, n
    above. On a series that does not rise it is one of the crossings, picked by the path
    of the bisection (which depends on n)."""
    if key > value(n - 1):
        return n
    if key < value(0):
        return -1
    if n <= 4:
        i = 1
        while i < n and key >= value(i):
            i += 1
        return i - 1
    guess = max(min(guess, n - 3), 1)
    imin, imax = 0, n
    if key < value(guess):
        if key >= value(guess - 1):
            return guess - 1
        imax = guess - 1
        if guess > _IN_CACHE and key >= value(guess - _IN_CACHE):
            imin = guess - _IN_CACHE
    elif key < value(guess + 1):
        return guess
    elif key < value(guess + 2):
        return guess + 1
    else:
        imin = guess + 2
        if guess < n - _IN_CACHE - 1 and key < value(guess + _IN_CACHE):
            imax = guess + _IN_CACHE
    while imin < imax:
        imid = imin + ((imax - imin) >> 1)
        if key >= value(imid):
            imin = imid + 1
        else:
            imax = imid
    return imin - 1


#: numpy's LIKELY_IN_CACHE_SIZE: the search looks this far from its guess first
_IN_CACHE = 8


class _Crossings:
    """The true chainage where the train reported a value: the whole run's
    ``np.interp(value, reported, true)``. The reported chainage (the odometry placed by the
    fixes) does not rise monotonically — its noise and the fixes' corrections set it back by
    up to half a metre — so a value is crossed a few times within a metre, and which
    crossing ``np.interp`` takes depends on its bisection over the whole run. Kept for each
    value: the samples from the last one below it before its first crossing to the first one
    above it after its last (captured once the train has reported :data:`CAPTURE_M` more);
    every sample before lies below the value, every one after above, so the search over the
    whole run (:func:`numpy_search`) sees the same comparisons, and the answer is
    ``np.interp`` over the same two samples."""

    def __init__(self) -> None:
        self.pending: set[float] = set()
        self.regions: dict[float, tuple[int, np.ndarray, np.ndarray]] = {}
        self._answers: dict[float, float] = {}
        self.n_samples: int | None = None  # the run's, at its end
        self._max_key = -math.inf

    def ask(self, key: float) -> None:
        if math.isfinite(key) and key not in self.regions:
            self.pending.add(key)

    def capture(self, trail: _Trail, reported_max_m: float, final: bool) -> None:
        rep = trail.cols["rep"]
        for key in [k for k in self.pending if final or reported_max_m > k + CAPTURE_M]:
            if trail.trimmed and not rep[0] < key:
                raise RuntimeError(f"streamed scores: {key} precedes the truth kept")
            above = np.flatnonzero(rep >= key)
            below = np.flatnonzero(rep <= key)
            lo = max((above[0] if above.size else rep.size) - 1, 0)
            hi = min((below[-1] if below.size else -1) + 1, rep.size - 1)
            self.regions[key] = (int(trail.cols["i"][lo]), rep[lo:hi + 1].copy(),
                                 trail.cols["x"][lo:hi + 1].copy())
            self.pending.discard(key)
            self._max_key = max(self._max_key, key)

    def check(self, reported_m: np.ndarray) -> None:
        """Samples after a capture must lie above its value (a set-back of more than
        :data:`CAPTURE_M` would break it)."""
        if reported_m.size and float(reported_m.min()) <= self._max_key:
            late = [k for k in self.regions if k >= float(reported_m.min())]
            raise RuntimeError(f"streamed scores: the reported chainage came back below "
                               f"{late[:3]} after {CAPTURE_M} m")

    def bounds(self, key: float) -> tuple[float, float] | None:
        """The true chainage range the answer lies in (None: not captured yet)."""
        region = self.regions.get(key)
        return None if region is None else (float(region[2][0]), float(region[2][-1]))

    def answer(self, key: float) -> float:
        if not math.isfinite(key):
            return math.nan
        if key not in self._answers:
            i0, rep, x = self.regions[key]
            n = int(self.n_samples)

            def value(i: int) -> float:
                k = i - i0
                return -math.inf if k < 0 else math.inf if k >= rep.size else float(rep[k])

            j = numpy_search(key, value, n)
            if j in (-1, n, n - 1):
                k = 0 if j == -1 else rep.size - 1
                self._answers[key] = float(x[k])
            else:
                k = j - i0
                self._answers[key] = float(np.interp(key, rep[k:k + 2], x[k:k + 2]))
        return self._answers[key]


class StreamScorer:
    """Observes a streamed run (:func:`~rail_adhesion.pipeline.stream.run_stream`'s
    ``observer``) and gives the scores ``evaluate`` gives of the whole run (module
    docstring): :meth:`scores` → the detection scores with ``forces`` and, for a speed
    profile, ``braking``."""

    def __init__(self, settle_m: float = DEFAULT_SETTLE_M) -> None:
        self.settle_m = settle_m
        self.begin(None)

    def begin(self, scenario) -> None:
        """A (re)start of the run: everything from scratch."""
        self.scenario = scenario
        self.forces = ForceTally(self.settle_m)
        self.trail = _Trail()
        self.queries = _Queries()
        self.crossings = _Crossings()
        self._n_samples = 0
        self.detections: list = []
        self.scored_from: float | None = None
        self._est: tuple = (np.empty(0), np.empty(0))  # the last estimate: stamp [s], placed
        self._pending: dict | None = None  # samples waiting for the estimate after them
        self._rmax = -math.inf  # the running maximum of the reported chainage
        self._open: dict[int, float] = {}  # open events' start [m]
        self._opened: set[int] = set()
        self._braking = _BrakingTally(scenario) if scenario is not None and \
            scenario.varying_speed else None
        if scenario is not None:
            for s, _, _ in scenario.adhesion.patches:
                self.queries.ask("time_at", float(s))
                self.queries.ask("reported_at", float(s))

    def part(self, part, record, position, outputs: list) -> None:
        """One part: its truth, its estimates, the position tracker fed with its readings,
        its detector outputs (placed)."""
        truth = part.truth
        t_est = np.asarray(record.t_ns) * 1e-9
        placed = _placed_chainage(record, position)
        if self.scored_from is None and np.any(record.calibrated):
            self.scored_from = float(placed[np.asarray(record.calibrated, bool)][0])
        self.forces.add(truth, record)
        demand = truth.traction_demand_n
        cols = {"t": truth.t_s, "x": truth.chainage_m, "cond": truth.condition.astype(int),
                "brk": (np.asarray(demand, float) <= -BRAKE_DEMAND_N if demand is not None
                        else np.zeros(len(truth), bool))}
        self._reported(cols, t_est, placed, final=False)
        self._outputs(outputs)
        self._trim()

    def finish(self, outputs: list) -> None:
        """The detector's last outputs; the look-ups still open answered at the run's end."""
        self._outputs(outputs, final=True)
        self._reported(None, np.empty(0), np.empty(0), final=True)
        self._resolve(final=True)
        self.forces.finish()

    def _reported(self, cols: dict | None, t_est, placed, final: bool) -> None:
        """Samples whose reported chainage is known (the estimates around them are in) join
        the trail: the whole run's interpolation over the same two estimates."""
        pending = self._pending
        if cols is not None:
            pending = cols if pending is None else {k: np.concatenate([pending[k], cols[k]])
                                                     for k in cols}
        if pending is None or not len(pending["t"]):
            return
        xp = np.concatenate([self._est[0], t_est])
        fp = np.concatenate([self._est[1], placed])
        n_ready = len(pending["t"]) if final else int(np.searchsorted(
            pending["t"], xp[-1], side="right")) if xp.size else 0
        if xp.size:
            self._est = (xp[-1:], fp[-1:])
        ready = {k: v[:n_ready] for k, v in pending.items()}
        self._pending = {k: v[n_ready:] for k, v in pending.items()}
        if not n_ready:
            return
        ready["rep"] = np.interp(ready["t"], xp, fp) if xp.size else ready["x"].copy()
        ready["i"] = np.arange(self._n_samples, self._n_samples + n_ready, dtype=float)
        self._n_samples += n_ready
        self._rmax = max(self._rmax, float(ready["rep"].max()))
        self.crossings.check(ready["rep"])
        if self._braking is not None:
            self._braking.add(ready)
        self.trail.extend(ready)
        self._resolve(final=False)

    def _trim(self) -> None:
        """Drop the truth no look-up can ask for any more: more than :data:`TRAIL_M` behind
        the train, an open event's start and a window still waiting for its samples."""
        x = self.trail.cols["x"]
        if not x.size:
            return
        keep = min([float(x[-1]), *self._open.values()]) - TRAIL_M
        if self._braking is not None:
            keep = min(keep, self._braking.oldest_window_m() - TRAIL_M)
        self.trail.trim(keep)

    def _outputs(self, outputs: list, final: bool = False) -> None:
        q = self.queries
        for d in outputs:
            if isinstance(d, AdhesionEvent):
                self.crossings.ask(float(d.start_chainage_m))
                if d.status == EVENT_OPEN and d.event_id not in self._opened:
                    self._opened.add(d.event_id)
                    q.ask("true_x_at", float(d.stamp_s))
                if d.status == EVENT_CLOSED:
                    self._open.pop(d.event_id, None)
                else:
                    self._open[d.event_id] = float(d.start_chainage_m)
            elif isinstance(d, AdhesionState) and self._braking is not None:
                self.crossings.ask(float(d.window_start_m))
                self.crossings.ask(float(d.chainage_m))
                self._braking.windows.add((float(d.window_start_m), float(d.chainage_m)))
        self.detections += outputs
        if not final:
            self._resolve(final=False)

    def _resolve(self, final: bool) -> None:
        chained = False
        for kind, _, value in self.queries.resolve(self.trail, final):
            if kind == "true_x_at":  # the time at that chainage (an event's latency)
                self.queries.ask("time_at", value)
                chained = True
        if chained or final:  # the chainages just asked, while the trail still holds them
            self.queries.resolve(self.trail, final)
        self.crossings.capture(self.trail, self._rmax, final)
        if final:
            self.crossings.n_samples = self._n_samples
        if self._braking is not None:
            self._braking.resolve(self.trail, self.crossings, final)

    # -- the look-ups of evaluation/detection.py (RunLookups) and braking.py (SampleFacts) --

    def true_x_at(self, t_s: float) -> float:
        return self.queries.get("true_x_at", t_s)

    def time_at(self, x_m: float) -> float:
        return self.queries.get("time_at", x_m)

    def reported_at(self, x_m: float) -> float:
        return self.queries.get("reported_at", x_m)

    def true_x_of(self, reported_m: float) -> float:
        return self.crossings.answer(reported_m)

    def scores(self) -> dict:
        """The run's scores, as :func:`rail_adhesion.evaluation.batch.run_one` gives them."""
        sc = self.scenario
        calibrated = self.scored_from is not None
        scored_from = self.scored_from if calibrated else 0.0
        out = score_detections(sc, calibrated, scored_from, self.detections, self)
        out["forces"] = self.forces.scores()
        if self._braking is not None:
            patches, events, windows = run_braking_inputs(self.detections, sc.adhesion,
                                                          out["scored_from_m"])
            out["braking"] = braking_scores_from(self._braking.facts(self), patches, events,
                                                 windows)
        return out


def _placed_chainage(record, position) -> np.ndarray:
    """The chainage the train reported at each estimate (pipeline/positioning.py
    ``run_chainage``: the tracker's state at the estimate's stamp)."""
    x = np.asarray(record.chainage_m, dtype=float)
    if position is None or not position.config.enabled:
        return x.copy()
    return np.array([position.chainage(s, t * 1e-9) for t, s in
                     zip(np.asarray(record.t_ns).tolist(), x.tolist(), strict=True)], float)


class _BrakingTally:
    """What the braking measures read from the truth samples (braking.py ``SampleFacts``),
    accumulated as the samples join the trail: the braking stretches, the Dry / Wet chainage
    braked over, each Low / Very Low patch's braking share and position error at its start,
    and each window's truth samples."""

    def __init__(self, scenario) -> None:
        self.patches = [(float(s), float(e)) for s, e, _ in scenario.adhesion.patches]
        self.inside = {p: [0, 0] for p in self.patches}  # samples in [p0, p1), braking
        self.position_error: dict[float, float] = {}
        self.stretches: list[tuple[float, float]] = []
        self.braked = ExactSum()
        self.windows: set[tuple[float, float]] = set()  # asked, not answered yet
        self.window_samples: dict[tuple[float, float], tuple] = {}
        self._run_start: float | None = None  # the braking stretch going on
        self._last_x = math.nan  # its last sample's chainage
        self._prev: tuple[float, bool] | None = None  # the previous sample's x, braking
        self._first: tuple[float, float] | None = None  # the run's first sample's x, rep

    def add(self, s: dict) -> None:
        x, brk, rep = s["x"], s["brk"].astype(bool), s["rep"]
        if self._first is None:
            self._first = (float(x[0]), float(rep[0]))
        x_prev = np.concatenate([[x[0] if self._prev is None else self._prev[0]], x])
        step = np.abs(np.diff(x_prev))
        if self._prev is None:
            step[0] = 0.0  # the first sample has no step (the whole run's diff starts at 1)
        dry_wet = np.isin(s["cond"], _DRY_WET)
        self.braked.add(step[brk & dry_wet])
        self._stretches(x, brk)
        for p0, p1 in self.patches:
            inside = (x >= p0) & (x < p1)
            self.inside[(p0, p1)][0] += int(inside.sum())
            self.inside[(p0, p1)][1] += int(brk[inside].sum())
            if p0 not in self.position_error and np.any(x >= p0):
                k = int(np.argmax(x >= p0))
                self.position_error[p0] = float(rep[k] - x[k])
        self._prev = (float(x[-1]), bool(brk[-1]))

    def _stretches(self, x: np.ndarray, brk: np.ndarray) -> None:
        """Runs of consecutive braking samples, one going on across the parts."""
        prev = self._prev[1] if self._prev is not None else False
        before = np.concatenate([[prev], brk[:-1]])
        after = np.concatenate([brk[1:], [False]])
        if self._run_start is not None and not brk[0]:  # it ended with the previous part
            self.stretches.append((self._run_start, self._last_x))
            self._run_start = None
        queue = [self._run_start] if self._run_start is not None else []
        queue += x[brk & ~before].tolist()  # where stretches start
        self._run_start = None
        for k in np.flatnonzero(brk & ~after).tolist():  # where they end (or the part does)
            start = queue.pop(0)
            if k == x.size - 1:  # still braking at the part's end
                self._run_start, self._last_x = start, float(x[k])
            else:
                self.stretches.append((start, float(x[k])))

    def oldest_window_m(self) -> float:
        return min((w0 for w0, _ in self.windows), default=math.inf)

    def resolve(self, trail: _Trail, crossings: _Crossings, final: bool) -> None:
        """Keep what a window's verdict needs once its ends' crossings are captured and the
        truth has passed them: its truth samples between the ranges its ends can take in
        true chainage as counts, those within the ranges one by one (the ends themselves
        are known at the run's end, :meth:`_Crossings.answer`)."""
        x = trail.cols["x"]
        for w in list(self.windows):
            ra, rb = crossings.bounds(w[0]), crossings.bounds(w[1])
            if ra is None or rb is None or not (final or (x.size and x[-1] >= rb[1])):
                continue
            if trail.trimmed and not x[0] < ra[0]:
                raise RuntimeError(f"streamed scores: window {w} precedes the truth kept")
            span = (x >= ra[0]) & (x < rb[1])
            core = span & (x > ra[1]) & (x < rb[0])  # inside whatever the ends turn out
            edge = span & ~core
            cond, brk = trail.cols["cond"], trail.cols["brk"].astype(bool)
            self.window_samples[w] = (int(core.sum()), int(brk[core].sum()),
                                      np.unique(cond[core]), x[edge].copy(),
                                      cond[edge].copy(), brk[edge].copy())
            self.windows.discard(w)

    def window_answer(self, w: tuple[float, float], to_true) -> tuple | None:
        """(the conditions, the braking share) of the window's truth samples, as braking.py
        ``SampleFacts.window_samples`` (None: no sample)."""
        n_core, brk_core, codes, x, cond, brk = self.window_samples[w]
        inside = (x >= to_true(w[0])) & (x < to_true(w[1]))
        n = n_core + int(inside.sum())
        if n == 0:
            return None
        return (np.unique(np.concatenate([codes, cond[inside]])),
                (brk_core + int(brk[inside].sum())) / n)

    def facts(self, scorer: StreamScorer) -> _StreamFacts:
        if self._run_start is not None:  # a stretch still braking at the run's end
            self.stretches.append((self._run_start, self._last_x))
            self._run_start = None
        return _StreamFacts(self, scorer)


class _StreamFacts:
    """braking.py's ``SampleFacts`` questions answered from a :class:`_BrakingTally`."""

    def __init__(self, tally: _BrakingTally, scorer: StreamScorer) -> None:
        self.tally = tally
        self.to_true = scorer.true_x_of
        self.stretches = tally.stretches
        self.braked_km = tally.braked.value / 1e3

    def patch_braking(self, p0: float, p1: float) -> float:
        n, braking = self.tally.inside[(p0, p1)]
        return braking / n if n else 0.0

    def position_error(self, p0: float) -> float:
        if p0 in self.tally.position_error:
            return self.tally.position_error[p0]
        x0, rep0 = self.tally._first  # no sample reaches p0: the whole run's argmax is 0
        return float(rep0 - x0)

    def window_samples(self, w0: float, w1: float):
        return self.tally.window_answer((w0, w1), self.to_true)
