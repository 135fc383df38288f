"""FMI behaviour through fmpy: reset loops, FMU state, threads, and bad
input (error status, a log message naming the problem, the process
survives, the instance stays usable or at least freeable). The generic tests
run on every FMU in conftest.FMI_FMUS, those that mean the same in FMI 3.0
(`both`) also on conftest.FMI3_FMUS; the plant-specific ones follow.
tests/test_fmi3_behaviour.py has the FMI 3.0 probes of the rest."""
import random
import re
import struct
import threading

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2FMUstate

from conftest import BOTH_VERSIONS, FMI_FMUS, expect_error, generic_run, initialize

H = 1e-3
N = 300
cases = pytest.mark.parametrize("case", FMI_FMUS, ids=lambda c: c.id)
both = pytest.mark.parametrize("case", BOTH_VERSIONS, ids=lambda c: c.label)


def fresh_run(u, n=N, name="run"):
    fmu = u.slave(name=name)
    initialize(fmu)
    ys = generic_run(u, fmu, n, H)
    fmu.terminate()
    fmu.freeInstance()
    return ys


# ----- reset -----------------------------------------------------------------


@both
def test_reset_loop_is_bit_identical(case, unpacked):
    u = unpacked(case)
    tunable, value = case.tunable
    fmu = u.slave()
    runs = []
    for _ in range(3):
        initialize(fmu)
        runs.append(generic_run(u, fmu, N, H))
        # leave the instance dirty: a tunable parameter and the inputs
        # changed; fmi2Reset must restore the start values
        fmu.setReal([u.vr[tunable]], [value])
        fmu.setReal(u.input_vrs(), [7.0 * m for m in case.inputs.values()])
        fmu.doStep(N * H, H)
        fmu.terminate()
        fmu.reset()
    fmu.freeInstance()
    reference = fresh_run(u)
    for ys in runs:
        assert np.array_equal(ys, reference)
    assert np.ptp(reference, axis=0).max() > 0  # the run does something


# ----- FMU state -------------------------------------------------------------


@both
def test_fmu_state_restore_is_bit_identical(case, unpacked):
    u = unpacked(case)
    fmu = u.slave()
    initialize(fmu)
    generic_run(u, fmu, N, H)
    state = fmu.getFMUstate()
    first = generic_run(u, fmu, N, H, k0=N)
    fmu.setFMUstate(state)
    again = generic_run(u, fmu, N, H, k0=N)
    # and once more from the same state object (it is not consumed)
    fmu.setFMUstate(state)
    third = generic_run(u, fmu, N, H, k0=N)
    fmu.freeFMUstate(state)
    fmu.terminate()
    fmu.freeInstance()
    assert np.array_equal(first, again) and np.array_equal(first, third)
    # the continuation is the continuation of the uninterrupted run
    assert np.array_equal(first, fresh_run(u, 2 * N)[N:])


@both
def test_serialized_state_continues_bit_identically_in_a_fresh_instance(case, unpacked):
    u = unpacked(case)
    fmu = u.slave(name="original")
    initialize(fmu)
    generic_run(u, fmu, N, H)
    state = fmu.getFMUstate()
    data = fmu.serializeFMUstate(state)
    fmu.freeFMUstate(state)
    assert isinstance(data, bytes) and len(data) > 0
    expected = generic_run(u, fmu, N, H, k0=N)
    fmu.terminate()
    fmu.freeInstance()

    other = u.slave(name="fresh")  # only instantiated, never initialized
    state = other.deSerializeFMUstate(data)
    other.setFMUstate(state)
    other.freeFMUstate(state)
    # serializing the restored instance gives the same bytes (plain data:
    # no pointers, nothing instance-specific)
    again = other.getFMUstate()
    assert other.serializeFMUstate(again) == data
    other.freeFMUstate(again)
    assert np.array_equal(generic_run(u, other, N, H, k0=N), expected)
    other.terminate()
    other.freeInstance()


