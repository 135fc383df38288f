"""Where things are: the repository, the built FMUs, the output folder.

In the repository (or an editable install of it) the FMUs are in
target/fmu/ and results go to out/; elsewhere, and whenever they are set,
the environment variables CRANE_FMU_DIR and CRANE_OUT_DIR say where."""
import os
from pathlib import Path


def _root() -> Path:
    repo = Path(__file__).resolve().parents[2]
    return repo if (repo / "Cargo.toml").is_file() else Path.cwd()


ROOT = _root()
FMU_DIR = Path(os.environ.get("CRANE_FMU_DIR", ROOT / "target" / "fmu"))
OUT_DIR = Path(os.environ.get("CRANE_OUT_DIR", ROOT / "out"))
PLANT_FMU = FMU_DIR / "CranePlant.fmu"
CONTROLLER_FMU = FMU_DIR / "CraneController.fmu"
# The FMI 3.0 FMUs of the same models (the same binaries inside).
FMI3_DIR = FMU_DIR / "fmi3"
PLANT_FMU3 = FMI3_DIR / "CranePlant.fmu"
CONTROLLER_FMU3 = FMI3_DIR / "CraneController.fmu"
# The closed loop of both models as one FMU (crane-closed-loop), FMI 2.0 and 3.0.
CLOSED_LOOP_FMU = FMU_DIR / "CraneClosedLoop.fmu"
CLOSED_LOOP_FMU3 = FMI3_DIR / "CraneClosedLoop.fmu"
# The same loop as fmu-manipulation-toolbox's container of the two FMUs (an
# interoperability check: tests/test_closed_loop_artifacts.py).
CONTAINER_FMU = FMU_DIR / "container" / "CraneClosedLoop.fmu"
