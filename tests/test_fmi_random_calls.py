"""Trying to break the FMUs: seeded random sequences of FMI calls with
random, often absurd arguments (unknown value references, NaN, ±Inf, huge
values, negative or enormous steps, wrong communication points, corrupted
FMU states), called through the raw C functions.

Whatever happens, every call must return in bounded time with a status of
the standard, never fmi2Fatal (that would mean a panic reached the
boundary), every error must be explained in the log, and afterwards
fmi2Reset must bring the instance back to a state where a clean run works.
"""
import ctypes
import math
import random

import pytest

from conftest import FMI_FMUS

OK, WARNING, DISCARD, ERROR, FATAL = range(5)
VALUES = [0.0, 1.0, -1.0, 0.4, 1e-3, 2.5e7, -2.5e7, 1e300, -1e300, 5e-324,
          math.nan, math.inf, -math.inf]


def _raw(fmu):
    """The library's functions with their C signatures."""
    dll, c = fmu.dll, ctypes.c_void_p
    d, u, sz, i = ctypes.c_double, ctypes.c_uint, ctypes.c_size_t, ctypes.c_int
    sig = {
        "fmi2SetupExperiment": [c, i, d, d, i, d],
        "fmi2EnterInitializationMode": [c],
        "fmi2ExitInitializationMode": [c],
        "fmi2Terminate": [c],
        "fmi2Reset": [c],
        "fmi2SetReal": [c, ctypes.POINTER(u), sz, ctypes.POINTER(d)],
        "fmi2GetReal": [c, ctypes.POINTER(u), sz, ctypes.POINTER(d)],
        "fmi2SetInteger": [c, ctypes.POINTER(u), sz, ctypes.POINTER(i)],
        "fmi2GetInteger": [c, ctypes.POINTER(u), sz, ctypes.POINTER(i)],
        "fmi2SetBoolean": [c, ctypes.POINTER(u), sz, ctypes.POINTER(i)],
        "fmi2GetBoolean": [c, ctypes.POINTER(u), sz, ctypes.POINTER(i)],
        "fmi2DoStep": [c, d, d, i],
        "fmi2GetFMUstate": [c, ctypes.POINTER(c)],
        "fmi2SetFMUstate": [c, c],
        "fmi2FreeFMUstate": [c, ctypes.POINTER(c)],
        "fmi2SerializedFMUstateSize": [c, c, ctypes.POINTER(sz)],
        "fmi2SerializeFMUstate": [c, c, ctypes.c_char_p, sz],
        "fmi2DeSerializeFMUstate": [c, ctypes.c_char_p, sz, ctypes.POINTER(c)],
        "fmi2GetRealStatus": [c, i, ctypes.POINTER(d)],
        "fmi2CancelStep": [c],
    }
    fns = {}
    for name, args in sig.items():
        f = getattr(dll, name)
        f.argtypes, f.restype = args, ctypes.c_int
        fns[name] = f
    return fns


