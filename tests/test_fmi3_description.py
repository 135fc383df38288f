"""The FMI 3.0 model description generated from the same variable tables as
the FMI 2.0 one (`package-crane-* --print-fmi3-description`): valid against
the FMI 3.0 schema (the XSD fmpy ships, and fmpy's own checks), and saying
the same as the shipped FMI 2.0 description about every variable. It is not
yet packaged in an FMU: the FMI 3.0 C API is still to come."""
import subprocess

import pytest
from fmpy import read_model_description

from conftest import FMI_FMUS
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
    assert set(v3) - {"time"} == set(v2)
    for name, a in v2.items():
        b = v3[name]
        assert (b.valueReference, b.causality, b.variability, b.type) == (
            a.valueReference, a.causality, a.variability, TYPES[a.type]), name
        assert b.start == a.start and b.unit == a.unit and b.min == a.min and b.max == a.max, name
        assert b.description == a.description, name
        if a.type == "Enumeration":
            assert [i.name for i in b.declaredType.items] == [i.name for i in a.declaredType.items], name


def test_fmi3_model_structure_names_the_same_dependencies(descriptions):
    md2, md3 = descriptions
    deps2 = {u.variable.name: sorted(d.name for d in (u.dependencies or [])) for u in md2.outputs}
    deps3 = {u.variable.name: sorted(d.name for d in (u.dependencies or [])) for u in md3.outputs}
    assert deps3 == deps2
    assert {u.variable.name for u in md3.initialUnknowns} == {u.variable.name for u in md2.initialUnknowns}
