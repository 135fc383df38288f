"""Identification under sensor noise and load changes, against the truth.

The plant's seeded sensor noise (sigma_xp, sigma_pLe, sigma_aL, seed; both
variants, docs/model.md §3.5) at the levels of ordinary industrial
transducers (crane.scenario.SENSOR_NOISE: 0.1 mm, 0.05 MPa — a 25 MPa
sensor at 0.2 % FS — and 0.05 m/s²) and at half of them, over seeds. The
linear plant gives the exact truth (the numpy oracle: eigenvalues of A for
ω0, Kx of docs/model.md §1.5, Kp1 from the low-frequency response); the
nonlinear plant is judged against its linearization at the operating point
(crane.oracles.truth). The identification runs in the default `iv` estimator
(docs/model.md §4.3); the report's RLS (`identification = report`) is run
beside it and printed, so the comparison the docs quote is re-measured here.

Where the bounds come from (the design the estimates feed, docs/model.md §5):

- Kx and ω0 within 5 %: K1 = ωa/Kx (63) sets the position loop's crossover
  ωc (54), so a 5 % error in Kx moves ωc and the closed loop's poles by
  5 %, well inside the 20 % overshoot bound the load-change tests apply
  (the design's ζa = 0.8 gives 5 % by (58)); F3's band-pass (65) is
  centred on ω0 with corners ω0/8 and 8 ω0, and its phase at a resonance
  5 % off is under 1°.
- Kp1 within 10 %: K3 ∝ 1/Kp1 (69), so 10 % in Kp1 is 10 % in the damping
  the pressure feedback adds, ζ0e = 0.5 ± 0.05, above the ζ ≳ 0.4 that
  every closed-loop pole keeps for M2 from 3e4 to 1.2e5 kg
  (docs/findings.md, ζ0e).
- The nonlinear plant within 7 % (docs/requirements.md R-ID-NL, Kp1 included): the
  linearization is itself a model of a plant whose resonance moves with the
  piston (ω0 20.98 rad/s at 0.3 m, 20.45 at 0.5 m: ±1.3 % about the mean)
  and whose valve in motion is another linear system than at rest; 2 % on
  top of the linear plant's ω0 and Kx bounds. Kp1 needed 12 % while the
  pressure identifier sampled single 1 ms readings (worst −7.9 % at full
  noise, −4.8 % at half: the noise's share); with the mean over T it is
  within the 7 % (docs/testing.md).
- Load changes: the same bounds against the new plant, at every sample from
  20 s after the change on (docs/requirements.md R-ID-LOAD: "within 20 s of normal operation"),
  transients of the steps included.
- Noise-free, "no worse than today": the bounds today's identification
  tests hold the report's RLS to (tests/test_controller_identification.py:
  5 % on ω0 and Kx) and Kp1 within 10 % as above; the two estimators'
  figures are printed side by side.
"""
import numpy as np
import pytest

from crane import scenario
from crane.cosim import master
from crane.cosim.closed_loop_metrics import step_metrics, step_times
from crane.oracles.truth import plant_values as true_values

H = 1e-3
STOP = 40.0  # t_adapt = 10 s, then 30 s of adaptive operation
SEEDS = range(1, 6)
LEVELS = {"full": 1.0, "half": 0.5}
METHODS = {"report": 1, "iv": 2}
RECORD = ["controller.w0_hat", "controller.Kx_hat", "controller.Kp1_hat", "plant.xp"]
NAMES = ("w0", "Kx", "Kp1")
BOUND = {"w0": 0.05, "Kx": 0.05, "Kp1": 0.10}


def noise(level, seed):
    return {k: v * LEVELS[level] for k, v in scenario.SENSOR_NOISE.items()} | {"seed": seed}


def final_errors(plant, controller, stop=STOP, truth_plant=None):
    """The relative errors of w0_hat, Kx_hat, Kp1_hat at `stop`; the
    controller is told nothing of the plant's load."""
    system = master.closed_loop(plant, controller)
    system.record = RECORD
    r = master.run_fmpy(system, stop, H)
    truth = true_values(truth_plant if truth_plant is not None else plant, r["plant.xp"][-1])
    return np.array([r[f"controller.{n}_hat"][-1] / truth[n] - 1 for n in NAMES])