class Driver:
    """One instance and a random generator of calls on it."""

    def __init__(self, unpacked, seed):
        self.u = unpacked
        self.rng = random.Random(seed)
        self.fmu = unpacked.slave(name=f"random{seed}")
        self.c = self.fmu.component
        self.f = _raw(self.fmu)
        self.states = []
        variables = unpacked.md.modelVariables
        self.vrs = {t: [v.valueReference for v in variables if v.type in t]
                    for t in (("Real",), ("Integer", "Enumeration"), ("Boolean",))}

    def vr_list(self, kind):
        pool = self.vrs[kind] + [99999, 2**32 - 1]
        n = self.rng.choice([0, 1, 1, 2, 3])
        return [self.rng.choice(pool) for _ in range(n)]

    def time(self):
        t = ctypes.c_double(math.nan)
        s = self.f["fmi2GetRealStatus"](self.c, 2, ctypes.byref(t))  # fmi2LastSuccessfulTime
        return t.value if s == OK else 0.0

    def call(self):
        r, f, c = self.rng, self.f, self.c
        op = r.randrange(14)
        if op == 0:
            return f["fmi2SetupExperiment"](c, r.randint(0, 1), r.choice(VALUES), r.choice([0.0, 1.0, math.nan]),
                                            r.randint(0, 1), r.choice([10.0, 0.5, -1.0, math.inf]))
        if op == 1:
            return f["fmi2EnterInitializationMode"](c)
        if op == 2:
            return f["fmi2ExitInitializationMode"](c)
        if op == 3:
            return f["fmi2Terminate"](c) if r.random() < 0.3 else f["fmi2Reset"](c)
        if op in (4, 5):
            kind = ("Real",) if op == 4 else r.choice([("Integer", "Enumeration"), ("Boolean",)])
            vrs = self.vr_list(kind)
            arr = (ctypes.c_uint * len(vrs))(*vrs)
            if kind == ("Real",):
                vals = (ctypes.c_double * len(vrs))(*[r.choice(VALUES) for _ in vrs])
                return f["fmi2SetReal"](c, arr, len(vrs), vals)
            vals = (ctypes.c_int * len(vrs))(*[r.choice([0, 1, 2, 3, 4, -7, 2**31 - 1]) for _ in vrs])
            name = "fmi2SetInteger" if kind[0] == "Integer" else "fmi2SetBoolean"
            return f[name](c, arr, len(vrs), vals)
        if op == 6:
            kind = r.choice(list(self.vrs))
            vrs = self.vr_list(kind)
            arr = (ctypes.c_uint * len(vrs))(*vrs)
            if kind == ("Real",):
                return f["fmi2GetReal"](c, arr, len(vrs), (ctypes.c_double * max(1, len(vrs)))())
            name = "fmi2GetInteger" if kind[0] == "Integer" else "fmi2GetBoolean"
            return f[name](c, arr, len(vrs), (ctypes.c_int * max(1, len(vrs)))())
        if op in (7, 8, 9):
            t = self.time() if r.random() < 0.8 else r.choice([-1.0, 1e9, math.nan])
            h = r.choice([1e-3, 1e-3, 2e-2, 0.3, 1e-9, 0.0, -1e-3, 1e6, math.nan, math.inf])
            return f["fmi2DoStep"](c, t, h, 1)
        if op == 10:
            s = ctypes.c_void_p()
            status = f["fmi2GetFMUstate"](c, ctypes.byref(s))
            if status == OK:
                self.states.append(s)
            return status
        if op == 11:
            if not self.states:
                return f["fmi2SetFMUstate"](c, None)
            return f["fmi2SetFMUstate"](c, r.choice(self.states))
        if op == 12:
            if not self.states:
                return f["fmi2CancelStep"](c)
            s = self.states.pop(r.randrange(len(self.states)))
            return f["fmi2FreeFMUstate"](c, ctypes.byref(s))
        # Serialize a state, maybe corrupt it, deserialize.
        if not self.states:
            return f["fmi2CancelStep"](c)
        s, n = r.choice(self.states), ctypes.c_size_t()
        status = f["fmi2SerializedFMUstateSize"](c, s, ctypes.byref(n))
        if status != OK:
            return status
        buf = ctypes.create_string_buffer(n.value)
        f["fmi2SerializeFMUstate"](c, s, buf, n.value)
        data = bytearray(buf.raw)
        if r.random() < 0.5 and data:
            data[r.randrange(len(data))] ^= 1 << r.randrange(8)
        if r.random() < 0.2:
            data = data[: r.randrange(len(data) + 1)]
        out = ctypes.c_void_p()
        status = f["fmi2DeSerializeFMUstate"](c, bytes(data), len(data), ctypes.byref(out))
        if status == OK:
            self.states.append(out)
        return status

    def clean_run(self):
        """After fmi2Reset, a plain run from the start values works."""
        f, c = self.f, self.c
        assert f["fmi2Reset"](c) == OK
        assert f["fmi2SetupExperiment"](c, 0, 0.0, 0.0, 0, 0.0) == OK
        assert f["fmi2EnterInitializationMode"](c) == OK
        assert f["fmi2ExitInitializationMode"](c) == OK
        for k in range(20):
            assert f["fmi2DoStep"](c, k * 1e-3, 1e-3, 1) == OK
        vrs = self.u.output_vrs()
        out = (ctypes.c_double * len(vrs))()
        assert f["fmi2GetReal"](c, (ctypes.c_uint * len(vrs))(*vrs), len(vrs), out) == OK
        assert all(math.isfinite(x) for x in out)

    def close(self):
        for s in self.states:
            self.f["fmi2FreeFMUstate"](self.c, ctypes.byref(s))
        self.fmu.freeInstance()


@pytest.mark.parametrize("case", FMI_FMUS, ids=lambda c: c.id)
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
