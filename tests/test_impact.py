"""Impact detection (report §7) on the nonlinear plant: the load is
lowered onto a stiff, damped obstacle (k_obstacle = 1e8 N/m, d_obstacle =
2e6 N s/m; the plant's default soft obstacle decelerates the load so gently
that its high-passed aL, 0.6 m/s², stays below normal operation's peaks of
0.78 m/s² — the §7 criterion cannot tell it from a reference step)."""
import numpy as np
import pytest

from crane import master

H = 1e-3
OBSTACLE = {"model": 2, "obstacle": True, "x_obstacle": 0.33, "k_obstacle": 1e8, "d_obstacle": 2e6}
RECORD = ["controller.impact", "controller.u", "controller.aL_hp", "controller.f_impact_hat",
          "plant.vp", "plant.f_contact", "plant.xp"]


def lower_onto_obstacle(mode, stop=4.0, events=()):
    cs = {"u_db": 0.05, "mode": mode, "t_adapt": 0.0}
    s = master.closed_loop(OBSTACLE, cs, xr=lambda t: 0.4 if t < 1 else 0.25, events=events)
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
    # The piston stops: the valve closes with its spool dynamics (~50 ms),
    # the load bounces once on the obstacle; what remains is the creep of
    # the valve's leakage (Kc) restoring the pressure.
    vp = np.abs(r["plant.vp"])
    v03 = vp[t >= t[kd] + 0.3].max()
    v06 = vp[t >= t[kd] + 0.6].max()
    # Force estimate against the plant's contact force, 1 s after detection
    # and later (the contact force decays as the leakage lifts the load).
    late = t >= t[kd] + 1.0
    fc, fh = r["plant.f_contact"][late], r["controller.f_impact_hat"][late]
    err = np.abs(fh - fc) / fc
    print(f"mode {mode}: detection {1e3 * delay:.0f} ms after contact; max |vp| from +0.3 s "
          f"{1e3 * v03:.2f} mm/s, from +0.6 s {1e3 * v06:.2f} mm/s; "
          f"contact force {fc[0]:.0f} N, estimate {fh[0]:.0f} N, max rel. error {err.max():.3f}")
    assert v03 < 3e-3 and v06 < 1e-3
    assert err.max() < 0.2


def test_reset_clears_the_latch_and_control_resumes():
    r = lower_onto_obstacle(3, stop=5.0, events=[(3.0, "controller.impact_reset", True),
                                                  (3.1, "controller.impact_reset", False)])
    t = r["time"]
    assert r["controller.impact"][(t > 2.0) & (t < 3.0)].all()
    after = t > 3.05
    assert not r["controller.impact"][after].any()
    assert np.abs(r["controller.u"][after]).max() > 0


@pytest.mark.parametrize("plant,mode", [({}, 3), ({"model": 2}, 3), ({"model": 2}, 4)])
def test_no_false_detection_in_normal_operation(plant, mode):
    cs = {"mode": mode, **({"u_db": 0.05} if plant else {})}
    s = master.closed_loop(plant, cs)
    s.record = ["controller.impact", "controller.aL_hp"]
    r = master.run_fmpy(s, 60.0, H)
    peak = np.abs(r["controller.aL_hp"]).max()
    print(f"plant {plant or 'linear'}, mode {mode}: peak |aL_hp| {peak:.3f} m/s2 (threshold 2.0)")
    assert not r["controller.impact"].any()
