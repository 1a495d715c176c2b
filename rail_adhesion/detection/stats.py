"""Small numeric functions of the detector: numpy's mean, nanmean and linear quantile without
their per-call overhead (the same operations, hence the same bits), log Φ, and the prefix SSE of
an origin (or intercept) fit used by the change-point localisation, and sums and dot products of
many windows' bins at once that are numpy's of each window alone, bit for bit."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["log_norm_cdf", "mean", "nanmean", "prefix_sse", "quantile_linear", "segment_dots",
           "segment_sums", "segments_by_length"]

Segments = list[tuple[np.ndarray, np.ndarray]]


def prefix_sse(f: np.ndarray, s: np.ndarray, intercept: bool) -> np.ndarray:
    """SSE of the best fit f ≈ b s (+ c) over the first k points, k = 0..n (0 for k < 2)."""
    z = np.zeros(1)
    cff = np.concatenate([z, np.cumsum(f * f)])
    cfs = np.concatenate([z, np.cumsum(f * s)])
    css = np.concatenate([z, np.cumsum(s * s)])
    if intercept:
        k = np.arange(f.size + 1, dtype=float)
        cf = np.concatenate([z, np.cumsum(f)])
        cs = np.concatenate([z, np.cumsum(s)])
        kk = np.maximum(k, 1.0)
        cff = cff - cf * cf / kk
        cfs = cfs - cf * cs / kk
        css = css - cs * cs / kk
    with np.errstate(divide="ignore", invalid="ignore"):
        sse = np.where(css > 0, cff - cfs * cfs / np.where(css > 0, css, 1.0), cff)
    sse[:2] = 0.0
    return np.maximum(sse, 0.0)


def mean(values: np.ndarray) -> float:
    """``np.mean`` of a non-empty float array — the same pairwise sum, the same division — as
    a Python float, without its per-call overhead (a few dozen means per window)."""
    return float(np.add.reduce(values)) / values.size


def nanmean(values: np.ndarray) -> float:
    """``np.nanmean`` of a float array with at least one non-NaN value, as :func:`mean`
    (NaNs replaced by 0 in the sum and left out of the count, as numpy does)."""
    nan = np.isnan(values)
    return float(np.add.reduce(np.where(nan, 0.0, values))) / (values.size - int(nan.sum()))


def quantile_linear(values: np.ndarray, q: float) -> float:
    """``np.quantile(values, q)`` (its default 'linear' method) of a 1-D array of finite
    values, operation for operation (numpy's ``_lerp``), without its per-call overhead: the
    detector asks for one quantile of ~20 values per window."""
    v = sorted(values.tolist())
    n = len(v)
    virtual = (n - 1) * q
    lo = min(max(math.floor(virtual), 0), n - 1)
    a, b = v[lo], v[min(lo + 1, n - 1)]
    gamma = virtual - lo if virtual < n - 1 else 0.0
    diff = b - a
    return b - diff * (1.0 - gamma) if gamma >= 0.5 else a + diff * gamma


def log_norm_cdf(z: float) -> float:
    """log Φ(z), floored at log(1e-12) so one check never dominates absolutely."""
    return max(math.log(max(0.5 * math.erfc(-z / math.sqrt(2.0)), 1e-300)), math.log(1e-12))



def segments_by_length(offsets: np.ndarray) -> Segments:
    """Segments [offsets[w], offsets[w + 1]) of a concatenation grouped by their length: per
    length > 0, (the segments w, their element positions as a (segments, length) matrix)."""
    lengths = np.diff(offsets)
    groups = []
    for length in np.unique(lengths[lengths > 0]).tolist():
        w = np.flatnonzero(lengths == length)
        groups.append((w, offsets[w][:, None] + np.arange(length)))
    return groups


def segment_sums(values: np.ndarray, groups: Segments, count: int) -> np.ndarray:
    """``np.add.reduce`` of each of ``count`` segments of ``values`` (along its last axis; 0 for
    an empty one), bit for bit: numpy sums each row of a C-contiguous array pairwise as it
    sums that row alone (``np.add.reduceat`` would add sequentially)."""
    out = np.zeros((*values.shape[:-1], count))
    for w, idx in groups:
        # contiguous rows: numpy's fancy index leaves the leading axis innermost
        out[..., w] = np.add.reduce(np.ascontiguousarray(values[..., idx]), axis=-1)
    return out


def segment_dots(a: np.ndarray, b: np.ndarray, groups: Segments, count: int) -> np.ndarray:
    """``a_w @ b_w`` of each of ``count`` segments, bit for bit: a matmul of stacked vectors
    calls the same BLAS dot product for each row as ``@`` for the pair alone."""
    out = np.zeros(count)
    for w, idx in groups:
        out[w] = np.matmul(a[idx][:, None, :], b[idx][:, :, None])[:, 0, 0]
    return out
