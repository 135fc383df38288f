"""CranePlant through co-simulation against the independent numpy oracle of
docs/model.md §1.4 (python/crane/oracles/linear_model.py): step and sine inputs, our own
stepping loop and fmpy's simulate_fmu."""
import dataclasses

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import plant_cosimulate, rel_err
from crane.oracles import linear_model as lm

OUTPUTS = ("xp", "pLe", "aL")
TOL = 1e-9
WORST = {}  # accuracy figures, printed at the end of the module


def assert_matches_oracle(ys, ref, xp0, label):
    errs = {}
    # xp relative to its start, so the 0.4 m offset does not hide an error
    errs["xp"] = rel_err(ys[:, 0] - xp0, ref[:, 0] - xp0)
    errs["pLe"] = rel_err(ys[:, 1], ref[:, 1])
    errs["aL"] = rel_err(ys[:, 2], ref[:, 2])
    WORST[label] = max(errs.values())
    print(f"{label}: relative errors {errs}")
    for name, e in errs.items():
        assert e <= TOL, f"{label}: {name} relative error {e:.3e} > {TOL}"


def inputs(kind, n, h):
    t = np.arange(n) * h
    if kind == "step":
        u = np.where(t >= 0.1, 0.5, 0.0)
        f = np.where(t >= 0.6, 1.0e4, 0.0)  # f feeds through to aL (21)
    else:
        u = 0.4 * np.sin(2 * np.pi * 3.0 * t)
        f = 5.0e3 * np.sin(7.0 * t)
    return u, f


@pytest.mark.parametrize("h", [1e-3, 1e-2])
@pytest.mark.parametrize("kind", ["step", "sine"])
def test_cosimulation_matches_oracle(plant, kind, h):
    n = int(round(1.5 / h))
    u, f = inputs(kind, n, h)
    ys = plant_cosimulate(plant, u, f, h)
    ref = lm.simulate(u, f, h)
    assert_matches_oracle(ys, ref, lm.Parameters().xp0, f"{kind} h={h}")
    # the response is not trivial (so the comparison means something)
    assert np.ptp(ref[:, 1]) > 1e5 and np.ptp(ref[:, 0]) > 1e-3


def test_cosimulation_with_other_parameters_matches_oracle(plant):
    p = dataclasses.replace(lm.Parameters(), M2=2.0e4, K=3.0e7, Bp=2.0e3, xp0=0.1, zv=0.5)
    h, n = 2e-3, 600
    u, f = inputs("sine", n, h)
    params = {k: getattr(p, k) for k in ("M2", "K", "Bp", "xp0", "zv")}
    ys = plant_cosimulate(plant, u, f, h, params=params)
    ref = lm.simulate(u, f, h, p)
    assert_matches_oracle(ys, ref, p.xp0, "sine, other parameters")
    # and it differs from the default-parameter response
    assert rel_err(ref[:, 1], lm.simulate(u, f, h)[:, 1]) > 1e-2


def test_simulate_fmu_step_input_matches_oracle(plant):
    """fmpy's own loop: at t_k it applies the input table (interpolated
    linearly, the value after an event at a repeated time) and calls
    doStep(t_k, h); after the step it records. A table that is constant
    apart from one jump at a grid point makes the held values unambiguous;
    the recorded `u` (the input during the step just taken) proves it."""
    h, stop, ts = 1e-3, 1.0, 0.25
    table = np.array(
        [(0.0, 0.0, 0.0), (ts, 0.0, 0.0), (ts, 0.5, 0.0), (stop, 0.5, 0.0)],
        dtype=[("time", float), ("u", float), ("f", float)],
    )
    res = simulate_fmu(
        plant.dir,
        input=table,
        stop_time=stop,
        output_interval=h,
        output=["u", *OUTPUTS],
        fmi_type="CoSimulation",
    )
    n = int(round(stop / h))
    t = np.arange(n + 1) * h
    assert len(res) == n + 1 and np.allclose(res["time"], t, rtol=0, atol=1e-12)
    u = np.where(np.arange(n) >= int(round(ts / h)), 0.5, 0.0)
    # what fmpy fed during step k is recorded in row k + 1
    assert np.array_equal(res["u"][1:], u)
    ref = lm.simulate(u, np.zeros(n), h)
    ys = np.column_stack([res[name] for name in OUTPUTS])
    assert_matches_oracle(ys, ref, lm.Parameters().xp0, "simulate_fmu step")


def test_simulate_fmu_constant_input_and_start_values_match_oracle(plant):
    """Constant input and parameters given as start values to simulate_fmu."""
    h, stop = 5e-3, 2.0
    p = dataclasses.replace(lm.Parameters(), M2=1.2e5, xp0=0.2)
    res = simulate_fmu(
        plant.dir,
        start_values={"u": -0.3, "M2": p.M2, "xp0": p.xp0},
        stop_time=stop,
        output_interval=h,
        output=list(OUTPUTS),
        fmi_type="CoSimulation",
    )
    n = int(round(stop / h))
    ref = lm.simulate(np.full(n, -0.3), np.zeros(n), h, p)
    ys = np.column_stack([res[name] for name in OUTPUTS])
    assert_matches_oracle(ys, ref, p.xp0, "simulate_fmu constant")
    # The piston moves at Kx u (23) once the transients are over: the
    # oracle run for 6 s, the speed over its last 0.5 s. From rest the
    # speed's deviation starts at -Kx u; the slowest mode that is not the
    # integrator (the resonance, sigma = 1.29 1/s at M2 = 1.2e5) has decayed
    # by exp(-sigma 5.5 s) = 8e-4 when the window opens, which bounds what
    # is left of it. (At 2 s, the FMU run's length, 0.84 % was left.)
    n6 = int(round(6.0 / h))
    ref6 = lm.simulate(np.full(n6, -0.3), np.zeros(n6), h, p)
    v = (ref6[-1, 0] - ref6[-101, 0]) / (100 * h)
    sigma = min(-e.real for e in np.linalg.eigvals(lm.state_space(p)[0]) if e.real < -1e-6)
    bound = np.exp(-sigma * (6.0 - 100 * h))
    print(f"piston speed {v:.6f} m/s vs Kx u {lm.velocity_gain(p) * -0.3:.6f} ({v / (lm.velocity_gain(p) * -0.3) - 1:+.1e}, "
          f"bound {bound:.1e} from sigma {sigma:.3f} 1/s)")
    assert v == pytest.approx(lm.velocity_gain(p) * -0.3, rel=bound)


def teardown_module():
    print("max relative errors vs the oracle:", {k: f"{v:.2e}" for k, v in WORST.items()})
