"""CraneClosedLoop.fmu, the closed loop built from the two model crates
(crane-closed-loop), FMI 2.0 and 3.0: valid, the interface of the two
FMUs' loop (every parameter of each as plant.<name> / controller.<name>,
the report's experiment as start values), and the same numbers as the two
FMUs stepped in Jacobi order by crane.cosim.master, bit for bit: both run the
same models' code in the same order at the same points, so any difference
(a connection, an order, a start value, a time) shows in the last bits at
once and in xp within a step."""
import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from crane import scenario
from crane.cosim import master, sweep
from crane.paths import (CLOSED_LOOP_FMU, CLOSED_LOOP_FMU3, CONTROLLER_FMU, CONTROLLER_FMU3, PLANT_FMU,
                         PLANT_FMU3)

VERSIONS = {2: CLOSED_LOOP_FMU, 3: CLOSED_LOOP_FMU3}
COMPONENTS = {2: (PLANT_FMU, CONTROLLER_FMU), 3: (PLANT_FMU3, CONTROLLER_FMU3)}
STOP = 20.0  # s: two of the report's reference steps
H = 0.01  # s: the communication step, ten inner steps
SIGNALS = ["xp", "pLe", "aL", "u", "w0_hat", "Kx_hat", "f_hat"]


def _variables(path):
    return {v.name: v for v in read_model_description(str(path)).modelVariables}


@pytest.mark.parametrize("version", VERSIONS)
def test_fmpy_validates_it(version):
    assert validate_fmu(str(VERSIONS[version])) == []


@pytest.mark.parametrize("version", VERSIONS)
def test_its_interface_is_the_two_fmus_with_the_reports_experiment(version):
    v = _variables(VERSIONS[version])
    plant, controller = (_variables(p) for p in COMPONENTS[version])
    assert {n for n, x in v.items() if x.causality == "input"} == {"xr", "f", "freeze", "impact_reset"}
    # Every output of both under its own name, the LQG gains left out.
    outputs = [n for c in (plant, controller) for n, x in c.items() if x.causality == "output"]
    assert {n for n, x in v.items() if x.causality == "output"} == {
        n for n in outputs if not n.startswith(("Lbar", "Kbar", "l0"))}
    # Every parameter of each, its type and variability, and its start
    # value: the model's own, or the report's experiment's (crane.scenario).
    starts = {"plant": scenario.PLANT, "controller": scenario.CONTROLLER}
    expected = {f"{side}.{n}" for side, c in zip(starts, (plant, controller)) for n, x in c.items()
                if x.causality == "parameter"}
    assert {n for n, x in v.items() if x.causality == "parameter"} == expected
    for side, model in zip(starts, (plant, controller)):
        for name, x in model.items():
            if x.causality != "parameter":
                continue
            mine = v[f"{side}.{name}"]
            assert (mine.type, mine.variability) == (x.type, x.variability), name
            if name not in starts[side]:
                assert mine.start == x.start, name
            elif x.type == "Enumeration":
                assert int(mine.start) == master.enumeration_index(x, starts[side][name]), name
            else:
                assert float(mine.start) == starts[side][name], name


# Parameter sets: the report's experiment; a heavier load that both are
# told of and a stiffer arm for the plant alone; the linear plant under the
# LQG controller with another noise seed.
CASES = {
    "defaults": {},
    "heavy-stiff": {"plant.M2": 1.2e5, "controller.M2": 1.2e5, "plant.K": 8e7},
    "linear-lqg": {"plant.model": 1, "controller.mode": 4, "plant.seed": 7},
}


def _master(starts, version):
    plant, controller = dict(scenario.PLANT), dict(scenario.CONTROLLER)
    for k, value in starts.items():
        side, name = k.split(".", 1)
        (plant if side == "plant" else controller)[name] = value
    record = ["plant." + n for n in ("xp", "pLe", "aL")] + ["controller." + n for n in ("u", "w0_hat", "Kx_hat",
                                                                                         "f_hat")]
    r = master.run_fmpy(master.closed_loop(plant, controller, record=record, fmi_version=version), STOP)
    return np.column_stack([r[n] for n in record])


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("case", CASES)
def test_it_equals_the_two_fmu_loop_bit_for_bit(case, version):
    starts = CASES[case]
    n = int(round(STOP / H))
    xr = master.reference_steps().sample(np.arange(n + 1) * H)
    ours = sweep.simulate(VERSIONS[version].read_bytes(), starts, xr, H, SIGNALS)[:, :-1]
    theirs = _master(starts, version)[::10]
    assert ours.shape == theirs.shape
    for j, name in enumerate(SIGNALS):
        differ = np.nonzero(ours[:, j] != theirs[:, j])[0]
        assert len(differ) == 0, (name, differ[:3], ours[differ[:3], j], theirs[differ[:3], j])
    assert np.ptp(ours[:, 0]) > 0.1, "the loop followed the reference steps"
