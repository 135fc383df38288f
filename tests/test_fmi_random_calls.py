"""Trying to break the FMUs: seeded random sequences of FMI calls with
random, often absurd arguments (unknown value references, NaN, ±Inf, huge
values, negative or enormous steps, wrong communication points, corrupted
FMU states), called through the raw C functions of FMI 2.0 and of FMI 3.0 (the same
operations through each version's functions: Raw2, Raw3).

Whatever happens, every call must return in bounded time with a status of
the standard, never Fatal (that would mean a panic reached the
boundary), every error must be explained in the log, and afterwards
Reset must bring the instance back to a state where a clean run works.
"""
import ctypes
import math
import random

import pytest

from conftest import BOTH_VERSIONS

OK, WARNING, DISCARD, ERROR, FATAL = range(5)
VALUES = [0.0, 1.0, -1.0, 0.4, 1e-3, 2.5e7, -2.5e7, 1e300, -1e300, 5e-324,
          math.nan, math.inf, -math.inf]


P = ctypes.POINTER


def _bind(dll, sig):
    fns = {}
    for name, args in sig.items():
        f = getattr(dll, name)
        f.argtypes, f.restype = args, ctypes.c_int
        fns[name] = f
    return fns


class Raw2:
    """The FMI 2.0 library's functions with their C signatures, under the
    names of what the driver does."""

    setup_enters = False  # fmi2SetupExperiment does not enter initialization mode

    def __init__(self, dll):
        c, d, u, sz, i = ctypes.c_void_p, ctypes.c_double, ctypes.c_uint, ctypes.c_size_t, ctypes.c_int
        self.f = _bind(dll, {
            "fmi2SetupExperiment": [c, i, d, d, i, d],
            "fmi2EnterInitializationMode": [c],
            "fmi2ExitInitializationMode": [c],
            "fmi2Terminate": [c],
            "fmi2Reset": [c],
            "fmi2SetReal": [c, P(u), sz, P(d)],
            "fmi2GetReal": [c, P(u), sz, P(d)],
            "fmi2SetInteger": [c, P(u), sz, P(i)],
            "fmi2GetInteger": [c, P(u), sz, P(i)],
            "fmi2SetBoolean": [c, P(u), sz, P(i)],
            "fmi2GetBoolean": [c, P(u), sz, P(i)],
            "fmi2DoStep": [c, d, d, i],
            "fmi2GetFMUstate": [c, P(c)],
            "fmi2SetFMUstate": [c, c],
            "fmi2FreeFMUstate": [c, P(c)],
            "fmi2SerializedFMUstateSize": [c, c, P(sz)],
            "fmi2SerializeFMUstate": [c, c, ctypes.c_char_p, sz],
            "fmi2DeSerializeFMUstate": [c, ctypes.c_char_p, sz, P(c)],
            "fmi2GetRealStatus": [c, i, P(d)],
            "fmi2CancelStep": [c],
        })
        f = self.f
        self.enter, self.exit = f["fmi2EnterInitializationMode"], f["fmi2ExitInitializationMode"]
        self.terminate, self.reset = f["fmi2Terminate"], f["fmi2Reset"]
        self.get_state, self.set_state, self.free_state = (
            f["fmi2GetFMUstate"], f["fmi2SetFMUstate"], f["fmi2FreeFMUstate"])
        self.state_size, self.serialize, self.deserialize = (
            f["fmi2SerializedFMUstateSize"], f["fmi2SerializeFMUstate"], f["fmi2DeSerializeFMUstate"])
        self.odd = f["fmi2CancelStep"]  # never allowed (synchronous steps)
        self.int_types = ("Integer", "Enumeration")
        self.ctypes = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int}

    def setup(self, c, tol_defined, tol, start, stop_defined, stop):
        return self.f["fmi2SetupExperiment"](c, tol_defined, tol, start, stop_defined, stop)

    def access(self, c, get, kind, vrs, values):
        """Get or set `vrs` of `kind` ("Real", "Integer", "Boolean") with the array `values`."""
        name = ("fmi2Get" if get else "fmi2Set") + kind
        return self.f[name](c, (ctypes.c_uint * len(vrs))(*vrs), len(vrs), values)

    def step(self, c, t, h):
        return self.f["fmi2DoStep"](c, t, h, 1)

    def time(self, c):
        t = ctypes.c_double(math.nan)
        s = self.f["fmi2GetRealStatus"](c, 2, ctypes.byref(t))  # fmi2LastSuccessfulTime
        return t.value if s == OK else 0.0


