"""What the FMUs say about themselves: validation, the fmpy CLI, the model
description of CranePlant against docs/model.md §2 and docs/fmus.md's variable overview, and loading."""
import re
import subprocess
import sys

import pytest
from fmpy.validation import validate_fmu

from conftest import FMI_FMUS

# docs/fmus.md's "CranePlant" variables and docs/model.md §1.4/§2: name -> unit.
PLANT_UNITS = {
    "f": "N",
    "xp": "m",
    "pLe": "Pa",
    "aL": "m/s2",
    "xL": "m",
    "vp": "m/s",
    "vL": "m/s",
    "p1": "Pa",
    "p2": "Pa",
}

# docs/model.md §2, the default parameter set (SI), and the unit of each.
PLANT_PARAMETERS = {
    "A1": (1.2272e-2, "m2"),
    "A2": (8.4234e-3, "m2"),
    "l": (0.80, "m"),
    "beta": (1.0e9, "Pa"),
    "M1": (100.0, "kg"),
    "M2": (6.0e4, "kg"),
    "K": (5.0e7, "N/m"),
    "B": (1.0e5, "N.s/m"),
    "Bp": (5.0e3, "N.s/m"),
    "Kq": (1.667e-3, "m3/s"),
    "Kc": (2.0e-11, "m3/(s.Pa)"),
    "wv": (100.0, "rad/s"),
    "zv": (0.7, "1"),
}


@pytest.mark.parametrize("case", FMI_FMUS, ids=lambda c: c.id)
def test_validate_fmu_reports_no_problems(case):
    assert validate_fmu(str(case.path)) == []


def fmpy_info(path):
    r = subprocess.run(
        [sys.executable, "-m", "fmpy.cli", "info", str(path)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_fmpy_info_cli_lists_variables_with_units():
    out = fmpy_info(FMI_FMUS[0].path)
    assert re.search(r"Model Name\s+CranePlant", out)
    assert re.search(r"FMI Type\s+Co-Simulation", out)
    for name, unit in PLANT_UNITS.items():
        causality = "input" if name == "f" else "output"
        pattern = rf"^\s+{re.escape(name)}\s+{causality}\s+(\S+\s+)?{re.escape(unit)}\s"
        assert re.search(pattern, out, re.M), f"{name} [{unit}] not in fmpy info:\n{out}"
    # the input u (unit 1) with its start value 0
    assert re.search(r"^\s+u\s+input\s+0\s", out, re.M)


def test_plant_model_description_matches_model_md(plant):
    md = plant.md
    v = plant.by_name
    assert md.fmiVersion == "2.0"
    assert md.coSimulation.modelIdentifier == "CranePlant"
    for name, (start, unit) in PLANT_PARAMETERS.items():
        assert v[name].causality == "parameter", name
        assert float(v[name].start) == pytest.approx(start, rel=1e-12), name
        assert (v[name].unit or "1") == unit, name
    # only M2 is tunable (load changes, docs/model.md §2.2); the others are fixed
    assert v["M2"].variability == "tunable"
    for name in set(PLANT_PARAMETERS) - {"M2"}:
        assert v[name].variability == "fixed", name
    assert v["xp0"].causality == "parameter" and v["xp0"].unit == "m"
    for name in ("u", "f"):
        assert v[name].causality == "input" and float(v[name].start) == 0.0
    for name, unit in PLANT_UNITS.items():
        assert v[name].unit == unit, name
    # displayUnits a person reads (MPa for pressures, mm for lengths)
    assert v["pLe"].displayUnit == "MPa" and v["xp"].displayUnit == "mm"
    # every output is listed in ModelStructure/Outputs
    listed = {u.variable.name for u in md.outputs}
    assert listed == {x.name for x in md.modelVariables if x.causality == "output"}
    assert set(PLANT_UNITS) - {"f"} <= listed
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canNotUseMemoryManagementFunctions
    assert not cs.canInterpolateInputs and not cs.providesDirectionalDerivative


@pytest.mark.parametrize("case", FMI_FMUS, ids=lambda c: c.id)
def test_fmu2slave_loads_with_all_symbols(case, unpacked):
    u = unpacked(case)
    # FMU2Slave resolves every fmi2 function of the co-simulation API
    # (requireFunctions) at construction; a missing symbol raises.
    fmu = u.slave(instantiate=False)
    assert len(fmu._functions) >= 34
    assert fmu.getVersion() == "2.0"
    assert fmu.getTypesPlatform() == "default"
    fmu.instantiate(callbacks=fmu.cb)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.terminate()
    fmu.freeInstance()
    assert fmu.log.messages == [] or all(s < 3 for s, _, _ in fmu.log.messages)
