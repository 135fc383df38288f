"""FMI 3.0 behaviour through fmpy, beside the version-independent tests of
test_fmi_behaviour.py that run on both versions: fmpy's validation and
simulation of the FMI 3.0 FMUs, and the FMI 2.0 bad-input probes in their
FMI 3.0 form (NULL pointers, calls out of sequence, the functions of modes
this FMU does not have, the type of each get/set, nValues, the independent
variable time, instantiation flags). Each refusal must be an error status
with a log message naming the problem, and leave the instance usable: the
run that follows equals a fresh one bit for bit."""
import ctypes

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi3 import fmi3Float64, fmi3ValueReference
from fmpy.validation import validate_fmu

from conftest import FMI3_FMUS, FMI_FMUS, expect_error, generic_run, initialize

H = 1e-3
N = 200
TIME = 999999  # the value reference of the independent variable time (modeldesc/src/xml3.rs)
fmi3 = pytest.mark.parametrize("case", FMI3_FMUS, ids=lambda c: c.label)


def fresh_run(u, n=N):
    fmu = u.slave(name="fresh")
    initialize(fmu)
    ys = generic_run(u, fmu, n, H)
    fmu.terminate()
    fmu.freeInstance()
    return ys


@fmi3
def test_fmpy_validates_the_fmi3_fmu_without_problems(case):
    assert validate_fmu(str(case.path)) == []


@pytest.mark.parametrize("fmu2, fmu3", list(zip(FMI_FMUS, FMI3_FMUS)), ids=[c.id for c in FMI_FMUS])
def test_fmpy_simulates_the_fmi3_fmu_as_it_simulates_the_fmi2_one(fmu2, fmu3):
    """fmpy's own master on both versions, same settings: the same model
    code sees the same calls, so every output equals the FMI 2.0 run's bit
    for bit (the oracle is the FMI 2.0 FMU, itself tested against the report
    and scipy elsewhere)."""
    kw = dict(stop_time=0.5, output_interval=1e-3, step_size=1e-3)
    r2, r3 = simulate_fmu(str(fmu2.path), **kw), simulate_fmu(str(fmu3.path), **kw)
    assert len(r2) == len(r3) == 501
    # An FMI 3.0 array is the FMI 2.0 family of scalars at consecutive value
    # references from its own, row-major: read whole, it equals the elements.
    columns, by_vr = {}, {v.valueReference: v.name for v in read_model_description(str(fmu2.path)).modelVariables}
    for v in read_model_description(str(fmu3.path)).modelVariables:
        n = int(np.prod([int(d.start) for d in v.dimensions])) if v.dimensions else 1
        columns[v.name] = [by_vr[v.valueReference + k] for k in range(n)] if v.dimensions else [v.name]
    names = [n for n in r2.dtype.names if n != "time"]
    covered = [e for name in r3.dtype.names if name != "time" for e in columns[name]]
    assert names and sorted(names) == sorted(covered)
    assert np.array_equal(r2["time"], r3["time"])
    for name in r3.dtype.names[1:]:
        whole = r3[name].reshape(len(r3), -1)
        by_element = np.column_stack([r2[e] for e in columns[name]])
        assert np.array_equal(whole, by_element), name
    assert max(np.ptp(r2[n].astype(float)) for n in names) > 0  # the run does something


@fmi3
def test_instantiation_refuses_what_the_fmu_does_not_offer(case, unpacked):
    u = unpacked(case)
    for kwargs, text in [
        (dict(eventModeUsed=True), "hasEventMode=false"),
        (dict(requiredIntermediateVariables=[u.output_vrs()[0]]), "providesIntermediateUpdate=false"),
    ]:
        fmu = u.slave(instantiate=False)
        with pytest.raises(Exception, match="Failed to instantiate"):
            fmu.instantiate(callbacks=fmu.cb, **kwargs)
        assert text in " | ".join(fmu.log.texts()), (kwargs, fmu.log.texts())
        fmu.freeLibrary()
    wrong = u.slave(guid="{12345678-0000-0000-0000-000000000000}", instantiate=False)
    with pytest.raises(Exception, match="Failed to instantiate"):
        wrong.instantiate(callbacks=wrong.cb)
    assert "wrong instantiationToken \"{12345678" in " | ".join(wrong.log.texts())
    # Model Exchange is not offered: NULL and a message saying why
    log = []
    callback = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)
    me = wrong.dll.fmi3InstantiateModelExchange
    me.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_bool, ctypes.c_bool,
                   ctypes.c_void_p, callback]
    me.restype = ctypes.c_void_p
    cb = callback(lambda env, status, category, message: log.append(message.decode()))
    assert me(b"me", u.md.instantiationToken.encode(), None, False, False, None, cb) is None
    assert "co-simulation only" in log[0], log
    wrong.freeLibrary()


