"""Impact detection across real contacts (docs/model.md §9) and no false
alarms without one.

Grid: the nonlinear plant with its load-holding valves (docs/model.md §3.2)
lowers the load (adaptive controller at its defaults, reference a ramp at
the approach speed from rest at 0.4 m) onto an obstacle at x_obstacle = 0.3 m, over
stiffness 3e6 … 1e9 N/m (soil … steel), contact damping ratio 0.05 … 0.5
(d = 2 ζ sqrt(k M2)) and approach speed 20 … 150 mm/s, both ends of each
range and four points inside: 12 cases. u_max = 1 so the valve can reach
150 mm/s (Kx = 0.156 m/s per unit command).

The controller is told nothing of the load: it learns it (M2_hat) and
takes any load in [M2_min, M2_max] for no contact (docs/model.md §9).
Bounds, all from the problem statement:
- the detectability floor F_min (output f_impact_min) as derived from the
  controller's noise allowance (default 0.1 mm, 0.05 MPa, 0.05 m/s²) and the
  load estimate: floor(M2_min) (M2_hat + 3 std)/M2_min, floor(M) =
  500 N + 6 sqrt(g0 ((A1 sigma_pLe)² + (M sigma_aL)²)), with the filter's
  noise gain g0 = 3 h w_force/16 of (s/w_force + 1)^-3 (within 3 % for the
  discrete filter; the xp terms add < 1 %): within 5 %;
- detection within 30 ms of the contact force first exceeding F_min, and
  where the force passes F_min at once (within 1 ms of first contact),
  within 30 ms of first contact;
- the piston's speed below 1 mm/s from 0.3 s after detection on (the run
  ends 3 s after the contact; impact_reset is never raised), with the
  controller's stop action, the hold (docs/model.md §9);
- f_impact_hat within 15 % of f_contact from 0.5 s after detection on;
  where the contact carries less than F_min (a load lifted off the
  obstacle, f_contact 0), within 15 % of F_min: no estimate resolves a
  force below the detectability floor.
The cases where the hold or the force bound is not met are marked xfail
with the cause (docs/findings.md, Known limitations).
Unknown loads: the grid with the plant's M2 at 0.5 and 2.5 times the
controller's prior, detection within 30 ms of F_min as above.

No false alarms: 10 minutes each of the report's reference steps, with the
sensor noise, with saturating steps, with the load M2 changed by +50 %
and by -50 % (the plant's tunable M2), and under noise with the plant's M2
at 0.5 and 2.5 times the controller's prior — recording only what is
asserted; and per mode (proportional, fixed, adaptive, LQG) under noise
with the plant's M2 at 0.5 and 2.5 times the prior, on the closed-loop FMU. All the runs go to a Dask LocalCluster at once (crane.cosim.cluster).
"""
import numpy as np
import pytest

from crane.cosim import cluster, impact_grid, master
from crane.cosim.impact_grid import (CASES, FORCE_ERROR, H, HOLD_SPEED, LATENCY, M2, RECORD, SENSOR_NOISE, SIGMAS,
                               figures, table)
from crane.cosim.impact_grid import lower_onto as run_case

# FORCE_ERROR: relative, from 0.5 s after detection; the hold: below HOLD_SPEED from 0.3 s;
# SIGMAS: the detection floor's standard deviations (docs/model.md §9)
SEEDS = (1, 2, 3)  # the sensor noise's seeds
UNKNOWN_LOADS = (0.5, 2.5)  # the plant's M2 over the controller's prior, for detection
OFF_LOADS = (0.5, 1.5)  # the same, for the hold and the force estimate

# The controller's defaults the floor is derived from (its variable table).
A1, FORCE_FLOOR, W_FORCE, M2_MIN, M2_MAX = 1.2272e-2, 500.0, 150.0, 2e4, 2.4e5


def expected_f_min(m2_hat, m2_std, sigma=(1e-4, 5e4, 0.05)):
    """F_min from the derivation (module notes)."""
    g0 = 3 * H * W_FORCE / 16
    floor = FORCE_FLOOR + SIGMAS * np.sqrt(g0 * ((A1 * sigma[1]) ** 2 + (M2_MIN * sigma[2]) ** 2))
    return floor * min(m2_hat + 3 * m2_std, M2_MAX) / M2_MIN


# Every run of the module, (case, m2_factor, noise_seed), computed at once on Dask.
KEYS = ([(c, 1.0, None) for c in CASES] + [(c, f, None) for f in UNKNOWN_LOADS + OFF_LOADS for c in CASES]
        + [(c, 1.0, s) for s in SEEDS for c in CASES])
