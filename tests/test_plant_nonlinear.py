"""The nonlinear variant of CranePlant (model = nonlinear, docs/model.md §3):
accuracy against an independent Radau solution, small-signal agreement with
the linear variant, end stops, dead band, pump saturation, obstacle contact,
sensor noise, bad parameters, FMU state, fmpy and libcosim.

Run:  .venv/bin/python -m pytest tests/test_plant_nonlinear.py
"""
import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from crane.oracles import linear_model as lm
from crane.oracles import nonlinear_model as nm

NONLINEAR = 2
A1, A2 = 1.2272e-2, 8.4234e-3


def nl_slave(plant, params=None, tolerance=None, model=NONLINEAR):
    """An initialized CranePlant instance of the given variant with `params`
    (bool -> Boolean, seed -> Integer, else Real) set in initialization mode."""
    fmu = plant.slave()
    fmu.setupExperiment(tolerance=tolerance, startTime=0.0)
    fmu.enterInitializationMode()
    set_parameters(fmu, plant, dict(params or {}, model=model))
    fmu.exitInitializationMode()
    return fmu


def set_parameters(fmu, plant, params):
    for name, value in params.items():
        vr = [plant.vr[name]]
        if isinstance(value, bool):
            fmu.setBoolean(vr, [value])
        elif name in ("model", "seed"):
            fmu.setInteger(vr, [int(value)])
        else:
            fmu.setReal(vr, [value])


def step_loop(fmu, plant, u, f, h, outputs):
    """At t_k: set u[k], f[k], read the outputs, doStep(t_k, h); after the
    last step read once more (linear_model.simulate's convention).
    Returns shape (n + 1, len(outputs)) and n_steps after each step."""
    vr = plant.vr
    outs = [vr[o] for o in outputs]
    n = len(u)
    ys = np.empty((n + 1, len(outs)))
    steps = np.empty(n, dtype=int)
    for k in range(n):
        fmu.setReal([vr["u"], vr["f"]], [u[k], f[k]])
        ys[k] = fmu.getReal(outs)
        fmu.doStep(k * h, h)
        steps[k] = fmu.getInteger([vr["n_steps"]])[0]
    ys[n] = fmu.getReal(outs)
    return ys, steps


def run(plant, u, f, h, params=None, tolerance=None, outputs=nm.OUTPUTS, model=NONLINEAR):
    fmu = nl_slave(plant, params, tolerance, model)
    try:
        return step_loop(fmu, plant, u, f, h, outputs)
    finally:
        fmu.terminate()
        fmu.freeInstance()


# ----- accuracy --------------------------------------------------------------

# 5 s: valve step into the end stop at l, a command inside the dead band,
# lowering onto the obstacle, rest on it, an external force step.
SCENARIO = dict(xp0=0.7, obstacle=True, x_obstacle=0.66)
# fmi2SetupExperiment tolerance of the FMU runs judged against 1e-6 of each
# output's range (the accuracy goal). At 1e-8 the goal was met with a margin
# of only 1.8-1.9 (5.2e-7 in vp at 0.1 ms steps), and an error-controlled
# integrator's global error is not bounded by its tolerance, nor the same
# step sequence on every libm; at 1e-9 the worst is 1.9e-7 (margin 5).
ACCURACY_TOLERANCE = 1e-9


def scenario(h):
    t = np.arange(int(round(5.0 / h))) * h
    u = np.select([t < 0.2, t < 1.2, t < 1.6, t < 3.6], [0.0, 1.0, 0.03, -0.6], 0.0)
    f = np.where(t >= 4.5, 5e3, 0.0)
    return t, u, f


@pytest.fixture(scope="module")
def radau_reference():
    # rtol 1e-12, not the 1e-10 the accuracy goal was first stated with: at
    # 1e-10 Radau's own vp is off by 2e-6 of max |vp| (t = 0.116 s, measured
    # against 1e-12), so it could not judge the FMU to 1e-6.
    _, u, f = scenario(1e-3)
    return nm.simulate(u, f, 1e-3, nm.Parameters(**SCENARIO), rtol=1e-12)


def relative_errors(ys, ref):
    """Per output: max |error| over the run / max |reference|."""
    scale = np.max(np.abs(ref), axis=0)
    scale[scale == 0] = 1.0
    return np.max(np.abs(ys - ref), axis=0) / scale


