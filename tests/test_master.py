"""crane.master as a user calls it: what it records by default, and
Enumeration values by name."""
import numpy as np
import pytest

from crane import master


def test_records_the_loop_by_default_and_more_on_request():
    r = master.run_fmpy(master.closed_loop({}, {}), 0.05)
    loop = {"controller.xr", "plant.xp", "plant.pLe", "plant.aL", "controller.u",
            "controller.xp", "controller.pLe", "controller.aL", "plant.u"}
    assert set(r.dtype.names) == {"time"} | loop
    r2 = master.run_fmpy(master.closed_loop({}, {}, record=["controller.w0_hat"]), 0.05)
    assert r2.dtype.names == ("time", "controller.w0_hat")
    everything = master.run_fmpy(master.closed_loop({}, {}, record="all"), 0.05)
    assert {"plant.vp", "controller.Kx_hat", "controller.impact"} <= set(everything.dtype.names)
    # The same run, whatever is recorded.
    assert np.array_equal(r["plant.xp"], everything["plant.xp"])


def test_enumerations_by_name_are_their_index():
    by_name = master.run_fmpy(master.closed_loop({"model": "nonlinear"}, {"mode": "lqg"},
                                                 xr=lambda t: 0.45), 0.2)
    by_index = master.run_fmpy(master.closed_loop({"model": 2}, {"mode": 4}, xr=lambda t: 0.45), 0.2)
    assert np.array_equal(by_name["plant.xp"], by_index["plant.xp"])
    assert np.array_equal(by_name["controller.u"], by_index["controller.u"])
    with pytest.raises(ValueError, match="not one of linear, nonlinear"):
        master.run_fmpy(master.closed_loop({"model": "quadratic"}, {}), 0.01)


def test_the_package_installs_with_master_oracles_sweep_and_demos(tmp_path):
    """`pip install ./python`: the wheel it builds holds the crane package."""
    import subprocess
    import sys
    import zipfile

    from crane.paths import ROOT

    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                    "-w", str(tmp_path), str(ROOT / "python")], check=True, capture_output=True)
    (wheel,) = tmp_path.glob("crane_fmu-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for module in ("master", "scenario", "linear_model", "nonlinear_model", "truth", "sweep", "ssp",
                   "closed_loop_fmu", "demo", "demo_closed_loop", "paths"):
        assert f"crane/{module}.py" in names, module
    entry_points = next(n for n in names if n.endswith("entry_points.txt"))
    assert "crane-sweep = crane.sweep:main" in zipfile.ZipFile(wheel).read(entry_points).decode()
