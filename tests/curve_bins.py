"""Hand-built detector bins of a window in a curve, shared by the flange-contact tests."""

from __future__ import annotations

import numpy as np

from rail_adhesion.detection.bins import BinStore


def curve_bins(vehicle, speed_mps: float, moment_level: float, best_nis: float,
               length_m: int = 40, lateral_over_q: float = 0.0) -> BinStore:
    """1 m bins in a curve: no creepage (no slope fit), |M_z|/(2a Q) = ``moment_level`` and
    F_y/2 = ``lateral_over_q`` × Q in every bin, a bank whose four hypotheses misfit equally
    (mean NIS ``best_nis``, equal log-likelihoods)."""
    q, a, n = vehicle.wheel_load_n, vehicle.half_contact_spacing_m, 12.0
    x = np.arange(length_m) + 0.5
    t0 = x / speed_mps
    one = np.ones(length_m)
    cols = {"n": n * one, "t_first": t0, "t_last": t0 + 0.9 / speed_mps, "x_first": x - 0.45,
            "x_last": x + 0.45, "f_y": 2.0 * lateral_over_q * q * n * one,
            "m_z": moment_level * q * 2.0 * a * n * one,
            "s_y": 0.0 * one, "s_x": 0.0 * one, "var_f": 1e4 * n * one, "var_m": 2e4 * n * one,
            "n_var": n * one, "n_hint": n * one, "n_hint_true": 0.0 * one, "n_bank": n * one,
            "index": np.arange(length_m)}
    for j in range(4):
        cols[f"ll_{j}"] = -best_nis * n * one
        cols[f"nis_{j}"] = best_nis * n * one
    store = BinStore()
    store.set_columns(cols)
    store.final = length_m - 1
    return store