_runs = {}


def lower_onto(k, zeta, v, m2_factor=1.0, noise_seed=None):
    """The run of one case (the latency, hold and force tests share it)."""
    if not _runs:
        keys = [(*c, f, s) for c, f, s in dict.fromkeys(KEYS)]
        # crane.cosim.impact_grid.lower_onto's positional arguments: k, zeta, v, after, record, m2_factor, noise_seed
        runs = cluster.map_cases(run_case, [(k, z, v, 3.0, RECORD, f, s) for k, z, v, f, s in keys])
        _runs.update(zip(keys, runs))
    key = (k, zeta, v, m2_factor, noise_seed)
    if key not in _runs:
        _runs[key] = run_case(k, zeta, v, m2_factor=m2_factor, noise_seed=noise_seed)
    return _runs[key]


def case_id(c):
    return f"k{c[0]:.0e}-z{c[1]}-v{1e3 * c[2]:.0f}"


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_detected_within_30_ms_of_the_floor(case):
    f = figures(lower_onto(*case))
    assert f["detected"] and f["k_detect"] >= f["k_contact"], f
    assert f["f_min"] == pytest.approx(expected_f_min(f["m2_hat"], f["m2_hat_std"]), rel=0.05)
    assert f["from_f_min"] <= LATENCY + 1e-9, f
    if f["at_once"]:
        assert f["from_contact"] <= LATENCY + 1e-9, f


@pytest.mark.parametrize("factor", UNKNOWN_LOADS)
@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_detected_within_30_ms_of_the_floor_with_an_unknown_load(case, factor):
    """The plant's M2 at 0.5 and 2.5 times the controller's prior, the
    controller not told: F_min follows the load estimate (printed per case)."""
    f = figures(lower_onto(*case, m2_factor=factor))
    after = f"{1e3 * f['from_f_min']:.0f} ms after it" if f["passes_f_min"] else "the force stays below it"
    print(f"{case_id(case)} M2 x{factor}: F_min {1e-3 * f['f_min']:.1f} kN (M2_hat {f['m2_hat']:.3g} kg), "
          f"detected {after}, {1e3 * f['from_contact']:.0f} ms after contact")
    assert f["detected"] and f["k_detect"] >= f["k_contact"], f
    assert f["f_min"] == pytest.approx(expected_f_min(f["m2_hat"], f["m2_hat_std"]), rel=0.05)
    # A contact whose force stays below F_min need not be seen; this one is.
    if f["passes_f_min"]:
        assert f["from_f_min"] <= LATENCY + 1e-9, f
    if f["at_once"]:
        assert f["from_contact"] <= LATENCY + 1e-9, f


def _xfail(fails, reason, variants=(None,)):
    """The grid's cases (times the variants: a load factor or a noise seed),
    strict xfail where `fails` (a set, or a dict by variant) has them."""
    def failing(c, x):
        return c in (fails[x] if isinstance(fails, dict) else fails)
    return [pytest.param(c, *([] if x is None else [x]), id=case_id(c) + ("" if x is None else f"-{x}"),
                         marks=[pytest.mark.xfail(strict=True, reason=reason)] if failing(c, x) else [])
            for x in variants for c in CASES]


# Without sensor noise, the controller at its defaults (its noise
# parameters those of the sensors' default noise, so the hold reads its
# filtered estimates, docs/model.md §9 "The hold under noise"): the
# requirement is missed at the fastest approaches on soft and timber-like
# contacts and on the bouncing steel; measured max |vp| from +0.3 s (mm/s),
# each asserted below CEILING times that beside the strict xfail.
CLEAN_HOLD_FAILS = {(3e6, 0.5, 0.15): 2.53, (1e9, 0.05, 0.02): 1.28, (3e7, 0.05, 0.15): 1.84}


@pytest.mark.parametrize("case", _xfail(set(CLEAN_HOLD_FAILS), "the hold's noise filters at the fastest "
                                        "approaches and on bouncing steel: 1.3-2.5 mm/s"))
def test_piston_holds_still_after_the_stop(case):
    f = figures(lower_onto(*case))
    assert f["v_hold"] < HOLD_SPEED, f


