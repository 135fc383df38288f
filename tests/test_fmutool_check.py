"""fmu-manipulation-toolbox's checker (`fmutool -check`: the FMI 2.0 and
3.0 schemas and its semantic rules) on every FMU the project builds, both
versions: it must find nothing, not even a warning. That it can find
something: the same check on a CranePlant whose description names its
outputs with a causality that does not exist."""
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from crane.paths import (CLOSED_LOOP_FMU, CLOSED_LOOP_FMU3, CONTROLLER_FMU, CONTROLLER_FMU3, PLANT_FMU,
                         PLANT_FMU3)

FMUS = {"CranePlant": PLANT_FMU, "CraneController": CONTROLLER_FMU, "CraneClosedLoop": CLOSED_LOOP_FMU,
        "CranePlant-fmi3": PLANT_FMU3, "CraneController-fmi3": CONTROLLER_FMU3,
        "CraneClosedLoop-fmi3": CLOSED_LOOP_FMU3}
TOOL = Path(sys.executable).with_name("fmutool")


def _check(path):
    run = subprocess.run([str(TOOL), "-input", str(path), "-check"], capture_output=True, text=True, timeout=300)
    log = run.stdout + run.stderr
    complaints = [line for line in log.splitlines() if re.match(r"(WARNING|ERROR|CRITICAL)\b", line)]
    return run.returncode, log, complaints


@pytest.mark.parametrize("name", FMUS)
def test_fmutool_check_finds_nothing(name):
    code, log, complaints = _check(FMUS[name])
    version = "3.0" if name.endswith("fmi3") else "2.0"
    assert code == 0 and complaints == [], log
    assert f"compliant with FMI-{version}" in log and "No semantic error" in log, log


def test_fmutool_check_finds_a_broken_description(tmp_path):
    bad = tmp_path / "CranePlant.fmu"
    with zipfile.ZipFile(PLANT_FMU) as src, zipfile.ZipFile(bad, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                data = data.replace(b'causality="output"', b'causality="outptu"')
            dst.writestr(item, data)
    code, log, complaints = _check(bad)
    assert code != 0 and any("is not an output" in c for c in complaints), log
