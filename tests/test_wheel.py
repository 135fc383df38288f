"""The package as a user installs it: a wheel built from python/ holds the
layers and no research code; installed with the extra `studies` alone
into a fresh virtual environment outside the repository (the dependencies
at requirements.txt's versions), its crane-sweep runs a 2-point study on
the FMUs given by path from a folder outside the repository (rows equal,
bit for bit, to the repository's package's), and without
an FMU location it fails saying where to point, not with a traceback."""
import csv
import os
import shutil
import subprocess
import sys
import zipfile

import pytest

from crane.cosim import sweep
from crane.paths import CLOSED_LOOP_FMU, ROOT


# The environment of an installed package: nothing of the repository on the
# path, no FMU or output folder set.
CLEAN = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "CRANE_FMU_DIR", "CRANE_OUT_DIR")}


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """The wheel, built from a copy of python/ (the build's egg-info stays
    out of the repository)."""
    d = tmp_path_factory.mktemp("wheel")
    shutil.copytree(ROOT / "python", d / "src", ignore=shutil.ignore_patterns("*.egg-info", "build", "__pycache__"))
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "-w", str(d), str(d / "src")],
                   check=True, capture_output=True, env=CLEAN)
    (path,) = d.glob("crane_fmu-*.whl")
    return path


def test_the_wheel_holds_the_layers_and_no_research_code(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for module in ("paths", "scenario", "cosim/master", "cosim/jacobi", "cosim/sweep", "cosim/ssp",
                   "cosim/closed_loop_fmu", "cosim/campaign", "oracles/linear_model", "oracles/nonlinear_model",
                   "oracles/truth", "demos/demo", "demos/demo_closed_loop"):
        assert f"crane/{module}.py" in names, module
    assert "crane/cosim/jacobi.c" in names
    assert not [n for n in names if "hold_bound" in n or "hold_plan" in n or n.startswith("research")]
    entry_points = next(n for n in names if n.endswith("entry_points.txt"))
    text = zipfile.ZipFile(wheel).read(entry_points).decode()
    assert "crane-sweep = crane.cosim.sweep:main" in text and "crane-campaign = crane.cosim.campaign:main" in text


def test_an_installed_crane_sweep_runs_a_study_outside_the_repository(wheel, tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, env=CLEAN)
    install = subprocess.run([str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet", "-c",
                              str(ROOT / "requirements.txt"), f"{wheel}[studies]"], capture_output=True, text=True,
                             env=CLEAN)
    assert install.returncode == 0, install.stderr[-3000:]
    work = tmp_path / "work"
    work.mkdir()
    def run(*args, **extra):
        return subprocess.run([str(venv / "bin" / "crane-sweep"), *map(str, args)], cwd=work, env={**CLEAN, **extra},
                              capture_output=True, text=True, timeout=600)

    where = subprocess.run([str(venv / "bin" / "python"), "-c", "import crane; print(crane.__file__)"], cwd=work,
                           env=CLEAN, capture_output=True, text=True, check=True).stdout
    assert str(venv) in where and str(ROOT) not in where

    shown = run("--help")
    assert shown.returncode == 0 and "--fmu PATH" in shown.stdout and "--fmu-dir DIR" in shown.stdout, shown.stderr

    for missing, said in ((run("--param", "M2=3e4,6e4"), "no folder of FMUs is known"),
                          (run("--param", "M2=3e4,6e4", CRANE_FMU_DIR=str(work)), f"{work}/CraneClosedLoop.fmu is missing")):
        assert missing.returncode != 0 and said in missing.stderr, missing.stderr
        assert "CRANE_FMU_DIR" in missing.stderr and "scripts/build-fmus" in missing.stderr, missing.stderr
        assert "Traceback" not in missing.stderr, missing.stderr

    study = run("--fmu", CLOSED_LOOP_FMU, "--param", "plant.M2=3e4,1.2e5", "--seconds", "12", "--workers", "1")
    assert study.returncode == 0, study.stderr[-3000:]
    with open(work / "out" / "sweep" / "results.csv") as f:  # outside the repository: ./out
        rows = list(csv.DictReader(f))
    assert [float(r["plant.M2"]) for r in rows] == [3e4, 1.2e5]
    assert (work / "out" / "sweep" / "settling_time.png").is_file()
    # The same points run here, by the repository's package: the same rows.
    variables = sweep.closed_loop_variables()
    for row in rows:
        point = {"plant.M2": float(row["plant.M2"])}
        ours = sweep.run_point(point, sweep.start_values(point, variables), CLOSED_LOOP_FMU.read_bytes(), 12.0)
        assert row["error"] == ours["error"] == "", (row, ours)
        for metric in sweep.METRICS:
            assert float(row[metric]) == ours[metric], (metric, row, ours)


def test_requirements_pin_every_dependency_and_extra():
    """scripts/venv installs requirements.txt, then the package with all
    its extras under it as constraints: requirements.txt names each."""
    import re
    import tomllib

    project = tomllib.loads((ROOT / "python" / "pyproject.toml").read_text())["project"]
    name = lambda req: re.split(r"[\[<>=!~ ;]", req, maxsplit=1)[0].lower().replace("_", "-")  # noqa: E731
    wanted = {name(r) for r in project["dependencies"]}
    extras = project["optional-dependencies"]
    for extra, reqs in extras.items():
        wanted |= {name(r) for r in reqs}
        if extra != "all":
            assert {name(r) for r in reqs} <= {name(r) for r in extras["all"]}, extra
    pinned = {name(line) for line in (ROOT / "requirements.txt").read_text().splitlines()
              if line.strip() and not line.startswith("#")}
    assert wanted <= pinned, wanted - pinned