def reseal_with_guid(data, guid):
    """The sealed state format of fmu-core/src/snapshot.rs with another GUID:
    'CRANEFMU', u32 version, len+GUID, len+payload, FNV-1a-128 checksum.
    (Only to build a well-formed state of "another model".)"""
    assert data[:8] == b"CRANEFMU"
    pos = 12
    (n,) = struct.unpack_from("<Q", data, pos)
    pos += 8 + n
    (m,) = struct.unpack_from("<Q", data, pos)
    payload = data[pos + 8 : pos + 8 + m]
    g = guid.encode()
    body = data[:12] + struct.pack("<Q", len(g)) + g + struct.pack("<Q", len(payload)) + payload
    h = 0x6C62272E07BB014262B821756295C58D
    for b in body:
        h = ((h ^ b) * 0x0000000001000000000000000000013B) % (1 << 128)
    return body + h.to_bytes(16, "little")


@both
def test_corrupted_serialized_state_is_refused(case, unpacked):
    u = unpacked(case)
    fmu = u.slave()
    initialize(fmu)
    generic_run(u, fmu, N, H)
    state = fmu.getFMUstate()
    data = fmu.serializeFMUstate(state)
    fmu.freeFMUstate(state)
    rng = random.Random(1)
    flipped = [bytearray(data) for _ in range(8)]
    for b in flipped:
        b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
    bad = {
        "truncated": data[:-1],
        "half": data[: len(data) // 2],
        "one byte": data[:1],
        "random bytes": bytes(rng.randrange(256) for _ in range(len(data))),
        "another model": reseal_with_guid(data, "{00000000-0000-0000-0000-000000000000}"),
        "trailing byte": data + b"\0",
        **{f"flipped {i}": bytes(b) for i, b in enumerate(flipped)},
    }
    for label, blob in bad.items():
        # (fmi2DeSerializeFMUstate or fmi3DeserializeFMUState: the match ignores case)
        text = expect_error(fmu, lambda: fmu.deSerializeFMUstate(blob), "DeserializeFMUState")
        assert "state" in text.lower(), (label, text)
    # the resealed one really is well-formed: refused for the GUID, not the checksum
    n = len(fmu.log.messages)
    with pytest.raises(FMICallException):
        fmu.deSerializeFMUstate(bad["another model"])
    assert "another model" in fmu.log.since(n)[0]
    # a NULL / foreign state object in fmi2SetFMUstate
    expect_error(fmu, lambda: fmu.setFMUstate(fmi2FMUstate()), "FMUstate")
    # the instance is untouched and still works: it continues as an
    # uninterrupted run does
    assert np.array_equal(generic_run(u, fmu, N, H, k0=N), fresh_run(u, 2 * N)[N:])
    fmu.terminate()
    fmu.freeInstance()


# ----- threads -----------------------------------------------------------------


@both
def test_two_instances_on_two_threads_match_sequential_runs(case, unpacked):
    u = unpacked(case)
    n = 5000
    scales = (1.0, -0.6)

    def run(scale, out, key):
        fmu = u.slave(name=f"thread{key}")
        initialize(fmu)
        ins, outs = u.input_vrs(), u.output_vrs()
        ys = np.empty((n, len(outs)))
        for k in range(n):
            t = k * H
            fmu.setReal(ins, [scale * v for v in u.input_values(t)])
            fmu.doStep(t, H)
            ys[k] = fmu.getReal(outs)
        fmu.terminate()
        fmu.freeInstance()
        out[key] = ys

    sequential, parallel = {}, {}
    for i, s in enumerate(scales):
        run(s, sequential, i)
    threads = [threading.Thread(target=run, args=(s, parallel, i)) for i, s in enumerate(scales)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert set(parallel) == {0, 1}
    for i in range(len(scales)):
        assert np.array_equal(parallel[i], sequential[i])
    assert not np.array_equal(sequential[0], sequential[1])


# ----- bad input, generic ------------------------------------------------------


@cases
def test_wrong_guid_returns_null_with_a_message(case, unpacked):
    u = unpacked(case)
    fmu = u.slave(guid="{12345678-0000-0000-0000-000000000000}", instantiate=False)
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(callbacks=fmu.cb)
    assert fmu.component is None
    text = " | ".join(fmu.log.texts())
    assert "guid" in text.lower() and "12345678" in text, text
    fmu.fmi2FreeInstance(None)  # freeing the NULL instance is harmless
    fmu.freeLibrary()
    # the right GUID still works afterwards
    ok = u.slave()
    ok.freeInstance()


@cases
def test_calls_out_of_sequence_are_refused(case, unpacked):
    u = unpacked(case)
    fmu = u.slave()
    # doStep before initialization
    expect_error(fmu, lambda: fmu.doStep(0.0, H), "fmi2DoStep", "illegal call sequence")
    expect_error(fmu, fmu.exitInitializationMode, "illegal call sequence")
    expect_error(fmu, fmu.terminate, "illegal call sequence")
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    expect_error(fmu, lambda: fmu.doStep(0.0, H), "illegal call sequence")
    expect_error(fmu, lambda: fmu.setupExperiment(startTime=0.0), "illegal call sequence")
    fmu.exitInitializationMode()
    expect_error(fmu, fmu.enterInitializationMode, "illegal call sequence")
    # still usable: the run equals a fresh one
    ys = generic_run(u, fmu, N, H)
    assert np.array_equal(ys, fresh_run(u))
    fmu.terminate()
    expect_error(fmu, lambda: fmu.doStep(N * H, H), "illegal call sequence")
    fmu.freeInstance()


@cases
def test_bad_values_and_steps_are_refused(case, unpacked):
    u = unpacked(case)
    fmu = u.slave()
    initialize(fmu, stop=1.0)
    first_in = u.input_vrs()[0]
    out_name = case.outputs[0]
    # unknown value reference (get and set)
    bogus = max(u.vr.values()) + 1000
    expect_error(fmu, lambda: fmu.getReal([bogus]), f"unknown value reference {bogus}")
    expect_error(fmu, lambda: fmu.setReal([bogus], [0.0]), f"unknown value reference {bogus}")
    # a Real through the Integer / Boolean functions
    expect_error(fmu, lambda: fmu.getInteger([first_in]), "not a")
    expect_error(fmu, lambda: fmu.setBoolean([first_in], [True]), "not a")
    # NaN and Inf inputs
    for bad in (float("nan"), float("inf"), -float("inf")):
        expect_error(fmu, lambda: fmu.setReal([first_in], [bad]), "not a finite number")
    # setting an output
    expect_error(fmu, lambda: fmu.setReal([u.vr[out_name]], [1.0]), out_name, "output")
    # setting a fixed parameter after initialization
    fixed, value = case.fixed_parameter
    expect_error(fmu, lambda: fmu.setReal([u.vr[fixed]], [value]), fixed, "fixed parameter")
    # h <= 0, NaN h
    for h in (0.0, -H, float("nan")):
        expect_error(fmu, lambda: fmu.doStep(0.0, h), "communicationStepSize")
    # the wrong communication point
    expect_error(fmu, lambda: fmu.doStep(0.5, H), "currentCommunicationPoint")
    # unsupported functions
    out_vr = u.vr[out_name]
    expect_error(
        fmu,
        lambda: fmu.getDirectionalDerivative([out_vr], [first_in], [1.0]),
        "not supported",
    )
    expect_error(fmu, lambda: fmu.setRealInputDerivatives([first_in], [1], [1.0]), "not supported")
    expect_error(fmu, lambda: fmu.getRealOutputDerivatives([out_vr], [1]), "not supported")
    expect_error(fmu, fmu.cancelStep, "fmi2CancelStep")
    # none of it changed anything: the run equals a fresh one
    ys = generic_run(u, fmu, N, H)
    assert np.array_equal(ys, fresh_run(u))
    # a step past stopTime = 1.0
    t = N * H
    expect_error(fmu, lambda: fmu.doStep(t, 1.0), "stopTime")
    fmu.doStep(t, 1.0 - t)  # exactly to stopTime is fine
    fmu.terminate()
    fmu.freeInstance()


@both
def test_bad_parameter_is_refused_naming_it(case, unpacked):
    u = unpacked(case)
    fmu = u.slave()
    name, value = case.bad_parameter
    expect_error(fmu, lambda: fmu.setReal([u.vr[name]], [value]), name, "out of range")
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    expect_error(fmu, lambda: fmu.setReal([u.vr[name]], [value]), name)
    fmu.exitInitializationMode()
    # the refused value was not stored: the run is the default one
    assert np.array_equal(generic_run(u, fmu, N, H), fresh_run(u))
    fmu.terminate()
    fmu.freeInstance()


# ----- bad input, plant-specific ---------------------------------------------------


@pytest.fixture(params=[c for c in BOTH_VERSIONS if c.id == "CranePlant"], ids=lambda c: c.label)
def plant_both(request, unpacked):
    """The plant as FMI 2.0 and as FMI 3.0 FMU."""
    return unpacked(request.param)


def test_plant_xp0_beyond_stroke_refused_at_exit_initialization(plant_both):
    plant = plant_both
    fmu = plant.slave()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([plant.vr["xp0"]], [0.9])  # each alone is in range, l = 0.8
    expect_error(fmu, fmu.exitInitializationMode, "xp0", "l")
    # still in initialization mode: fix it and go on
    fmu.setReal([plant.vr["xp0"]], [0.7])
    fmu.exitInitializationMode()
    assert fmu.getReal([plant.vr["xp"]]) == [0.7]
    fmu.doStep(0.0, H)
    fmu.terminate()
    fmu.freeInstance()


def test_plant_tunable_m2_refused_out_of_range_keeps_old_value(plant_both):
    plant = plant_both
    fmu = plant.slave()
    initialize(fmu)
    for bad in (0.0, -6e4, float("nan")):
        expect_error(fmu, lambda: fmu.setReal([plant.vr["M2"]], [bad]), "M2")
    assert fmu.getReal([plant.vr["M2"]]) == [6.0e4]
    fmu.freeInstance()


def test_plant_setup_experiment_refuses_bad_times(plant):
    fmu = plant.slave()
    expect_error(fmu, lambda: fmu.setupExperiment(startTime=1.0, stopTime=0.5), "stopTime")
    expect_error(fmu, lambda: fmu.setupExperiment(tolerance=-1.0, startTime=0.0), "tolerance")
    # a later start time is honoured by the step check
    fmu.setupExperiment(startTime=2.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    expect_error(fmu, lambda: fmu.doStep(0.0, H), "currentCommunicationPoint")
    fmu.doStep(2.0, H)
    assert fmu.getRealStatus(2) == pytest.approx(2.0 + H)  # fmi2LastSuccessfulTime
    fmu.freeInstance()



# ----- boundaries a hostile importer probes ----------------------------------------


def no_long_numbers(text):
    """Numbers in messages are compact (1e308, not 309 digits)."""
    assert not re.search(r"\d{20}", text), text


@pytest.mark.parametrize("fmu_id, name, value, shown", [
    ("CranePlant", "A1", 1e300, "1e300"),
    ("CranePlant", "M2", 1e-300, "1e-300"),
    ("CranePlant", "wv", 1e12, "1e12"),
    ("CranePlant", "f", 1e308, "1e308"),
    ("CraneController", "T", 5e-324, "5e-324"),
    ("CraneController", "wa", 1e308, "1e308"),
    ("CraneController", "Kx", 5e-324, "5e-324"),
])
@pytest.mark.parametrize("version", [2, 3], ids=["fmi2", "fmi3"])
def test_physically_impossible_values_are_refused_naming_the_range(unpacked, fmu_id, name, value, shown, version):
    u = unpacked(next(c for c in BOTH_VERSIONS if c.id == fmu_id and c.version == version))
    fmu = u.slave()
    text = expect_error(fmu, lambda: fmu.setReal([u.vr[name]], [value]), f"{name} = {shown}", "out of range", "must be in [")
    no_long_numbers(text)
    # refused, not stored: the instance initializes and runs on the defaults
    initialize(fmu)
    assert np.array_equal(generic_run(u, fmu, 10, H), fresh_run(u, 10))
    fmu.freeInstance()


def test_plant_retune_to_a_denormal_mass_is_refused(plant_both):
    plant = plant_both
    fmu = plant.slave()
    initialize(fmu)
    text = expect_error(fmu, lambda: fmu.setReal([plant.vr["M2"]], [5e-324]), "M2 = 5e-324", "out of range")
    no_long_numbers(text)
    assert fmu.getReal([plant.vr["M2"]]) == [6.0e4]
    fmu.doStep(0.0, H)
    fmu.freeInstance()


def test_plant_annulus_larger_than_the_piston_is_refused_at_exit(plant_both):
    plant = plant_both
    fmu = plant.slave()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([plant.vr["A2"]], [2e-2])  # in its own range, but above A1 = 1.2272e-2
    expect_error(fmu, fmu.exitInitializationMode, "A2 = 0.02", "A1")
    fmu.setReal([plant.vr["A2"]], [8e-3])
    fmu.exitInitializationMode()
    fmu.doStep(0.0, H)
    fmu.freeInstance()


def test_controller_catch_up_is_bounded_whatever_the_time(unpacked):
    """At startTime 1e15 a 1e-9 t tolerance admitted a communication point
    1e6 s ahead, and the identification caught up 5e7 samples in one call
    (14.7 s). The tolerance is now bounded by the step: refused at once."""
    import time
    u = unpacked(FMI_FMUS[1])
    fmu = u.slave()
    initialize(fmu, start=1e15)
    t0 = time.perf_counter()
    expect_error(fmu, lambda: fmu.doStep(1e15 + 1e6, 1.0), "currentCommunicationPoint", "1e15")
    for k in range(3):
        fmu.doStep(1e15 + k, 1.0)  # 50 samples of T = 0.02 s each
    assert time.perf_counter() - t0 < 1.0
    fmu.freeInstance()


@cases
def test_a_step_below_the_time_resolution_is_refused(case, unpacked):
    u = unpacked(case)
    fmu = u.slave()
    initialize(fmu, start=1e17)
    text = expect_error(fmu, lambda: fmu.doStep(1e17, 1.0), "time resolution", "t = 1e17")
    no_long_numbers(text)
    assert fmu.getRealStatus(2) == 1e17  # fmi2LastSuccessfulTime: not advanced
    fmu.doStep(1e17, 16.0)
    assert fmu.getRealStatus(2) == 1e17 + 16.0
    fmu.freeInstance()


def test_plant_meaningless_tolerance_is_clamped_with_a_warning(plant):
    """A tolerance of 1e-300 made the nonlinear plant's error estimate
    overflow ("state became non-finite"); it is clamped to 1e-14."""
    fmu = plant.slave()
    fmu.setupExperiment(tolerance=1e-300, startTime=0.0)  # fmi2Warning: fmpy goes on
    assert any(s == 1 and "using 1e-14" in m for s, _, m in fmu.log.messages), fmu.log.messages
    fmu.enterInitializationMode()
    fmu.setInteger([plant.vr["model"]], [2])
    fmu.setReal([plant.vr["u"]], [0.5])
    fmu.exitInitializationMode()
    for k in range(5):
        fmu.doStep(k * H, H)
    assert np.all(np.isfinite(fmu.getReal([plant.vr["xp"], plant.vr["pLe"]])))
    fmu.freeInstance()


def reseal(data, payload_edit):
    """The sealed state format of fmu-core/src/snapshot.rs with the payload
    changed by payload_edit(bytearray) and the checksum recomputed."""
    assert data[:8] == b"CRANEFMU"
    pos = 12
    (n,) = struct.unpack_from("<Q", data, pos)
    guid = data[pos + 8 : pos + 8 + n]
    pos += 8 + n
    (m,) = struct.unpack_from("<Q", data, pos)
    payload = bytearray(data[pos + 8 : pos + 8 + m])
    payload_edit(payload)
    body = data[:12] + struct.pack("<Q", len(guid)) + guid + struct.pack("<Q", len(payload)) + bytes(payload)
    h = 0x6C62272E07BB014262B821756295C58D
    for b in body:
        h = ((h ^ b) * 0x0000000001000000000000000000013B) % (1 << 128)
    return body + h.to_bytes(16, "little")


# Instance::payload: mode u64, time, start f64, (bool, f64) tolerance,
# (bool, f64) stop time, then the values: u64 count and one f64 per value reference.
VALUES_AT = 8 + 8 + 8 + 9 + 9 + 8


@cases
def test_a_crafted_state_with_invalid_values_is_refused(case, unpacked):
    u = unpacked(case)
    fmu = u.slave()
    initialize(fmu)
    generic_run(u, fmu, 20, H)
    state = fmu.getFMUstate()
    data = fmu.serializeFMUstate(state)
    fmu.freeFMUstate(state)
    expected = generic_run(u, fmu, 20, H, k0=20)
    state = fmu.deSerializeFMUstate(data)
    fmu.setFMUstate(state)
    fmu.freeFMUstate(state)

    def setting(name, value):
        return lambda p: struct.pack_into("<d", p, VALUES_AT + 8 * u.vr[name], value)

    first_in = next(iter(case.inputs))
    for name, value, why in [
        (first_in, float("nan"), f"{first_in} = NaN is not a finite number"),
        ("M1", -1.0, "M1 = -1 is out of range"),
        ("M1", 1e300, "M1 = 1e300 is out of range"),
    ]:
        bad = reseal(data, setting(name, value))
        text = expect_error(fmu, lambda: fmu.deSerializeFMUstate(bad), "cannot restore FMU state", why)
        no_long_numbers(text)
    # left as it was: it continues like the uninterrupted run
    assert np.array_equal(generic_run(u, fmu, 20, H, k0=20), expected)
    fmu.freeInstance()


def measured_feedthrough(u, fmu):
    """{output: {input: changed}} measured through the C API: each input set
    to another value, the outputs read without a step."""
    md = u.md
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    outputs = [v for v in md.modelVariables if v.causality == "output"]

    def get(v):
        if v.type == "Real":
            return fmu.getReal([v.valueReference])[0]
        if v.type == "Boolean":
            return fmu.getBoolean([v.valueReference])[0]
        return fmu.getInteger([v.valueReference])[0]

    def put(v, x):
        if v.type == "Real":
            fmu.setReal([v.valueReference], [x])
        elif v.type == "Boolean":
            fmu.setBoolean([v.valueReference], [bool(x)])
        else:
            fmu.setInteger([v.valueReference], [int(x)])

    found = {}
    for i in inputs:
        before = {o.name: get(o) for o in outputs}
        old = get(i)
        put(i, (not old) if i.type == "Boolean" else old + 0.37 * max(1.0, abs(old)) + 1e3 * (i.name == "f"))
        after = {o.name: get(o) for o in outputs}
        put(i, old)
        assert {o.name: get(o) for o in outputs} == before
        for o in outputs:
            found.setdefault(o.name, {})[i.name] = after[o.name] != before[o.name]
    return found


@pytest.mark.parametrize("case, start", [
    (FMI_FMUS[0], {}),
    (FMI_FMUS[0], {"model": 2}),
    (FMI_FMUS[0], {"model": 2, "obstacle": 1, "sigma_aL": 0.05}),
    (FMI_FMUS[1], {}),
    (FMI_FMUS[1], {"mode": 4}),
], ids=["plant", "plant-nonlinear", "plant-nonlinear-noise", "controller", "controller-lqg"])
def test_declared_dependencies_are_the_measured_feedthrough(unpacked, case, start):
    u = unpacked(case)
    declared = {o.variable.name: {d.name for d in o.dependencies} for o in u.md.outputs}
    fmu = u.slave()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in start.items():
        v = u.by_name[name]
        if v.type == "Real":
            fmu.setReal([v.valueReference], [value])
        elif v.type == "Boolean":
            fmu.setBoolean([v.valueReference], [bool(value)])
        else:
            fmu.setInteger([v.valueReference], [value])
    fmu.exitInitializationMode()
    generic_run(u, fmu, 50, H)  # away from rest
    for o, deps in measured_feedthrough(u, fmu).items():
        assert {i for i, changed in deps.items() if changed} == declared[o], o
    fmu.freeInstance()
