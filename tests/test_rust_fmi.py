"""rust-fmi's importer (the `fmi` crate from crates.io, a dev-dependency of
crane-closed-loop: crane-closed-loop/examples/rust_fmi.rs) loads the two
FMI 2.0 FMUs and CraneClosedLoop.fmu and runs them: the two in Jacobi order
at 1 ms, the closed loop at 10 ms. Both runs must equal fmpy's (crane.cosim.master
on the two FMUs; the closed-loop FMU stepped through fmpy's instance) bit
for bit: another importer making the same calls must get the same numbers.
Its FMI 3.0 parser refuses the FMI 3.0 FMUs: a strict expected failure."""
import subprocess

import numpy as np
import pytest

from crane import scenario
from crane.cosim import master, sweep
from crane.paths import (CLOSED_LOOP_FMU, CLOSED_LOOP_FMU3, CONTROLLER_FMU, CONTROLLER_FMU3, PLANT_FMU,
                         PLANT_FMU3, ROOT)

STOP = 20.0  # s: two of the report's reference steps
EXAMPLE = ROOT / "target" / "debug" / "examples" / "rust_fmi"


@pytest.fixture(scope="module")
def rust_fmi():
    """The example, built as `cargo test -p crane-closed-loop` builds it."""
    subprocess.run(["cargo", "build", "--quiet", "-p", "crane-closed-loop", "--example", "rust_fmi"],
                   cwd=ROOT, check=True, timeout=1800)
    return EXAMPLE


def _scenario(extra):
    """Start values of both FMUs: the report's experiment and `extra`, by full name, as numbers."""
    starts = {f"plant.{k}": v for k, v in scenario.PLANT.items()}
    starts.update({f"controller.{k}": v for k, v in scenario.CONTROLLER.items()})
    starts["plant.model"] = 2  # nonlinear, by its index
    starts.update(extra)
    return starts


@pytest.mark.parametrize("extra", [{}, {"plant.M2": 1.2e5, "controller.M2": 1.2e5, "plant.K": 8e7}],
                         ids=["defaults", "heavy-stiff"])
def test_rust_fmi_runs_both_loops_bit_for_bit_as_fmpy(rust_fmi, extra):
    starts = _scenario(extra)
    run = subprocess.run([str(rust_fmi), str(PLANT_FMU), str(CONTROLLER_FMU), str(CLOSED_LOOP_FMU), str(STOP),
                          *[f"{k}={v}" for k, v in starts.items()]],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    bits = np.array([[int(x, 16) for x in line.split()] for line in run.stdout.splitlines()], dtype=np.uint64)
    two, closed = bits[:, :2].view(np.float64), bits[:, 2:].view(np.float64)

    side = lambda s: {k.split(".", 1)[1]: v for k, v in starts.items() if k.startswith(s + ".")}  # noqa: E731
    r = master.run_fmpy(master.closed_loop(side("plant"), side("controller")), STOP)
    fmpy_two = np.column_stack([r["plant.xp"], r["controller.u"]])[::10]
    n = int(round(STOP / 0.01))
    fmpy_closed = sweep.simulate(CLOSED_LOOP_FMU.read_bytes(), starts, master.reference_steps().sample(
        np.arange(n + 1) * 0.01), 0.01, ["xp", "u"])[:, :2]
    assert two.shape == fmpy_two.shape == closed.shape == fmpy_closed.shape
    assert np.array_equal(two, fmpy_two), np.nonzero(two != fmpy_two)[0][:5]
    assert np.array_equal(closed, fmpy_closed), np.nonzero(closed != fmpy_closed)[0][:5]
    # The closed-loop FMU is the two FMUs' loop (tests/test_closed_loop_fmu.py), in this importer too.
    assert np.array_equal(closed, two)
    assert np.ptp(two[:, 0]) > 0.1, "the loop followed the reference steps"


class RejectsUnit(Exception):
    """rust-fmi refused a description for a `unit` on a Float64."""


@pytest.mark.xfail(strict=True, raises=RejectsUnit, reason="rust-fmi 0.8.0's FMI 3.0 parser rejects the `unit` "
                   "attribute on Float64 variables, which FMI 3.0 allows (its bug)")
@pytest.mark.parametrize("path", [PLANT_FMU3, CONTROLLER_FMU3, CLOSED_LOOP_FMU3], ids=lambda p: p.stem)
def test_rust_fmi_loads_the_fmi3_fmus(rust_fmi, path):
    run = subprocess.run([str(rust_fmi), "--fmi3", str(path)], capture_output=True, text=True, timeout=300)
    if run.returncode != 0 and 'unknown field "unit"' in run.stderr:
        raise RejectsUnit(run.stderr)
    assert run.returncode == 0, run.stderr  # any other refusal fails
