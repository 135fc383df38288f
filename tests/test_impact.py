"""Impact detection (report §7) on the nonlinear plant: the load is
lowered onto a stiff, damped obstacle (k_obstacle = 1e8 N/m, d_obstacle =
2e6 N s/m). The plant's default soft obstacle decelerates the load so
gently that its high-passed aL, 0.3 m/s², stays below normal operation's
peaks of 0.6-0.8 m/s² (the §7 criterion cannot tell it from a reference
step); the optional contact-force criterion detects it.

The stop action is the hold (docs/model.md §9); judged against the
nonlinear oracle's prediction for a closed valve from the same state."""
import numpy as np
import pytest

from crane.cosim import master

H = 1e-3
OBSTACLE = {"model": 2, "obstacle": True, "x_obstacle": 0.33, "k_obstacle": 1e8, "d_obstacle": 2e6}
RECORD = ["controller.impact", "controller.u", "controller.aL_hp", "controller.f_impact_hat",
          "controller.Kx_hat", "controller.w0_hat", "controller.Kp1_hat",
          "plant.vp", "plant.f_contact", "plant.xp", "plant.xL", "plant.vL", "plant.p1", "plant.p2", "plant.xv"]


def closed_valve_prediction(r, k, t_end, t_from=None):
    """Max |vP| over [t_from (default t_k), t_end] predicted by the nonlinear oracle
    (python/crane/oracles/nonlinear_model.py, written from docs/model.md 3) from the
    plant's state at sample k with the valve command 0: the spool settled
    (vV from the recorded xV), only the leakage Kc/2 per land flows, and the
    pressures drift back toward carrying the whole load while the contact
    force decays (slow poles of the oracle linearized at the contact: see
    creep_poles)."""
    from scipy.integrate import solve_ivp
    from crane.oracles import nonlinear_model as nl

    q = nl.Parameters(**{n: v for n, v in OBSTACLE.items() if n != "model"})
    cv = nl.orifice_coefficient(q)
    vv = (r["plant.xv"][k] - r["plant.xv"][k - 1]) / H
    x0 = [r[f"plant.{n}"][k] for n in ("xp", "vp", "xL", "vL", "p1", "p2", "xv")] + [vv]
    t0 = r["time"][k]
    sol = solve_ivp(nl.rhs, (t0, t_end), x0, args=(0.0, 0.0, q, cv), method="LSODA", rtol=1e-9, atol=1e-12,
                    t_eval=r["time"][(r["time"] >= t0) & (r["time"] <= t_end)])
    return np.abs(sol.y[1][sol.t >= (t0 if t_from is None else t_from) - 1e-12]).max()


def creep_poles(xp, f_contact):
    """The two slowest poles of the oracle linearized at rest at xp with the
    load partly on the obstacle (external force -f_contact, the obstacle's
    stiffness and damping on the load), valve closed."""
    from crane.oracles import nonlinear_model as nl, truth

    p = nl.Parameters()
    A, _, _ = truth.linearize(xp, p, f=-f_contact)
    A = A.copy()
    A[3, 2] -= OBSTACLE["k_obstacle"] / p.M2
    A[3, 3] -= OBSTACLE["d_obstacle"] / p.M2
    return sorted(np.linalg.eigvals(A), key=abs)[:2]


# The report's §7 criterion alone: the contact-force criterion (on by
# default) and the load-holding valve are tested in tests/test_impact_grid.py.
AL_ONLY = {"impact_force_threshold": 0.0}


def lower_onto_obstacle(mode, stop=4.0, events=()):
    cs = {"u_db": 0.05, "mode": mode, "t_adapt": 0.0, **AL_ONLY}
    s = master.closed_loop(OBSTACLE, cs, xr=lambda t: 0.4 if t < 1 else 0.25, events=events, record="all")
    s.record = RECORD
    return master.run_fmpy(s, stop, H)


def hold_figures(r):
    """Detection delay, and the hold against a closed valve: the measured
    max |vP| from +0.3 s and +0.6 s after detection, and what the oracle
    predicts for a closed valve from the plant's state at the detection."""
    t = r["time"]
    k0 = np.argmax(r["plant.f_contact"] > 0)
    kd = np.argmax(r["controller.impact"] > 0)
    vp = np.abs(r["plant.vp"])
    f = {"k0": k0, "kd": kd, "delay": t[kd] - t[k0]}
    for a in (0.3, 0.6):
        f[f"v{a}"] = vp[t >= t[kd] + a].max()
        f[f"closed{a}"] = closed_valve_prediction(r, kd + 1, t[-1], t_from=t[kd] + a)
    return f


_runs = {}


def held_run(mode):
    if mode not in _runs:
        _runs[mode] = lower_onto_obstacle(mode)
    return _runs[mode]


