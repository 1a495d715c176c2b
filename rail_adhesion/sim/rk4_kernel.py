"""Compiled hot loop of the production simulator: RK4 over a chunk of samples (docs/physics.md
§4.2).

The production configuration — conical profile, fixed normal loads (no load transfer), Polach
2005 law (§2.1, squared denominator) with linear spin (§2.5) or none, each wheel's force
limited to μQ or not, flange contact with friction (§4.5) —
is integrated here with numba: :func:`integrate_chunk` advances the state through the
precomputed substeps of :class:`rail_adhesion.sim.dynamics.Simulator` and returns, per sample, the
state, its derivatives and the contact quantities of
:class:`rail_adhesion.sim.dynamics.ContactState`. The arithmetic is that of
:meth:`rail_adhesion.sim.dynamics._Core.evaluate` for this configuration, operation for operation
(tests compare the two to rounding, and the physics tests run on this path). Every other
configuration stays on the Python path.

Constants are passed as one float64 array (:data:`CONSTANT_NAMES` order) and the presets as a
(4, 5) array [k_A, k_S, μ0, A, B] per condition code, so one compiled function serves every
vehicle and speed; ``cache=True`` keeps the machine code between processes.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from rail_adhesion.physics.contact import flange_contact, polach_wheel

__all__ = ["CONSTANT_NAMES", "N_DETAIL", "contact_detail", "contact_detail_at", "integrate_chunk"]

#: Order of the ``consts`` array.
CONSTANT_NAMES = (
    "speed_mps", "half_spacing_m", "nominal_radius_m", "conicity", "contact_angle_rad",
    "wheelset_mass_kg", "wheelset_yaw_inertia_kgm2", "suspended_mass_kg",
    "lateral_stiffness_npm", "lateral_damping_nspm", "yaw_stiffness_nmprad",
    "yaw_damping_nmsprad", "flange_clearance_m", "flange_stiffness_npm", "normal_load_n",
    "shear_ab_n", "c11", "c22", "f23_nm", "f33_nm2", "limit_to_friction", "flange_angle_rad",
    "flange_friction", "flange_radius_offset_m",
)
#: Length of a detail row: 6 derivatives, then the 24 ContactState fields in their order.
N_DETAIL = 30

_jit = numba.njit(cache=True, nogil=True)


#: Polach 2005 (§2.1) + linear spin (§2.5) on one wheel: the function the Python path calls.
_wheel = _jit(polach_wheel)
#: flange contact with friction (§4.5): the function the Python path calls.
_flange = _jit(flange_contact)


@_jit
def contact_detail(x, kappa, a_nc, dvk, y_t, y_tp, prm, c, out):
    """§4.2 right-hand side at one instant into ``out`` (:data:`N_DETAIL` floats): ẋ (6), then
    r_L, r_R, δ_L^T, δ_R^T, φ, φ̇, s_xL, s_yL, ω_L, s_xR, s_yR, ω_R, N_L, N_R, F_xL, F_yL, M_zL,
    F_xR, F_yR, M_zR, F_y, M_z, N_lat, F_fl (the ContactState order)."""
    contact_detail_at(x, kappa, a_nc, dvk, y_t, y_tp, prm, c, c[0], 0.0, out)


@_jit
def contact_detail_at(x, kappa, a_nc, dvk, y_t, y_tp, prm, c, v, xi, out):
    """:func:`contact_detail` at the speed ``v`` (instead of the constant ``c[0]``) with the
    common longitudinal creepage ``xi`` (V − r0 ω)/V added to both wheels' s_x (§4.6)."""
    a, r0, lam, d0 = c[1], c[2], c[3], c[4]
    m_w, i_w, m_s = c[5], c[6], c[7]
    k_y, c_y, k_psi, c_psi, y_fl, k_fl = c[8], c[9], c[10], c[11], c[12], c[13]
    q, g_ab, c11, c22, f23, f33 = c[14], c[15], c[16], c[17], c[18], c[19]
    limit, gamma, mu_f, dr_f = c[20], c[21], c[22], c[23]
    k_a, k_s, mu0, a_ratio, b_spm = prm[0], prm[1], prm[2], prm[3], prm[4]
    y, yd, psi, psid, ys, ysd = x[0], x[1], x[2], x[3], x[4], x[5]
    y_rel = y - y_t
    r_l = r0 + lam * y_rel
    r_r = r0 - lam * y_rel
    phi = lam * y_rel / a
    phi_dot = (lam / a) * (yd - v * y_tp)
    # Creepages, eqs 7–12 corrected (§3.2) with the §3.3 rule (ẏ, ψ not shifted).
    yaw_term = a * psid / v
    sxl = 1.0 + a * kappa - r_l / r0 - yaw_term + xi
    sxr = 1.0 - a * kappa - r_r / r0 + yaw_term + xi
    syl = (yd + r_l * phi_dot) / v - psi
    syr = (yd + r_r * phi_dot) / v - psi
    dlt = d0 + phi
    drt = d0 - phi
    cos_l = math.cos(dlt)
    sin_l = math.sin(dlt)
    cos_r = math.cos(drt)
    sin_r = math.sin(drt)
    abs_yaw = psid / v - kappa
    spl = -math.sin(d0) / r0 + abs_yaw * cos_l
    spr = math.sin(d0) / r0 + abs_yaw * cos_r
    fxl, fyl, mzl = _wheel(sxl, syl, spl, q, k_a, k_s, mu0, a_ratio, b_spm, v, g_ab, c11, c22,
                           f23, f33, limit)
    fxr, fyr, mzr = _wheel(sxr, syr, spr, q, k_a, k_s, mu0, a_ratio, b_spm, v, g_ab, c11, c22,
                           f23, f33, limit)
    f_lat = fyl * cos_l + fyr * cos_r
    n_lat = -q * sin_l + q * sin_r
    m_yaw = a * (fxr - fxl) + mzl + mzr
    f_fl, _, m_fl, _ = _flange(y_rel, yd, psi, psid, kappa, v, a, r0, y_fl, k_fl, gamma, mu_f,
                               dr_f)
    susp = k_y * (ys - y) + c_y * (ysd - yd)
    out[0] = yd
    out[1] = (f_lat + n_lat + susp + f_fl) / m_w + a_nc
    out[2] = psid
    out[3] = (m_yaw + m_fl + a * psi * (q * sin_l + q * sin_r) - k_psi * psi
              - c_psi * psid) / i_w + dvk
    out[4] = ysd
    out[5] = -susp / m_s + a_nc
    out[6] = r_l
    out[7] = r_r
    out[8] = dlt
    out[9] = drt
    out[10] = phi
    out[11] = phi_dot
    out[12] = sxl
    out[13] = syl
    out[14] = spl
    out[15] = sxr
    out[16] = syr
    out[17] = spr
    out[18] = q
    out[19] = q
    out[20] = fxl
    out[21] = fyl
    out[22] = mzl
    out[23] = fxr
    out[24] = fyr
    out[25] = mzr
    out[26] = f_lat
    out[27] = m_yaw
    out[28] = n_lat
    out[29] = f_fl


