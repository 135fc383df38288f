"""The per-step part of a fixed-step co-simulation loop over FMU instances
that fmpy loaded (FMU2Slave or FMU3Slave), without fmpy's per-call Python:
each communication point k is one row of a preallocated array; the gets
write outputs into its columns, the sets take inputs from its columns,
then every FMU steps from t0 + k h by h (not after the last point).

The rows run in C (jacobi.c, built with the C compiler on first use into
the user's cache folder), calling the FMUs' functions through their
addresses; where there is no C compiler, the same calls are made from
Python through ctypes (`Loop.python_rows`), row for row alike. An FMI 3.0
step that asks for an event, termination or an early return counts as an
error (status 3).
"""
from __future__ import annotations

import ctypes
import functools
import hashlib
import os
import shutil
import subprocess
import tempfile
from ctypes import c_bool, c_double, c_int, c_long, c_size_t, c_void_p
from dataclasses import dataclass
from pathlib import Path

import numpy as np

SOURCE = Path(__file__).with_name("jacobi.c")


class _Fmu(ctypes.Structure):
    _fields_ = [("instance", c_void_p), ("fmi3", c_int), ("get_real", c_void_p), ("set_real", c_void_p),
                ("get_boolean", c_void_p), ("do_step", c_void_p)]


class _Call(ctypes.Structure):
    _fields_ = [("fmu", c_int), ("boolean", c_int), ("vr", c_void_p), ("n", c_size_t), ("column", c_size_t)]


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "crane-fmu"


@functools.lru_cache(maxsize=None)
def native():
    """jacobi.c as a loaded library (built once per version of the source),
    or None without a C compiler."""
    source = SOURCE.read_bytes()
    lib = _cache_dir() / f"jacobi-{hashlib.sha256(source).hexdigest()[:16]}.so"
    if not lib.is_file():
        cc = shutil.which(os.environ.get("CC", "cc")) or shutil.which("gcc")
        if cc is None or os.name == "nt":
            return None
        lib.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(dir=lib.parent) as tmp:
            out = Path(tmp) / lib.name
            # No contraction to fused multiply-adds: t0 + k h as Python computes it.
            run = subprocess.run([cc, "-O2", "-ffp-contract=off", "-shared", "-fPIC", "-o", str(out), str(SOURCE)],
                                 capture_output=True, text=True)
            if run.returncode != 0:
                return None
            os.replace(out, lib)
    so = ctypes.CDLL(str(lib))
    so.jacobi_rows.restype = c_long
    so.jacobi_rows.argtypes = [c_void_p, c_int, c_void_p, c_int, c_void_p, c_int, c_void_p, c_size_t,
                               c_long, c_long, c_long, c_double, c_double, ctypes.POINTER(c_int)]
    return so


def _function(dll, name, *argtypes):
    """(address, ctypes function taking addresses as ints) of `name`."""
    addr = ctypes.cast(getattr(dll, name), c_void_p).value
    return addr, ctypes.CFUNCTYPE(c_int, *argtypes)(addr)


class Instance:
    """The functions of one fmpy slave's instance that a loop calls."""

    def __init__(self, slave):
        comp = slave.component
        self.instance = comp.value if hasattr(comp, "value") else comp
        self.fmi3 = type(slave).__name__.startswith("FMU3")
        p, n, v = c_void_p, c_size_t, ("fmi3" if self.fmi3 else "fmi2")
        tail = (n,) if self.fmi3 else ()
        names = {"get_real": "GetFloat64" if self.fmi3 else "GetReal",
                 "set_real": "SetFloat64" if self.fmi3 else "SetReal", "get_boolean": "GetBoolean"}
        self.functions = {key: _function(slave.dll, v + name, p, p, n, p, *tail) for key, name in names.items()}
        step_args = (p, c_double, c_double, c_bool, p, p, p, p) if self.fmi3 else (p, c_double, c_double, c_int)
        self.functions["do_step"] = _function(slave.dll, v + "DoStep", *step_args)

    def struct(self) -> _Fmu:
        return _Fmu(self.instance, self.fmi3, *(self.functions[k][0] for k in
                                                ("get_real", "set_real", "get_boolean", "do_step")))


