"""Low-adhesion detector: creep-force estimates → adhesion class per distance window → events.

docs/detection.md §8 (slope-ratio rule, Dry/Wet only through saturation, excitation and irregularity
caveats, detector design) and §9.2 (event metrics). Pure core, no ROS; the outputs
:class:`AdhesionState` and :class:`AdhesionEvent` carry the fields of
``msg_defs/msg/AdhesionState.msg`` / ``AdhesionEvent.msg`` (the ROS header as ``stamp_s`` and
``frame_id``).

Pipeline
--------
1. **Bins.** Samples (t, x, F̂_y, M̂_z, ŝ_y, ŝ_xL, covariance, flange hint) are averaged in
   fixed chainage bins of ``bin_length_m``: a quasi-static low-pass that also decimates; bin
   means cut the errors-in-variables attenuation of the fits (§8.4) by the averaging factor.
2. **Windows** of ``window_length_m`` every ``window_hop_m`` on a chainage grid anchored at 0.
3. **Slope fits** (§8.2): F̂_y ≈ −2 k_y ŝ_y and M̂_z ≈ 2a k_x ŝ_xL, least squares through the
   origin (or with an intercept, ``fit_intercept``), r̂_y = k̂_y/f22, r̂_x = k̂_x/f11 with the
   nominal Kalker coefficients of the vehicle's patch at the static wheel load W/2.
   A channel is used only when its RMS creepage reaches ``min_rms_creepage`` (excitation gate,
   §8.4), it has ``min_bins_per_fit`` bins, and the origin-fit R² = (ΣFŝ)²/(ΣF² Σŝ²) — the
   ratio of the forward to the reverse regression slope, the errors-in-variables bracket —
   reaches ``min_fit_r2``, and the slope opposes the creepage (r̂ > 0). The longitudinal
   channel is used only in curves (``longitudinal_min_curvature_per_m``): elsewhere its
   excitation is irregularity-driven, and the unmeasured −λ y_t/r0 term of ŝ_xL biases k̂_x
   toward LOW (§8.4).
4. **Class likelihoods from the presets.** For every configured preset the same regression is
   applied to the forces the Polach law (``contact.polach_force``, left and right wheel at
   Q = W/2, the window speed) predicts at the observed creepages: the expected secant slope
   ratio r^c of that window's operating creepage (§8.2 table, combined creep and c_jj
   included). r̂ ~ N(r^c, σ²), σ² = SE² + σ_model², SE from the fit residuals (effective sample
   count ``residual_correlation_length_m``) and the estimate covariance. Optional factors: the
   saturation check P(|F̂_wheel| ≤ μ0 Q (1 + margin)) per preset (§8.3, §8.5) and flange
   evidence. Posterior ∝ prior × likelihood. No threshold is typed in: changing the presets
   moves every decision boundary.
5. **Dry vs Wet** (§8.3): with the paper's Table 2 they share the initial slope, so at small
   creepage r^dry ≈ r^wet and their likelihoods are ≈ equal: the probability mass of "normal"
   splits ≈ evenly, the reported class is the larger one, and ``confidence`` (= its
   probability) is ≈ 0.5, which says the split is undetermined. They separate only when the
   operating creepage reaches saturation (|ŝ| ≳ 1e-3), where the predicted secant ratios differ.
6. **Flange contact** (§4.2, §4.4, §7.2, §8.5): the estimator's F̂_y then includes the flange
   force. A window is flagged when (a) the caller's ``flange_hint`` is true for ≥
   ``flange_window_fraction`` of its bins, (b) the quasi-static lateral displacement implied by
   ŝ_xL, y = r0 (aκ − ŝ_xL)/λ (§3.2 with ψ̇ ≈ 0), reaches ``flange_clearance_fraction`` of the
   flange clearance, or (c) the longitudinal channel alone favours a preset whose creep-only
   cant-deficiency limit (§4.4: m_t|a_nc| ≤ 4a max_s[F²/s]/(k_ψ+K_gψ) and < 2F_max, both from
   the preset's Polach curve) is below the window's |a_nc| while the lateral channel alone
   favours a preset that can curve creep-only: the lateral force is then the flange, not the
   creep slope. Flagged windows drop the lateral fit (§8.5); the longitudinal fit (M̂_z, no
   flange moment in the §4.2 model) remains. Flange contact is itself evidence: presets that
   could curve creep-only at this |a_nc| get the factor ``flange_evidence_factor`` (< 1); if
   |a_nc| exceeds even the Dry/Wet limits the flange says nothing about adhesion (excessive
   cant deficiency) and no factor applies. On straight track (mean |κ| below
   ``longitudinal_min_curvature_per_m``), where every preset curves creep-only, Dry and Wet get
   ``tangent_flange_evidence_factor``: their creep forces keep the wheelset off the flange
   against irregularity, those of Low and Very Low (≤ μ0 Q, physics.md §2.5) need not.
   *Hard* flange contact (the bank's best mean NIS above ``hard_flange_nis_ratio`` × 5 dof:
   the wheelset thrown onto the flange, as a nearly free Low wheelset is) gives Dry and Wet
   ``hard_flange_evidence_factor`` instead, and its friction limit allows
   ``flange_friction_allowance`` × Q for the flange's moment in M̂_z (docs/detection.md
   "Detection under mismatch: the flange windows").
7. **Events**: ``open_after_windows`` consecutive LOW/VERY_LOW windows open an event (if its
   extent ≥ ``min_event_length_m``), each further low window updates it, and
   ``close_after_windows`` consecutive windows that are not low close it (hysteresis). Start and
   end are localised by a two-slope change point over the bins of the first/last low window
   (§9.2 localisation), falling back to the window midpoint when the change is not
   significant.

Sign conventions (§1, §8.2): forces of the rails on the wheelset, ŝ_xR = −ŝ_xL (conical),
F_y = F_yL + F_yR, M_z = a (F_xR − F_xL).

Modules: :mod:`~rail_adhesion.detection.settings` (the parameters),
:mod:`~rail_adhesion.detection.bins` (1), :mod:`~rail_adhesion.detection.evidence` (3, 4, the
saturation and response-bank evidence), :mod:`~rail_adhesion.detection.classify` (2–6 for one
window), :mod:`~rail_adhesion.detection.events` and :mod:`~rail_adhesion.detection.localise` (7);
this module composes them as the streaming :class:`Detector` and the whole-run
:func:`detect_batch`, which differ only in how the bins are summed and share every decision.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from rail_adhesion.detection.bins import Bin, BinStore, accepted_samples, add_sample, bin_columns
from rail_adhesion.detection.braking import BrakingEvidence, braking_bin_sums
from rail_adhesion.detection.classify import WindowClassifier
from rail_adhesion.detection.creep_scale import (
    NOMINAL,
    BankBaseline,
    CreepScale,
    CreepScaleIdentifier,
    part_window_values,
)
from rail_adhesion.detection.events import EventTracker
from rail_adhesion.detection.evidence import (
    creep_only_cant_deficiency_limit_mps2,
    predicted_slope_ratios,
)
from rail_adhesion.detection.flange_level import flange_moment_level
from rail_adhesion.detection.localise import ChangePointLocaliser
from rail_adhesion.detection.outputs import (
    EVENT_CLOSED,
    EVENT_OPEN,
    EVENT_UPDATE,
    AdhesionEvent,
    AdhesionState,
)
from rail_adhesion.detection.settings import (
    DetectorConfig,
    detector_config_from_dict,
    load_detector_config,
)
from rail_adhesion.physics.contact import CONDITIONS, AdhesionPreset, preset_family

if TYPE_CHECKING:  # the compiled module loads numba: imported when first used
    from rail_adhesion.detection.window_kernel import Cover

__all__ = [
    "EVENT_CLOSED",
    "EVENT_OPEN",
    "EVENT_UPDATE",
    "AdhesionEvent",
    "AdhesionState",
    "Detector",
    "DetectorConfig",
    "creep_only_cant_deficiency_limit_mps2",
    "detect_batch",
    "detector_config_from_dict",
    "load_detector_config",
    "predicted_slope_ratios",
]

WINDOW_HISTORY = 2000  # window states kept for diagnostics (10 km at the default 5 m hop)

Outputs = list[AdhesionState | AdhesionEvent]


class Detector:
    """Streaming low-adhesion detector (module docstring).

    ``update(...)`` takes one creep-force estimate and returns the outputs that became due
    (:class:`AdhesionState` per completed window, then :class:`AdhesionEvent` messages);
    ``finish()`` completes the last window and closes an open event. Chainage must not
    decrease (a decreasing sample is ignored and counted in ``rejected_samples``).

    ``track`` supplies κ(x) and a_nc(x) (``curvature``, ``cant_deficiency_mps2``) and
    ``latlon``; ``presets`` (name → :class:`~rail_adhesion.physics.contact.AdhesionPreset` for
    dry, wet, low, very_low) overrides the configured family — the class models follow them.
    """

    def __init__(self, vehicle, track, config: DetectorConfig | None = None,
                 presets: Mapping[str, AdhesionPreset] | None = None) -> None:
        self.vehicle = vehicle
        self.track = track
        self.config = cfg = config if config is not None else load_detector_config()
        self.presets = _complete_family(cfg, vehicle, presets)
        self.rejected_samples = 0
        self._store = BinStore()
        self._classifier = WindowClassifier(cfg, vehicle, track, self.presets)
        self._braking = BrakingEvidence(cfg, vehicle, self.presets)  # §8.6
        self._creep = CreepScaleIdentifier(cfg)
        self._bank_baseline = BankBaseline(cfg)
        #: the bank's persistent {Low, Very Low} log-odds, as taken off the next window
        self.bank_offset = 0.0
        #: the identified creep-coefficient scale after the latest window (docs/detection.md
        #: "The creep coefficient identified on line")
        self.creep_scale: CreepScale = NOMINAL
        localiser = ChangePointLocaliser(cfg, self._store.arrays, self._classifier.bank_usable)
        self._events = EventTracker(cfg, track, localiser.locate)
        self._windows_kernel = None
        self._cur: Bin | None = None
        self._first_bin: int | None = None
        self._next_end: int | None = None
        self._keep_bins = 2 * cfg.window_bins + (cfg.open_after_windows
                                                 + cfg.close_after_windows + 4) * cfg.hop_bins
        self._last_x = -math.inf
        # the latest window states (diagnostics); bounded so an endless run keeps flat memory
        self.windows: deque[AdhesionState] = deque(maxlen=WINDOW_HISTORY)

    # -- streaming input ---------------------------------------------------------------------
    def update(self, t_s: float, chainage_m: float, lateral_force_n: float,
               yaw_moment_nm: float, creepage_y: float, creepage_x_left: float,
               covariance: ArrayLike | None = None,
               flange_hint: bool | None = None,
               response_log_likelihood: Sequence[float] | None = None,
               response_nis: Sequence[float] | None = None,
               longitudinal: Sequence[float] | None = None,
               ) -> Outputs:
        """Add one estimate. ``covariance`` = 2×2 covariance of (F̂_y, M̂_z) or None;
        ``flange_hint`` = caller's flange-contact indication for this sample, or None;
        ``response_log_likelihood``, ``response_nis`` = the estimator's response-bank outputs
        per condition (:mod:`rail_adhesion.estimation.response_bank`), or None / NaN when it gave
        none; ``longitudinal`` = the estimator's longitudinal channel (6 numbers of
        :class:`~rail_adhesion.estimation.longitudinal.LongitudinalOutput`) or None."""
        x = float(chainage_m)
        if not x >= self._last_x:
            self.rejected_samples += 1
            return []
        self._last_x = x
        b = math.floor(x / self.config.bin_length_m)
        out: Outputs = []
        if self._cur is None or b != self._cur.index:
            if self._cur is not None:
                self._store.finalise(self._cur)
                out += self._complete_windows(upto_bin=b)
            self._cur = Bin(b)
            if self._first_bin is None:
                self._init_grid(b)
        if covariance is None:
            var_f = var_m = math.nan
        else:
            c = np.asarray(covariance, float)
            var_f, var_m = float(c[0, 0]), float(c[1, 1])
        add_sample(self._cur, float(t_s), x, float(lateral_force_n), float(yaw_moment_nm),
                   float(creepage_y), float(creepage_x_left), var_f, var_m, flange_hint,
                   response_log_likelihood, response_nis)
        if longitudinal is not None:
            self._braking.add(b, longitudinal)
        return out

    def finish(self) -> Outputs:
        """End of run: complete the window ending at the last bin, close any open event."""
        out: Outputs = []
        if self._cur is not None:
            self._store.finalise(self._cur)
            out += self._complete_windows(upto_bin=self._cur.index + 1)
            self._cur = None
        return out + self._events.finish()

    # -- bins / windows ----------------------------------------------------------------------
    def _init_grid(self, first_bin: int) -> None:
        cfg = self.config
        h, w = cfg.hop_bins, cfg.window_bins
        self._first_bin = first_bin
        self._next_end = -((-(first_bin + w)) // h) * h  # first grid end with a full window

    def add_bin_columns(self, columns: dict[str, np.ndarray]) -> Outputs:
        """Batch path: every bin at once (columns of :data:`~rail_adhesion.detection.bins.FIELDS`
        and ``index``, bins in increasing order, none empty), fed through the same window and
        event machine as the stream: bin i becomes final, then the windows due before bin
        i + 1 are completed; the end of the run follows the last bin."""
        return self._add_final_bins(columns, None) + self._events.finish()

    def _add_final_bins(self, columns: dict[str, np.ndarray], next_index: int | None
                        ) -> Outputs:
        """:meth:`add_bin_columns` for final bins followed by bin ``next_index`` (None: the end
        of the run follows them; the events stay as they are)."""
        base = self._store.extend_columns(columns)
        index = columns["index"].tolist()
        if not index:
            return []
        if self._first_bin is None:
            self._init_grid(index[0])
        # every bin given is final, so the windows due before ``next_index`` (or the end) are
        # classified in one pass, in the order the stream completes them
        self._store.final = base + len(index) - 1
        return self._complete_windows(upto_bin=index[-1] + 1 if next_index is None
                                      else next_index)

    def _complete_windows(self, upto_bin: int) -> Outputs:
        """Evaluate every window whose end bin ≤ ``upto_bin`` (all its bins are final), the
        windows' arithmetic in one compiled pass (:mod:`~rail_adhesion.detection.window_kernel`)."""
        cfg = self.config
        out: Outputs = []
        if self._next_end is not None and self._next_end <= upto_bin:
            ends = np.arange(self._next_end, upto_bin + 1, cfg.hop_bins, dtype=np.int64)
            starts = ends - cfg.window_bins
            arr = self._store.arrays(int(starts[0]), int(ends[-1]))
            braking = [self._braking.loglik(st, en)
                       for st, en in zip(starts.tolist(), ends.tolist(), strict=True)]
            plain = np.array([ll is None for ll in braking])
            results = [None] * len(braking)
            cover = self._compiled().cover(arr, starts, ends)
            scales, shifts = self._persistent(arr, cover, len(starts))
            # §8.6: the braking channel is in the readable path only; the rest in one pass
            if plain.any():
                compiled = self._compiled().classify(arr, starts[plain], ends[plain],
                                                     scales[plain], shifts[plain],
                                                     cover if plain.all() else None)
                for i, res in zip(np.flatnonzero(plain).tolist(), compiled, strict=True):
                    results[i] = res
            for i in np.flatnonzero(~plain).tolist():
                st, en = int(starts[i]), int(ends[i])
                results[i] = self._classifier.classify(self._store.arrays(st, en), st, en,
                                                       braking[i], float(scales[i]),
                                                       float(shifts[i]))
                results[i].braking_slide = self._braking.slide(st, en)
            for res in results:
                if res.low and res.state.flange_contact:
                    # the tread's level between the flange's impacts (§8.5), for the event's call
                    res.flange_moment_level = flange_moment_level(
                        self.vehicle, self._store.arrays(res.start_bin, res.end_bin))
                self.windows.append(res.state)
                out.append(res.state)
                out += self._events.add(res)
            self._next_end = int(ends[-1]) + cfg.hop_bins
        self._store.drop_before(upto_bin - self._keep_bins)
        self._braking.drop_before(upto_bin - self._keep_bins)
        return out

    def _persistent(self, arr: dict[str, np.ndarray], cover: Cover, count: int
                    ) -> tuple[np.ndarray, np.ndarray]:
        """The creep-coefficient scale and the bank offset of each window, in order: the
        identifiers' estimates from the windows before it, then the window's own values added
        (neither depends on a window's class, so the windows are then classified in one pass;
        docs/detection.md "The creep coefficient identified on line"). The windows' values
        are formed for all of them at once (:func:`~rail_adhesion.detection.creep_scale.
        part_window_values`) over the ``count`` windows' covered bins in ``arr`` (``cover``:
        :meth:`~rail_adhesion.detection.window_kernel.CompiledWindows.cover`)."""
        cfg = self.config
        scales, shifts = np.ones(count), np.zeros(count)
        if not (cfg.creep_scale_identification or cfg.bank_baseline_correction):
            return scales, shifts
        log_ratio, log_odds = np.full(count, math.nan), np.full(count, math.nan)
        if cover.windows.size:
            cl = self._classifier
            log_ratio[cover.windows], log_odds[cover.windows] = part_window_values(
                cfg, self.vehicle, self.presets, arr, cover.pos, cover.offsets,
                cover.speed[cover.windows], cl._cov_scale, cl._n_eff_scale)
        for i, (ratio, odds) in enumerate(zip(log_ratio.tolist(), log_odds.tolist(),
                                              strict=True)):
            scales[i], shifts[i] = self._creep.estimate().value, self._bank_baseline.offset()
            if cfg.creep_scale_identification:
                self._creep.add(ratio)
            if cfg.bank_baseline_correction:
                self._bank_baseline.add(odds)
        # what the summary reports: the estimates with every window so far
        self.creep_scale, self.bank_offset = self._creep.estimate(), self._bank_baseline.offset()
        return scales, shifts

    def _compiled(self):
        if self._windows_kernel is None:
            from rail_adhesion.detection.window_kernel import (  # deferred: numba
                CompiledWindows,
            )

            self._windows_kernel = CompiledWindows(self._classifier)
        return self._windows_kernel


