"""LQG mode (mode = 4) in closed loop with the linear and the nonlinear
plant: zero steady-state error after steps, the resonance damped (decay
ratio of the load's oscillation against P control), no windup when the
command saturates."""
import numpy as np
import pytest

from crane.cosim import master

H = 1e-3


def run(plant, controller, stop, xr):
    s = master.closed_loop(plant, controller, xr=xr, record="all")
    s.record = ["plant.xp", "plant.xL", "controller.u", "controller.limited", "controller.xr"]
    return master.run_fmpy(s, stop, H)


@pytest.mark.parametrize("plant", [{}, {"model": 2}], ids=["linear", "nonlinear"])
def test_steps_settle_with_zero_error(plant):
    cs = {"mode": 4, **({"u_db": 0.05} if plant else {})}
    r = run(plant, cs, 40.0, master.reference_steps((0.45, 0.40, 0.48, 0.42), period=10.0))
    e = r["plant.xp"] - r["controller.xr"]
    for k in range(1, 5):
        i = int(round(k * 10.0 / H)) - 1
        err = e[i]
        print(f"{'nonlinear' if plant else 'linear'}: error 10 s after step {k}: {err:.2e} m")
        # Nonlinear (dead band u_db = 0.05, leakage): ~1.3e-8 m. The observer
        # fed the command instead of the valve opening gave a limit cycle of
        # ±0.05…0.25 mm (up to 1.7e-4 m here).
        assert abs(err) < (1e-6 if not plant else 1e-7)
        if plant:
            # No limit cycle: over the last 5 s the error creeps to zero from
            # one side (|e| ≤ 2.5e-5 m at 5 s, monotone), it does not cross.
            last = e[i + 1 - int(round(5.0 / H)):i + 1]
            print(f"  last 5 s: max |e| {np.max(np.abs(last)):.2e} m (< 5e-5), sign changes "
                  f"{np.count_nonzero(np.sign(last) != np.sign(err))}, max increase of |e| "
                  f"{np.diff(np.abs(last)).max():.1e}")
            assert np.all(np.sign(last) == np.sign(err)), (last.min(), last.max())
            # 5e-5: the smallest amplitude of the limit cycle this guards
            # against (0.05 mm). The creep measures 2.5e-5 at its start
            # (margin 2.0); sign and monotony above are the sharper checks.
            assert np.max(np.abs(last)) < 5e-5
            assert np.all(np.diff(np.abs(last)) <= 1e-12)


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
    # The force step is the excitation, not a contact: the impact detector's
    # force criterion (which counts f as one, docs/model.md §9) is off.
    for name, cs in [("P", {"mode": 1}), ("LQG", {"mode": 4})]:
        s = master.closed_loop({}, dict(cs, impact_force_threshold=0.0), xr=lambda t: 0.4, record="all")
        s.inputs["plant.f"] = lambda t: 2e3 if t >= 1.0 else 0.0
        s.record = ["plant.xL", "plant.xp"]
        r = master.run_fmpy(s, 6.0, H)
        res[name] = decay_ratio(r["plant.xp"] - r["plant.xL"], r["time"], 1.0)
    print(f"decay ratio of the resonance: P control {res['P']:.3f}, LQG {res['LQG']:.3f}")
    # Measured: 0.83 (zeta ~ 0.06) under P control, 0.53 (zeta ~ 0.2) under LQG.
    assert res["LQG"] < 0.7 * res["P"]