def distribution(errors):
    """Per estimate: min … max over seeds (%), and the worst |error|."""
    e = 100 * np.asarray(errors)
    return ", ".join(f"{n} {e[:, i].min():+.2f} … {e[:, i].max():+.2f} % (worst {np.abs(e[:, i]).max():.2f})"
                     for i, n in enumerate(NAMES))


def assert_worst_seed(errors, bound=BOUND):
    worst = np.abs(np.asarray(errors)).max(axis=0)
    for i, n in enumerate(NAMES):
        assert worst[i] < bound[n], (n, worst[i], bound[n])


def test_linear_plant_noise_is_seeded_and_restarts_at_reset():
    """The linear variant's sensor noise: the set deviation on each output,
    the same sequence for the same seed, another for another seed, and
    fmi2Reset restarts it."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    from crane.paths import PLANT_FMU

    md = read_model_description(str(PLANT_FMU))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(PLANT_FMU)),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="noisy")
    fmu.instantiate()
    sigma = scenario.SENSOR_NOISE

    def run(seed, n=5000):
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setReal([vr[k] for k in sigma], list(sigma.values()))
        fmu.setInteger([vr["seed"]], [seed])
        fmu.exitInitializationMode()
        ys = []
        for k in range(n):
            ys.append(fmu.getReal([vr["xp"], vr["pLe"], vr["aL"]]))
            fmu.doStep(k * H, H)
        fmu.reset()
        return np.array(ys)

    a, b, c = run(7), run(7), run(8)
    fmu.freeInstance()  # reset left it instantiated
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    # At rest the linear plant's outputs are xp0, 0, 0: what remains is noise.
    for j, s in enumerate(sigma.values()):
        dev = a[:, j] - a[:, j].mean()
        assert abs(dev.std() / s - 1) < 0.05, (j, dev.std(), s)


@pytest.mark.parametrize("level", LEVELS)
@pytest.mark.parametrize("m2", [3e4, 6e4, 1.2e5])
def test_linear_plant_estimates_under_noise_over_seeds(m2, level):
    """Adaptive mode, the report's reference steps, 30 s after t_adapt: the
    worst of 5 seeds within the bounds of the module notes (iv). The
    report's RLS on the same runs is printed for the comparison."""
    errors = {}
    for name, code in METHODS.items():
        errors[name] = [final_errors(dict(noise(level, s), M2=m2), {"identification": code}) for s in SEEDS]
        print(f"\nM2 = {m2:.0e}, noise {level}, {name}: {distribution(errors[name])}", end="")
    assert_worst_seed(errors["iv"])


def test_noise_free_accuracy_is_no_worse_than_the_reports():
    """Noise off, the same experiment, M2 from 3e4 to 1.2e5 kg: both
    estimators within today's bounds (module notes)."""
    for m2 in (3e4, 6e4, 1.2e5):
        e = {name: final_errors({"M2": m2}, {"identification": code}) for name, code in METHODS.items()}
        print(f"\nM2 = {m2:.0e}, noise-free: " + "; ".join(
            f"{name} " + ", ".join(f"{n} {100 * v:+.2f} %" for n, v in zip(NAMES, e[name])) for name in e), end="")
        for name in e:
            assert_worst_seed([e[name]])


def nonlinear_errors(m2, controller, level="full"):
    """final_errors on the demo's nonlinear plant at load M2, 5 seeds."""
    plant = {k: v for k, v in scenario.PLANT.items() if k not in scenario.SENSOR_NOISE} | {"M2": m2}
    return [final_errors(plant | noise(level, s), controller, truth_plant=plant) for s in SEEDS]


