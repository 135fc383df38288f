"""The closed loop CranePlant + CraneController through the one master
(python/crane/cosim/master.py): settling, overshoot, resonance damping, load
change, saturation, fmpy vs libcosimpy, and FMI 3.0 vs FMI 2.0. Runs on the linear plant and,
when the plant has the `model` parameter, on the nonlinear one."""
import control
import numpy as np
import pytest
from fmpy import read_model_description

from crane.cosim import master
from crane.cosim.closed_loop_metrics import design_overshoot, resonance_decay_time, step_metrics, step_times
from crane.oracles import linear_model as lm
from crane.oracles.truth import plant_values as true_values
from crane.paths import CONTROLLER_FMU, PLANT_FMU

H = 1e-3
WA, ZA = 4.0, 0.8  # the controller defaults


def _has_nonlinear():
    return any(v.name == "model" for v in read_model_description(str(PLANT_FMU)).modelVariables)


PLANTS = [pytest.param({}, id="linear")]
if _has_nonlinear():
    # Dead band of the valve compensated by the controller (as on the real crane).
    PLANTS.append(pytest.param({"model": 2}, id="nonlinear"))

CONTROLLER_FOR = {"linear": {}, "nonlinear": {"u_db": 0.05}}

_cache = {}


def run(plant_start, controller_start, stop=60.0, **kw):
    key = (tuple(sorted(plant_start.items())), tuple(sorted(controller_start.items())), stop,
           tuple(sorted((k, repr(v)) for k, v in kw.items())))
    if key not in _cache:
        _cache[key] = master.run_fmpy(master.closed_loop(plant_start, controller_start, **kw, record="all"), stop, H)
    return _cache[key]


def windows(r):
    ks = list(step_times(r)) + [len(r)]
    return [(a, b) for a, b in zip(ks[:-1], ks[1:])]


def assert_steps_settle(r, final_error=1e-3):
    """Each reference step after t_adapt = 10 s settles to 1 mm within 8 s,
    ends within final_error, and overshoots at most the design's (ζa) + 3 %."""
    bound = design_overshoot(WA, ZA) + 0.03
    checked = 0
    for k0, k1 in windows(r):
        if r["time"][k0] < 10.0:
            continue
        m = step_metrics(r, k0, k1)
        print(f"step at {r['time'][k0]:.0f} s: settling {m['settling_time']:.3f} s (< 8), final error "
              f"{m['final_error']:.2e} m (< {final_error:.0e}), overshoot {m['overshoot']:.4f} (<= {bound:.4f})")
        assert m["settling_time"] < 8.0, m
        assert abs(m["final_error"]) < final_error, m
        assert m["overshoot"] <= bound, (m, bound)
        checked += 1
    assert checked == 5


@pytest.mark.parametrize("plant", PLANTS)
def test_adaptive_steps_settle_without_excess_overshoot(plant, request):
    cs = CONTROLLER_FOR[request.node.callspec.id]
    r = run(plant, cs)
    assert_steps_settle(r)
    assert (r["controller.active_mode"][r["time"] >= 10.0 + H] == 2).all()


@pytest.mark.parametrize("h", [5e-3, 1e-2])
@pytest.mark.parametrize("mode", [3, 4])
def test_longer_communication_steps_still_settle(mode, h):
    """The same 60 s experiment on the nonlinear plant with 5 and 10 ms
    communication steps (the controller samples its identification at
    T = 20 ms whatever h is; the plant integrates to each point): adaptive
    and LQG steps still settle to 1 mm within the PID-type design's
    overshoot bound, and end within 0.1 mm (measured: <= 0.047 mm, LQG at
    10 ms)."""
    r = master.run_fmpy(master.closed_loop({"model": 2}, {"u_db": 0.05, "mode": mode}, record="all"), 60.0, h)
    assert_steps_settle(r, final_error=1e-4)


def _with_force_pulse(plant, controller, t_pulse=45.0):
    """The standard run plus a 0.05 s force pulse of 50 kN on the load at
    t_pulse (after the last reference step has settled): it rings the
    resonance directly, so its decay shows the damping the loop gives it."""
    # A force on the load is a contact to the impact detector's force
    # criterion (docs/model.md §9); here it is the test's excitation.
    system = master.closed_loop(plant, dict(controller, impact_force_threshold=0.0), record="all")
    system.inputs["plant.f"] = lambda t: 5e4 if t_pulse <= t < t_pulse + 0.05 else 0.0
    return master.run_fmpy(system, 50.0, H)