@pytest.mark.parametrize("h", [1e-3, 1e-4])
def test_agrees_with_radau_reference(plant, radau_reference, h):
    _, u, f = scenario(h)
    ys, steps = run(plant, u, f, h, SCENARIO, tolerance=ACCURACY_TOLERANCE)
    ys = ys[:: int(round(1e-3 / h))]
    ref = radau_reference
    # The scenario does what it says: end stop, obstacle contact.
    assert ref[:, nm.OUTPUTS.index("f_stop")].min() < -1e5
    assert ref[:, nm.OUTPUTS.index("f_contact")].max() > 5e4
    err = relative_errors(ys, ref)
    print(f"h = {h}: internal steps {steps.sum()}, max relative error per output:",
          dict(zip(nm.OUTPUTS, np.round(err, 10))))
    assert np.all(err < 1e-6), dict(zip(nm.OUTPUTS, err))


def test_1ms_and_01ms_agree_within_the_tolerance(plant):
    runs = []
    for h in (1e-3, 1e-4):
        _, u, f = scenario(h)
        ys, _ = run(plant, u, f, h, SCENARIO, tolerance=ACCURACY_TOLERANCE)
        runs.append(ys[:: int(round(1e-3 / h))])
    err = relative_errors(runs[1], runs[0])
    print("1 ms vs 0.1 ms: max relative difference", err.max())
    assert np.all(err < 1e-6), dict(zip(nm.OUTPUTS, err))


def test_default_tolerance_is_sensible(plant, radau_reference):
    _, u, f = scenario(1e-3)
    ys, steps = run(plant, u, f, 1e-3, SCENARIO)
    err = relative_errors(ys, radau_reference)
    print("default tolerance: max relative error", err.max())
    assert np.all(err < 3e-5), dict(zip(nm.OUTPUTS, err))
    assert steps.min() >= 1


# ----- small-signal agreement with the linear variant ------------------------


def sine_response(plant, model, w, params=None, amplitude=2e-3):
    """Complex gain u -> (xp, pLe, aL) from a co-simulated sine, fitted over
    the last two periods after the transients (offset and drift removed)."""
    h = 1e-3
    settle, periods = 8.0, 2
    n = int(round((settle + periods * 2 * math.pi / w) / h))
    t = np.arange(n) * h
    u = amplitude * np.sin(w * t)
    ys, _ = run(plant, u, np.zeros(n), h, dict(params or {}, overlap=0.0), model=model,
                outputs=("xp", "pLe", "aL"))
    ys = ys[:n]
    keep = t >= settle
    tt = t[keep]
    basis = np.column_stack([np.sin(w * tt), np.cos(w * tt), np.ones_like(tt), tt - tt.mean()])
    coef, *_ = np.linalg.lstsq(basis, ys[keep], rcond=None)
    # y = a sin + b cos = Im(G e^{jwt}) amplitude  ->  G = (a + j b) / amplitude
    return (coef[0] + 1j * coef[1]) / amplitude