def test_no_windup_under_saturation():
    """A 0.3 m step saturates the valve for 3.6 s. The integrator x9 of (28)
    holds while the limit is active, so when the limit releases it still has
    its value from before the step, which is also its final value (the
    plant integrates; no load changes): from the release on, the error
    xr - xp must integrate to zero, the overshoot's area paying back the
    approach's. A wound-up integrator would carry the error area of the
    limited phase (0.58 m s here) and pay that back instead. Asserted:
    |area after the release| < 1 % of the area while limited (measured
    3.5e-5 of it: one sample, h e(release), of the discrete integrator).
    The overshoot (2.9 mm, 1 % of the step) is the LQ loop's response from
    the release state, printed, not a requirement."""
    r = run({}, {"mode": 4, "u_max": 0.5}, 20.0, lambda t: 0.4 if t < 1 else 0.7)
    assert r["controller.limited"].sum() * H > 1.0
    limited = np.nonzero(r["controller.limited"] > 0.5)[0]
    assert len(limited) == limited[-1] - limited[0] + 1  # one limited phase
    e = r["controller.xr"] - r["plant.xp"]
    area_limited = e[limited].sum() * H
    area_after = e[limited[-1] + 1:].sum() * H
    over = r["plant.xp"].max() - 0.7
    print(f"saturated for {r['controller.limited'].sum() * H:.2f} s, overshoot {1e3 * over:.2f} mm, "
          f"final error {abs(r['plant.xp'][-1] - 0.7):.1e} m; error area while limited {area_limited:.4f} m s, "
          f"after the release {area_after:.2e} m s ({abs(area_after) / area_limited:.1e} of it)")
    assert abs(area_after) < 0.01 * area_limited
    assert abs(r["plant.xp"][-1] - 0.7) < 1e-5


# ----- FMU state in LQG mode ---------------------------------------------------

def lqg_instance(u, name):
    """CraneController alone in LQG mode with the §6.2 deformation
    compensation (observer with the force state) and impact detection."""
    fmu = u.slave(name=name)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setInteger([u.vr["mode"]], [4])
    fmu.setBoolean([u.vr["deformation_compensation"], u.vr["lqg_aL"]], [True, True])
    fmu.exitInitializationMode()
    return fmu


LQG_OUTPUTS = ("u", "u_limited", "f_hat", "deformation_hat", "f_impact_hat", "aL_hp", "Lbar_1", "Kbar_f_pLe")


def lqg_run(u, fmu, n, k0=0):
    """Inputs like a plant near rest under load: xr steps, xp follows, pLe
    around 4 MPa, aL small; the outputs after each step."""
    outs = [u.vr[o] for o in LQG_OUTPUTS]
    ins = [u.vr[i] for i in ("xr", "xp", "pLe", "aL")]
    ys = np.empty((n, len(outs)))
    for k in range(n):
        t = (k0 + k) * H
        fmu.setReal(ins, [0.4 + 0.05 * (t > 0.1), 0.4 + 0.04 * np.sin(3 * t),
                          4e6 + 3e5 * np.sin(7 * t), 0.2 * np.sin(11 * t)])
        fmu.doStep(t, H)
        ys[k] = fmu.getReal(outs)
    return ys


def test_fmu_state_round_trip_in_lqg_mode(unpacked):
    from conftest import FMI_FMUS

    u = unpacked(next(c for c in FMI_FMUS if c.id == "CraneController"))
    n = 400
    fmu = lqg_instance(u, "original")
    lqg_run(u, fmu, n)
    state = fmu.getFMUstate()
    first = lqg_run(u, fmu, n, k0=n)
    fmu.setFMUstate(state)
    again = lqg_run(u, fmu, n, k0=n)
    data = fmu.serializeFMUstate(state)
    fmu.freeFMUstate(state)
    fmu.terminate()
    fmu.freeInstance()
    assert np.array_equal(first, again)
    assert np.ptp(first[:, 0]) > 0 and np.ptp(first[:, 2]) > 0  # the LQG law and f_hat move
    # Into a fresh instance with the same parameters.
    other = lqg_instance(u, "fresh")
    s2 = other.deSerializeFMUstate(data)
    other.setFMUstate(s2)
    other.freeFMUstate(s2)
    assert np.array_equal(lqg_run(u, other, n, k0=n), first)
    other.terminate()
    other.freeInstance()
    # The same from an uninterrupted run.
    ref = lqg_instance(u, "reference")
    assert np.array_equal(lqg_run(u, ref, 2 * n)[n:], first)
    ref.terminate()
    ref.freeInstance()
