"""LQG mode (mode = 4) in closed loop with the linear and the nonlinear
plant: zero steady-state error after steps, the resonance damped (decay
ratio of the load's oscillation against P control), no windup when the
command saturates."""
import numpy as np
import pytest

from crane import master

H = 1e-3


def run(plant, controller, stop, xr):
    s = master.closed_loop(plant, controller, xr=xr)
    s.record = ["plant.xp", "plant.xL", "controller.u", "controller.limited", "controller.xr"]
    return master.run_fmpy(s, stop, H)


@pytest.mark.parametrize("plant", [{}, {"model": 2}], ids=["linear", "nonlinear"])
def test_steps_settle_with_zero_error(plant):
    cs = {"mode": 4, **({"u_db": 0.05} if plant else {})}
    r = run(plant, cs, 40.0, master.reference_steps((0.45, 0.40, 0.48, 0.42), period=10.0))
    for k in range(1, 5):
        i = int(round(k * 10.0 / H)) - 1
        err = r["plant.xp"][i] - r["controller.xr"][i]
        print(f"{'nonlinear' if plant else 'linear'}: error 10 s after step {k}: {err:.2e} m")
        assert abs(err) < (1e-6 if not plant else 2e-4)


def decay_ratio(x, t, t0):
    """Ratio of successive peaks of the load's oscillation about its final
    value after t0 (the resonance)."""
    seg = x[t >= t0] - x[-1]
    peaks = [abs(seg[i]) for i in range(1, len(seg) - 1)
             if abs(seg[i]) >= abs(seg[i - 1]) and abs(seg[i]) > abs(seg[i + 1]) and abs(seg[i]) > 1e-7]
    return peaks[1] / peaks[0] if len(peaks) > 1 else 0.0


def test_resonance_is_damped_against_p_control():
    """A small load-force step (plant input f, 2 kN at t = 1 s) excites the
    resonance without saturation; the decay ratio of successive peaks
    (half a period apart) of the deflection xp - xL about its final value."""
    res = {}
    for name, cs in [("P", {"mode": 1}), ("LQG", {"mode": 4})]:
        s = master.closed_loop({}, cs, xr=lambda t: 0.4)
        s.inputs["plant.f"] = lambda t: 2e3 if t >= 1.0 else 0.0
        s.record = ["plant.xL", "plant.xp"]
        r = master.run_fmpy(s, 6.0, H)
        res[name] = decay_ratio(r["plant.xp"] - r["plant.xL"], r["time"], 1.0)
    print(f"decay ratio of the resonance: P control {res['P']:.3f}, LQG {res['LQG']:.3f}")
    # Measured: 0.83 (zeta ~ 0.06) under P control, 0.53 (zeta ~ 0.2) under LQG.
    assert res["LQG"] < 0.7 * res["P"]


def test_no_windup_under_saturation():
    """A 0.3 m step saturates the valve for about 2 s; with the integrator
    held while the limit is active the overshoot stays small."""
    r = run({}, {"mode": 4, "u_max": 0.5}, 20.0, lambda t: 0.4 if t < 1 else 0.7)
    assert r["controller.limited"].sum() * H > 1.0
    over = r["plant.xp"].max() - 0.7
    print(f"saturated for {r['controller.limited'].sum() * H:.2f} s, overshoot {1e3 * over:.2f} mm")
    assert over < 0.01 * 0.3
    assert abs(r["plant.xp"][-1] - 0.7) < 1e-5