@pytest.mark.parametrize("w", [1.0, 3.0, 10.0, 20.55, 30.0])
def test_small_signal_frequency_response_matches_linear(plant, w):
    """Dead band off, around the rest point. With the default dead volumes
    (0.1 l each, +2 %/+3 % capacitance against (6)) the resonance sits 0.4 %
    lower, which near 20.55 rad/s shows as 4.9 degrees of phase. The
    nonlinear/linear ratio is judged against the same ratio of the
    nonlinear oracle linearized at rest (crane.oracles.truth, overlap removed) and
    the linear model: within 0.5 degrees and 1 % (measured: 0.025 degrees;
    0.47 % in gain at the resonance, the one figure above the fit's noise:
    the small signal's own nonlinearity, the pressures swinging by ~2 % of
    ps/2 there). Both are sine fits after 8 s (the lightly damped free
    response has then fallen to exp(-zeta0 w0 8 s) = 1.2e-5; it is at most
    60x the forced response, xP at 30 rad/s against xP at the resonance:
    7e-4 of the fit, 0.04 degrees if it were all phase): 0.5 degrees is
    10x that.
    Gains also within 5 % of the linear variant outright. With the dead
    volumes -> 0 (V1 = A1 xP, V2 = A2 (l - xP), exactly (6) at xp0 = l/2)
    the complex responses agree within 5 %."""
    from crane.oracles import truth

    g_lin = sine_response(plant, 1, w)
    g_nl = sine_response(plant, NONLINEAR, w)
    g_nl0 = sine_response(plant, NONLINEAR, w, {"V01": 1e-7, "V02": 1e-7})
    gain = np.abs(g_nl) / np.abs(g_lin) - 1
    phase = np.degrees(np.angle(g_nl / g_lin))
    dev0 = np.abs(g_nl0 - g_lin) / np.abs(g_lin)
    A, b, C = truth.linearize(nm.Parameters().xp0, nm.Parameters())
    g_truth = np.vstack([C, A[3]]) @ np.linalg.solve(1j * w * np.eye(len(b)) - A, b)  # xP, pLe, aL = dvL/dt
    g_model = lm.frequency_response(w)[0]
    gain_pred = np.abs(g_truth) / np.abs(g_model) - 1
    phase_pred = np.degrees(np.angle(g_truth / g_model))
    print(f"w = {w}: |G| linear {np.abs(g_lin)}, gain deviation {gain} (oracle {gain_pred}), "
          f"phase deviation {phase} deg (oracle {phase_pred}); without dead volumes {dev0}")
    assert np.all(np.abs(gain) < 0.05), gain
    assert np.all(np.abs(gain - gain_pred) < 0.01), (gain, gain_pred)
    assert np.all(np.abs(phase - phase_pred) < 0.5), (phase, phase_pred)
    assert np.all(dev0 < 0.05), dev0
    # The FMU's linear variant is the linear model, once the zero-order
    # hold is taken out (sinc(w h / 2) and the half-step delay w h / 2: 1.5 %
    # of the gain at 30 rad/s): within 5e-3, 7x what the free response left
    # after 8 s can do to the fit (7e-4, see above).
    zoh = np.sinc(w * 1e-3 / 2 / np.pi) * np.exp(-0.5j * w * 1e-3)
    d_lin = np.max(np.abs(g_lin - g_model * zoh) / np.abs(g_lin))
    print(f"  FMU linear vs linear model x hold: {d_lin:.1e} (without the hold "
          f"{np.max(np.abs(g_lin - g_model) / np.abs(g_lin)):.1e})")
    assert d_lin < 5e-3


# ----- effects ---------------------------------------------------------------


def test_end_stops_hold_the_piston_and_pressures_stay_bounded(plant):
    h, n = 1e-3, 10_000
    for u0, limit in ((1.0, 0.8), (-1.0, 0.0)):
        ys, _ = run(plant, np.full(n, u0), np.zeros(n), h,
                    outputs=("xp", "p1", "p2", "f_stop", "pLe"))
        xp, p1, p2 = ys[:, 0], ys[:, 1], ys[:, 2]
        assert np.all(np.isfinite(ys))
        print(f"u = {u0}: xp {xp.min():.5f}..{xp.max():.5f}, final {xp[-1]:.6f} (stop {limit}), p "
              f"{np.minimum(p1, p2).min():.3e}..{np.maximum(p1, p2).max():.3e} Pa, final max p {max(p1[-1], p2[-1]):.3e}, "
              f"f_stop {ys[-1, 3]:.3e} N")
        assert np.all((xp > -2e-3) & (xp < 0.8 + 2e-3)), (xp.min(), xp.max())
        assert abs(xp[-1] - limit) < 1e-3  # at the stop, small penetration
        assert np.all((np.minimum(p1, p2) > -5e6) & (np.maximum(p1, p2) < 50e6))
        # At the stop the supplied chamber reaches about the supply pressure
        # (ps = 25 MPa, the most it can reach): measured 24.7 MPa, 0.3 MPa
        # below ps against the 5 MPa the bound allows.
        assert max(p1[-1], p2[-1]) > 20e6
        assert abs(ys[-1, 3]) > 1e4