@fmi3
def test_calls_out_of_sequence_and_other_modes_are_refused(case, unpacked):
    u = unpacked(case)
    fmu = u.slave()
    expect_error(fmu, lambda: fmu.doStep(0.0, H), "fmi3DoStep", "illegal call sequence")
    expect_error(fmu, fmu.exitInitializationMode, "illegal call sequence")
    expect_error(fmu, fmu.terminate, "illegal call sequence")
    expect_error(fmu, lambda: fmu.getFloat64(u.output_vrs()), "illegal call sequence")
    expect_error(fmu, fmu.enterConfigurationMode, "no structural parameters")
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    expect_error(fmu, fmu.enterInitializationMode, "illegal call sequence")
    expect_error(fmu, fmu.enterStepMode, "eventModeUsed=false")
    fmu.exitInitializationMode()
    expect_error(fmu, fmu.enterEventMode, "hasEventMode=false")
    expect_error(fmu, fmu.enterStepMode, "illegal call sequence")
    c, n = fmu.component, ctypes.c_size_t()
    expect_error(fmu, lambda: fmu.fmi3EvaluateDiscreteStates(c), "co-simulation only")
    expect_error(fmu, lambda: fmu.fmi3SetTime(c, 0.0), "co-simulation only")
    expect_error(fmu, lambda: fmu.fmi3GetNumberOfContinuousStates(c, ctypes.byref(n)), "co-simulation only")
    vr, x, q = (fmi3ValueReference * 1)(1), (fmi3Float64 * 1)(), (ctypes.c_int * 1)()
    expect_error(fmu, lambda: fmu.fmi3GetIntervalDecimal(c, vr, 1, x, q), "clocks")
    # (fmpy's getNumberOfVariableDependencies passes a type, not an instance: the raw call)
    dependencies = fmu.fmi3GetNumberOfVariableDependencies
    expect_error(fmu, lambda: dependencies(c, u.output_vrs()[0], ctypes.byref(n)), "not supported")
    # still usable: the run equals a fresh one
    assert np.array_equal(generic_run(u, fmu, N, H), fresh_run(u))
    fmu.terminate()
    expect_error(fmu, lambda: fmu.doStep(N * H, H), "illegal call sequence")
    fmu.freeInstance()