class PartDetector:
    """:func:`detect_batch` over a run fed in parts (the offline engine's stream): each part's
    estimates are binned at once; the bins a later sample may still add to — the last one —
    wait with their samples for the next part, so every bin sums its samples in one
    :func:`~rail_adhesion.detection.bins.bin_columns` call, in sample order: the same numbers
    as the whole run at once. Memory stays flat (the bin store drops what no window reads)."""

    def __init__(self, vehicle, track, config: DetectorConfig | None = None,
                 presets: Mapping[str, AdhesionPreset] | None = None) -> None:
        self.detector = Detector(vehicle, track, config, presets)
        self._max_x = -np.inf       # running maximum of the chainage so far (acceptance rule)
        self._pending: tuple | None = None  # the last bin's samples, as columns

    def add(self, t_s, chainage_m, lateral_force_n, yaw_moment_nm, creepage_y, creepage_x_left,
            covariance, response_log_likelihood, response_nis, longitudinal=None,
            valid=None) -> Outputs:
        """One part of the estimates (arrays as for :func:`detect_batch`); the outputs due."""
        det = self.detector
        x = np.asarray(chainage_m, float)
        n = x.size
        if n == 0:
            return []
        keep = np.zeros(n, dtype=bool)
        judged = np.ones(n, dtype=bool) if valid is None else np.asarray(valid, bool).reshape(n)
        xj = x[judged]
        keep[judged] = accepted_samples(xj, self._max_x)
        if xj.size:
            self._max_x = np.maximum.accumulate(np.concatenate([[self._max_x], xj]))[-1]
        det.rejected_samples += int((judged & ~keep).sum())
        if longitudinal is None:
            longitudinal = np.full((n, 6), np.nan)
        part = tuple(np.asarray(a, float)[keep] for a in (
            t_s, x, lateral_force_n, yaw_moment_nm, creepage_y, creepage_x_left,
            covariance, response_log_likelihood, response_nis, longitudinal))
        if self._pending is not None:
            part = tuple(np.concatenate([a, b]) for a, b in zip(self._pending, part,
                                                                strict=True))
        if part[0].size == 0:
            return []
        bins = np.floor(part[1] / det.config.bin_length_m)
        cut = int(np.searchsorted(bins, bins[-1], side="left"))
        self._pending = tuple(a[cut:] for a in part)
        if cut == 0:
            return []
        columns = _bin_part(det, tuple(a[:cut] for a in part))
        return det._add_final_bins(columns, int(bins[-1]))

    def finish(self) -> Outputs:
        """The end of the run: the last bin, then the events closed."""
        det = self.detector
        out: Outputs = []
        if self._pending is not None and self._pending[0].size:
            out = det._add_final_bins(_bin_part(det, self._pending), None)
        self._pending = None
        return out + det._events.finish()