def test_command_inside_the_dead_band_does_not_move_the_piston(plant):
    h = 1e-3
    u = np.r_[np.full(2000, 0.04), np.full(1000, 0.1)]  # overlap 0.05
    ys, _ = run(plant, u, np.zeros(len(u)), h, outputs=("xp", "xv"))
    print(f"dead band: xv - 0.04 {ys[1999, 1] - 0.04:.1e}, max |xp - 0.4| {np.max(np.abs(ys[:2001, 0] - 0.4)):.1e}, "
          f"beyond {ys[-1, 0] - 0.4:.4f} m")
    assert abs(ys[1999, 1] - 0.04) < 1e-3
    assert np.max(np.abs(ys[:2001, 0] - 0.4)) < 1e-9
    assert ys[-1, 0] - 0.4 > 5e-3  # beyond the dead band it moves


def test_pump_saturation_limits_the_piston_speed(plant):
    # 4 s: at 2 s the pressures were still settling (0.3 % off the
    # continuity below), at 4 s 2e-6; the stop at 0.8 m is reached at 5.3 s.
    h, n, q_pump = 1e-3, 4000, 0.8e-3
    ys, _ = run(plant, np.ones(n), np.zeros(n), h, {"q_pump": q_pump}, outputs=("vp", "p1"))
    vp, p1 = ys[-1]
    # Pump flow plus the spool's leakage into chamber 1 fills it (docs/model.md §3.2).
    leak = 0.5 * 2e-11 * (25e6 - 2 * p1)
    print(f"pump: vp {vp:.6f} m/s, (q_pump + leak)/A1 {(q_pump + leak) / A1:.6f} ({vp / ((q_pump + leak) / A1) - 1:+.2e}), "
          f"q_pump/A1 {q_pump / A1:.6f}")
    assert abs(vp - (q_pump + leak) / A1) < 5e-3 * vp
    # q_pump / A1, raised by the (large, Kc = 2e-11) spool leakage, by at
    # most Kc ps / 2 (at p1 = 0).
    assert q_pump / A1 < vp < (q_pump + 0.5 * 2e-11 * 25e6) / A1
    free, _ = run(plant, np.ones(2000), np.zeros(2000), h, outputs=("vp",))
    print(f"  without the pump limit vp {free[-1, 0]:.6f} m/s = {free[-1, 0] / vp:.3f} x the limited one")
    assert free[-1, 0] > 1.5 * vp


def test_cavitation_keeps_a_chamber_drawn_empty_near_zero_pressure(plant):
    """A pulling load (F0 = -150 kN) with the valve fully open toward +x:
    the load draws chamber 1 faster than the valve fills it. Without the
    cavitation model p1 went to -10 MPa absolute; with it (p_cav = 1e5 Pa)
    p1 stays within a few hundred Pa of 0 while the piston runs, and the
    FMU agrees with the Radau oracle of the same equations."""
    h, n = 1e-3, 2000
    params = dict(F0=-1.5e5, xp0=0.3)
    u = np.where(np.arange(n) * h >= 0.2, 1.0, 0.0)
    f = np.zeros(n)
    ys, _ = run(plant, u, f, h, params, tolerance=ACCURACY_TOLERANCE)
    ref = nm.simulate(u, f, h, nm.Parameters(**params), rtol=1e-12)
    p1 = ys[:, nm.OUTPUTS.index("p1")]
    assert p1.min() > -1e3 and (p1 < 1e5).sum() > 100  # drawn down, and long
    err = relative_errors(ys, ref)
    print("cavitation scenario: min p1", p1.min(), "Pa; max relative error per output:",
          dict(zip(nm.OUTPUTS, np.round(err, 10))))
    assert np.all(err < 1e-6), dict(zip(nm.OUTPUTS, err))