@fmi3
def test_values_of_the_wrong_type_or_count_are_refused(case, unpacked):
    u = unpacked(case)
    fmu = u.slave()
    initialize(fmu, stop=1.0)
    first_in, out = u.input_vrs()[0], u.output_vrs()[0]
    bogus = max(u.vr.values()) + 1000
    enum = next(v for v in u.md.modelVariables if v.type == "Enumeration")
    items = len(enum.declaredType.items)
    int32 = next((v for v in u.md.modelVariables if v.type == "Int32"), None)
    expect_error(fmu, lambda: fmu.getFloat64([bogus]), f"unknown value reference {bogus}")
    expect_error(fmu, lambda: fmu.setFloat64([bogus], [0.0]), f"unknown value reference {bogus}")
    expect_error(fmu, lambda: fmu.getInt32([first_in]), "not a Int32 variable")
    expect_error(fmu, lambda: fmu.setBoolean([first_in], [True]), "not a Boolean variable")
    expect_error(fmu, lambda: fmu.getFloat32([out]), "not a Float32 variable")
    expect_error(fmu, lambda: fmu.getUInt8([out]), "not a UInt8 variable")
    expect_error(fmu, lambda: fmu.getString([out]), "not a String variable")
    # an Enumeration is an Int64 in FMI 3.0, not an Int32; its range is its items
    assert fmu.getInt64([enum.valueReference]) == [int(enum.start)]
    expect_error(fmu, lambda: fmu.getInt32([enum.valueReference]), "not a Int32 variable")
    if int32 is not None:
        expect_error(fmu, lambda: fmu.getInt64([int32.valueReference]), "not a Int64 variable")
    # after initialization an Enumeration parameter is fixed; before, its range is checked
    expect_error(fmu, lambda: fmu.setInt64([enum.valueReference], [1]), "fixed parameter")
    other = u.slave(name="other")
    expect_error(other, lambda: other.setInt64([enum.valueReference], [items + 1]), enum.name)
    other.freeInstance()
    for bad in (float("nan"), float("inf")):
        expect_error(fmu, lambda: fmu.setFloat64([first_in], [bad]), "not a finite number")
    expect_error(fmu, lambda: fmu.setFloat64([u.vr[case.outputs[0]]], [1.0]), case.outputs[0], "output")
    # time is the independent variable: readable, not settable
    expect_error(fmu, lambda: fmu.setFloat64([TIME], [1.0]), "independent variable")
    # nValues must be what the value references hold (one each: scalars)
    vr = (fmi3ValueReference * 2)(first_in, out)
    values = (fmi3Float64 * 3)()
    for n in (0, 1, 3):
        expect_error(fmu, lambda: fmu.fmi3GetFloat64(fmu.component, vr, 2, values, n), f"nValues = {n}")
        expect_error(fmu, lambda: fmu.fmi3SetFloat64(fmu.component, vr, 2, values, n), f"nValues = {n}")
    # unsupported capabilities
    expect_error(fmu, lambda: fmu.getDirectionalDerivative([out], [first_in], [1.0]), "not supported")
    expect_error(fmu, lambda: fmu.getAdjointDerivative([first_in], [out], [1.0]), "not supported")
    expect_error(fmu, lambda: fmu.getOutputDerivatives([out], [1]), "not supported")
    for h in (0.0, -H, float("nan")):
        expect_error(fmu, lambda: fmu.doStep(0.0, h), "communicationStepSize")
    expect_error(fmu, lambda: fmu.doStep(0.5, H), "currentCommunicationPoint")
    # none of it changed anything
    assert np.array_equal(generic_run(u, fmu, N, H), fresh_run(u))
    assert fmu.getFloat64([TIME]) == [N * H]
    expect_error(fmu, lambda: fmu.doStep(N * H, 1.0), "stopTime")
    fmu.doStep(N * H, 1.0 - N * H)  # exactly to stopTime is fine
    fmu.terminate()
    fmu.freeInstance()


@fmi3
def test_null_pointers_are_errors_naming_the_argument(case, unpacked):
    u = unpacked(case)
    fmu = u.slave()
    initialize(fmu)
    c, vr = fmu.component, (fmi3ValueReference * 1)(u.output_vrs()[0])
    null = ctypes.POINTER(fmi3Float64)()
    expect_error(fmu, lambda: fmu.fmi3GetFloat64(c, vr, 1, null, 1), "values is NULL")
    expect_error(fmu, lambda: fmu.fmi3SetFloat64(c, None, 1, (fmi3Float64 * 1)(0.1), 1), "valueReferences is NULL")
    flag = ctypes.c_bool()
    last = fmi3Float64()
    step = fmu.dll.fmi3DoStep
    step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_bool] + [ctypes.c_void_p] * 4
    step.restype = ctypes.c_int
    for i, name in enumerate(["eventHandlingNeeded", "terminateSimulation", "earlyReturn", "lastSuccessfulTime"]):
        outs = [ctypes.addressof(flag)] * 3 + [ctypes.addressof(last)]
        outs[i] = None
        n = len(fmu.log.messages)
        assert step(c, 0.0, H, True, *outs) == 3
        assert f"{name} is NULL" in " | ".join(fmu.log.since(n))
    expect_error(fmu, lambda: fmu.fmi3GetFMUState(c, None), "FMUstate is NULL")
    # a NULL instance: an error status, and nothing to log to
    reset = fmu.dll.fmi3Reset
    reset.argtypes, reset.restype = [ctypes.c_void_p], ctypes.c_int
    assert reset(None) == 3
    # the refused steps did not run: the run equals a fresh one
    assert np.array_equal(generic_run(u, fmu, N, H), fresh_run(u))
    fmu.freeInstance()


