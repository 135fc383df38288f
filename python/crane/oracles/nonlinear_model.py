"""An independent Python implementation of the nonlinear CranePlant
(docs/model.md §3), written from the equations of the FMU's documentation page
(fmu-plant/src/documentation.html), not from the Rust code, and solved with
scipy's Radau at tight tolerances: the accuracy oracle of the FMU.

State x = (xP, vP, xL, vL, p1, p2, xV, vV) with absolute pressures;
inputs (u, f) held piecewise constant; outputs as the FMU names them.
"""
from dataclasses import asdict, dataclass

import numpy as np

from crane._extras import need
from crane.oracles.linear_model import Parameters as LinearParameters


@dataclass(frozen=True)
class Parameters(LinearParameters):
    """docs/model.md §2 plus the nonlinear variant's parameters (SI units)."""

    ps: float = 25e6
    pt: float = 0.0
    V01: float = 1e-4
    V02: float = 1e-4
    F0: float = 48107.5
    overlap: float = 0.05
    dp_reg: float = 1e5
    p_cav: float = 1e5
    q_pump: float = 2.0e-3
    k_stop: float = 1e9
    d_stop: float = 1e6
    obstacle: bool = False
    x_obstacle: float = 0.3
    k_obstacle: float = 4.81075e6
    d_obstacle: float = 3.2e5
    load_holding: bool = False
    pilot_opening: float = 0.01

    def as_start_values(self):
        return asdict(self)


def sqrt_reg(dp, dp_reg):
    """Regularized orifice root dp / (dp^2 + dp_reg^2)^(1/4)."""
    return dp / (dp * dp + dp_reg * dp_reg) ** 0.25


def orifice_coefficient(p: Parameters):
    """Cv such that the valve's flow gain at rest, (ps - pt)/2 across each edge, is Kq."""
    return p.Kq / sqrt_reg(0.5 * (p.ps - p.pt), p.dp_reg)


def gap_force(k, d, pen, pen_rate):
    """One-sided spring-damper, damping limited by the spring force (>= 0)."""
    if pen <= 0.0:
        return 0.0
    spring = k * pen
    return spring + min(max(d * pen_rate, -spring), spring)


def valve_flows(p: Parameters, cv, xv, p1, p2):
    """(q1 into chamber 1, q2 out of chamber 2)."""
    x = min(max(xv, -1.0), 1.0)
    a_pos = max(x - p.overlap, 0.0)
    a_neg = max(-x - p.overlap, 0.0)
    q_pa = cv * a_pos * sqrt_reg(p.ps - p1, p.dp_reg)
    q_bt = cv * a_pos * sqrt_reg(p2 - p.pt, p.dp_reg)
    q_pb = cv * a_neg * sqrt_reg(p.ps - p2, p.dp_reg)
    q_at = cv * a_neg * sqrt_reg(p1 - p.pt, p.dp_reg)
    demand = max(q_pa, 0.0) + max(q_pb, 0.0)
    if demand > p.q_pump:
        q_pa *= p.q_pump / demand
        q_pb *= p.q_pump / demand
    kl = 0.5 * p.Kc
    leak1 = kl * ((p.ps - p1) - (p1 - p.pt))
    leak2 = kl * ((p2 - p.pt) - (p.ps - p2))
    q1, q2 = q_pa - q_at + leak1, q_bt - q_pb + leak2
    if p.load_holding:
        # A pilot-operated check valve per chamber: inflow passes, outflow
        # only as far as the opening toward the chamber's drain (a- for A->T,
        # a+ for B->T) pilots it open: smoothstep of opening / pilot_opening.
        if q1 < 0.0:
            q1 *= smoothstep(a_neg / p.pilot_opening)
        if q2 > 0.0:
            q2 *= smoothstep(a_pos / p.pilot_opening)
    return q1, q2