@pytest.mark.parametrize("plant", PLANTS)
def test_resonance_decays_faster_than_under_p_control(plant, request):
    from crane.cosim.closed_loop_metrics import resonance_decay_rate

    cs = CONTROLLER_FOR[request.node.callspec.id]
    w0 = lm.resonance()[0]
    k0 = int(45.0 / H)
    rates = {}
    for name, mode in (("P", 1), ("adaptive", 3)):
        r = _with_force_pulse(plant, dict(cs, mode=mode))
        rates[name] = resonance_decay_rate(r, k0, len(r), w0)
    ratio = rates["adaptive"] / rates["P"]
    print(f"resonance decay rate after a force pulse: P {rates['P']:.2f} 1/s, "
          f"adaptive {rates['adaptive']:.2f} 1/s, ratio {ratio:.1f}")
    assert ratio > 2.0, rates


def test_resonance_decays_faster_after_reference_steps():
    """The report's reference steps on the linear plant. After each step the
    command is limited (adaptive: K1 = wa/Kx asks for u ~ 5 on 0.2 m; P:
    KP 0.2 = 1.6) and the loop is open until the limit releases; from there
    the resonance in pLe decays at the closed loop's rate. Measured by an AR
    fit (free_resonance_decay_rate); the P figure is checked against the P
    loop's resonant eigenvalue (numpy), the adaptive one against the
    python-control loop with the estimates at the step."""
    from crane.cosim.closed_loop_metrics import free_resonance_decay_rate

    w0 = lm.resonance()[0]
    A, B, C, _ = lm.state_space()
    ev = np.linalg.eigvals(A - 8.0 * B[:, [0]] @ C[[0]])  # u = KP (xr - xp), KP = 8
    sigma_p_true = min(-e.real for e in ev if e.imag > 0 and w0 / 2 < abs(e) < 2 * w0)
    rates = {}
    for name, mode in (("P", 1), ("adaptive", 3)):
        r = run({}, {"mode": mode})
        ks = list(step_times(r)) + [len(r)]
        rates[name] = [free_resonance_decay_rate(r, k0, k1, w0) for k0, k1 in zip(ks[:-1], ks[1:])
                       if r["time"][k0] > 15.0]
        if name == "adaptive":
            k = ks[1]
            est = [r["controller." + n][k] for n in ("Kx_hat", "w0_hat", "z0_hat", "Kp1_hat")]
    poles = control.poles(_python_control_loop(*est))
    # The resonance band's slowest pole (a damped pair, or two real poles
    # when the estimates overdamp it), not the cancelled plant pair (-1.41).
    sigma_pc = min(-p.real for p in poles if p.imag >= 0 and w0 / 2 < abs(p) < 2 * w0 and -p.real > 5)
    print(f"free resonance decay after reference steps: P {np.round(rates['P'], 4)} 1/s (eigenvalue "
          f"{sigma_p_true:.4f}), adaptive {np.round(rates['adaptive'], 1)} 1/s (python-control "
          f"{sigma_pc:.1f}); ratio >= {min(rates['adaptive']) / max(rates['P']):.1f}")
    assert len(rates["P"]) == len(rates["adaptive"]) == 4
    assert np.allclose(rates["P"], sigma_p_true, rtol=0.05)
    assert min(rates["adaptive"]) > 0.7 * sigma_pc
    assert min(rates["adaptive"]) / max(rates["P"]) > 10.0


def _python_control_loop(kx, w0, z0, kp1, wa=WA):
    """xr -> xP of the oracle's linear plant closed by
    u = F1 (xr - F2 xP - F3 pLe) with the gains of (63)(69), in python-control:
    U = F1/(1 + F1 Y) Xr with Y = F2 Pxp + F3 Pp, then XP = Pxp U."""
    import control

    A, B, C, _ = lm.state_space()
    s = control.tf("s")
    z0e, r = 0.5, 8.0  # the controller defaults
    k1 = wa / kx
    k3 = 2 * (z0e - z0) / (w0 * k1 * kp1)
    f1 = k1 * (wa / s + 1)
    f2 = (s / (wa / (2 * ZA)) + 1) / (s / wa + 1)
    w31, w32 = w0 / r, w0 * r
    f3 = k3 * s * (1 / w31 + 1 / w32) / ((s / w31 + 1) * (s / w32 + 1))
    pxp = control.ss(A, B[:, [0]], C[[0]], 0)
    ppl = control.ss(A, B[:, [0]], C[[1]], 0)
    y = control.ss(f2) * pxp + control.ss(f3) * ppl
    return pxp * control.feedback(control.ss(f1), y)


