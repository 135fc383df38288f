"""Where things are: the repository, the built FMUs, the output folder."""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"
OUT_DIR = ROOT / "out"
PLANT_FMU = FMU_DIR / "CranePlant.fmu"
CONTROLLER_FMU = FMU_DIR / "CraneController.fmu"
