"""The closed loop as one system, as other FMI tools take it:
target/fmu/CraneClosedLoop.ssp (SSP 1.0) in libcosim and in Ecos, and
target/fmu/container/CraneClosedLoop.fmu (fmu-manipulation-toolbox's FMU container
of both FMUs, kept as a check of that importer; the closed loop built from
the two model crates is tests/test_closed_loop_fmu.py's) in fmpy's
simulate_fmu. Each must reproduce the project's own Jacobi master
(crane.cosim.master.run_fmpy) on the report's experiment.

Bound: 1e-9 of each signal's largest magnitude. All runs step the same FMU
binaries in the same (Jacobi) order at 1 ms, so the arithmetic is the same;
what may differ is how each importer represents time (libcosim counts
integer nanoseconds, the others add doubles), which moves the communication
points by ~1e-13 s and so the controller's sampling by as little. The
measured differences are ≤ 1e-10 (docs/testing.md); a wrong connection,
order, start value or step would show at 1e-3 or more.
"""
import zipfile
from pathlib import Path
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import xmlschema
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from crane import scenario
from crane.cosim import master, ssp
from crane.cosim.sweep import closed_loop_inputs
from crane.paths import CONTAINER_FMU, CONTROLLER_FMU, FMU_DIR, PLANT_FMU

SSP = FMU_DIR / "CraneClosedLoop.ssp"
CLOSED_LOOP_FMU = CONTAINER_FMU
SCHEMAS = Path(__file__).parent / "schemas" / "ssp-1.0"
STOP = 30.0  # s: three of the report's reference steps
BOUND = 1e-9
N = int(round(STOP / scenario.STEP))


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


@pytest.fixture(scope="module")
def reference():
    """The project's master on the report's experiment: xp and u at every 1 ms."""
    system = master.System(
        fmus={"plant": (PLANT_FMU, scenario.PLANT), "controller": (CONTROLLER_FMU, scenario.CONTROLLER)},
        inputs={"controller.xr": master.reference_steps()},
        record=["plant.xp", "controller.u"],
    )
    r = master.run_fmpy(system, STOP, scenario.STEP)
    return r["plant.xp"], r["controller.u"]


def _assert_agrees(name, xp, u, reference, every=1):
    e_xp, e_u = _rel(xp, reference[0][::every]), _rel(u, reference[1][::every])
    print(f"{name}: |xp - master| {e_xp:.1e}, |u - master| {e_u:.1e} of their largest magnitude")
    assert e_xp <= BOUND and e_u <= BOUND, (name, e_xp, e_u)


# --- the SSP package --------------------------------------------------------

def test_ssp_holds_the_shipped_fmus_connections_and_parameters():
    with zipfile.ZipFile(SSP) as z:
        assert z.read("resources/CranePlant.fmu") == PLANT_FMU.read_bytes()
        assert z.read("resources/CraneController.fmu") == CONTROLLER_FMU.read_bytes()
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": ssp.SSD_NS["ssd"], "ssv": ssp.SSD_NS["ssv"]}
    connections = {
        (f"{c.get('startElement')}.{c.get('startConnector')}", f"{c.get('endElement')}.{c.get('endConnector')}")
        for c in root.iterfind(".//ssd:Connection", ns)
    }
    assert connections == set(master.CONNECTIONS)
    values = {
        (comp.get("name"), p.get("name")): float(p[0].get("value"))
        for comp in root.iterfind(".//ssd:Component", ns)
        for p in comp.iterfind(".//ssv:Parameter", ns)
    }
    assert values[("plant", "model_code")] == 2  # nonlinear
    for k, v in scenario.CONTROLLER.items():
        assert values[("controller", k)] == v
    experiment = root.find("ssd:DefaultExperiment", ns)
    assert float(experiment.get("stopTime")) == scenario.STOP


def test_ssd_is_valid_ssp_1_0():
    """Against the SSP 1.0 schemas (tests/schemas/ssp-1.0, the Modelica
    Association's normative XSDs); the inline parameter sets also against
    the ParameterValues schema."""
    with zipfile.ZipFile(SSP) as z:
        text = z.read("SystemStructure.ssd").decode()
    xmlschema.XMLSchema(str(SCHEMAS / "SystemStructureDescription.xsd")).validate(text)
    ssv = xmlschema.XMLSchema(str(SCHEMAS / "SystemStructureParameterValues.xsd"))
    sets = ET.fromstring(text).iterfind(".//{%s}ParameterSet" % ssp.SSD_NS["ssv"])
    n = 0
    for s in sets:
        ssv.validate(ET.tostring(s, encoding="unicode"))
        n += 1
    assert n == 2