def test_position_loop_matches_58_from_python_control():
    """Fixed mode with the plant's true model, a step small enough not to
    limit the command: the simulated xp matches the closed loop computed with
    python-control (the oracle plant with F1, F2, F3), and stays near the
    design (58) (s/wa + 1)/(s²/wa² + 2 za s/wa + 1)."""
    import control

    w0, z0 = lm.resonance()
    kx = lm.velocity_gain()
    kp1 = (lm.frequency_response([0.5])[0][1] / 0.5j).real
    cs = dict(mode=2, Kx=kx, w0=w0, z0=z0, Kp1=kp1, u_max=1.0)
    r = run({}, cs, stop=5.0, xr=master.reference_steps((0.41,), period=100.0))
    t = r["time"]
    xp = (r["plant.xp"] - 0.4) / 0.01
    assert np.abs(r["controller.u"]).max() < 1.0
    _, y_full = control.step_response(_python_control_loop(kx, w0, z0, kp1), t)
    _, y58 = control.step_response(control.tf([1 / WA, 1], [1 / WA**2, 2 * ZA / WA, 1]), t)
    err_full = np.abs(xp - y_full).max()
    err58 = np.abs(xp - y58).max()
    # How far the loop may be from (58): as far as the python-control loop
    # is (the oracle's deviation, 0.17 here), plus what the simulated loop
    # may differ from that oracle (0.02); was a fitted 0.25. It follows from
    # err_full < 0.02 (triangle inequality): it says what "near (58)" means,
    # the judge is the oracle comparison.
    dev_pc = np.abs(y_full - y58).max()
    print(f"max |xp - python-control loop| = {err_full:.4f}, max |xp - (58)| = {err58:.4f} of the step "
          f"(python-control loop vs (58): {dev_pc:.4f})")
    assert err_full < 0.02
    assert err58 < dev_pc + 0.02


def test_position_loop_is_58_when_slow_against_the_resonance():
    """(58) is the position loop on the integrator Kx/s. The crane adds the
    valve's lag and the load resonance, and the pressure feedback F3 takes
    part of the command in the position band (F1 F3 pLe ≈ (2ζ0e/ω0)(s + ωa)
    F1 U): python-control (full plant + F1 F2 F3, closed-loop poles) gives
    max |y - y58| ≈ 0.036 ωa (rad/s) of the step with F3 off and ≈ 0.04 ωa
    with the defaults (ζ0e 0.5, r 8), at every load (3e4..1.2e5 kg) and every
    ζ0e/r tried (0.3..1, 1.5..8, ω32 kept or omitted): at ωa = 4 the
    deviation is 11-14 % even at ζ0e = 0.3, and the defaults are kept for
    their damping (least-damped closed-loop pole ζ 0.42, 0.82, 0.73 at M2 =
    3e4, 6e4, 1.2e5; ζ0e = 0.3 would give 0.33/0.30/0.24). With ωa = 0.5
    rad/s (ωa/ω0 = 1/40) the simulated loop is (58) within 3 % of the step
    (python-control: 2.9 %)."""
    import control

    wa = 0.5
    w0, z0 = lm.resonance()
    kx = lm.velocity_gain()
    kp1 = (lm.frequency_response([0.5])[0][1] / 0.5j).real
    cs = dict(mode=2, Kx=kx, w0=w0, z0=z0, Kp1=kp1, u_max=1.0, wa=wa)
    r = run({}, cs, stop=30.0, xr=master.reference_steps((0.41,), period=100.0))
    t = r["time"]
    xp = (r["plant.xp"] - 0.4) / 0.01
    _, y58 = control.step_response(control.tf([1 / wa, 1], [1 / wa**2, 2 * ZA / wa, 1]), t)
    _, y_full = control.step_response(_python_control_loop(kx, w0, z0, kp1, wa), t)
    err58, err_full = np.abs(xp - y58).max(), np.abs(xp - y_full).max()
    dev_pc = np.abs(y_full - y58).max()
    print(f"wa = {wa}: max |xp - (58)| = {err58:.4f}, max |xp - python-control loop| = {err_full:.4f} of the step "
          f"(python-control loop vs (58): {dev_pc:.4f})")
    assert err_full < 0.01
    # (58) within the oracle's deviation from it plus the simulated loop's
    # allowed distance to the oracle (was a fitted 0.035, measured 0.0295);
    # follows from err_full < 0.01, the oracle comparison is the judge.
    assert err58 < dev_pc + 0.01