def test_obstacle_stops_the_tip_and_the_contact_force_balances(plant):
    h, n = 1e-3, 8000
    x_obstacle = 0.35
    params = {"obstacle": True, "x_obstacle": x_obstacle}
    ys, _ = run(plant, np.full(n, -1.0), np.zeros(n), h, params,
                outputs=("xL", "f_contact", "pLe", "xp", "vL"))
    xl, fc, ple = ys[-1, 0], ys[-1, 1], ys[-1, 2]
    assert abs(ys[-1, 4]) < 1e-5  # at rest on the obstacle
    # Static balance of (1)+(2): the obstacle carries F0 + f - A1 pLe.
    expected = 48107.5 - A1 * ple
    print(f"obstacle: f_contact {fc:.2f} N vs {expected:.2f} ({fc / expected - 1:+.1e}), xL error "
          f"{xl - (x_obstacle - fc / 4.81075e6):.1e} m, vL {ys[-1, 4]:.1e}")
    assert abs(fc - expected) < 1e-3 * expected
    # The tip stops at x_obstacle minus the deformation f_contact / k_obstacle.
    deformation = fc / 4.81075e6
    assert abs(xl - (x_obstacle - deformation)) < 1e-6
    assert 0.005 < deformation < 0.1
    assert ys[:, 1].min() == 0.0 and np.all(ys[:, 1] >= 0.0)


# Onto a stiff obstacle with the valve open, then closed (from 1.2 s): the
# load rests on the obstacle and the closed valve's leakage would let it creep.
HOLD_OBSTACLE = {"obstacle": True, "x_obstacle": 0.35, "k_obstacle": 1e8, "d_obstacle": 2e6}


def closing_on_the_obstacle(h=1e-3, n=8000):
    u = np.where(np.arange(n) * h < 1.2, -0.5, 0.0)
    return u, np.zeros(n)


def test_load_holding_valves_agree_with_radau_reference(plant):
    """The load-holding valves (docs/model.md §3.2) on: the FMU against the
    oracle's Radau solution of the same equations, 4 s onto the obstacle
    and held with the valve closed."""
    u, f = closing_on_the_obstacle(n=4000)
    params = dict(HOLD_OBSTACLE, load_holding=True)
    ref = nm.simulate(u, f, 1e-3, nm.Parameters(**params), rtol=1e-12)
    ys, _ = run(plant, u, f, 1e-3, params, tolerance=ACCURACY_TOLERANCE)
    err = relative_errors(ys, ref)
    print("load holding: max relative error per output:", dict(zip(nm.OUTPUTS, np.round(err, 10))))
    assert np.all(err < 1e-6), dict(zip(nm.OUTPUTS, err))


def test_load_holding_valves_stop_the_creep_of_a_closed_valve(plant):
    """The load on the obstacle, valve closed: without load-holding valves
    the leakage relaxes the pressures, the piston creeps up and lifts the
    load off; with them the chamber that would drain is sealed (the other
    fills through its check valve up to the leakage equilibrium, ps/2, and
    then stops) and the load stays on the obstacle."""
    u, f = closing_on_the_obstacle()
    runs = {}
    for holding in (False, True):
        ys, _ = run(plant, u, f, 1e-3, dict(HOLD_OBSTACLE, load_holding=holding), outputs=("vp", "f_contact"))
        assert ys[1300, 1] > 1e5  # pressed onto the obstacle when the valve closes
        runs[holding] = ys
    late = slice(3000, None)  # from 1.8 s after closing
    v = {k: np.abs(y[late, 0]).max() for k, y in runs.items()}
    fc = {k: y[-1, 1] for k, y in runs.items()}
    print(f"from 1.8 s after closing: max |vp| {1e3 * v[False]:.3f} mm/s without load holding, "
          f"{1e3 * v[True]:.3f} with; final contact force {fc[False]:.0f} N without, {fc[True]:.0f} N with")
    assert v[True] < 0.2 * v[False] and v[True] < 1e-4
    assert fc[False] < 1e-2 * runs[False][1300, 1]
    assert fc[True] > 0.5 * runs[True][1300, 1]


def test_default_obstacle_deforms_one_centimetre_under_the_default_load():
    p = nm.Parameters()
    assert abs(p.F0 / p.k_obstacle - 0.01) < 1e-6


# ----- noise -----------------------------------------------------------------

SIGMA = {"sigma_xp": 1e-4, "sigma_pLe": 2e4, "sigma_aL": 0.05}


def noisy_run(plant, seed, n=10_000):
    ys, _ = run(plant, np.zeros(n), np.zeros(n), 1e-3, dict(SIGMA, seed=seed),
                outputs=("xp", "pLe", "aL"))
    return ys


