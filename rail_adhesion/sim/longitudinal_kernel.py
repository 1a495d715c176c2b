"""Compiled loop of the varying-speed simulator: traction, braking, wheel slide (docs/physics.md
§4.6).

The state is z = [y, ẏ, ψ, ψ̇, y_s, ẏ_s, s, V, ω]: the §4.2 lateral states, the chainage, the
speed and the wheelset's angular velocity. The lateral right-hand side is
:func:`rail_adhesion.sim.rk4_kernel.contact_detail_at` (the §4.2 one, at the current speed, with
the common longitudinal creepage ξ = (V − r0 ω)/max(V, V_min) added to both wheels' s_x); the
longitudinal part is

    m_t V̇ = F_xL + F_xR − R(V),   I_yy ω̇ = T − r0 (F_xL + F_xR),   ṡ = V,

with R(V) = (A + B V + C V²)·min(1, V/V_min). The controller and the WSP run once per sample
(:func:`control_step`, a digital controller: the torque T is held over the sample interval);
the substeps of an interval follow from the speed at its start (:func:`substeps_at`).

Every function here is plain Python on floats and numpy arrays, compiled with numba for the
production path; ``integrate_route.py_func`` is the same loop interpreted (tests compare the
two, and the lateral right-hand side with :meth:`rail_adhesion.sim.dynamics._Core.evaluate`).

Track inputs come from a table on a uniform chainage grid (:data:`TABLE_STEP_M`): κ, θ_c, y_t,
y_t′ interpolated linearly (exact for κ and θ_c except in the one cell holding a section
boundary), dκ/dx and the condition code of the cell.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from rail_adhesion.sim.rk4_kernel import N_DETAIL, contact_detail_at

__all__ = [
    "EXTRA_NAMES",
    "LONGITUDINAL_NAMES",
    "MEMORY_NAMES",
    "N_STATE_LONG",
    "TABLE_STEP_M",
    "control_step",
    "integrate_route",
    "profile_demand",
]

_jit = numba.njit(cache=True, nogil=True)

N_STATE_LONG = 9
#: chainage step of the track-input table [m]
TABLE_STEP_M = 0.05
#: order of the longitudinal constants array
LONGITUDINAL_NAMES = (
    "total_mass_kg", "rolling_radius_m", "spin_inertia_kgm2", "davis_a_n", "davis_b_nspm",
    "davis_c_ns2pm2", "max_traction_force_n", "max_brake_force_n", "speed_gain_nspm",
    "wsp_release_creepage", "wsp_readhesion_creepage", "wsp_min_release_s", "wsp_reapply_s",
    "wsp_cut_fraction", "min_speed_mps", "stop_speed_mps", "gravity_mps2",
    "lateral_step_ref_s", "reference_speed_mps", "rotation_step_per_speed", "dt_s",
    "route_length_m",
)
#: the controller's memory between samples
MEMORY_NAMES = ("wsp_mode", "wsp_level", "release_start_s", "stopped", "stop_until_s",
                "resume_from_m", "resume_to_m", "resume_speed_mps", "departing")
#: per-sample outputs beyond the state and the §4.2 detail row
EXTRA_NAMES = ("longitudinal_accel_mps2", "angular_accel_radps2", "longitudinal_creepage",
               "demanded_speed_mps", "demanded_accel_mps2", "traction_demand_n",
               "drive_torque_nm", "wsp_mode", "wheel_slide", "stopped", "substeps")
N_EXTRA = len(EXTRA_NAMES)
#: a stop is taken when the demand there is below this [m/s] (and the train below stop speed)
_STOP_DEMAND_MPS = 1.0
#: a train standing this close to the route's end has arrived [m]
_END_TOLERANCE_M = 5.0


@_jit
def profile_demand(s, pc, pv):
    """Demanded (speed, acceleration) at chainage s: v² linear in s between the points
    (:class:`rail_adhesion.physics.speed_profile.SpeedProfile`, its array form)."""
    n = pc.shape[0]
    i = max(int(np.searchsorted(pc, s, side="right")) - 1, 0)
    if i >= n - 1:
        return pv[n - 1], 0.0
    acc = (pv[i + 1] ** 2 - pv[i] ** 2) / (2.0 * (pc[i + 1] - pc[i]))
    return math.sqrt(max(pv[i] ** 2 + 2.0 * acc * (s - pc[i]), 0.0)), acc


@_jit
def _resistance(v, lc):
    """Davis running resistance, faded to 0 at standstill (no push backwards)."""
    return (lc[3] + lc[4] * v + lc[5] * v * v) * min(1.0, max(v, 0.0) / lc[14])


@_jit
def _depart(s, pc, pv, mem):
    """Leave a stop from wherever the train stands: the demand rises to the next moving
    point's speed with v² linear from here (a train that overran or stopped short keeps the
    profile's later points)."""
    mem[3] = 0.0
    mem[8] = 1.0
    for j in range(pc.shape[0]):
        if pc[j] > s + 1.0 and pv[j] > 0.0:
            mem[5], mem[6], mem[7] = s, pc[j], pv[j]
            return
    mem[5], mem[6], mem[7] = s, s, 0.0