@pytest.mark.parametrize("level", LEVELS)
def test_nonlinear_plant_estimates_under_noise_over_seeds(level):
    """The report's experiment (crane.scenario: nonlinear plant, dead band
    compensated, identification frozen for large commands) with noise, 30 s
    after t_adapt: the worst of 5 seeds within 7 % of the nonlinear plant
    linearized at the piston's position (crane.oracles.truth), Kp1 too (module
    notes)."""
    errors = nonlinear_errors(6e4, scenario.CONTROLLER, level)
    print(f"\nnonlinear plant, noise {level}, iv: {distribution(errors)}", end="")
    assert_worst_seed(errors, {"w0": 0.07, "Kx": 0.07, "Kp1": 0.07})


LARGE_COMMAND_FREEZE = {"u_id": 0.3, "t_id_hold": 1.0}  # an option, off by default


_freeze_errors = {}


def freeze_errors(m2):
    if m2 not in _freeze_errors:
        _freeze_errors[m2] = nonlinear_errors(m2, scenario.CONTROLLER | LARGE_COMMAND_FREEZE)
    return _freeze_errors[m2]


# Measured worst of 5 seeds with the freeze: w0 -36.8 %, Kp1 +45.8 % at 3e4;
# w0 +13.9 %, Kp1 -17.8 % at 1.2e5; Kx within 2.4 %. Ceilings 1.5 times that.
FREEZE_CEILING = {3e4: {"w0": 0.55, "Kx": 0.07, "Kp1": 0.69}, 1.2e5: {"w0": 0.21, "Kx": 0.07, "Kp1": 0.27}}


@pytest.mark.parametrize("m2", [3e4, 1.2e5])
def test_nonlinear_plant_off_nominal_loads_with_the_large_command_freeze_ceiling(m2):
    """Beside the strict xfail below: no worse than measured, times 1.5."""
    assert_worst_seed(freeze_errors(m2), FREEZE_CEILING[m2])


@pytest.mark.xfail(strict=True, reason="known limitation of the option (docs/findings.md, Light loads on "
                   "the nonlinear plant): the large-command freeze (u_id 0.3, t_id_hold 1 s) discards most of a "
                   "step's excitation away from the nominal load; measured worst w0 -36.8 % at 3e4, +13.9 % at "
                   "1.2e5 (without the freeze, the default, -5.2 %, -5.2 %)")
@pytest.mark.parametrize("m2", [3e4, 1.2e5])
def test_nonlinear_plant_off_nominal_loads_with_the_large_command_freeze(m2):
    """The option u_id = 0.3, t_id_hold = 1 s at a light and a heavy load,
    full noise: the nonlinear plant's 7 % (module notes), worst of 5 seeds."""
    errors = freeze_errors(m2)
    print(f"\nnonlinear plant, M2 = {m2:.0e}, the large-command freeze: {distribution(errors)}", end="")
    assert_worst_seed(errors, {"w0": 0.07, "Kx": 0.07, "Kp1": 0.07})


@pytest.mark.parametrize("m2", [3e4, 6e4, 1.2e5])
def test_nonlinear_plant_any_load_without_the_large_command_freeze(m2):
    """The demo's settings without the large-command freeze (u_id = 0), full
    noise, M2 from 3e4 to 1.2e5 kg: within the nonlinear plant's 7 %
    (module notes), worst of 5 seeds."""
    errors = nonlinear_errors(m2, scenario.CONTROLLER | {"u_id": 0.0})
    print(f"\nnonlinear plant, M2 = {m2:.0e}, no large-command freeze: {distribution(errors)}", end="")
    assert_worst_seed(errors, {"w0": 0.07, "Kx": 0.07, "Kp1": 0.07})


LOAD_LEVELS = (0.5, 0.3) * 4  # the report's steps every 10 s, to 80 s
T_CHANGE = 40.0
LOAD_CHANGES = [(6e4, 1.2e5), (3e4, 1.2e5), (1.2e5, 3e4), (1.2e5, 6e4), (6e4, 3e4)]
_load_runs = {}