class Raw3(Raw2):
    """The same for FMI 3.0: setup and entering initialization are one
    function, Real is Float64, Integer Int32 or (enumerations) Int64, Boolean
    a C bool, every get/set has nValues, time is the variable 999999."""

    setup_enters = True

    def __init__(self, dll):
        c, d, u, sz, b = ctypes.c_void_p, ctypes.c_double, ctypes.c_uint, ctypes.c_size_t, ctypes.c_bool
        i32, i64 = ctypes.c_int32, ctypes.c_int64
        self.f = _bind(dll, {
            "fmi3EnterInitializationMode": [c, b, d, d, b, d],
            "fmi3ExitInitializationMode": [c],
            "fmi3Terminate": [c],
            "fmi3Reset": [c],
            **{f"fmi3{op}{t}": [c, P(u), sz, P(ct), sz]
               for op in ("Get", "Set") for t, ct in (("Float64", d), ("Int32", i32), ("Int64", i64),
                                                       ("Boolean", ctypes.c_uint8))},
            "fmi3DoStep": [c, d, d, b, P(b), P(b), P(b), P(d)],
            "fmi3GetFMUState": [c, P(c)],
            "fmi3SetFMUState": [c, c],
            "fmi3FreeFMUState": [c, P(c)],
            "fmi3SerializedFMUStateSize": [c, c, P(sz)],
            "fmi3SerializeFMUState": [c, c, ctypes.c_char_p, sz],
            "fmi3DeserializeFMUState": [c, ctypes.c_char_p, sz, P(c)],
            "fmi3EnterEventMode": [c],
        })
        f = self.f
        self.enter = lambda c: f["fmi3EnterInitializationMode"](c, False, 0.0, 0.0, False, 0.0)
        self.exit, self.terminate, self.reset = (
            f["fmi3ExitInitializationMode"], f["fmi3Terminate"], f["fmi3Reset"])
        self.get_state, self.set_state, self.free_state = (
            f["fmi3GetFMUState"], f["fmi3SetFMUState"], f["fmi3FreeFMUState"])
        self.state_size, self.serialize, self.deserialize = (
            f["fmi3SerializedFMUStateSize"], f["fmi3SerializeFMUState"], f["fmi3DeserializeFMUState"])
        self.odd = f["fmi3EnterEventMode"]  # never allowed (hasEventMode=false)
        self.int_types = ("Int32", "Enumeration")
        # Booleans as bytes: the driver also sends bytes other than 0 and 1.
        self.ctypes = {"Real": d, "Integer": i32, "Enumeration": i64, "Boolean": ctypes.c_uint8}
        self.names = {"Real": "Float64", "Integer": "Int32", "Enumeration": "Int64", "Boolean": "Boolean"}

    def setup(self, c, tol_defined, tol, start, stop_defined, stop):
        return self.f["fmi3EnterInitializationMode"](c, bool(tol_defined), tol, start, bool(stop_defined), stop)

    def access(self, c, get, kind, vrs, values):
        name = ("fmi3Get" if get else "fmi3Set") + self.names[kind]
        return self.f[name](c, (ctypes.c_uint * len(vrs))(*vrs), len(vrs), values, len(vrs))

    def step(self, c, t, h):
        flags = [ctypes.c_bool() for _ in range(3)]
        last = ctypes.c_double()
        return self.f["fmi3DoStep"](c, t, h, True, *map(ctypes.byref, flags), ctypes.byref(last))

    def time(self, c):
        t = (ctypes.c_double * 1)(math.nan)
        s = self.access(c, True, "Real", [999999], t)  # the independent variable time
        return t[0] if s == OK else 0.0