@_jit
def _stop_dwell(s, pc, pv, pd):
    """Dwell of the stop point nearest to s [s]."""
    best, dwell = 1.0e300, 0.0
    for j in range(pc.shape[0]):
        if pv[j] == 0.0 and abs(pc[j] - s) < best:
            best, dwell = abs(pc[j] - s), pd[j]
    return dwell


@_jit
def _demand(s, pc, pv, mem):
    if mem[6] > s:   # departing from a stop away from the profile's point
        span = mem[6] - mem[5]
        return (mem[7] * math.sqrt(max(s - mem[5], 0.0) / span),
                mem[7] * mem[7] / (2.0 * span))
    return profile_demand(s, pc, pv)


@_jit
def _wsp(t, xi, force, mem, lc):
    """Wheel-slide protection (and anti-slip): release when |ξ| passes the release creepage in
    the direction of the demand, hold at least the minimum release, re-apply once below the
    re-adhesion creepage by a ramp; a new slide during the ramp releases again."""
    sliding = (xi > lc[9] and force < 0.0) or (xi < -lc[9] and force > 0.0)
    if mem[0] == 0.0:
        if sliding:
            mem[0], mem[1], mem[2] = 1.0, lc[13], t
    elif mem[0] == 1.0:
        if t - mem[2] >= lc[11] and abs(xi) < lc[10]:
            mem[0] = 2.0
    else:
        if sliding:
            mem[0], mem[1], mem[2] = 1.0, lc[13], t
        else:
            mem[1] += lc[20] * (1.0 - lc[13]) / lc[12]
            if mem[1] >= 1.0:
                mem[0], mem[1] = 0.0, 1.0


@_jit
def control_step(t, z, pc, pv, pd, lc, mem, out):
    """The controller at one sample: stops and departures, the force demand (feed-forward
    m_t a + R(V) plus the speed-error term, within the force limits), WSP, the torque T.
    Writes ``out`` = [v_dem, a_dem, F_dem, T, WSP mode (0 off, 1 releasing, 2 re-applying),
    stopped]; returns T."""
    s, v, omega = z[6], z[7], z[8]
    out[:] = 0.0
    if mem[3] != 0.0:
        if t < mem[4]:
            out[5] = 1.0
            return 0.0
        _depart(s, pc, pv, mem)
    v_dem, a_dem = _demand(s, pc, pv, mem)
    if mem[8] != 0.0 and v > lc[14]:
        mem[8] = 0.0
    if mem[8] == 0.0 and v < lc[15] and v_dem < _STOP_DEMAND_MPS:
        mem[3], mem[4] = 1.0, t + _stop_dwell(s, pc, pv, pd)
        mem[0], mem[1] = 0.0, 1.0
        out[0], out[5] = v_dem, 1.0
        return 0.0
    force = lc[0] * a_dem + _resistance(v, lc) + lc[8] * (v_dem - v)
    force = min(max(force, -lc[7]), lc[6])
    r0 = lc[1]
    xi = (v - r0 * omega) / max(v, lc[14])
    _wsp(t, xi, force, mem, lc)
    torque = mem[1] * (r0 * force + lc[2] * a_dem / r0)
    if torque < 0.0 and omega <= 0.0:
        torque = 0.0   # a brake holds, it never drives backwards
    out[0], out[1], out[2], out[3] = v_dem, a_dem, force, torque
    out[4] = mem[0]
    return torque


@_jit
def _inputs(s, table, x0):
    """κ, θ_c, dκ/dx, y_t, y_t′, condition at chainage s from the table."""
    u = (s - x0) / TABLE_STEP_M
    n = table.shape[0]
    i = min(max(math.floor(u), 0), n - 2)
    f = min(max(u - i, 0.0), 1.0)
    lo, hi = table[i], table[i + 1]
    return (lo[0] + f * (hi[0] - lo[0]), lo[1] + f * (hi[1] - lo[1]), lo[2],
            lo[3] + f * (hi[3] - lo[3]), lo[4] + f * (hi[4] - lo[4]), int(lo[5]))


