"""CranePlant in libcosim (libcosimpy), a second, independent importer:
integer nanosecond time, its own FMI Library loader and step loop. Its
results must agree with fmpy's and with the numpy oracle."""
import numpy as np
import pytest
from libcosimpy.CosimEnums import CosimErrorCode, CosimExecutionState, CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from conftest import initialize, rel_err
from crane.oracles import linear_model as lm

STEP_NS = 1_000_000  # 1 ms
N = 1000
OUTPUTS = ("xp", "pLe", "aL")

log_output_level(CosimLogLevel.ERROR)


def libcosim_run(plant, u_initial, override=None):
    """Run CranePlant for N steps; u set as an initial value, and optionally
    overridden by a manipulator from step k on: override = (k, value).
    Returns the output time series after steps 1..N, shape (N, 3)."""
    ex = CosimExecution.from_step_size(step_size=STEP_NS)
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(plant.case.path), instance_name="plant"))
    series = CosimObserver.create_time_series(buffer_size=N + 10)
    last = CosimObserver.create_last_value()
    assert ex.add_observer(series) and ex.add_observer(last)
    vrs = [plant.vr[n] for n in OUTPUTS]
    for vr in vrs:
        series.start_time_series(idx, vr, CosimVariableType.REAL)
    assert ex.real_initial_value(idx, plant.vr["u"], u_initial)
    if override is None:
        assert ex.step(N)
    else:
        k, value = override
        manipulator = CosimManipulator.create_override()
        assert ex.add_manipulator(manipulator)
        assert ex.step(k)
        assert manipulator.slave_real_values(idx, [plant.vr["u"]], [value])
        assert ex.step(N - k)
    status = ex.status()
    assert status.current_time == N * STEP_NS
    assert status.state == CosimExecutionState.STOPPED.value
    assert status.error_code == CosimErrorCode.SUCCESS.value
    ys = []
    for vr in vrs:
        times, steps, values = series.time_series_real_samples(idx, vr, from_step=1, sample_count=N)
        assert list(steps) == list(range(1, N + 1))
        assert times[-1] == N * STEP_NS
        ys.append(values)
    ys = np.array(ys).T
    assert np.array_equal(last.last_real_values(idx, vrs), ys[-1])
    return ys


def fmpy_run(plant, u, libcosim_times=True):
    """fmpy, our loop: u[k] set at t_k, doStep(t_k, t_{k+1} - t_k), outputs
    read after the step. libcosim keeps time in integer nanoseconds and
    calls doStep(t_k, t_{k+1} - t_k) with t_k = k·1e6/1e9 s, so its step
    sizes differ from 1e-3 by an ulp now and then (each such h gets its own
    exact ZOH); with libcosim_times those are the arguments used here too."""
    fmu = plant.slave()
    initialize(fmu, vr=plant.vr)
    outs = [plant.vr[n] for n in OUTPUTS]
    if libcosim_times:
        t = np.array([k * STEP_NS / 1e9 for k in range(len(u) + 1)])
    else:
        t = np.arange(len(u) + 1) * (STEP_NS * 1e-9)
    ys = np.empty((len(u), 3))
    for k, uk in enumerate(u):
        fmu.setReal([plant.vr["u"]], [uk])
        h = t[k + 1] - t[k] if libcosim_times else STEP_NS * 1e-9
        fmu.doStep(t[k], h)
        ys[k] = fmu.getReal(outs)
    fmu.terminate()
    fmu.freeInstance()
    return ys


def assert_agree(a, b, tol):
    errs = [rel_err(a[:, 0] - 0.4, b[:, 0] - 0.4), rel_err(a[:, 1], b[:, 1]), rel_err(a[:, 2], b[:, 2])]
    print("relative differences", errs)
    assert max(errs) <= tol, errs


def test_libcosim_constant_input_agrees_with_fmpy_and_oracle(plant):
    ys = libcosim_run(plant, 0.3)
    u = np.full(N, 0.3)
    # the same doStep arguments give bit-identical results in both importers
    assert np.array_equal(ys, fmpy_run(plant, u))
    # a uniform h = 1e-3: the ulp-level step differences hardly matter
    assert_agree(ys, fmpy_run(plant, u, libcosim_times=False), 1e-11)
    assert_agree(ys, lm.simulate(u, np.zeros(N), 1e-3)[1:], 1e-9)
    print(f"xp travel {ys[-1, 0] - 0.4:.5f} m vs Kx u t {lm.velocity_gain() * 0.3:.5f} m")
    assert ys[-1, 0] - 0.4 == pytest.approx(lm.velocity_gain() * 0.3 * 1.0, rel=0.2)


def test_libcosim_override_manipulator_agrees_with_fmpy_and_oracle(plant):
    k = 400
    ys = libcosim_run(plant, 0.3, override=(k, -0.2))
    u = np.where(np.arange(N) < k, 0.3, -0.2)
    # the same doStep arguments give bit-identical results in both importers
    assert np.array_equal(ys, fmpy_run(plant, u))
    # a uniform h = 1e-3: the ulp-level step differences hardly matter
    assert_agree(ys, fmpy_run(plant, u, libcosim_times=False), 1e-11)
    assert_agree(ys, lm.simulate(u, np.zeros(N), 1e-3)[1:], 1e-9)
