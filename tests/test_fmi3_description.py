"""The FMI 3.0 model description generated from the same variable tables as
the FMI 2.0 one (`package-crane-* --print-fmi3-description`): valid against
the FMI 3.0 schema (the XSD fmpy ships, and fmpy's own checks), and saying
the same as the shipped FMI 2.0 description about every variable, and it is
the description inside the FMI 3.0 FMU (target/fmu/fmi3/)."""
import subprocess

import numpy as np

import pytest
from fmpy import read_model_description

from conftest import FMI3_FMUS, FMI_FMUS
from crane.paths import ROOT

PACKAGER = {"CranePlant": "package-crane-plant", "CraneController": "package-crane-controller"}
TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "Enumeration": "Enumeration"}


@pytest.fixture(params=FMI_FMUS, ids=lambda c: c.id)
def descriptions(request, tmp_path):
    case = request.param
    xml = subprocess.run([str(ROOT / "target" / "release" / PACKAGER[case.id]), "--print-fmi3-description"],
                         check=True, capture_output=True, text=True).stdout
    path = tmp_path / "modelDescription.xml"
    path.write_text(xml)
    return read_model_description(str(case.path)), read_model_description(str(path), validate=True)


def test_fmi3_description_is_valid_and_says_what_fmi2_says(descriptions):
    md2, md3 = descriptions
    assert md3.fmiVersion == "3.0"
    assert md3.instantiationToken == md2.guid
    assert md3.coSimulation.modelIdentifier == md2.coSimulation.modelIdentifier
    v2 = {v.name: v for v in md2.modelVariables}
    v3 = {v.name: v for v in md3.modelVariables}
    (time,) = [v for v in md3.modelVariables if v.causality == "independent"]
    assert time.name == "time" and time.type == "Float64"
    # A family of FMI 2.0 scalars is one FMI 3.0 array at its first
    # element's value reference, its elements at the consecutive ones.
    by_vr = {v.valueReference: v for v in md2.modelVariables}
    family = {}
    for b in (b for b in md3.modelVariables if b.dimensions):
        n = int(np.prod([int(d.start) for d in b.dimensions]))
        elements = [by_vr[b.valueReference + k] for k in range(n)]
        family.update((e.name, b.name) for e in elements)
        assert all((e.causality, e.variability, TYPES[e.type]) == (b.causality, b.variability, b.type)
                   for e in elements), b.name
        units = {e.unit for e in elements}
        assert b.unit == (units.pop() if len(units) == 1 else None), b.name
        if b.start is not None:
            assert [float(x) for x in str(b.start).split()] == [float(e.start) for e in elements], b.name
    assert set(v3) - {"time"} == {family.get(n, n) for n in v2}
    assert bool(family) == (md2.coSimulation.modelIdentifier == "CraneController")  # the LQG families
    for name, a in ((n, a) for n, a in v2.items() if n not in family):
        b = v3[name]
        assert (b.valueReference, b.causality, b.variability, b.type) == (
            a.valueReference, a.causality, a.variability, TYPES[a.type]), name
        assert b.start == a.start and b.unit == a.unit and b.min == a.min and b.max == a.max, name
        assert b.description == a.description, name
        if a.type == "Enumeration":
            assert [i.name for i in b.declaredType.items] == [i.name for i in a.declaredType.items], name


def test_fmi3_model_structure_names_the_same_dependencies(descriptions):
    md2, md3 = descriptions
    # A family's elements (FMI 2.0) are one array (FMI 3.0), at the first's value reference.
    array_of = {}
    for b in (b for b in md3.modelVariables if b.dimensions):
        n = int(np.prod([int(d.start) for d in b.dimensions]))
        array_of.update((b.valueReference + k, b.name) for k in range(n))
    name = lambda v: array_of.get(v.valueReference, v.name)
    deps2 = {name(u.variable): sorted(d.name for d in (u.dependencies or [])) for u in md2.outputs}
    deps3 = {u.variable.name: sorted(d.name for d in (u.dependencies or [])) for u in md3.outputs}
    assert deps3 == deps2
    assert {u.variable.name for u in md3.initialUnknowns} == {name(u.variable) for u in md2.initialUnknowns}


@pytest.mark.parametrize("case", FMI3_FMUS, ids=lambda c: c.label)
def test_the_fmi3_fmu_holds_this_description_and_the_fmi2_binary(case, unpacked):
    u = unpacked(case)
    xml = subprocess.run([str(ROOT / "target" / "release" / PACKAGER[case.id]), "--print-fmi3-description"],
                         check=True, capture_output=True, text=True).stdout
    with open(f"{u.dir}/modelDescription.xml") as f:
        assert f.read() == xml
    fmi2 = unpacked(next(c for c in FMI_FMUS if c.id == case.id))
    name = case.id + ".so"
    with open(f"{u.dir}/binaries/x86_64-linux/{name}", "rb") as a, open(f"{fmi2.dir}/binaries/linux64/{name}", "rb") as b:
        assert a.read() == b.read()