def _nonlinear_estimates(controller):
    """The report's experiment (crane.scenario, as the demo runs it: steps 0.5/0.3 m
    every 10 s, adaptive from 10 s, u_db = 0.05) on the noise-free
    nonlinear plant: the final estimates' relative errors against the plant
    linearized at rest at the final position (crane.oracles.truth). Deterministic
    (no noise, fixed steps): between machines the figures move at rounding
    level (the C test's linux64/win64 comparison of an adaptive nonlinear
    run: < 1e-9 of scale)."""
    from crane import scenario
    from crane.oracles import truth
    from crane.scenario import SENSOR_NOISE

    # Noise-free here; with the demo's sensor noise: tests/test_identification_noise.py.
    plant = {k: v for k, v in scenario.PLANT.items() if k not in SENSOR_NOISE}
    r = run(plant, controller, stop=scenario.STOP)
    tv = truth.true_values(r["plant.xp"][-1])
    errs = {n: r[f"controller.{n}_hat"][-1] / tv[n] - 1 for n in ("w0", "z0", "Kx", "Kp1")}
    print("final estimates vs crane.oracles.truth: " + ", ".join(f"{n} {100 * e:+.1f} %" for n, e in errs.items()))
    return errs


# The large-command freeze, an option (off by default): at the nominal load it
# keeps the estimates of the plant at rest (docs/findings.md).
LARGE_COMMAND_FREEZE = {"u_id": 0.3, "t_id_hold": 1.0}
Z0_CEILING = 3.0  # the default's measured +2.23 (zeta0_hat 0.22 against 0.07) and a margin


def test_adaptive_estimates_on_the_nonlinear_plant():
    """At the controller's defaults (crane.scenario: no large-command
    freeze): w0_hat within the nonlinear plant's 7 % (the identification
    learns the plant in motion and over 0.3-0.5 m; docs/testing.md), Kx_hat
    and Kp1_hat within 5 %. Measured: w0 -5.6 %, Kx +0.1 %, Kp1 -0.6 %.
    zeta0_hat is the plant in motion's (0.14-0.22 with the valve far open):
    +223 %, held below a ceiling here, the requirement a strict xfail below."""
    from crane.scenario import CONTROLLER

    errs = _nonlinear_estimates(CONTROLLER)
    assert abs(errs["w0"]) < 0.07, errs
    for n in ("Kx", "Kp1"):
        assert abs(errs[n]) < 0.05, (n, errs)
    assert abs(errs["z0"]) < Z0_CEILING, errs


@pytest.mark.xfail(strict=True, reason="known limitation (docs/findings.md): without the large-command "
                   "freeze zeta0_hat is the plant in motion's, +223 % on the noise-free nonlinear plant")
def test_adaptive_damping_estimate_on_the_nonlinear_plant():
    from crane.scenario import CONTROLLER

    assert abs(_nonlinear_estimates(CONTROLLER)["z0"]) < 0.25


def test_adaptive_estimates_on_the_nonlinear_plant_with_the_large_command_freeze():
    """The option u_id = 0.3, t_id_hold = 1 s at the nominal load: the
    final w0_hat, Kx_hat, Kp1_hat within 5 % and zeta0_hat within 25 % of
    the linearization (measured w0 -4.3 %, Kx +0.8 %, Kp1 -3.1 %, zeta0
    +23.7 %; margins 1.16, 6, 1.6, 1.05). Away from the nominal load the
    freeze starves the identification (tests/test_identification_noise.py)."""
    from crane.scenario import CONTROLLER

    errs = _nonlinear_estimates(CONTROLLER | LARGE_COMMAND_FREEZE)
    for n in ("w0", "Kx", "Kp1"):
        assert abs(errs[n]) < 0.05, (n, errs)
    assert abs(errs["z0"]) < 0.25, errs