class Driver:
    """One instance and a random generator of calls on it."""

    def __init__(self, unpacked, seed):
        self.u = unpacked
        self.rng = random.Random(seed)
        self.fmu = unpacked.slave(name=f"random{seed}")
        self.c = self.fmu.component
        self.raw = (Raw3 if unpacked.case.version == 3 else Raw2)(self.fmu.dll)
        self.states = []
        variables = unpacked.md.modelVariables
        real = ("Real", "Float64")
        self.vrs = {t: [v.valueReference for v in variables if v.type in t and v.causality != "independent"]
                    for t in (real, self.raw.int_types, ("Boolean",))}
        self.kind = {real: "Real", self.raw.int_types: "Integer", ("Boolean",): "Boolean"}

    def vr_list(self, kind):
        pool = self.vrs[kind] + [99999, 2**32 - 1]
        n = self.rng.choice([0, 1, 1, 2, 3])
        return [self.rng.choice(pool) for _ in range(n)]

    def call(self):
        r, raw, c = self.rng, self.raw, self.c
        op = r.randrange(14)
        if op == 0:
            return raw.setup(c, r.randint(0, 1), r.choice(VALUES), r.choice([0.0, 1.0, math.nan]),
                             r.randint(0, 1), r.choice([10.0, 0.5, -1.0, math.inf]))
        if op == 1:
            return raw.enter(c)
        if op == 2:
            return raw.exit(c)
        if op == 3:
            return raw.terminate(c) if r.random() < 0.3 else raw.reset(c)
        if op in (4, 5, 6):
            get = op == 6
            types = list(self.vrs)
            kind = types[0] if op == 4 else r.choice(types if get else types[1:])
            vrs = self.vr_list(kind)
            name = self.kind[kind]
            if name == "Integer" and raw.int_types[0] == "Int32" and vrs and r.random() < 0.5:
                name = "Enumeration"  # FMI 3.0: enumerations go through Int64
            ctype = raw.ctypes[name]
            if get:
                vals = (ctype * max(1, len(vrs)))()
            elif name == "Real":
                vals = (ctype * len(vrs))(*[r.choice(VALUES) for _ in vrs])
            else:
                pool = [0, 1, 2, 3, 4, 255] if ctype is ctypes.c_uint8 else [0, 1, 2, 3, 4, -7, 2**31 - 1]
                vals = (ctype * len(vrs))(*[r.choice(pool) for _ in vrs])
            return raw.access(c, get, name, vrs, vals)
        if op in (7, 8, 9):
            t = raw.time(c) if r.random() < 0.8 else r.choice([-1.0, 1e9, math.nan])
            h = r.choice([1e-3, 1e-3, 2e-2, 0.3, 1e-9, 0.0, -1e-3, 1e6, math.nan, math.inf])
            return raw.step(c, t, h)
        if op == 10:
            s = ctypes.c_void_p()
            status = raw.get_state(c, ctypes.byref(s))
            if status == OK:
                self.states.append(s)
            return status
        if op == 11:
            if not self.states:
                return raw.set_state(c, None)
            return raw.set_state(c, r.choice(self.states))
        if op == 12:
            if not self.states:
                return raw.odd(c)
            s = self.states.pop(r.randrange(len(self.states)))
            return raw.free_state(c, ctypes.byref(s))
        # Serialize a state, maybe corrupt it, deserialize.
        if not self.states:
            return raw.odd(c)
        s, n = r.choice(self.states), ctypes.c_size_t()
        status = raw.state_size(c, s, ctypes.byref(n))
        if status != OK:
            return status
        buf = ctypes.create_string_buffer(n.value)
        raw.serialize(c, s, buf, n.value)
        data = bytearray(buf.raw)
        if r.random() < 0.5 and data:
            data[r.randrange(len(data))] ^= 1 << r.randrange(8)
        if r.random() < 0.2:
            data = data[: r.randrange(len(data) + 1)]
        out = ctypes.c_void_p()
        status = raw.deserialize(c, bytes(data), len(data), ctypes.byref(out))
        if status == OK:
            self.states.append(out)
        return status

    def clean_run(self):
        """After Reset, a plain run from the start values works."""
        raw, c = self.raw, self.c
        assert raw.reset(c) == OK
        assert raw.setup(c, 0, 0.0, 0.0, 0, 0.0) == OK
        if not raw.setup_enters:
            assert raw.enter(c) == OK
        assert raw.exit(c) == OK
        for k in range(20):
            assert raw.step(c, k * 1e-3, 1e-3) == OK
        vrs = self.u.output_vrs()
        out = (ctypes.c_double * len(vrs))()
        assert raw.access(c, True, "Real", vrs, out) == OK
        assert all(math.isfinite(x) for x in out)

    def close(self):
        for s in self.states:
            self.raw.free_state(self.c, ctypes.byref(s))
        self.fmu.freeInstance()


@pytest.mark.parametrize("case", BOTH_VERSIONS, ids=lambda c: c.label)
@pytest.mark.parametrize("seed", range(4))
def test_random_call_sequences_never_crash_or_go_fatal(unpacked, case, seed):
    d = Driver(unpacked(case), seed)
    statuses = []
    for _ in range(400):
        before = len(d.fmu.log.messages)
        s = d.call()
        statuses.append(s)
        assert s in (OK, WARNING, DISCARD, ERROR), f"status {s}: {d.fmu.log.texts()[-3:]}"
        if s in (DISCARD, ERROR):
            assert len(d.fmu.log.messages) > before, "an error without a log message"
    # The sequences reach the interesting places, not just refusals.
    assert statuses.count(OK) > 50 and statuses.count(ERROR) > 20
    d.clean_run()
    d.close()