@_jit
def integrate_chunk(x0, k0, n_total, sample_in, first_sub, owner, h, p0, pm, p1, dvks, conds,
                    presets, c):
    """Samples k0 .. k0 + len(sample_in) − 1 from the state ``x0`` at sample k0.

    ``sample_in`` rows: κ, a_nc, d(Vκ)/dt, y_t, y_t′, condition at each sample; substep j
    (``owner[j]`` = its sample, length ``h[j]``) has inputs κ, a_nc, y_t, y_t′ at its start
    (``p0``), midpoint (``pm``) and end (``p1``) and piecewise-constant d(Vκ)/dt, condition
    (``dvks``, ``conds``); ``first_sub[i]`` is sample i's first substep. Returns (states
    (n, 6) at the samples, detail (n, :data:`N_DETAIL`) at the samples, state after the last
    sample's interval).
    """
    n = sample_in.shape[0]
    m = owner.shape[0]
    states = np.empty((n, 6))
    detail = np.empty((n, N_DETAIL))
    x = x0.copy()
    k1 = np.empty(N_DETAIL)
    k2 = np.empty(N_DETAIL)
    k3 = np.empty(N_DETAIL)
    k4 = np.empty(N_DETAIL)
    xs = np.empty(6)
    for i in range(n):
        k = k0 + i
        states[i, :] = x
        kappa, a_nc, dvk, y_t, y_tp = (sample_in[i, 0], sample_in[i, 1], sample_in[i, 2],
                                       sample_in[i, 3], sample_in[i, 4])
        cond = int(sample_in[i, 5])
        row = detail[i]
        contact_detail(x, kappa, a_nc, dvk, y_t, y_tp, presets[cond], c, row)
        if k + 1 >= n_total:
            continue
        j = first_sub[i]
        first = True
        while j < m and owner[j] == k:
            hj = h[j]
            dv = dvks[j]
            cj = conds[j]
            prm = presets[cj]
            if first and dv == dvk and cj == cond and p0[j, 0] == kappa:
                k1[:6] = row[:6]   # the sample's own evaluation: same state, same inputs
            else:
                contact_detail(x, p0[j, 0], p0[j, 1], dv, p0[j, 2], p0[j, 3], prm, c, k1)
            first = False
            half = 0.5 * hj
            for r in range(6):
                xs[r] = x[r] + half * k1[r]
            contact_detail(xs, pm[j, 0], pm[j, 1], dv, pm[j, 2], pm[j, 3], prm, c, k2)
            for r in range(6):
                xs[r] = x[r] + half * k2[r]
            contact_detail(xs, pm[j, 0], pm[j, 1], dv, pm[j, 2], pm[j, 3], prm, c, k3)
            for r in range(6):
                xs[r] = x[r] + hj * k3[r]
            contact_detail(xs, p1[j, 0], p1[j, 1], dv, p1[j, 2], p1[j, 3], prm, c, k4)
            h6 = hj / 6.0
            for r in range(6):
                x[r] = x[r] + h6 * (k1[r] + 2.0 * (k2[r] + k3[r]) + k4[r])
            j += 1
    return states, detail, x