def test_noise_is_reproducible_and_has_the_set_deviation(plant):
    a, b, c = noisy_run(plant, 7), noisy_run(plant, 7), noisy_run(plant, 8)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    clean, _ = run(plant, np.zeros(10_000), np.zeros(10_000), 1e-3, outputs=("xp", "pLe", "aL"))
    noise = a - clean
    for j, s in enumerate(SIGMA.values()):
        print(f"noise {j}: std/sigma - 1 {noise[:, j].std() / s - 1:+.4f} (< 0.05), mean/sigma "
              f"{noise[:, j].mean() / s:+.4f} (< 0.05)")
        assert abs(noise[:, j].std() / s - 1) < 0.05, (j, noise[:, j].std(), s)
        assert abs(noise[:, j].mean()) < 0.05 * s


def test_reset_restarts_the_noise_sequence(plant):
    fmu = nl_slave(plant, dict(SIGMA, seed=3))
    first, _ = step_loop(fmu, plant, np.zeros(100), np.zeros(100), 1e-3, ("xp", "pLe", "aL"))
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    set_parameters(fmu, plant, dict(SIGMA, seed=3, model=NONLINEAR))
    fmu.exitInitializationMode()
    again, _ = step_loop(fmu, plant, np.zeros(100), np.zeros(100), 1e-3, ("xp", "pLe", "aL"))
    fmu.terminate()
    fmu.freeInstance()
    assert np.array_equal(first, again)


# ----- FMU state, failures, parameters ---------------------------------------


def test_fmu_state_restores_bit_identically(plant):
    fmu = nl_slave(plant, dict(SIGMA, obstacle=True, x_obstacle=0.38))
    vr = plant.vr
    outs = [vr[o] for o in nm.OUTPUTS]
    fmu.setReal([vr["u"]], [-0.5])
    for k in range(300):
        fmu.doStep(k * 1e-3, 1e-3)
    state = fmu.getFMUstate()
    blob = fmu.serializeFMUstate(state)

    def go(k0):
        ys = []
        for k in range(k0, k0 + 300):
            fmu.doStep(k * 1e-3, 1e-3)
            ys.append(fmu.getReal(outs) + fmu.getInteger([vr["n_steps"]]))
        return np.array(ys)

    a = go(300)
    fmu.setFMUstate(state)
    b = go(300)
    fmu.setFMUstate(fmu.deSerializeFMUstate(blob))
    c = go(300)
    fmu.freeFMUstate(state)
    fmu.terminate()
    fmu.freeInstance()
    assert np.array_equal(a, b) and np.array_equal(a, c)
    assert a[:, nm.OUTPUTS.index("f_contact")].max() > 0


def test_step_that_cannot_meet_the_tolerance_is_discarded_without_nan(plant):
    fmu = nl_slave(plant, {"k_stop": 1e15, "xp0": 0.79})
    vr = plant.vr
    fmu.setReal([vr["u"]], [1.0])
    with pytest.raises(FMICallException) as e:
        fmu.doStep(0.0, 20.0)
    assert e.value.status in (2, 3)  # fmi2Discard or fmi2Error
    assert any("integrator" in m or "step" in m for m in fmu.log.texts()), fmu.log.texts()
    ys = fmu.getReal([vr[o] for o in nm.OUTPUTS])
    assert np.all(np.isfinite(ys))
    fmu.freeInstance()


@pytest.mark.parametrize("name, value, extra", [
    ("V01", 0.0, {}),
    ("V02", -1e-4, {}),
    ("pt", 2e6, {"ps": 1e6}),
    ("ps", 1e6, {"pt": 1e6}),
    ("k_stop", -1e9, {}),
    ("k_obstacle", -1.0, {}),
    ("d_obstacle", -1.0, {}),
    ("ps", float("nan"), {}),
    ("F0", float("nan"), {}),
    ("F0", 1e6, {}),
    ("xp0", 0.9, {}),
    ("overlap", 1.0, {}),
    ("p_cav", 0.0, {}),
])
def test_bad_parameters_are_refused_with_a_message_naming_them(plant, name, value, extra):
    """Refused when set (the table's range) or at exitInitializationMode (the
    model's cross-checks): either way the message names the parameter."""
    fmu = plant.slave()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    set_parameters(fmu, plant, dict(extra, model=NONLINEAR))
    n = len(fmu.log.messages)
    with pytest.raises(FMICallException):
        set_parameters(fmu, plant, {name: value})
        fmu.exitInitializationMode()
    text = " | ".join(fmu.log.since(n))
    assert name in text, text
    fmu.freeInstance()