@dataclass
class Call:
    """A get or set of instance `fmu` (an index): value references `vr`
    to or from columns column, column + 1, ... (a get of Booleans stores 0/1)."""

    fmu: int
    vr: list
    column: int
    boolean: bool = False


class Loop:
    """Rows of a Jacobi loop over `instances` (crane.cosim.jacobi.Instance)."""

    def __init__(self, instances: list, gets: list, sets: list):
        self.instances, self.gets, self.sets = instances, gets, sets
        self._vrs = [np.ascontiguousarray(c.vr, dtype=np.uint32) for c in gets + sets]
        structs = [_Call(c.fmu, c.boolean, v.ctypes.data, len(c.vr), c.column) for c, v in zip(gets + sets, self._vrs)]
        self._fmus = (_Fmu * len(instances))(*[i.struct() for i in instances])
        self._gets = (_Call * max(len(gets), 1))(*structs[:len(gets)])
        self._sets = (_Call * max(len(sets), 1))(*structs[len(gets):])

    def rows(self, rec: np.ndarray, k0: int, k1: int, n_steps: int, t0: float, h: float, one_row=False):
        """Rows k0 .. k1 - 1 of `rec` (C-contiguous float64; `one_row`: row 0
        for all); raises on a status > 1 naming the row's time."""
        assert rec.dtype == np.float64 and rec.flags.c_contiguous
        stride = 0 if one_row else rec.shape[1]
        so = native()
        if so is None:
            k, status = self.python_rows(rec, stride, k0, k1, n_steps, t0, h)
        else:
            st = c_int()
            k = so.jacobi_rows(self._fmus, len(self.instances), self._gets, len(self.gets), self._sets,
                               len(self.sets), rec.ctypes.data, stride, k0, k1, n_steps, t0, h, ctypes.byref(st))
            status = st.value
        if status > 1:
            raise RuntimeError(f"a get, set or step at t = {t0 + k * h:g} returned status {status} "
                               "(the FMUs' log says why)")

    def python_rows(self, rec, stride, k0, k1, n_steps, t0, h):
        """What jacobi.c does, through ctypes: (the failed row or k1, its status)."""
        base = rec.ctypes.data
        calls = []
        for c, v, kind in zip(self.gets + self.sets, self._vrs, ["get"] * len(self.gets) + ["set"] * len(self.sets)):
            inst = self.instances[c.fmu]
            key = "set_real" if kind == "set" else ("get_boolean" if c.boolean else "get_real")
            fn = self.instances[c.fmu].functions[key][1]
            calls.append((fn, inst.instance, v.ctypes.data, len(c.vr), 8 * c.column, c.boolean and kind == "get",
                          inst.fmi3))
        steps = [(i.functions["do_step"][1], i.instance, i.fmi3) for i in self.instances]
        flags = (c_bool * 3)()
        last = c_double()
        at = [ctypes.addressof(flags) + i for i in range(3)] + [ctypes.addressof(last)]
        booleans = np.zeros(64, dtype=np.intc)
        for k in range(k0, k1):
            a = base + 8 * k * stride
            status = 0
            for fn, inst, vr, n, off, boolean, fmi3 in calls:
                if boolean:
                    b = booleans.view(np.bool_) if fmi3 else booleans
                    status |= fn(inst, vr, n, b.ctypes.data, n) if fmi3 else fn(inst, vr, n, b.ctypes.data)
                    rec.reshape(-1)[k * stride + off // 8:][:n] = b[:n] != 0
                else:
                    status |= fn(inst, vr, n, a + off, n) if fmi3 else fn(inst, vr, n, a + off)
            if k < n_steps:
                for fn, inst, fmi3 in steps:
                    t = t0 + k * h
                    if fmi3:
                        s = fn(inst, t, h, True, *at)
                        status |= 3 if (flags[0] or flags[1] or flags[2]) else s
                    else:
                        status |= fn(inst, t, h, 1)
            if status > 1:
                return k, status
        return k1, 0