@pytest.mark.parametrize("z0e", [0.3, 0.5])
def test_load_change_is_followed(z0e):
    """M2 doubles at t = 20 s; ω0_hat reaches the new resonance (the
    eigenvalue pair of the oracle's A) within 5 % within 15 s (docs/model.md §6).
    Without the identifiers' valve model (wv_id = 0) the second-order fit of
    (24) absorbs the valve's lag and ω0_hat settled ~6 % high at z0e = 0.5;
    with it -1.3 % (z0e 0.5), -0.4 % (0.3)."""
    levels = tuple(0.4 + 0.05 * ((-1) ** i) for i in range(40))
    # The load doubles unknown to the controller, every default on: the
    # impact detection learns the load and takes no contact (docs/model.md §9).
    r = run({}, {"z0e": z0e}, stop=40.0, xr=master.reference_steps(levels, period=1.0),
            events=[(20.0, "plant.M2", 1.2e5)])
    new = lm.resonance(lm.Parameters(M2=1.2e5))[0]
    old = lm.resonance()[0]
    w = r["controller.w0_hat"]
    assert abs(w[int(19.9 / H)] / old - 1) < 0.05
    late = w[int(35.0 / H):]
    print(f"z0e {z0e}: max |xp - 0.4| {np.abs(r['plant.xp'] - 0.4).max():.4f} m, max end-of-level error "
          f"{np.abs(r['plant.xp'][[int((k + 0.99) / H) for k in range(21, 40)]] - r['controller.xr'][[int((k + 0.99) / H) for k in range(21, 40)]]).max():.2e} m")
    print(f"z0e {z0e}: w0_hat/old - 1 at 19.9 s = {w[int(19.9 / H)] / old - 1:+.4f}, "
          f"w0_hat/new - 1 over 35-40 s = {(late / new - 1).min():+.4f}..{(late / new - 1).max():+.4f}")
    bound = 0.05
    assert np.abs(late / new - 1).max() < bound, (late.min(), late.max(), new)
    # Stable: the position stays near the reference band, the command bounded.
    assert np.abs(r["plant.xp"] - 0.4).max() < 0.1
    # 0.99 s into each 1 s level (a 0.1 m step) the design loop (58) is
    # still 4.0 mm off (its overshoot then); 5 mm is that plus the 1 mm
    # settling band. Measured 2.0 / 2.6 mm (z0e 0.3 / 0.5).
    ends = [int((k + 0.99) / H) for k in range(21, 40)]
    assert np.abs(r["plant.xp"][ends] - r["controller.xr"][ends]).max() < 5e-3


@pytest.mark.parametrize("identification", ["report", "iv"])
def test_saturation_no_windup_and_estimates_hold(identification):
    """A 0.3 m step limits the command: no windup, and the estimates hold —
    the report's RLS frozen while limited (§4.5), `iv` learning on
    (docs/model.md §4.4): the limit does not drive its estimates away from
    the linear model's values (the report's warning: a saturated valve makes
    Kx look small) — an estimate within the bounds of
    tests/test_identification_noise.py (5 %, 5 %, 10 %) at the limit's start
    stays within them throughout, and from the limit's end on all are
    within them (Kx_hat, 33 % low before this first large step, is within
    them by the limit's end)."""
    code = {"report": 1, "iv": 2}[identification]
    r = run({}, {"t_adapt": 5.0, "identification": code}, stop=20.0,
            xr=master.reference_steps((0.45, 0.45, 0.75, 0.75), period=5.0))
    k0 = int(10.0 / H)
    lim = r["controller.limited"][k0:] > 0.5
    assert lim.sum() * H > 0.5, "the large step must limit the command"
    m = step_metrics(r, k0, len(r))
    print(f"saturated step: limited {lim.sum() * H:.2f} s, overshoot {m['overshoot']:.4f} (<= "
          f"{design_overshoot(WA, ZA) + 0.03:.4f}), final error {m['final_error']:.2e} m (< 1e-3)")
    assert m["overshoot"] <= design_overshoot(WA, ZA) + 0.03, m
    assert abs(m["final_error"]) < 1e-3
    assert np.abs(r["controller.u"]).max() <= 0.9 + 1e-12
    idx = np.nonzero(lim)[0] + k0
    if identification == "report":
        # While limited the identification is frozen: the estimates do not move.
        for name in ("Kx_hat", "w0_hat", "Kp1_hat"):
            v = r["controller." + name]
            jumps = np.abs(np.diff(v))[idx[:-1]]
            assert jumps.max() <= 1e-12 * np.abs(v).max(), name
        return
    truth = true_values({})
    for name, bound in (("Kx", 0.05), ("w0", 0.05), ("Kp1", 0.10)):
        e = np.abs(r[f"controller.{name}_hat"] / truth[name] - 1)
        late = e[idx[-1]:].max()
        print(f"; {name}_hat {100 * e[idx[0]]:.2f} % at the limit's start, {100 * e[idx[-1]]:.2f} % at its end, "
              f"within {100 * late:.2f} % after (< {100 * bound:.0f} %)", end="")
        if e[idx[0]] < bound:
            assert e[idx[0]:].max() < bound, name
        assert late < bound, (name, late)