@pytest.mark.parametrize("case", list(CLEAN_HOLD_FAILS), ids=case_id)
def test_hold_ceiling_without_noise(case):
    """Where the requirement is not met: no worse than measured, times CEILING."""
    f = figures(lower_onto(*case))
    assert 1e3 * f["v_hold"] < CEILING * CLEAN_HOLD_FAILS[case], f


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_force_estimate_within_15_percent(case):
    f = figures(lower_onto(*case))
    assert f["force_error"] < FORCE_ERROR, f


# The same grid with the plant's load 50 % lighter and 50 % heavier than
# the controller's prior (the controller learns it, M2_hat, from the ramp's
# start; the obstacles the same). The hold (its damper and force limit on
# M2_hat and the identified omega0) misses 1 mm/s from +0.3 s at the fastest
# approaches, on lightly damped contacts and, with the heavy load, on most
# contacts stiffer than soil; measured max |vp| from +0.3 s (mm/s), each
# asserted below CEILING times that (deterministic runs) beside the strict
# xfail of the requirement.
OFF_LOAD_HOLD_FAILS = {
    0.5: {(3e6, 0.05, 0.15): 3.90, (3e6, 0.5, 0.15): 1.23, (1e9, 0.05, 0.02): 2.10, (1e9, 0.05, 0.15): 4.96,
          (3e7, 0.05, 0.15): 2.63, (1e8, 0.1, 0.05): 2.16},
    1.5: {(3e6, 0.05, 0.02): 2.88, (3e6, 0.05, 0.15): 2.73, (3e6, 0.5, 0.15): 1.50, (1e9, 0.05, 0.02): 2.22,
          (1e9, 0.05, 0.15): 2.20, (1e7, 0.3, 0.1): 1.39, (3e7, 0.2, 0.08): 1.11, (3e7, 0.05, 0.15): 6.26,
          (1e8, 0.1, 0.05): 1.80},
}
# The force estimate is within 15 % (of F_min where the load has left the
# obstacle) in every case with either load.
OFF_LOAD_FORCE_FAILS = {0.5: {}, 1.5: {}}
CEILING = 1.5


@pytest.mark.parametrize("case, factor", _xfail(OFF_LOAD_HOLD_FAILS, "the hold at the fastest approaches, "
                                                "on bouncing steel and with the heavy load: 1.1-6.3 mm/s",
                                                variants=OFF_LOADS))
def test_piston_holds_still_with_an_unknown_load(case, factor):
    f = figures(lower_onto(*case, m2_factor=factor))
    assert f["detected"]
    assert f["v_hold"] < HOLD_SPEED, f


@pytest.mark.parametrize("case, factor", _xfail(OFF_LOAD_FORCE_FAILS, "on steel the light load bounces",
                                                variants=OFF_LOADS))
def test_force_estimate_within_15_percent_with_an_unknown_load(case, factor):
    f = figures(lower_onto(*case, m2_factor=factor))
    assert f["force_error"] < FORCE_ERROR, f


@pytest.mark.parametrize("case, factor", [(c, x) for x in OFF_LOADS for c in OFF_LOAD_HOLD_FAILS[x]])
def test_hold_and_force_ceilings_with_an_unknown_load(case, factor):
    """Where the requirement is not met: no worse than measured, times CEILING."""
    f = figures(lower_onto(*case, m2_factor=factor))
    assert 1e3 * f["v_hold"] < CEILING * OFF_LOAD_HOLD_FAILS[factor][case], f
    if case in OFF_LOAD_FORCE_FAILS[factor]:
        assert f["force_error"] < CEILING * OFF_LOAD_FORCE_FAILS[factor][case], f


# Under the controller's default sensor noise (SENSOR_NOISE, three seeds,
# the worst asserted). The hold reads x_hat predicted from its command and
# aL low-passed (docs/model.md §9, "The hold under noise"; raw, they passed
# 0.9-2.9 mm/s of noise to the valve and met the bound in 1 case). Measured
# worst max |vp| from +0.3 s (mm/s) where it is still missed:
NOISY_HOLD_FAILS = {(3e6, 0.5, 0.15): 2.54, (1e9, 0.05, 0.02): 1.33, (1e9, 0.05, 0.15): 1.18,
                    (1e9, 0.5, 0.15): 1.26, (3e7, 0.05, 0.15): 1.97}


@pytest.mark.parametrize("case", _xfail(set(NOISY_HOLD_FAILS), "the hold under noise at the fastest approaches "
                                        "and on steel: 1.2-2.5 mm/s from +0.3 s"))
def test_piston_holds_still_under_sensor_noise(case):
    worst = max(figures(lower_onto(*case, noise_seed=s))["v_hold"] for s in SEEDS)
    print(f"{case_id(case)}: worst max |vp| from +0.3 s over seeds {SEEDS}: {1e3 * worst:.2f} mm/s")
    assert worst < HOLD_SPEED