def _bin_part(det: Detector, part: tuple) -> dict[str, np.ndarray]:
    """The bins of a part's samples (all kept); their braking sums go to the detector."""
    t, x, f_y, m_z, s_y, s_x, cov, ll, q, lon = part
    bin_length_m = det.config.bin_length_m
    det._braking.extend(*braking_bin_sums(det.config, np.floor(x / bin_length_m), lon))
    return bin_columns(bin_length_m, np.ones(x.size, bool), t, x, (f_y, m_z, s_y, s_x), cov,
                       None, ll, q)


def _complete_family(cfg: DetectorConfig, vehicle,
                     presets: Mapping[str, AdhesionPreset] | None) -> dict[str, AdhesionPreset]:
    """One preset per condition, in CONDITIONS order: ``presets`` or the configured family
    (the vehicle's without one); a family without Low/Very Low presets (polach2005) is
    completed from the paper's."""
    fam = cfg.preset_family or vehicle.preset_family
    family = dict(presets if presets is not None else preset_family(fam))
    missing = [c for c in CONDITIONS if c not in family]
    if missing:
        paper = preset_family("paper")
        for c in missing:
            family[c] = paper[c]
    return {c: family[c] for c in CONDITIONS}


def detect_batch(vehicle, track, config: DetectorConfig | None, t_s: ArrayLike,
                 chainage_m: ArrayLike, lateral_force_n: ArrayLike, yaw_moment_nm: ArrayLike,
                 creepage_y: ArrayLike, creepage_x_left: ArrayLike,
                 covariance: ArrayLike | None = None, flange_hint: ArrayLike | None = None,
                 presets: Mapping[str, AdhesionPreset] | None = None,
                 response_log_likelihood: ArrayLike | None = None,
                 response_nis: ArrayLike | None = None,
                 longitudinal: ArrayLike | None = None,
                 valid: ArrayLike | None = None,
                 ) -> Outputs:
    """Whole-run detection over arrays; identical to streaming + ``finish()``.

    ``covariance``: (n, 2, 2) array or None; ``flange_hint``: (n,) bool array or None;
    ``response_log_likelihood``, ``response_nis``: (n, 4) arrays or None; ``longitudinal``:
    (n, 6) the longitudinal channel (§8.6) or None; ``valid``: (n,) bool or None, the
    estimates that may be judged (the others are held back, as the streaming path's stage
    holds them, docs/estimator.md §7.13). The bins
    are accumulated vectorised (:func:`~rail_adhesion.detection.bins.bin_columns`: the same
    additions in the same order as the streaming path) and fed through the same window and
    event logic (:meth:`Detector.add_bin_columns`).
    """
    det = Detector(vehicle, track, config, presets)
    x = np.asarray(chainage_m, float)
    n = x.size
    t, f_y, m_z, s_y, s_x = (np.asarray(v, float).reshape(n) for v in (
        t_s, lateral_force_n, yaw_moment_nm, creepage_y, creepage_x_left))
    keep = np.zeros(n, dtype=bool)
    judged = np.ones(n, dtype=bool) if valid is None else np.asarray(valid, bool).reshape(n)
    # the stream's rule over the judged samples: a sample below the running maximum drops
    keep[judged] = accepted_samples(x[judged])
    det.rejected_samples = int((judged & ~keep).sum())
    columns = bin_columns(det.config.bin_length_m, keep, t, x, (f_y, m_z, s_y, s_x), covariance,
                          flange_hint, response_log_likelihood, response_nis)
    if longitudinal is not None:
        lon = np.asarray(longitudinal, float).reshape(n, 6)[keep]
        det._braking.extend(*braking_bin_sums(
            det.config, np.floor(x[keep] / det.config.bin_length_m), lon))
    return [] if columns is None else det.add_bin_columns(columns)