def test_arrays_are_written_and_read_whole_and_equal_the_fmi2_elements(unpacked):
    """The LQG weights Q1 (9) and R2 (3) written whole through FMI 3.0 and
    by element through FMI 2.0, with the same new values: the designs
    agree, so the gains Lbar (9) and Kbar (10 x 3) read whole equal the FMI
    2.0 elements bit for bit (same code, same inputs). An element's own
    value reference, a wrong nValues and a NaN element are refused with
    messages naming them, and change nothing."""
    c3 = next(c for c in FMI3_FMUS if c.id == "CraneController")
    c2 = next(c for c in FMI_FMUS if c.id == "CraneController")
    u3, u2 = unpacked(c3), unpacked(c2)
    q1 = [1.0, 0.0, 0.5, 0.05, 0.0, 0.0, 0.0, 0.0, 2.0]
    r2 = [2e-4, 5.0, 1.0]
    mode = next(i + 1 for i, item in enumerate(
        next(v for v in u3.md.modelVariables if v.name == "mode").declaredType.items) if item.name == "lqg")
    f3 = u3.slave(name="fmi3")
    f3.enterInitializationMode()
    f3.setInt64([u3.vr["mode"]], [mode])
    f3.setFloat64([u3.vr["Q1"], u3.vr["R2"]], q1 + r2)
    assert f3.getFloat64([u3.vr["Q1"]], nValues=9) == q1
    first_of = {name: u3.vr[name] for name in ("Q1", "Kbar")}
    expect_error(f3, lambda: f3.setFloat64([first_of["Q1"] + 2], [1.0]), "element 2 of the array Q1")
    expect_error(f3, lambda: f3.getFloat64([first_of["Kbar"] + 1]), "element 1 of the array Kbar")
    expect_error(f3, lambda: f3.setFloat64([u3.vr["Q1"]], q1[:8]), "nValues = 8")
    expect_error(f3, lambda: f3.setFloat64([u3.vr["Q1"]], q1[:2] + [float("nan")] + q1[3:]), "Q1_3", "finite")
    f3.exitInitializationMode()
    f2 = u2.slave(name="fmi2")
    f2.setupExperiment()
    f2.enterInitializationMode()
    f2.setInteger([u2.vr["mode"]], [mode])
    f2.setReal([u2.vr[f"Q1_{i + 1}"] for i in range(9)], q1)
    f2.setReal([u2.vr[f"R2_{y}"] for y in ("xp", "pLe", "aL")], r2)
    f2.exitInitializationMode()
    kbar2 = f2.getReal([u2.vr[f"Kbar_{i}_{y}"] for i in [*range(1, 10), "f"] for y in ("xp", "pLe", "aL")])
    lbar2 = f2.getReal([u2.vr[f"Lbar_{i}"] for i in range(1, 10)])
    kbar3 = f3.getFloat64([u3.vr["Kbar"]], nValues=30)
    lbar3 = f3.getFloat64([u3.vr["Lbar"]], nValues=9)
    assert np.array_equal(kbar3, kbar2) and np.array_equal(lbar3, lbar2)
    assert f3.getFloat64([u3.vr["Q1"]], nValues=9) == q1, "the refused writes changed nothing"
    # the weights moved the design: against the defaults' gains
    d = u2.slave(name="defaults")
    d.setupExperiment()
    d.enterInitializationMode()
    d.setInteger([u2.vr["mode"]], [mode])
    d.exitInitializationMode()
    assert not np.array_equal(lbar2, d.getReal([u2.vr[f"Lbar_{i}"] for i in range(1, 10)]))
    for f in (f3, f2, d):
        f.terminate()
        f.freeInstance()
