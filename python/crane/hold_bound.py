"""The best hold any valve command can give after an impact: a lower bound
on max |vP| from `after` s past detection, over every command sequence
|u| <= u_max, found as a linear program (scipy's HiGHS).

Model: the linear plant of docs/model.md §1.4 (crane.linear_model, eqs.
(12)-(21)) with the obstacle's spring k and damper d on the load while in
contact (the contact force k (x_obstacle - xL) - d vL, an affine term),
discretized exactly (zero-order hold) at h. The command is free and known
in advance: no sensor noise, no delay, no dead band, full knowledge of the
obstacle and of the state at detection. Constraints that keep the linear
model honest: the contact pushes and never pulls (the load stays on the
obstacle), and both chamber pressures stay between the tank and the supply
pressure (no cavitation, no flow beyond the supply). So no controller of
this plant, causal or not, whose command changes only at the blocks'
edges (`block` steps; 1 for every communication step) holds better; the
bound is as exact as the linearization (the valve's flow gain Kq at the
rest pressure drop). Where the program is infeasible (the load leaves
the obstacle whatever the command) it gives no bound: inf.

The state at detection comes from a closed-loop run of the FMUs (its
nonlinear plant, converted to the linear model's deviations).

    bound(x0, k, d, ...) -> (v_min, u, vp)
    state_at_detection(run, k_detect) -> x0
"""
import numpy as np
from scipy.linalg import expm
from scipy.optimize import linprog

from crane import linear_model as lm
from crane import nonlinear_model as nm

H = 1e-3


def affine_system(k, d, x_obstacle, p=lm.Parameters(), q=nm.Parameters()):
    """(A, B, c) of dx/dt = A x + B u + c in contact: the linear model's
    state (deviations from rest at F0, docs/model.md §1.4) with the
    obstacle's force on the load; xL in the linear model is the nonlinear
    plant's + F0/K (the spring's rest deflection)."""
    A, B, _, _ = lm.state_space(p)
    A = A.copy()
    A[3, 2] -= k / p.M2
    A[3, 3] -= d / p.M2
    c = np.zeros(8)
    c[3] = k * (x_obstacle + q.F0 / p.K) / p.M2
    return A, B[:, 0], c


def discretize(A, b, c, h=H):
    """Exact ZOH of (A, [b c]) with the constant as an input held at 1,
    pressures scaled to MPa for expm's accuracy (as linear_model does)."""
    n = 8
    s = np.ones(n + 2)
    s[4:6] = 1e6
    M = np.zeros((n + 2, n + 2))
    M[:n, :n], M[:n, n], M[:n, n + 1] = A * h, b * h, c * h
    E = expm(M * s[None, :] / s[:, None]) * s[:, None] / s[None, :]
    return E[:n, :n], E[:n, n], E[:n, n + 1]


def state_at_detection(run, kd, q=nm.Parameters()):
    """The linear model's state from a run's recorded plant signals at
    sample kd (the valve's speed vV from the recorded spool positions)."""
    g = lambda name: run["plant." + name]
    rest = nm.rest_state(q)
    vv = (g("xv")[kd + 1] - g("xv")[kd - 1]) / (2 * H)
    return np.array([g("xp")[kd], g("vp")[kd], g("xL")[kd] + q.F0 / lm.Parameters().K, g("vL")[kd],
                     g("p1")[kd] - rest[4], g("p2")[kd] - rest[5], g("xv")[kd], vv])


def bound(x0, k, d, x_obstacle, after=0.3, horizon=2.5, block=5, u_max=1.0,
          p=lm.Parameters(), q=nm.Parameters()):
    """min over |u| <= u_max, u held over blocks of `block` steps, of
    max |vP(t)| for after <= t <= horizon (s after detection), in contact
    throughout, pressures in [pt, ps]. Returns (v_min, u per step, vP)."""
    Ad, bd, cd = discretize(*affine_system(k, d, x_obstacle, p, q))
    n_steps = int(round(horizon / H))
    n_blocks = n_steps // block
    # Free response (u = 0) and the response to a unit command held over
    # the first block; the system is time-invariant, so block j's response
    # is that one shifted by j*block steps.
    free, unit = np.empty((n_steps + 1, 8)), np.zeros((n_steps + 1, 8))
    x, z = np.array(x0, float), np.zeros(8)
    for i in range(n_steps + 1):
        free[i], unit[i] = x, z
        x = Ad @ x + cd
        z = Ad @ z + (bd if i < block else 0.0)
    rest = nm.rest_state(q)
    # Rows: the signals constrained at every step, as (weights on the state, offset).
    contact = np.zeros(8)
    contact[2], contact[3] = -k, -d  # k (x_obs - xL) - d vL, xL = xL_lin - F0/K
    c0 = k * (x_obstacle + q.F0 / p.K)
    e = np.eye(8)
    signals = [(contact, c0, 0.0, np.inf),
               (e[4], rest[4], q.pt, q.ps), (e[5], rest[5], q.pt, q.ps)]
    steps = np.arange(n_steps + 1)
    shift = steps[:, None] - block * np.arange(n_blocks)[None, :]

    def matrix(w):
        g = unit @ w
        return np.where(shift >= 0, g[np.clip(shift, 0, None)], 0.0)

    A_ub, b_ub = [], []
    late = steps * H >= after
    G = matrix(e[1])[late]
    f = free[late, 1]
    one = np.ones((len(f), 1))
    A_ub += [np.hstack([G, -one]), np.hstack([-G, -one])]
    b_ub += [-f, f]
    for w, off, lo, hi in signals:
        G = matrix(w)[1:]
        f = free[1:] @ w + off
        A_ub.append(np.hstack([-G, np.zeros((len(f), 1))]))
        b_ub.append(f - lo)
        if np.isfinite(hi):
            A_ub.append(np.hstack([G, np.zeros((len(f), 1))]))
            b_ub.append(hi - f)
    cost = np.zeros(n_blocks + 1)
    cost[-1] = 1.0
    bounds = [(-u_max, u_max)] * n_blocks + [(0, None)]
    r = linprog(cost, A_ub=np.vstack(A_ub), b_ub=np.concatenate(b_ub), bounds=bounds, method="highs")
    if r.status != 0:
        return np.inf, None, None
    u = np.repeat(r.x[:-1], block)
    vp = free[:, 1] + matrix(e[1]) @ r.x[:-1]
    return r.x[-1], u, vp