def test_noisy_hold_and_force_ceilings():
    """Where the requirement is not met under noise (the strict xfails
    around): no worse than measured, times CEILING. Measured worst over the
    seeds: max |vp| from +0.3 s per case (NOISY_HOLD_FAILS); the force
    bound's ratio per case (NOISY_FORCE_FAILS)."""
    for case, measured in NOISY_HOLD_FAILS.items():
        hold = max(figures(lower_onto(*case, noise_seed=s))["v_hold"] for s in SEEDS)
        assert 1e3 * hold < CEILING * measured, (case, hold)
    for case, measured in NOISY_FORCE_FAILS.items():
        ratio = noisy_force_ratio(case)
        assert ratio < CEILING * measured, (case, ratio)


def noisy_force_ratio(case):
    """The worst |f_hat - f_c| / (0.15 f_c + 6 sigma_f) from +0.5 s over the
    seeds (test_force_estimate_under_sensor_noise says why)."""
    worst = 0.0
    for seed in SEEDS:
        r = lower_onto(*case, noise_seed=seed)
        f = figures(r)
        sigma = impact_grid.force_noise(r, f["k_contact"], start=1.0)  # from the descent's start
        worst = max(worst, impact_grid.noisy_force_ratio(r, f, sigma))
    return worst


# Stiff, well damped steel at 150 mm/s under noise: the hold lifts the load
# off it and the estimate's filter lags the lift-off; measured worst ratio.
NOISY_FORCE_FAILS = {(1e9, 0.5, 0.15): 2.16}


@pytest.mark.parametrize("case", _xfail(set(NOISY_FORCE_FAILS), "the load lifts off the steel at 150 mm/s"))
def test_force_estimate_under_sensor_noise(case):
    """With noise the estimate carries the noise of its inputs: its
    standard deviation sigma_f is measured in the same run before the
    contact (from the start of the descent to 50 ms before it, where the
    estimate of a free load is noise alone: (1)+(2) are exact on the
    plant). The 15 % are reachable only where the contact force exceeds
    6 sigma_f / 0.15, so the bound is |f_hat - f_c| < 0.15 f_c + 6 sigma_f
    from +0.5 s: the six standard deviations of the detection floor (the
    ~120 independent values of the 150 rad/s estimate in 2.5 s pass them
    with a probability of 2e-7)."""
    worst = noisy_force_ratio(case)
    print(f"{case_id(case)}: worst |f_hat - f_c| / (0.15 f_c + 6 sigma_f) over seeds {SEEDS}: {worst:.2f}")
    assert worst < 1.0


def test_print_the_latency_table():
    lines = table(CASES, lower_onto)
    print("\n" + "\n".join(lines))
    assert len(lines) - 2 >= 12


def test_floor_is_lower_without_noise():
    """F_min with the controller's default sensor noise, and with the noise
    allowance set to 0 (a noiseless plant): both from the FMU's output, at
    the start (the load estimate at its prior), against the derivation."""
    vals = {}
    for name, cs in (("default", {}), ("no noise", {"impact_sigma_xp": 0.0, "impact_sigma_pLe": 0.0,
                                                    "impact_sigma_aL": 0.0})):
        s = master.closed_loop({"model": 2}, cs, xr=lambda t: 0.4)
        s.record = ["controller.f_impact_min", "controller.M2_hat", "controller.M2_hat_std"]
        r = master.run_fmpy(s, 0.01, H)
        vals[name] = r["controller.f_impact_min"][-1]
        sigma = (0.0, 0.0, 0.0) if name == "no noise" else (1e-4, 5e4, 0.05)
        expect = expected_f_min(r["controller.M2_hat"][-1], r["controller.M2_hat_std"][-1], sigma)
        assert vals[name] == pytest.approx(expect, rel=0.05), name
    print(f"F_min at the prior: {vals['default']:.0f} N with the default noise, {vals['no noise']:.0f} N without")
    assert vals["no noise"] < 0.5 * vals["default"]


# ----- no false alarms -----------------------------------------------------------

TEN_MINUTES = 600.0


def steps(low, high):
    return master.reference_steps(levels=(high, low) * 31, period=10.0)


