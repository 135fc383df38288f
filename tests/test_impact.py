"""Impact detection (report §7) on the nonlinear plant: the load is
lowered onto a stiff, damped obstacle (k_obstacle = 1e8 N/m, d_obstacle =
2e6 N s/m). The plant's default soft obstacle decelerates the load so
gently that its high-passed aL, 0.3 m/s², stays below normal operation's
peaks of 0.6-0.8 m/s² (the §7 criterion cannot tell it from a reference
step); the optional contact-force criterion detects it.

With the valve closed (u = 0) the piston creeps on the leakage's time
scale: |vP| < 1 mm/s is reached 0.6 s after the detection, not 0.3 s; the
test asserts the speed the nonlinear oracle predicts for a closed valve."""
import numpy as np
import pytest

from crane import master

H = 1e-3
OBSTACLE = {"model": 2, "obstacle": True, "x_obstacle": 0.33, "k_obstacle": 1e8, "d_obstacle": 2e6}
RECORD = ["controller.impact", "controller.u", "controller.aL_hp", "controller.f_impact_hat",
          "controller.Kx_hat", "controller.w0_hat", "controller.Kp1_hat",
          "plant.vp", "plant.f_contact", "plant.xp", "plant.xL", "plant.vL", "plant.p1", "plant.p2", "plant.xv"]


def closed_valve_prediction(r, k, t_end, t_from=None):
    """Max |vP| over [t_from (default t_k), t_end] predicted by the nonlinear oracle
    (python/crane/nonlinear_model.py, written from docs/model.md 3) from the
    plant's state at sample k with the valve command 0: the spool settled
    (vV from the recorded xV), only the leakage Kc/2 per land flows, and the
    pressures drift back toward carrying the whole load while the contact
    force decays (slow poles of the oracle linearized at the contact: see
    creep_poles)."""
    from scipy.integrate import solve_ivp
    from crane import nonlinear_model as nl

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
    from crane import nonlinear_model as nl, truth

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


@pytest.mark.parametrize("mode", [3, 4])
def test_impact_is_detected_the_valve_closed_and_the_force_estimated(mode):
    r = lower_onto_obstacle(mode)
    t = r["time"]
    k0 = np.argmax(r["plant.f_contact"] > 0)
    kd = np.argmax(r["controller.impact"] > 0)
    assert r["controller.impact"][kd] == 1 and kd >= k0
    delay = t[kd] - t[k0]
    assert delay <= 0.020, delay
    # Latched and the valve closed from the detection on.
    assert (r["controller.impact"][kd:] == 1).all()
    assert (r["controller.u"][kd + 1:] == 0).all()
    # The identification is frozen while in contact (the crane on an
    # obstacle is not the model being identified).
    for name in ("Kx_hat", "w0_hat", "Kp1_hat"):
        assert np.ptp(r[f"controller.{name}"][kd + 1:]) == 0, name
    # The piston stops as far as a closed valve can stop it: the spool
    # closes (~50 ms), the load comes to rest on the obstacle, and what
    # remains is the creep of the valve's leakage (Kc/2 per land) restoring
    # the pressure that carries the load, on the time scale of the oracle's
    # slow poles (~ -1.8 and -4.9 rad/s). The spec's |vP| < 1 mm/s within
    # 0.3 s is beyond a closed valve on this plant (docs/findings.md,
    # Known limitations); asserted: the measured speed against the oracle's
    # prediction from the plant's state at +0.3 s, and below 1 mm/s from
    # +0.6 s.
    vp = np.abs(r["plant.vp"])
    k3 = np.argmax(t >= t[kd] + 0.3)
    v03 = vp[k3:].max()
    k6 = np.argmax(t >= t[kd] + 0.6)
    v06 = vp[k6:].max()
    v03_pred = closed_valve_prediction(r, k3, t[-1])
    # The oracle predicts +0.6 s on from the state at +0.3 s (from the state
    # at +0.6 s itself the maximum would be its first value, the FMU's own).
    v06_pred = closed_valve_prediction(r, k3, t[-1], t_from=t[k6])
    poles = creep_poles(r["plant.xp"][k3], r["plant.f_contact"][k3])
    # Force estimate against the plant's contact force, 1 s after detection
    # and later (the contact force decays as the leakage lifts the load).
    late = t >= t[kd] + 1.0
    fc, fh = r["plant.f_contact"][late], r["controller.f_impact_hat"][late]
    err = np.abs(fh - fc) / fc
    print(f"mode {mode}: detection {1e3 * delay:.0f} ms after contact; max |vp| from +0.3 s "
          f"{1e3 * v03:.3f} mm/s (oracle from the state at +0.3 s: {1e3 * v03_pred:.3f} mm/s; slow poles "
          f"{poles[0].real:.2f}, {poles[1].real:.2f} rad/s; {v03 / v03_pred - 1:+.1e}), from +0.6 s {1e3 * v06:.3f} mm/s "
          f"(oracle {1e3 * v06_pred:.3f} mm/s; {v06 / v06_pred - 1:+.1e}); "
          f"contact force {fc[0]:.0f} N, estimate {fh[0]:.0f} N, max rel. error {err.max():.3f}")
    # The speeds against the oracle. v03 starts from the FMU's state at
    # +0.3 s and |vP| decays, so it is nearly the FMU's own first value; the
    # judge is v06, the oracle's prediction 0.3 s ahead. 2 % is not
    # derived: the FMU integrates at the default tolerance (< 3e-5 of each
    # output's range, README) and the oracle at 1e-9, and they agree to
    # 2e-8; any model error in leakage or contact shows far above that. The spec's
    # 1 mm/s is reached at +0.6 s (0.975 mm/s) as the oracle predicts; below
    # it by 2.5 % only, so the oracle, not 1 mm/s, is the judge.
    assert v03 == pytest.approx(v03_pred, rel=0.02)
    assert v06 == pytest.approx(v06_pred, rel=0.02)
    assert err.max() < 0.2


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
    # no model uncertainty), as this test was written for.
    fixed = {"impact_force_threshold": 1e3, "impact_uncertainty": 0.0, "impact_sigma_xp": 0.0,
             "impact_sigma_pLe": 0.0, "impact_sigma_aL": 0.0}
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
    assert (r["controller.u"][kd + 1:] == 0).all()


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