@_jit
def rhs(z, torque, stopped, table, x0, presets, c, lc, out, dz):
    """dz/dt of the 9-state model into ``dz``; the §4.2 detail row into ``out``; returns
    V̇. Standing: every derivative 0 (the detail at the stand-still floor speed)."""
    kappa, cant, dkdx, y_t, y_tp, cond = _inputs(z[6], table, x0)
    v = max(z[7], 0.0)
    v_eff = max(v, lc[14])
    xi = (v - lc[1] * z[8]) / v_eff
    a_nc = v * v * kappa - lc[16] * cant
    contact_detail_at(z, kappa, a_nc, v * v * dkdx, y_t, y_tp, presets[cond], c, v_eff, xi,
                      out)
    if stopped:
        dz[:] = 0.0
        return 0.0
    f_x = out[20] + out[23]
    v_dot = (f_x - _resistance(v, lc)) / lc[0]
    if z[7] <= 0.0 and v_dot < 0.0:
        v_dot = 0.0
    out[3] += kappa * v_dot          # d(Vκ)/dt = V² dκ/dx + κ V̇
    for r in range(6):
        dz[r] = out[r]
    dz[6] = v
    dz[7] = v_dot
    dz[8] = (torque - lc[1] * f_x) / lc[2]
    return v_dot


@_jit
def substeps_at(v, lc):
    """RK4 substeps of one sample interval at speed v: the lateral step of the reference speed
    scaled by v (its creep damping grows as 1/V) and the wheelset rotation's step
    I_yy V/(1.25·2 f r0²), both at the floor speed at least."""
    v_eff = max(v, lc[14])
    h = min(lc[17] * min(1.0, v_eff / lc[18]), lc[19] * v_eff)
    return max(1, math.ceil(lc[20] / h - 1e-12))


@_jit
def integrate_route(z0, mem, t0, n_max, table, x0, pc, pv, pd, presets, c, lc):
    """Up to ``n_max`` samples from the state ``z0`` at time ``t0`` (``mem`` the controller's
    memory, updated in place), until the chainage passes the route's end. Returns (states
    (n, 9), detail (n, N_DETAIL), extra (n, N_EXTRA), n, state after the last sample)."""
    states = np.zeros((n_max, N_STATE_LONG))
    detail = np.zeros((n_max, N_DETAIL))
    extra = np.zeros((n_max, N_EXTRA))
    z = z0.copy()
    ctl = np.zeros(6)
    k1, k2, k3, k4 = (np.zeros(N_STATE_LONG), np.zeros(N_STATE_LONG), np.zeros(N_STATE_LONG),
                      np.zeros(N_STATE_LONG))
    scratch = np.zeros(N_DETAIL)
    zs = np.zeros(N_STATE_LONG)
    dt = lc[20]
    n = 0
    while n < n_max and z[6] <= lc[21]:
        t = t0 + n * dt
        torque = control_step(t, z, pc, pv, pd, lc, mem, ctl)
        stopped = ctl[5] != 0.0
        if stopped and z[6] >= lc[21] - _END_TOLERANCE_M:
            break    # a stop at the route's end ends the run
        if stopped:
            z[7], z[8] = 0.0, 0.0
        states[n, :] = z
        row = detail[n]
        v_dot = rhs(z, torque, stopped, table, x0, presets, c, lc, row, k1)
        n_sub = 1 if stopped else substeps_at(z[7], lc)
        ex = extra[n]
        ex[0], ex[1] = v_dot, k1[8]
        ex[2] = (max(z[7], 0.0) - lc[1] * z[8]) / max(z[7], lc[14])
        ex[3], ex[4], ex[5], ex[6], ex[7] = ctl[0], ctl[1], ctl[2], ctl[3], ctl[4]
        ex[8] = 1.0 if ex[2] > lc[9] else (2.0 if ex[2] < -lc[9] else 0.0)
        ex[9], ex[10] = ctl[5], n_sub
        n += 1
        if stopped:
            continue
        h = dt / n_sub
        for j in range(n_sub):
            if j > 0:
                rhs(z, torque, False, table, x0, presets, c, lc, scratch, k1)
            for r in range(N_STATE_LONG):
                zs[r] = z[r] + 0.5 * h * k1[r]
            rhs(zs, torque, False, table, x0, presets, c, lc, scratch, k2)
            for r in range(N_STATE_LONG):
                zs[r] = z[r] + 0.5 * h * k2[r]
            rhs(zs, torque, False, table, x0, presets, c, lc, scratch, k3)
            for r in range(N_STATE_LONG):
                zs[r] = z[r] + h * k3[r]
            rhs(zs, torque, False, table, x0, presets, c, lc, scratch, k4)
            for r in range(N_STATE_LONG):
                z[r] += h / 6.0 * (k1[r] + 2.0 * (k2[r] + k3[r]) + k4[r])
    return states[:n], detail[:n], extra[:n], n, z