def smoothstep(x):
    """3 x^2 - 2 x^3 of x clamped to [0, 1]."""
    x = min(max(x, 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


def bulk_modulus_factor(pressure, p_cav):
    """Cavitation: the effective bulk modulus is beta times this, smoothstep
    3x^2 - 2x^3 of x = p/p_cav clamped to [0, 1], floored at 1e-6."""
    x = min(max(pressure / p_cav, 0.0), 1.0)
    return 1e-6 + (1.0 - 1e-6) * x * x * (3.0 - 2.0 * x)


def forces(p: Parameters, x):
    """(end-stop force on the piston, contact force on the load)."""
    xp, vp, xl, vl = x[0], x[1], x[2], x[3]
    if xp < 0.0:
        f_stop = gap_force(p.k_stop, p.d_stop, -xp, -vp)
    elif xp > p.l:
        f_stop = -gap_force(p.k_stop, p.d_stop, xp - p.l, vp)
    else:
        f_stop = 0.0
    f_contact = gap_force(p.k_obstacle, p.d_obstacle, p.x_obstacle - xl, -vl) if p.obstacle else 0.0
    return f_stop, f_contact


def rhs(t, x, u, f, p: Parameters, cv):
    """dx/dt for inputs (u, f) held; t unused (autonomous)."""
    xp, vp, xl, vl, p1, p2, xv, vv = x
    f_stop, f_contact = forces(p, x)
    spring = p.K * (xl - xp) + p.B * (vl - vp)
    dvp = (p.A1 * p1 - p.A2 * p2 - p.Bp * vp + spring + f_stop) / p.M1  # (1)
    dvl = (-spring - f - p.F0 + f_contact) / p.M2  # (2)
    xc = min(max(xp, 0.0), p.l)
    v1 = p.V01 + p.A1 * xc
    v2 = p.V02 + p.A2 * (p.l - xc)
    q1, q2 = valve_flows(p, cv, xv, p1, p2)
    dp1 = bulk_modulus_factor(p1, p.p_cav) * p.beta / v1 * (q1 - p.A1 * vp)  # (4)
    dp2 = bulk_modulus_factor(p2, p.p_cav) * p.beta / v2 * (p.A2 * vp - q2)  # (5)
    uc = min(max(u, -1.0), 1.0)
    dvv = p.wv**2 * (uc - xv) - 2 * p.zv * p.wv * vv  # (10)
    return np.array([vp, dvp, vl, dvl, dp1, dp2, vv, dvv])


# Central-difference steps per state (m, m/s, m, m/s, Pa, Pa, 1, 1/s) and
# for the command.
JACOBIAN_STEPS = np.array([1e-7, 1e-6, 1e-7, 1e-6, 1e1, 1e1, 1e-6, 1e-4])
JACOBIAN_DU = 1e-6


def jacobian(x, u, f, p: Parameters, cv):
    """(A, b): d(rhs)/dx and d(rhs)/du at (x, u, f), central differences.
    rhs is given the states as Python floats: the same arithmetic, bit for
    bit, in ~60 % of the time of numpy's scalars."""
    A = np.empty((8, 8))
    x = np.asarray(x, dtype=float)
    for j in range(8):
        d = np.zeros(8)
        d[j] = JACOBIAN_STEPS[j]
        A[:, j] = (rhs(0, (x + d).tolist(), u, f, p, cv) - rhs(0, (x - d).tolist(), u, f, p, cv)) / (2 * d[j])
    x = x.tolist()
    b = (rhs(0, x, u + JACOBIAN_DU, f, p, cv) - rhs(0, x, u - JACOBIAN_DU, f, p, cv)) / (2 * JACOBIAN_DU)
    return A, b


def rest_state(p: Parameters, f=0.0):
    """At rest at xp0 carrying F0 + f, with p1 + p2 = ps + pt."""
    load = p.F0 + f
    p1 = (load + p.A2 * (p.ps + p.pt)) / (p.A1 + p.A2)
    return np.array([p.xp0, 0.0, p.xp0 - load / p.K, 0.0, p1, p.ps + p.pt - p1, 0.0, 0.0])


OUTPUTS = ("xp", "pLe", "aL", "xL", "vp", "vL", "p1", "p2", "xv", "f_contact", "f_stop")


def outputs(x, f, p: Parameters):
    xp, vp, xl, vl, p1, p2, xv, vv = x
    f_stop, f_contact = forces(p, x)
    spring = p.K * (xl - xp) + p.B * (vl - vp)
    aL = (-spring - f - p.F0 + f_contact) / p.M2
    return np.array([xp, p1 - p.A2 / p.A1 * p2, aL, xl, vp, vl, p1, p2,
                     min(max(xv, -1.0), 1.0), f_contact, f_stop])


# Absolute tolerances per state, in the state's units.
ATOL = np.array([1e-13, 1e-13, 1e-14, 1e-13, 1e-4, 1e-4, 1e-13, 1e-11])


def trajectory(u, f, h, p: Parameters = Parameters(), rtol=1e-10, x0=None):
    """States at t = k h, k = 0..n, shape (n + 1, 8), for inputs u[k], f[k]
    held over [k h, (k+1) h), from the state x0 (default: at rest carrying
    F0 + f[0]). Integrates each run of constant input with Radau;
    trajectory.stats counts the right-hand sides and the runs."""
    solve_ivp = need("scipy.integrate").solve_ivp  # imported here: a sweep point's truth needs no scipy

    u, f = np.asarray(u, float), np.asarray(f, float)
    n = len(u)
    cv = orifice_coefficient(p)
    xs = np.empty((n + 1, 8))
    xs[0] = rest_state(p, f[0]) if x0 is None else x0
    k = 0
    stats = {"nfev": 0, "segments": 0}
    while k < n:
        j = k
        while j + 1 < n and u[j + 1] == u[k] and f[j + 1] == f[k]:
            j += 1
        # Constant input over steps k..j, i.e. t in [k h, (j+1) h].
        ts = np.arange(k, j + 2) * h
        sol = solve_ivp(rhs, (ts[0], ts[-1]), xs[k], method="Radau", t_eval=ts,
                        args=(u[k], f[k], p, cv), rtol=rtol, atol=ATOL)
        if not sol.success:
            raise RuntimeError(sol.message)
        stats["nfev"] += sol.nfev
        stats["segments"] += 1
        xs[k + 1:j + 2] = sol.y[:, 1:].T
        k = j + 1
    trajectory.stats = stats
    return xs


def simulate(u, f, h, p: Parameters = Parameters(), rtol=1e-10):
    """Outputs at t = k h, k = 0..n (rows, columns OUTPUTS) for inputs u[k],
    f[k] held over [k h, (k+1) h), in linear_model.simulate's convention,
    from rest (`trajectory`); simulate.stats as trajectory's."""
    f = np.asarray(f, float)
    xs = trajectory(u, f, h, p, rtol)
    simulate.stats = trajectory.stats
    fk = np.r_[f, f[-1:]]
    return np.array([outputs(x, fi, p) for x, fi in zip(xs, fk)])
