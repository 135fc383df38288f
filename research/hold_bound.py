"""The best hold any valve command can give after an impact: a lower bound
on max |vP| from `after` s past detection, over every command sequence
|u| <= u_max, found as a linear program (scipy's HiGHS).

Model: the linear plant of docs/model.md §1.4 (crane.oracles.linear_model, eqs.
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

    bound(linear_state(plant_state(run, k)), k, d, ...) -> (v_min, u, vp)

And the same question on the nonlinear plant itself: `nonlinear_plan`
improves a command (the hold's own, say) by successive linear programming
on the nonlinear oracle, linearized along its trajectory; a command it
finds is checked by the oracle's own run, and the tests replay it on the
CranePlant FMU.

    nonlinear_plan(plant_state(run, k), u0, q, ...) -> (score, u, states)
"""
import numpy as np
from scipy.optimize import linprog

from crane.oracles import linear_model as lm
from crane.oracles import nonlinear_model as nm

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
    """Exact ZOH of (A, [b c]), the constant an input held at 1."""
    Ad, Bd = lm.zoh(A, np.column_stack([b, c]), h, lm.PRESSURE_SCALE)
    return Ad, Bd[:, 0], Bd[:, 1]


def plant_state(run, k):
    """The nonlinear plant's state (crane.oracles.nonlinear_model's order) at sample
    k of a run that recorded the plant's xp, vp, xL, vL, p1, p2 and xv (the
    spool's speed vV from the neighbouring samples)."""
    g = lambda name: run["plant." + name]
    vv = (g("xv")[k + 1] - g("xv")[k - 1]) / (2 * H)
    return np.array([g(n)[k] for n in ("xp", "vp", "xL", "vL", "p1", "p2", "xv")] + [vv])


def linear_state(x, q=nm.Parameters()):
    """The linear model's deviations from rest for a nonlinear state x."""
    rest = nm.rest_state(q)
    z = np.array(x, float)
    z[2] += q.F0 / lm.Parameters().K
    z[4:6] -= rest[4:6]
    return z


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


# The nonlinear plant: successive linear programming on the oracle.

# State scales for the discretization (m, m/s, m, m/s, Pa, Pa, 1, 1/s).
SCALE = np.array([1e-3, 1e-3, 1e-3, 1e-3, 1e6, 1e6, 1e-1, 10.0])


def _step_matrices(x, u, q, cv, h=H):
    """(Ad, bd): the oracle's right-hand side linearized at (x, u)
    (`nonlinear_model.jacobian`), discretized exactly over h."""
    J, b = nm.jacobian(x, u, 0.0, q, cv)
    Ad, Bd = lm.zoh(J, b[:, None], h, SCALE)
    return Ad, Bd[:, 0]


def contact_force(q, xs):
    """The obstacle's spring and damper force, k (x_obstacle - xL) - d vL,
    as in contact (negative where the load is off it)."""
    return q.k_obstacle * (q.x_obstacle - xs[:, 2]) - q.d_obstacle * xs[:, 3]


# The weight of the command's total variation in the plan's objective
# (m/s per unit of u): 1e-6, so a total variation of 10 costs 0.01 mm/s.
SMOOTHING = 1e-6


# The weight of a shortfall of the contact force below its floor (m/s per
# N): 1 mm/s per kN.
SHORTFALL = 1e-6


def plan_score(q, xs, k0, f_floor):
    """max |vP| from step k0, plus SHORTFALL times the largest amount by
    which the contact force falls below f_floor."""
    return np.abs(xs[k0:, 1]).max() + SHORTFALL * max(0.0, f_floor - contact_force(q, xs[1:]).min())


def nonlinear_plan(x0, u0, q, after=0.3, block=5, f_floor=1e3, iterations=40, trust=0.3, log=None):
    """A command |u| <= 1 under which the nonlinear oracle (parameters q,
    obstacle on) from x0 keeps max |vP| small from `after` s and the load
    on the obstacle (contact force >= f_floor), improved from u0 (one value
    a step) by successive linear programming: linearize the oracle along
    its trajectory under the current command, solve the program of `bound`
    for a change within a trust region, keep it if the oracle's own run
    scores better (`plan_score`), widen or narrow the region. A local method:
    what it finds holds (the oracle says so), what it misses may exist.
    Returns (score, u, states)."""
    cv = nm.orifice_coefficient(q)
    n_blocks, k0 = len(u0) // block, int(round(after / H))
    u = np.repeat(np.asarray(u0, float)[: n_blocks * block].reshape(n_blocks, block).mean(axis=1), block)
    n = len(u)
    xs = nm.trajectory(u, np.zeros(n), H, q, rtol=1e-8, x0=x0)
    best = plan_score(q, xs, k0, f_floor)
    for it in range(iterations):
        # Sensitivities of every state to each block's command change.
        Z, rows = np.zeros((8, n_blocks)), [np.zeros((8, n_blocks))]
        for k in range(n):
            Ad, bd = _step_matrices(xs[k], u[k], q, cv)
            Z = Ad @ Z
            Z[:, k // block] += bd
            rows.append(Z.copy())
        S = np.array(rows)
        Gv, v0 = S[k0:, 1], xs[k0:, 1]
        Gf = -q.k_obstacle * S[1:, 2] - q.d_obstacle * S[1:, 3]
        f0 = contact_force(q, xs[1:])
        # Variables: the change per block, s (max |vP|), w (contact
        # shortfall), and per block the size of the command's step there
        # (its total variation, weighted lightly so that of equally good
        # commands the smoother one is taken, not a chattering one).
        nv, nf, nb = len(v0), len(f0), n_blocks
        zv, zf = np.zeros((nv, nb)), np.zeros((nf, nb))
        D = np.eye(nb) - np.eye(nb, k=-1)  # step j: u_j - u_{j-1}
        ub = u[::block]
        du0 = D @ ub
        du0[0] = 0.0
        D[0, 0] = 0.0
        A_ub = np.vstack([np.hstack([Gv, -np.ones((nv, 1)), np.zeros((nv, 1)), zv]),
                          np.hstack([-Gv, -np.ones((nv, 1)), np.zeros((nv, 1)), zv]),
                          np.hstack([-Gf, np.zeros((nf, 1)), -np.ones((nf, 1)), zf]),
                          np.hstack([D, np.zeros((nb, 2)), -np.eye(nb)]),
                          np.hstack([-D, np.zeros((nb, 2)), -np.eye(nb)])])
        b_ub = np.r_[-v0, v0, f0 - f_floor, -du0, du0]
        bounds = ([(max(-1 - a, -trust), min(1 - a, trust)) for a in ub] + [(0, None), (0, None)]
                  + [(0, None)] * nb)
        cost = np.r_[np.zeros(nb), 1.0, SHORTFALL, np.full(nb, SMOOTHING)]
        r = linprog(cost, A_ub=A_ub, b_ub=b_ub, bounds=bounds, method="highs")
        if r.status == 0:
            trial = u + np.repeat(r.x[:n_blocks], block)
            xt = nm.trajectory(trial, np.zeros(n), H, q, rtol=1e-8, x0=x0)
            score = plan_score(q, xt, k0, f_floor)
        else:
            score = np.inf
        if log:
            log(f"iteration {it}: {1e3 * score:.3f} mm/s (best {1e3 * best:.3f}), trust {trust:.3f}")
        if score < best:
            u, xs, best, trust = trial, xt, score, min(1.5 * trust, 2.0)
        else:
            trust *= 0.4
        if trust < 1e-3:
            break
    return best, u, xs