def load_change(m2_before, m2_after, seed):
    """The plant's tunable M2 steps at 40 s (a master event, with a
    reference step), full noise, to 80 s; with the errors of the estimates
    against the new plant from 20 s after the change on and the metrics of
    the steps after it."""
    key = (m2_before, m2_after, seed)
    if key not in _load_runs:
        # The load changes unknown to the controller, which is the point; the
        # controller runs at its defaults, impact detection included.
        system = master.closed_loop(dict(noise("full", seed), M2=m2_before), {},
                                    xr=master.reference_steps(LOAD_LEVELS),
                                    events=[(T_CHANGE, "plant.M2", m2_after)])
        system.record = RECORD + ["controller.xr"]
        r = master.run_fmpy(system, 80.0, H)
        truth = true_values({"M2": m2_after})
        late = r["time"] >= T_CHANGE + 20.0
        errors = np.array([r[f"controller.{n}_hat"][late] / truth[n] - 1 for n in NAMES]).T
        ks = list(step_times(r)) + [len(r)]
        steps = [step_metrics(r, k0, k1) for k0, k1 in zip(ks[:-1], ks[1:]) if r["time"][k0] >= T_CHANGE - H]
        _load_runs[key] = r, errors, steps
    return _load_runs[key]


@pytest.mark.parametrize("m2_before, m2_after", LOAD_CHANGES)
def test_load_change_keeps_the_loop_stable(m2_before, m2_after):
    """After the change every reference step overshoots at most 20 % and
    settles to 1 mm within 8 s; each run ends within 1 mm (5 seeds; the
    largest overshoot printed)."""
    worst = 0.0
    for seed in SEEDS:
        r, _, steps = load_change(m2_before, m2_after, seed)
        assert len(steps) == 4
        for m in steps:
            assert m["overshoot"] <= 0.20, (seed, m)
            assert m["settling_time"] < 8.0, (seed, m)
            worst = max(worst, m["overshoot"])
        assert np.abs(r["plant.xp"] - r["controller.xr"])[r["time"] >= 75.0].max() < 1e-3, seed
    print(f"\nM2 {m2_before:.0e} -> {m2_after:.0e}: largest overshoot after the change {100 * worst:.1f} %", end="")


@pytest.mark.parametrize("m2_before, m2_after", LOAD_CHANGES)
def test_load_change_estimates_reach_the_new_plant_within_20_s(m2_before, m2_after):
    """From 20 s after the change to the end of the run (every sample, the
    steps' transients included) the estimates stay within the bounds of the
    module notes of the new plant's values: the worst of 5 seeds, the
    distribution of each seed's largest error printed."""
    errors = []
    for seed in SEEDS:
        _, e, _ = load_change(m2_before, m2_after, seed)
        errors.append(e[np.abs(e).argmax(axis=0), range(len(NAMES))])
    print(f"\nM2 {m2_before:.0e} -> {m2_after:.0e} at {T_CHANGE:.0f} s, from +20 s: {distribution(errors)}", end="")
    assert_worst_seed(errors)


@pytest.mark.parametrize("case", ["nonlinear", "linear M2 = 3e4"])
def test_no_false_impact_alarm_in_10_minutes_under_noise(case):
    """Ten minutes of the report's reference steps with the sensor noise on:
    the impact detector (aL high-passed at 60 rad/s, threshold 2 m/s²)
    never fires. Printed: the peak |aL_hp| against the threshold. The
    nonlinear case is the demo's experiment; the linear plant at the
    lightest load has the largest accelerations of normal operation."""
    plant, controller = {
        "nonlinear": (dict(scenario.PLANT), dict(scenario.CONTROLLER)),
        "linear M2 = 3e4": (dict(scenario.SENSOR_NOISE, M2=3e4), {}),  # the controller not told
    }[case]
    system = master.closed_loop(plant, controller, xr=master.reference_steps((0.5, 0.3) * 30))
    system.record = ["controller.aL_hp", "controller.impact"]
    r = master.run_fmpy(system, 600.0, H)
    peak, threshold = np.abs(r["controller.aL_hp"][1:]).max(), 2.0
    print(f"\n{case}, 10 min under noise: peak |aL_hp| {peak:.3f} m/s² against the threshold {threshold}: "
          f"margin {threshold / peak:.2f}", end="")
    assert (r["controller.impact"] == 0).all()
    assert peak < threshold