@pytest.mark.parametrize(
    "plant_start, controller_start, active",
    [
        ({}, {"t_adapt": 1.0}, 2),  # adaptive, PID type from 1 s
        ({"model": 2}, {"mode": 4}, 3),  # nonlinear plant, LQG (Enumerations through their aliases)
    ],
    ids=["linear-adaptive", "nonlinear-lqg"],
)
def test_fmpy_and_libcosim_agree(plant_start, controller_start, active):
    system = master.closed_loop(
        plant_start=plant_start,
        controller_start=controller_start,
        xr=master.reference_steps((0.5, 0.45, 0.5), period=1.0),
        events=[(1.5, "plant.M2", 1.2e5)],
        record="all",
    )
    a = master.run_fmpy(system, 3.0, H)
    b = master.run_libcosim(system, 3.0, H)
    assert a.dtype.names == b.dtype.names
    # Both importers really ran the mode asked for (libcosim ignores Enumerations).
    assert a["controller.active_mode"][-1] == b["controller.active_mode"][-1] == active
    worst = max((np.abs(a[n][1:] - b[n][1:]).max() / max(1.0, np.abs(a[n]).max()), n) for n in a.dtype.names)
    print(f"fmpy vs libcosim: max |difference| / scale {worst[0]:.2e} ({worst[1]}; bound 1e-9)")
    for n in a.dtype.names:
        scale = max(1.0, np.abs(a[n]).max())
        d = np.abs(a[n][1:] - b[n][1:]).max()
        assert d <= 1e-9 * scale, (n, d, scale)


@pytest.mark.parametrize(
    "plant_start, controller_start",
    [
        ({"model": "nonlinear"}, {"u_db": 0.05}),  # sensor noise (default), adaptive control
        ({}, {"mode": "lqg"}),
    ],
    ids=["nonlinear-adaptive", "linear-lqg"],
)
def test_fmi3_closed_loop_equals_fmi2_bit_for_bit(plant_start, controller_start):
    """The same models through FMI 3.0 (target/fmu/fmi3, the same binaries)
    and FMI 2.0, driven by the same master with the same steps, reference
    steps and a parameter event: every recorded signal is equal to the last
    bit. The oracle is the FMI 2.0 run; a difference would be a boundary
    that changes a value or the order of calls (there is no tolerance: the
    same code on the same inputs rounds the same)."""
    runs = [
        master.run_fmpy(
            master.closed_loop(plant_start, controller_start, xr=master.reference_steps((0.5, 0.3, 0.45), period=4.0),
                               events=[(6.0, "plant.M2", 1.2e5)], record="all", fmi_version=version),
            12.0, H)
        for version in (2, 3)
    ]
    a, b = runs
    # An FMI 3.0 array element "controller.Kbar[k]" is the FMI 2.0 scalar at
    # the array's value reference + k (row-major).
    md2 = {v.name: v for v in read_model_description(str(CONTROLLER_FMU)).modelVariables}
    md3 = {v.name: v for v in read_model_description(str(CONTROLLER_FMU.parent / "fmi3" / CONTROLLER_FMU.name)).modelVariables}
    by_vr = {v.valueReference: n for n, v in md2.items()}

    def fmi2_name(n):
        if not n.endswith("]"):
            return n
        fmu, var = n.split(".", 1)
        base, k = var[:-1].split("[")
        return f"{fmu}.{by_vr[md3[base].valueReference + int(k)]}"

    assert sorted(a.dtype.names) == sorted(map(fmi2_name, b.dtype.names)) and len(a.dtype.names) > 50
    assert any(n.endswith("]") for n in b.dtype.names), "arrays recorded by element"
    for n in b.dtype.names:
        assert np.array_equal(a[fmi2_name(n)], b[n], equal_nan=True), n
    assert np.ptp(a["plant.xp"]) > 0.1  # the loop followed the steps


def test_csv_writer(tmp_path):
    r = run({}, {}, stop=1.0)
    master.write_csv(r, tmp_path / "r.csv")
    back = np.genfromtxt(tmp_path / "r.csv", delimiter=",", names=True, deletechars="")
    assert back.dtype.names == r.dtype.names
    assert np.allclose(back["plant.xp"], r["plant.xp"], rtol=1e-9)


def test_controller_fmu_exists():
    assert CONTROLLER_FMU.exists()