FALSE_ALARM = {
    "reference steps": ({}, steps(0.3, 0.5), []),
    "sensor noise": (SENSOR_NOISE, steps(0.3, 0.5), []),
    "saturated commands": ({}, steps(0.1, 0.7), []),
    "M2 +50 %": ({}, steps(0.3, 0.5), [(15.0, "plant.M2", 1.5 * M2)]),
    "M2 -50 %": ({}, steps(0.3, 0.5), [(15.0, "plant.M2", 0.5 * M2)]),
    "M2 x0.5 under noise": ({**SENSOR_NOISE, "M2": 0.5 * M2}, steps(0.3, 0.5), []),
    "M2 x2.5 under noise": ({**SENSOR_NOISE, "M2": 2.5 * M2}, steps(0.3, 0.5), []),
}


@pytest.mark.parametrize("name", list(FALSE_ALARM))
def test_no_false_alarm_in_ten_minutes(name):
    plant, xr, events = FALSE_ALARM[name]
    s = master.closed_loop({"model": 2, **plant}, {"u_db": 0.05}, xr=xr, events=events)
    s.record = ["controller.impact", "controller.f_impact_hat", "controller.f_impact_threshold",
                "controller.aL_hp", "controller.limited"]
    r = master.run_fmpy(s, TEN_MINUTES, H)
    ratio = np.abs(r["controller.f_impact_hat"][1:]) / r["controller.f_impact_threshold"][1:]
    peak = np.abs(r["controller.aL_hp"]).max()
    print(f"{name}: max |f_impact_hat| / threshold {ratio.max():.3f}, max |aL_hp| {peak:.2f} m/s2 "
          f"(threshold 2.0), command limited {100 * r['controller.limited'].mean():.1f} % of the time")
    if name == "saturated commands":
        assert r["controller.limited"].mean() > 0.2
    assert not r["controller.impact"].any()


# Per mode: the closed-loop FMU (one library, ~1 s per 10 minutes), the
# controller at its defaults in each of the campaign's four modes
# (crane.cosim.campaign: proportional, fixed PID type on the given model, adaptive
# from t_adapt on, LQG), under the default sensor noise of each seed, the
# plant's load at the ends of the range the controller takes for no contact
# (its defaults M2_min, M2_max) and 0.5 and 2.5 times its prior, not told.
MODES = ("proportional", "fixed", "adaptive", "lqg")
LOAD_RANGE = (2e4, 2.4e5)  # the controller's default M2_min, M2_max (kg)


@pytest.mark.parametrize("m2", [LOAD_RANGE[0], *(f * M2 for f in UNKNOWN_LOADS), LOAD_RANGE[1]])
@pytest.mark.parametrize("mode", MODES)
def test_no_false_alarm_in_ten_minutes_per_mode(mode, m2):
    """Ten minutes of the report's reference steps (0.5/0.3 m, 10 s), no
    obstacle, for each noise seed: no impact latched. Printed: the worst
    seed's force criterion margin, max |f_impact_hat| / f_impact_threshold
    (the threshold of each step), and peak |aL_hp| against the report's
    2 m/s²."""
    from crane.cosim import sweep
    from crane.paths import CLOSED_LOOP_FMU
    from crane.scenario import CONTROLLER

    fmu, variables = CLOSED_LOOP_FMU.read_bytes(), sweep.closed_loop_variables()
    t = np.arange(int(round(TEN_MINUTES / H)) + 1) * H
    xr = master.reference_steps((0.5, 0.3) * 30).sample(t)
    outputs = ["f_impact_hat", "f_impact_threshold", "aL_hp"]
    armed = t >= 1.0  # the force criterion arms at 0.5 s (impact.rs ARM_TIME)
    ratios, peaks = [], []
    for seed in SEEDS:
        point = {"plant.model": 2, "plant.M2": m2, "plant.seed": seed,
                 **{f"plant.{k}": v for k, v in SENSOR_NOISE.items()},
                 **{f"controller.{k}": v for k, v in CONTROLLER.items()}, "controller.mode": mode}
        rows = sweep.simulate(fmu, sweep.start_values(point, variables), xr, H, outputs)
        assert not rows[:, 3].any(), f"seed {seed}"
        ratios.append((np.abs(rows[armed, 0]) / rows[armed, 1]).max())
        peaks.append(np.abs(rows[1:, 2]).max())
    print(f"{mode}, M2 {m2:.3g} kg under noise, worst of seeds {SEEDS}: max |f_impact_hat| / threshold "
          f"{max(ratios):.3f}, max |aL_hp| {max(peaks):.2f} m/s2 (threshold 2.0)")
    assert max(ratios) < 1.0
