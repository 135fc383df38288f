"""crane.cosim.master as a user calls it: what it records by default, and
Enumeration values by name."""
import numpy as np
import pytest

from crane.cosim import master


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


def test_the_direct_loop_gives_the_rows_of_fmpys_calls():
    """The loop's signals by the direct C calls (the default record) and by
    fmpy's calls (taken when a Boolean is recorded too), with a parameter
    event and a reference change inside the run: the same rows, bit for bit."""
    from crane import scenario

    loop = ["controller.xr", "plant.xp", "plant.pLe", "plant.aL", "controller.u",
            "controller.xp", "controller.pLe", "controller.aL", "plant.u"]
    kw = dict(xr=master.reference_steps((0.5, 0.3), period=0.6), events=[(0.4, "plant.M2", 1.0e5)])
    direct = master.run_fmpy(master.closed_loop(scenario.PLANT, scenario.CONTROLLER, **kw), 1.0)
    calls = master.run_fmpy(master.closed_loop(scenario.PLANT, scenario.CONTROLLER, record=loop + ["controller.limited"],
                                               **kw), 1.0)
    assert set(direct.dtype.names) == {"time", *loop}
    for name in ["time", *loop]:
        assert np.array_equal(direct[name], calls[name]), name
    # The event and the step are in the run: M2 moved the plant's response.
    assert len(np.unique(direct["controller.xr"])) == 2


def test_the_rows_from_python_equal_the_rows_in_c(monkeypatch):
    """crane.cosim.jacobi without a C compiler makes the same calls from Python:
    the same rows, bit for bit."""
    from crane import scenario
    from crane.cosim import jacobi

    system = master.closed_loop(scenario.PLANT, scenario.CONTROLLER, xr=master.reference_steps((0.5, 0.3), 0.3))
    in_c = master.run_fmpy(system, 0.6)
    assert jacobi.native() is not None, "a C compiler is at hand on the test machines"
    monkeypatch.setattr(jacobi, "native", lambda: None)
    from_python = master.run_fmpy(system, 0.6)
    for name in in_c.dtype.names:
        assert np.array_equal(in_c[name], from_python[name]), name
