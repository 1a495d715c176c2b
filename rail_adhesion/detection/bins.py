"""Chainage bins: the sums over the samples of each bin (stream: one :class:`Bin` at a time;
batch: every bin at once as columns, the same additions in the same order), and the store the
windows read them from (sums turned into means)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["FIELDS", "LL", "NIS", "Bin", "BinStore", "accepted_samples", "add_sample",
           "bin_columns"]

FIELDS = ("n", "t_first", "t_last", "x_first", "x_last", "f_y", "m_z", "s_y", "s_x",
           "var_f", "var_m", "n_var", "n_hint", "n_hint_true", "n_bank",
           "ll_0", "ll_1", "ll_2", "ll_3", "nis_0", "nis_1", "nis_2", "nis_3")
LL = ("ll_0", "ll_1", "ll_2", "ll_3")
NIS = ("nis_0", "nis_1", "nis_2", "nis_3")


@dataclass
class Bin:
    """Sums over the samples of one chainage bin (sequential sums: stream = batch)."""

    index: int
    n: int = 0
    t_first: float = math.nan
    t_last: float = math.nan
    x_first: float = math.nan
    x_last: float = math.nan
    f_y: float = 0.0
    m_z: float = 0.0
    s_y: float = 0.0
    s_x: float = 0.0
    var_f: float = 0.0
    var_m: float = 0.0
    n_var: int = 0
    n_hint: int = 0
    n_hint_true: int = 0
    n_bank: int = 0
    ll_0: float = 0.0
    ll_1: float = 0.0
    ll_2: float = 0.0
    ll_3: float = 0.0
    nis_0: float = 0.0
    nis_1: float = 0.0
    nis_2: float = 0.0
    nis_3: float = 0.0


def add_sample(b: Bin, t, x, f_y, m_z, s_y, s_x, var_f, var_m, hint, ll=None,
               nis=None) -> None:
    """Add one estimate to the sums of its bin (``hint`` None: no flange indication;
    ``ll``/``nis`` None or non-finite: no response-bank reading)."""
    if b.n == 0:
        b.t_first, b.x_first = t, x
    b.n += 1
    b.t_last, b.x_last = t, x
    b.f_y += f_y
    b.m_z += m_z
    b.s_y += s_y
    b.s_x += s_x
    if math.isfinite(var_f) and math.isfinite(var_m):
        b.var_f += var_f
        b.var_m += var_m
        b.n_var += 1
    if hint is not None:
        b.n_hint += 1
        b.n_hint_true += int(bool(hint))
    if ll is not None and nis is not None:
        l0, l1, l2, l3 = (float(v) for v in ll)
        q0, q1, q2, q3 = (float(v) for v in nis)
        if all(math.isfinite(v) for v in (l0, l1, l2, l3, q0, q1, q2, q3)):
            b.n_bank += 1
            b.ll_0 += l0
            b.ll_1 += l1
            b.ll_2 += l2
            b.ll_3 += l3
            b.nis_0 += q0
            b.nis_1 += q1
            b.nis_2 += q2
            b.nis_3 += q3


class BinStore:
    """The final bins the windows read: the stream's :class:`Bin` objects, or the batch path's
    columns (every bin at once; the stream's view of them is the bins finalised so far, up to
    position ``final``, and not yet dropped). Bins before ``kept_from`` are dropped so an
    endless run keeps flat memory."""

    def __init__(self) -> None:
        self._bins: dict[int, Bin] = {}
        self._columns: dict[str, np.ndarray] | None = None
        self.final = -1
        self._kept_from = -math.inf

    def finalise(self, b: Bin) -> None:
        self._bins[b.index] = b

    def set_columns(self, columns: dict[str, np.ndarray]) -> None:
        self._columns = columns

    def extend_columns(self, columns: dict[str, np.ndarray]) -> int:
        """Append bins (columns, after every bin held) to the batch columns, first dropping the
        rows before ``kept_from`` (no window reads them again: flat memory for a run fed in
        parts); returns the position of the first appended bin."""
        old = self._columns
        if old is None:
            self._columns = columns
            return 0
        drop = int(np.searchsorted(old["index"], self._kept_from, side="left")) \
            if math.isfinite(self._kept_from) else 0
        self._columns = {f: np.concatenate([old[f][drop:], columns[f]]) for f in columns}
        self.final -= drop
        return old["index"].size - drop

    def drop_before(self, lo: int) -> None:
        self._kept_from = max(self._kept_from, lo)
        if self._columns is None:
            for k in [k for k in self._bins if k < lo]:
                del self._bins[k]

    def arrays(self, start: int, end: int) -> dict[str, np.ndarray]:
        """The non-empty final bins start..end-1 still kept, as arrays (sums → means)."""
        if self._columns is not None:
            cols = self._columns
            index = cols["index"][:self.final + 1]
            lo = int(np.searchsorted(index, max(start, self._kept_from), side="left"))
            hi = int(np.searchsorted(index, end, side="left"))
            arr = {f: cols[f][lo:hi] for f in FIELDS}
            arr["index"] = index[lo:hi]
        else:
            bins = [self._bins[k] for k in range(start, end) if k in self._bins
                    and self._bins[k].n > 0]
            arr = {f: np.array([getattr(b, f) for b in bins], float) for f in FIELDS}
            arr["index"] = np.array([b.index for b in bins], int)
        n = np.maximum(arr["n"], 1.0)
        for f in ("f_y", "m_z", "s_y", "s_x"):
            arr[f] = arr[f] / n
        nv = np.maximum(arr["n_var"], 1.0)
        arr["var_f"] = np.where(arr["n_var"] > 0, arr["var_f"] / nv, np.nan)
        arr["var_m"] = np.where(arr["n_var"] > 0, arr["var_m"] / nv, np.nan)
        arr["hint"] = np.where(arr["n_hint"] > 0,
                               arr["n_hint_true"] / np.maximum(arr["n_hint"], 1.0), 0.0) >= 0.5
        return arr


def accepted_samples(chainage_m: np.ndarray, before: float = -np.inf) -> np.ndarray:
    """The stream's acceptance rule over a whole run (or a part of one whose earlier samples'
    running maximum is ``before``): a sample below the running maximum of the chainage (or
    NaN) is dropped."""
    x = chainage_m
    keep = x >= np.maximum.accumulate(np.concatenate([[before], x[:-1]]))
    keep &= ~np.isnan(x)
    return keep


def bin_columns(bin_length_m: float, keep: np.ndarray, t_s: np.ndarray, chainage_m: np.ndarray,
                forces: Sequence[np.ndarray], covariance: ArrayLike | None,
                flange_hint: ArrayLike | None, response_log_likelihood: ArrayLike | None,
                response_nis: ArrayLike | None) -> dict[str, np.ndarray] | None:
    """Every bin's sums at once (columns of :data:`FIELDS` and ``index``) over the ``keep``
    samples, or None without any: sequential ``np.bincount`` sums, the same additions in the
    same order as :func:`add_sample`. ``forces`` = (F̂_y, M̂_z, ŝ_y, ŝ_xL) columns."""
    x, t = chainage_m, t_s
    n = x.size
    sel = np.flatnonzero(keep)
    if sel.size == 0:
        return None
    bidx = np.floor(x[sel] / bin_length_m).astype(np.int64)
    uniq, first, counts = np.unique(bidx, return_index=True, return_counts=True)
    inv = np.repeat(np.arange(uniq.size), counts)  # bidx is non-decreasing (sorted)
    last = first + counts - 1

    def sums(v, where=None):
        w = v[sel] if where is None else np.where(where, v[sel], 0.0)
        return np.bincount(inv, weights=w, minlength=uniq.size)

    ts, xs = t[sel], x[sel]
    columns = {"n": counts.astype(float), "t_first": ts[first], "t_last": ts[last],
               "x_first": xs[first], "x_last": xs[last]}
    columns.update(zip(("f_y", "m_z", "s_y", "s_x"), (sums(f) for f in forces), strict=True))
    columns.update(_variance_sums(sums, n, covariance, sel))
    columns.update(_hint_sums(sums, n, flange_hint))
    columns.update(_bank_sums(sums, n, response_log_likelihood, response_nis, sel))
    columns["index"] = uniq.astype(int)
    return columns


def _variance_sums(sums, n: int, covariance: ArrayLike | None, sel: np.ndarray) -> dict:
    if covariance is None:
        var_f = var_m = np.full(n, np.nan)
    else:
        c = np.asarray(covariance, float)
        var_f, var_m = c[:, 0, 0], c[:, 1, 1]
    good = np.isfinite(var_f) & np.isfinite(var_m)
    return {"var_f": sums(var_f, good[sel]), "var_m": sums(var_m, good[sel]),
            "n_var": sums(good.astype(float))}


def _hint_sums(sums, n: int, flange_hint: ArrayLike | None) -> dict:
    hint_known = np.zeros(n, bool) if flange_hint is None else np.array(
        [h is not None for h in flange_hint])
    hint_true = np.zeros(n, bool) if flange_hint is None else np.array(
        [bool(h) if h is not None else False for h in flange_hint])
    return {"n_hint": sums(hint_known.astype(float)), "n_hint_true": sums(hint_true.astype(float))}


def _bank_sums(sums, n: int, response_log_likelihood: ArrayLike | None,
               response_nis: ArrayLike | None, sel: np.ndarray) -> dict:
    if response_log_likelihood is None or response_nis is None:
        ll = nis = np.full((n, 4), np.nan)
    else:
        ll = np.asarray(response_log_likelihood, float).reshape(n, 4)
        nis = np.asarray(response_nis, float).reshape(n, 4)
    good = (np.isfinite(ll) & np.isfinite(nis)).all(axis=1)
    out = {"n_bank": sums(good.astype(float))}
    for names, a in ((LL, ll), (NIS, nis)):
        out.update((name, sums(a[:, j], good[sel]))
                   for j, name in enumerate(names))
    return out
