"""The lower bound on the hold after an impact (research/hold_bound.py):
a linear program over every valve command |u| <= u_max on the linear plant
in contact with the obstacle. docs/findings.md gives what it says about the
grid of tests/test_impact_grid.py.

Oracle: the same continuous affine system (the linear model of
crane.oracles.linear_model with the obstacle's spring and damper on the load)
integrated by scipy's solve_ivp (Radau, rtol 1e-10) with the program's
command held piecewise constant: the program's zero-order-hold matrices
and its block-shifted responses are checked against an integrator that
shares neither. Bounds: the ZOH is exact for a piecewise-constant input,
so the two differ by the integrator's tolerance (relative 1e-10 of states
of order 0.1 m/s, 1e7 Pa) plus the LP solver's feasibility tolerance
(HiGHS' default 1e-7 on rows scaled to order 1): 1e-6 m/s on vP, 1 kPa on
the pressures, 1 N on the contact force.
"""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import hold_bound as hb
from crane.oracles import linear_model as lm
from crane.oracles import nonlinear_model as nm

P, Q = lm.Parameters(), nm.Parameters()
X_OBSTACLE = 0.3
V_TOL, P_TOL, F_TOL = 1e-6, 1e3, 1.0


def at_contact(v, k, zeta):
    """Piston and load descending at v as the load meets the obstacle, the
    spring at its static deflection, the valve open for v (Kx xV = -v)."""
    x = np.zeros(8)
    x[0] = x[2] = X_OBSTACLE + Q.F0 / P.K
    x[1] = x[3] = -v
    x[6] = -v / lm.velocity_gain(P)
    return x, 2 * zeta * np.sqrt(k * P.M2)


def replay(x0, k, d, u, h=hb.H):
    """The states at t = i h under u[i] held over [i h, (i+1) h), by Radau."""
    A, b, c = hb.affine_system(k, d, X_OBSTACLE)
    xs, x = [np.array(x0, float)], np.array(x0, float)
    for ui in u:
        s = solve_ivp(lambda t, y: A @ y + b * ui + c, (0, h), x, method="Radau",
                      rtol=1e-10, atol=np.r_[[1e-12] * 4, [1e-3] * 2, [1e-12] * 2])
        x = s.y[:, -1]
        xs.append(x)
    return np.array(xs)


CASES = [(0.15, 3e7, 0.05), (0.02, 3e6, 0.5), (0.10, 1e8, 0.1)]


@pytest.mark.parametrize("v, k, zeta", CASES)
def test_the_programs_command_gives_the_bound_it_reports_and_keeps_its_constraints(v, k, zeta):
    x0, d = at_contact(v, k, zeta)
    horizon, after = 1.0, 0.3
    v_min, u, vp = hb.bound(x0, k, d, X_OBSTACLE, after=after, horizon=horizon)
    assert np.isfinite(v_min) and np.abs(u).max() <= 1.0 + 1e-9
    xs = replay(x0, k, d, u)
    t = np.arange(len(xs)) * hb.H
    late = t >= after - 1e-12
    print(f"v {v} k {k:.0e} zeta {zeta}: bound {1e3 * v_min:.4f} mm/s, "
          f"replayed {1e3 * np.abs(xs[late, 1]).max():.4f} mm/s")
    assert np.abs(xs[:, 1] - vp).max() < V_TOL
    assert np.abs(xs[late, 1]).max() < v_min + V_TOL
    rest = nm.rest_state(Q)
    for i in (4, 5):
        p = xs[1:, i] + rest[i]
        assert p.min() > Q.pt - P_TOL and p.max() < Q.ps + P_TOL
    contact = k * (X_OBSTACLE + Q.F0 / P.K - xs[1:, 2]) - d * xs[1:, 3]
    assert contact.min() > -F_TOL


def test_with_the_valve_closed_the_bound_is_the_free_response():
    """u_max = 0 leaves the program no choice: its bound is the largest
    |vP| of the free response from +0.3 s, which Radau computes alone. (No
    obstacle here: on one, the closed valve lets the load bounce off, which
    the program refuses as outside its model.)"""
    x0, _ = at_contact(0.05, 0.0, 0.0)
    v_min, _, _ = hb.bound(x0, 0.0, 0.0, X_OBSTACLE, horizon=1.0, u_max=0.0)
    xs = replay(x0, 0.0, 0.0, np.zeros(1000))
    t = np.arange(len(xs)) * hb.H
    free = np.abs(xs[t >= 0.3 - 1e-12, 1]).max()
    assert free > 1e-4  # the closed valve does not hold: the bound is not trivially 0
    assert abs(v_min - free) < V_TOL


def test_more_valve_never_makes_the_bound_worse():
    """The commands allowed at a smaller u_max are allowed at a larger one,
    so the bound cannot rise with u_max (up to the solver's tolerance)."""
    x0, d = at_contact(0.15, 3e7, 0.05)
    bounds = [hb.bound(x0, 3e7, d, X_OBSTACLE, horizon=1.0, u_max=m)[0] for m in (0.05, 0.2, 0.5, 1.0)]
    print("bound (mm/s) at u_max 0.05, 0.2, 0.5, 1:", [f"{1e3 * b:.3f}" for b in bounds])
    assert all(b2 <= b1 + V_TOL for b1, b2 in zip(bounds, bounds[1:]))


@pytest.mark.parametrize("case", [(3e6, 0.05, 0.15)], ids=["soil"])
def test_the_nonlinear_plant_admits_the_hold_at_the_fastest_approach(case):
    """The hold (|vP| < 1 mm/s from 0.3 s after detection, the load on the
    obstacle) is physically possible on the nonlinear plant at the grid's
    fastest approach onto lightly damped soil (3e6 N/m, zeta 0.05,
    150 mm/s), with the load kept on it at ~1 kN where the controller's
    hold leaves it pressed with ~30 kN: a command planned on the Python
    oracle (`nonlinear_plan`, from the valve closed at the FMU's state at
    detection: a start independent of the controller's hold) and replayed open loop on the CranePlant FMU, whose
    integrator and code share nothing with the oracle's. The replay first
    repeats the closed loop's command up to detection (the same state, to
    rounding), then the plan (1.5 s), then the valve closed for 1.5 s (the
    load-holding valves hold). Bounds: the requirement's 1 mm/s; the
    contact force above 0 (the load stays on the obstacle; the plan asks
    1 kN).

    Timber (3e7 N/m) is not asserted: the search is local and its path
    depends on rounding (docs/findings.md)."""
    import hold_plan
    from crane.cosim import impact_grid as ig

    t_detect, run, r, _ = hold_plan.compare(case)
    kd = ig.figures(run)["k_detect"]
    late = r["time"] >= t_detect + ig.HOLD_AFTER - 1e-9
    after = r["time"] >= t_detect - 1e-9
    v_hold = np.abs(r["vp"][late]).max()
    print(f"replayed on the FMU: max |vP| from +0.3 s "
          f"{1e3 * v_hold:.3f} mm/s, min contact force {r['f_contact'][after].min():.0f} N; "
          f"the controller's hold {1e3 * ig.figures(run)['v_hold']:.2f} mm/s")
    assert np.abs(r["xp"][:kd] - run["plant.xp"][:kd]).max() < 1e-9
    assert v_hold < ig.HOLD_SPEED
    assert r["f_contact"][after].min() > 0.0