def test_ps_not_above_pt_fails_at_exit_initialization_mode(plant):
    fmu = plant.slave()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    set_parameters(fmu, plant, {"model": NONLINEAR, "ps": 1e6, "pt": 2e6})
    with pytest.raises(FMICallException):
        fmu.exitInitializationMode()
    assert any("ps" in m and "pt" in m for m in fmu.log.texts()), fmu.log.texts()
    fmu.freeInstance()


# ----- importers -------------------------------------------------------------


def test_validates_and_simulates_in_fmpy(plant):
    assert validate_fmu(str(plant.case.path)) == []
    res = simulate_fmu(str(plant.case.path), stop_time=2.0, output_interval=1e-3,
                       start_values={"model": NONLINEAR, "u": 0.5},
                       output=["xp", "pLe", "n_steps"])
    assert res["xp"][-1] > 0.45
    assert np.all(res["n_steps"][1:] >= 1)
    lin = simulate_fmu(str(plant.case.path), stop_time=2.0, output_interval=1e-3,
                       start_values={"u": 0.5}, output=["xp", "n_steps"])
    assert np.all(lin["n_steps"] == 0)


def test_runs_in_libcosim(plant):
    from libcosimpy.CosimEnums import CosimErrorCode, CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    n = 1000
    ex = CosimExecution.from_step_size(step_size=1_000_000)
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(plant.case.path), instance_name="nl"))
    series = CosimObserver.create_time_series(buffer_size=n + 10)
    assert ex.add_observer(series)
    series.start_time_series(idx, plant.vr["xp"], CosimVariableType.REAL)
    series.start_time_series(idx, plant.vr["p1"], CosimVariableType.REAL)
    # libcosim ignores Enumeration variables; model_code selects the variant.
    assert ex.integer_initial_value(idx, plant.vr["model_code"], NONLINEAR)
    assert ex.real_initial_value(idx, plant.vr["u"], 0.5)
    assert ex.step(n)
    assert ex.status().error_code == CosimErrorCode.SUCCESS.value
    _, _, xp = series.time_series_real_samples(idx, plant.vr["xp"], from_step=1, sample_count=n)
    _, _, p1 = series.time_series_real_samples(idx, plant.vr["p1"], from_step=1, sample_count=n)
    ref, _ = run(plant, np.full(n, 0.5), np.zeros(n), 1e-3, outputs=("xp", "p1"))
    print(f"libcosim vs fmpy: xp {np.max(np.abs(np.array(xp) - ref[1:, 0])):.1e} m, p1 "
          f"{np.max(np.abs(np.array(p1) - ref[1:, 1])):.1e} Pa")
    assert np.max(np.abs(np.array(xp) - ref[1:, 0])) < 1e-8
    assert np.max(np.abs(np.array(p1) - ref[1:, 1])) < 1e-8 * 25e6
    assert min(p1) > 1e6  # absolute pressures


@pytest.mark.parametrize("model", [1, NONLINEAR], ids=["linear", "nonlinear"])
def test_deflection_is_the_piston_less_the_load_position(plant, model):
    """The output deflection is xP - xL (the arm's spring, (1)(2)), what
    the controller's deformation_hat estimates: against the plant's own xp
    and xL (noise off) through a valve step and an external force step,
    to the rounding of the subtraction (a few ulp of the stroke)."""
    n, h = 1500, 1e-3
    u = np.where(np.arange(n) < 500, 0.3, 0.0)
    f = np.where(np.arange(n) < 1000, 0.0, 2e4)
    ys, _ = run(plant, u, f, h, params=SCENARIO, outputs=("xp", "xL", "deflection"), model=model)
    xp, xl, d = ys.T
    print(f"\nmax |deflection| {np.abs(d).max() * 1e3:.3f} mm, "
          f"max |deflection - (xp - xL)| {np.abs(d - (xp - xl)).max():.1e} m", end="")
    assert np.abs(d).max() > 1e-4, "the load did deflect the arm"
    assert np.abs(d - (xp - xl)).max() <= 8 * np.finfo(float).eps * 1.0