def test_ssp_in_libcosim_matches_the_master(reference):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(str(SSP), step_size=int(round(scenario.STEP * 1e9)))
    plant, ctrl = (ex.slave_index_from_instance_name(n) for n in ("plant", "controller"))
    ref = {n: {v.name.decode(): v.reference for v in ex.slave_variables(i)} for n, i in
           (("plant", plant), ("controller", ctrl))}
    observer, override = CosimObserver.create_last_value(), CosimManipulator.create_override()
    ex.add_observer(observer)
    ex.add_manipulator(override)
    xr = master.reference_steps()
    xp, u = np.empty(N), np.empty(N)
    for k in range(N):
        override.slave_real_values(ctrl, [ref["controller"]["xr"]], [xr(k * scenario.STEP)])
        assert ex.step()
        xp[k] = observer.last_real_values(plant, [ref["plant"]["xp"]])[0]
        u[k] = observer.last_real_values(ctrl, [ref["controller"]["u"]])[0]
    # libcosim observes after each step: its row k is the master's row k + 1.
    _assert_agrees("libcosim (SSP)", xp, u, (reference[0][1:], reference[1][1:]))


def test_ssp_in_ecos_matches_the_master(reference):
    from ecospy import EcosSimulation

    sim = EcosSimulation(step_size=scenario.STEP, ssp_path=str(SSP))
    sim.init(parameter_set=ssp.PARAMETER_SET)
    assert sim.get_integer("plant::model_code") == 2  # nonlinear
    xr = master.reference_steps()
    xp, u = np.empty(N), np.empty(N)
    for k in range(N):
        sim.set_real("controller::xr", xr(k * scenario.STEP))
        sim.step()
        xp[k], u[k] = sim.get_real("plant::xp"), sim.get_real("controller::u")
    sim.terminate()
    _assert_agrees("Ecos (SSP)", xp, u, (reference[0][1:], reference[1][1:]))


# --- the closed-loop FMU ----------------------------------------------------

def test_closed_loop_fmu_validates_and_names_its_variables():
    assert validate_fmu(str(CLOSED_LOOP_FMU)) == []
    md = read_model_description(str(CLOSED_LOOP_FMU))
    v = {x.name: x for x in md.modelVariables}
    for name in ("xr", "f", "freeze", "impact_reset"):
        assert v[name].causality == "input", name
    for name in ("xp", "pLe", "aL", "u", "Kx_hat", "w0_hat", "z0_hat", "Kp1_hat", "impact"):
        assert v[name].causality == "output", name
    for name in ("plant.M2", "plant.K", "plant.xp0", "plant.model", "controller.mode"):
        assert v[name].causality == "parameter", name
    assert v["plant.M2"].variability == "tunable"
    # The report's experiment is the default: the nonlinear plant, the demo's controller.
    assert int(v["plant.model"].start) == 2  # nonlinear
    for k, value in scenario.CONTROLLER.items():
        assert float(v[f"controller.{k}"].start) == value
    platforms = {n.split("/")[1] for n in zipfile.ZipFile(CLOSED_LOOP_FMU).namelist()
                 if n.startswith("binaries/")}
    assert platforms == {"linux64", "win64"}


def _simulate_closed_loop_fmu(start_values=None, output_interval=0.01):
    inputs = closed_loop_inputs(master.reference_steps(), STOP, output_interval)
    return simulate_fmu(
        str(CLOSED_LOOP_FMU), stop_time=STOP, step_size=output_interval, output_interval=output_interval,
        input=inputs, output=["xp", "u", "w0_hat"], start_values=start_values or {},
    )


def test_closed_loop_fmu_in_simulate_fmu_matches_the_master(reference):
    import time

    t0 = time.perf_counter()
    r = _simulate_closed_loop_fmu()
    print(f"simulate_fmu, {STOP:.0f} s at 10 ms output: {time.perf_counter() - t0:.2f} s wall")
    every = 10  # the master's 1 ms rows at the FMU's 10 ms output points
    _assert_agrees("CraneClosedLoop.fmu", r["xp"], r["u"], reference, every)


def test_closed_loop_fmu_parameters_reach_the_embedded_fmus():
    """A heavier load (plant.M2) and the linear plant (plant.model) given to
    the closed-loop FMU act as in the master given them directly."""
    # The container's plant starts (scenario.PLANT: the sensor noise) with
    # the two given on top, as the closed-loop FMU applies them.
    plant = dict(scenario.PLANT, model="linear", M2=1.2e5)
    system = master.System(
        fmus={"plant": (PLANT_FMU, plant), "controller": (CONTROLLER_FMU, scenario.CONTROLLER)},
        inputs={"controller.xr": master.reference_steps()},
        record=["plant.xp", "controller.u"],
    )
    m = master.run_fmpy(system, STOP, scenario.STEP)
    r = _simulate_closed_loop_fmu({"plant.model": 1, "plant.M2": 1.2e5})
    _assert_agrees("CraneClosedLoop.fmu, linear plant, M2 = 1.2e5", r["xp"], r["u"],
                   (m["plant.xp"], m["controller.u"]), 10)