@pytest.mark.parametrize("mode", [3, 4])
def test_impact_is_detected_the_piston_held_and_the_force_estimated(mode):
    r = held_run(mode)
    t = r["time"]
    f = hold_figures(r)
    k0, kd = f["k0"], f["kd"]
    assert r["controller.impact"][kd] == 1 and kd >= k0
    assert f["delay"] <= 0.020, f
    # Latched from the detection on.
    assert (r["controller.impact"][kd:] == 1).all()
    # The identification is frozen while in contact (the crane on an
    # obstacle is not the model being identified).
    for name in ("Kx_hat", "w0_hat", "Kp1_hat"):
        assert np.ptp(r[f"controller.{name}"][kd + 1:]) == 0, name
    # The stop action is the hold (docs/model.md 9), on this plant without
    # the load-holding valves. Judged against the oracle's closed valve from
    # the same state at detection (the spool closing, the load coming to
    # rest on the obstacle, the leakage creep on the oracle's slow poles
    # ~ -1.8 and -4.9 rad/s, creep_poles): the hold must leave the piston
    # slower than a closed valve would, from +0.3 s and from +0.6 s, and
    # below the spec's 1 mm/s from +0.6 s.
    poles = creep_poles(r["plant.xp"][kd], r["plant.f_contact"][kd])
    # Force estimate against the plant's contact force, 0.5 s after detection
    # and later (the spec's instant).
    late = t >= t[kd] + 0.5
    fc, fh = r["plant.f_contact"][late], r["controller.f_impact_hat"][late]
    err = np.abs(fh - fc) / fc
    print(f"mode {mode}: detection {1e3 * f['delay']:.0f} ms after contact; max |vp| from +0.3 s "
          f"{1e3 * f['v0.3']:.3f} mm/s (closed valve, oracle: {1e3 * f['closed0.3']:.3f} mm/s), from +0.6 s "
          f"{1e3 * f['v0.6']:.3f} mm/s (closed valve {1e3 * f['closed0.6']:.3f} mm/s); closed-valve slow poles "
          f"{poles[0].real:.2f}, {poles[1].real:.2f} rad/s; contact force {fc[0]:.0f} N, estimate {fh[0]:.0f} N, "
          f"max rel. error from +0.5 s {err.max():.3f}")
    assert f["v0.3"] < f["closed0.3"]
    assert f["v0.6"] < f["closed0.6"]
    assert f["v0.6"] < 1e-3
    assert err.max() < 0.15


def test_piston_below_1_mm_s_from_0_3_s_without_load_holding_valves():
    f = hold_figures(held_run(3))
    assert f["v0.3"] < 1e-3, f


SOFT = {"model": 2, "obstacle": True, "x_obstacle": 0.33}  # the plant's default obstacle: F0 / 1 cm


@pytest.mark.parametrize("mode", [3, 4])
def test_force_criterion_detects_the_plants_soft_obstacle(mode):
    """The plant's default obstacle (k = F0 / 1 cm) decelerates the load too
    gently for the aL criterion (its |aL_hp| stays below normal operation's);
    the contact-force criterion (impact_force_threshold = 1 kN, where
    f_impact_hat stays below 0.2 N in normal operation with the plant's
    parameters) detects it within 20 ms of the first contact (the
    requirement). Measured 15 ms (margin 1.33). The delay is counted in
    whole 1 ms steps and would move by one only if f_impact_hat at the
    crossing (1077 N against the 1 kN threshold) moved by ~8 %; between
    machines it moves at rounding level."""
    runs = {}
    # "force": the criterion as a fixed 1 kN threshold (no noise allowance,
    # the load told to the controller within ±0.1 %: the option of a known
    # load), as this test was written for.
    fixed = {"impact_force_threshold": 1e3, "M2_min": 0.999 * 6e4, "M2_max": 1.001 * 6e4,
             "M2_prior_std": 1e-3, "impact_sigma_xp": 0.0, "impact_sigma_pLe": 0.0, "impact_sigma_aL": 0.0}
    for name, extra in (("aL only", AL_ONLY), ("force", fixed)):
        cs = {"u_db": 0.05, "mode": mode, "t_adapt": 0.0, **extra}
        s = master.closed_loop(SOFT, cs, xr=lambda t: 0.4 if t < 1 else 0.25, record="all")
        s.record = RECORD
        runs[name] = master.run_fmpy(s, 3.0, H)
    r = runs["aL only"]
    k0 = np.argmax(r["plant.f_contact"] > 0)
    assert k0 > 0 and r["plant.f_contact"].max() > 5e4
    assert not r["controller.impact"].any()
    r = runs["force"]
    t = r["time"]
    kd = np.argmax(r["controller.impact"] > 0)
    assert r["controller.impact"][kd] == 1 and kd >= k0
    print(f"mode {mode}: soft obstacle detected {1e3 * (t[kd] - t[k0]):.0f} ms after contact "
          f"(f_impact_hat {r['controller.f_impact_hat'][kd]:.0f} N, contact force {r['plant.f_contact'][kd]:.0f} N)")
    assert t[kd] - t[k0] <= 0.020
    assert (r["controller.impact"][kd:] == 1).all()


def test_reset_clears_the_latch_and_control_resumes():
    r = lower_onto_obstacle(3, stop=5.0, events=[(3.0, "controller.impact_reset", True),
                                                  (3.1, "controller.impact_reset", False)])
    t = r["time"]
    assert r["controller.impact"][(t > 2.0) & (t < 3.0)].all()
    after = t > 3.05
    assert not r["controller.impact"][after].any()
    assert np.abs(r["controller.u"][after]).max() > 0


@pytest.mark.parametrize("plant,mode,force", [({}, 3, 0.0), ({"model": 2}, 3, 0.0), ({"model": 2}, 4, 0.0),
                                              ({"model": 2}, 3, 1e3), ({"model": 2}, 4, 1e3)])
def test_no_false_detection_in_normal_operation(plant, mode, force):
    cs = {"mode": mode, "impact_force_threshold": force, **({"u_db": 0.05} if plant else {})}
    s = master.closed_loop(plant, cs, record="all")
    s.record = ["controller.impact", "controller.aL_hp", "controller.f_impact_hat"]
    r = master.run_fmpy(s, 60.0, H)
    peak = np.abs(r["controller.aL_hp"]).max()
    print(f"plant {plant or 'linear'}, mode {mode}: peak |aL_hp| {peak:.3f} m/s2 (threshold 2.0), "
          f"peak |f_impact_hat| {np.abs(r['controller.f_impact_hat']).max():.3f} N (threshold {force:.0f})")
    assert not r["controller.impact"].any()
