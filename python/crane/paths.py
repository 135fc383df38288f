"""Where things are: the repository, the built FMUs, the output folder.

The FMUs' folder is, in this order: the one a caller names (an argument:
`fmu_dir(explicit)`, the commands' --fmu-dir DIR or --fmu PATH), the
environment variable CRANE_FMU_DIR, then target/fmu/ of the repository
when the package runs from it (an editable install, or PYTHONPATH=python).
An install outside the repository given none of these raises
FileNotFoundError saying so; it never looks in the current directory.

The output folder: CRANE_OUT_DIR, else out/ of the repository, else ./out
of the current directory (an install outside the repository).

The FMUs' paths (PLANT_FMU, ..., FMU_DIR) and OUT_DIR are read at each
access, from the environment as it is then."""
import os
from pathlib import Path

FMU_ENV, OUT_ENV = "CRANE_FMU_DIR", "CRANE_OUT_DIR"


def _repository() -> Path | None:
    repo = Path(__file__).resolve().parents[2]
    return repo if (repo / "Cargo.toml").is_file() and (repo / "python" / "pyproject.toml").is_file() else None


# The repository the package runs from, or None (an install outside it).
ROOT = _repository()

# The FMUs by name, relative to the FMUs' folder.
FMUS = {
    "PLANT_FMU": "CranePlant.fmu",
    "CONTROLLER_FMU": "CraneController.fmu",
    # The FMI 3.0 FMUs of the same models (the same binaries inside).
    "PLANT_FMU3": "fmi3/CranePlant.fmu",
    "CONTROLLER_FMU3": "fmi3/CraneController.fmu",
    # The closed loop of both models as one FMU (crane-closed-loop), FMI 2.0 and 3.0.
    "CLOSED_LOOP_FMU": "CraneClosedLoop.fmu",
    "CLOSED_LOOP_FMU3": "fmi3/CraneClosedLoop.fmu",
    # The same loop as fmu-manipulation-toolbox's container of the two FMUs (an
    # interoperability check: tests/test_closed_loop_artifacts.py).
    "CONTAINER_FMU": "container/CraneClosedLoop.fmu",
}

HOW = (f"set {FMU_ENV} to the folder of the built FMUs, or give the command --fmu-dir DIR (or --fmu PATH); "
       "in the repository scripts/build-fmus builds them into target/fmu")


def fmu_dir(explicit: str | os.PathLike | None = None) -> Path:
    """The FMUs' folder (see the module's docstring)."""
    if explicit is not None:
        return Path(explicit)
    if os.environ.get(FMU_ENV):
        return Path(os.environ[FMU_ENV])
    if ROOT is not None:
        return ROOT / "target" / "fmu"
    raise FileNotFoundError(f"no folder of FMUs is known: {HOW}")


def elements(explicit: str | os.PathLike | None = None) -> dict:
    """The closed loop's two FMUs (FMI 2.0) by their element's name."""
    d = fmu_dir(explicit)
    return {"plant": d / FMUS["PLANT_FMU"], "controller": d / FMUS["CONTROLLER_FMU"]}


def missing(path: Path) -> str:
    """The message for an FMU that is not where it was looked for."""
    return f"{path} is missing: {HOW}"


def out_dir() -> Path:
    """The output folder (see the module's docstring)."""
    if os.environ.get(OUT_ENV):
        return Path(os.environ[OUT_ENV])
    return (ROOT if ROOT is not None else Path.cwd()) / "out"


def __getattr__(name: str) -> Path:
    if name in FMUS:
        return fmu_dir() / FMUS[name]
    if name == "FMU_DIR":
        return fmu_dir()
    if name == "FMI3_DIR":
        return fmu_dir() / "fmi3"
    if name == "OUT_DIR":
        return out_dir()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
