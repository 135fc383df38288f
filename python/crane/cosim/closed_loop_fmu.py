"""The closed loop as one FMU, `CraneClosedLoop.fmu`, for tools that take a
single FMU: CranePlant and CraneController embedded unchanged in an FMU
container built by fmu-manipulation-toolbox's `fmucontainer` (FMI 2.0
co-simulation), connected by the connection list of `crane.cosim.master`,
stepped in parallel (Jacobi) order at 1 ms inside, as `crane.cosim.master` does.

- inputs: `xr` (the controller's reference), `f` (the plant's external
  force), and the controller's Booleans `freeze` and `impact_reset`;
- outputs: every plant output and the controller's command and estimates
  (the LQG gains are left out), under their own names;
- parameters: every parameter of both, as `plant.<name>` and
  `controller.<name>`, with the report's experiment (`crane.scenario`) as
  start values. Enumerations appear as Integer parameters (their index).

    python -m crane.cosim.closed_loop_fmu [OUT_DIR]   # writes OUT_DIR/CraneClosedLoop.fmu

The tool warns about a loop of links through the plant; that is the
feedback loop itself: like `crane.cosim.master`, the container initializes each
FMU with its own start values and exchanges the outputs at t = 0 before the
first step, and the result equals `crane.cosim.master`'s bit for bit (tested).
"""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from crane import paths, scenario
from crane.cosim import master

NAME = "CraneClosedLoop"
ELEMENTS = ("plant", "controller")
INPUTS = ["controller.xr", "plant.f", "controller.freeze", "controller.impact_reset"]
# Controller outputs not exposed: the LQG gains (39 of them), read them from
# CraneController.fmu itself.
HIDDEN = ("Lbar_", "Kbar_", "l0")


def _variables(element):
    return master._variables(paths.elements()[element])[1]


def _outputs(element):
    return [n for n, v in _variables(element).items() if v.causality == "output"]


def _start(element, name, value):
    """A start value as the container takes it: an Enumeration by its index."""
    v = _variables(element)[name]
    return master.enumeration_index(v, value) if v.type == "Enumeration" else value


def description(starts: dict | None = None) -> dict:
    """The container's JSON description for `fmucontainer`."""
    starts = starts if starts is not None else {"plant": scenario.PLANT, "controller": scenario.CONTROLLER}
    fmu = {e: f"{e}.fmu" for e in ELEMENTS}
    split = lambda name: name.split(".", 1)  # noqa: E731
    exposed, dropped = [], []
    for e in ELEMENTS:
        for name in _outputs(e):
            (dropped if name.startswith(HIDDEN) else exposed).append([fmu[e], name, name])
    connected = {src for src, _ in master.CONNECTIONS}
    return {
        "name": f"{NAME}.fmu",
        "step_size": scenario.STEP,
        "auto_link": False,
        "auto_input": False,
        "auto_output": False,
        "auto_parameter": True,
        "auto_local": False,
        "fmu": [fmu[e] for e in ELEMENTS],
        "input": [[split(n)[1], fmu[split(n)[0]], split(n)[1]] for n in INPUTS],
        "output": exposed,
        "link": [
            [fmu[split(s)[0]], split(s)[1], fmu[split(d)[0]], split(d)[1]] for s, d in master.CONNECTIONS
        ],
        "start": [[fmu[e], k, _start(e, k, v)] for e, values in starts.items() for k, v in values.items()],
        "drop": [[f, p] for f, p, _ in dropped if f"{f[:-4]}.{p}" not in connected],
    }


def write(out_dir: Path | None = None, starts: dict | None = None) -> Path:
    """Builds out_dir/CraneClosedLoop.fmu (default: the FMUs' folder) from the two FMUs."""
    out_dir = Path(out_dir) if out_dir is not None else paths.FMU_DIR
    out_dir.mkdir(parents=True, exist_ok=True)
    tool = Path(sys.executable).with_name("fmucontainer")
    if not tool.is_file():
        raise FileNotFoundError(f"{tool} is missing: fmucontainer comes with crane-fmu's extra 'interop': "
                                "pip install 'crane-fmu[interop]'")
    with tempfile.TemporaryDirectory(prefix="crane-container-") as tmp:
        tmp = Path(tmp)
        for element, path in paths.elements().items():
            shutil.copyfile(path, tmp / f"{element}.fmu")  # the name is the parameters' prefix
        (tmp / f"{NAME}.json").write_text(json.dumps(description(starts), indent=1))
        run = subprocess.run(
            [str(tool), "-container", f"{NAME}.json", "-fmu-directory", str(tmp)],
            cwd=tmp, capture_output=True, text=True,
        )
        log = run.stdout + run.stderr
        if run.returncode != 0 or not (tmp / f"{NAME}.fmu").is_file():
            raise RuntimeError(f"fmucontainer failed:\n{log}")
        unexpected = [
            line for line in log.splitlines()
            if line.startswith(("WARNING", "ERROR", "CRITICAL")) and "Loop of links" not in line
        ]
        if unexpected:
            raise RuntimeError("fmucontainer warned:\n" + "\n".join(unexpected))
        shutil.move(tmp / f"{NAME}.fmu", out_dir / f"{NAME}.fmu")
    return out_dir / f"{NAME}.fmu"


if __name__ == "__main__":
    print(f"wrote {write(Path(sys.argv[1]) if len(sys.argv) > 1 else None)}")
