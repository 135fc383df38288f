"""The few C functions a co-simulation loop calls at every step, taken
straight from an FMU instance that fmpy loaded (FMU2Slave or FMU3Slave),
without fmpy's per-call Python: Float64/Real get and set at raw addresses
(so a loop reads outputs into, and sets inputs from, a preallocated numpy
array in place), the Boolean get, and doStep. Each returns the FMI status
(0 OK, 1 warning, 2 discard, 3 error, 4 fatal); an FMI 3.0 step that asks
for an event, termination or an early return counts as an error (3).
"""
from __future__ import annotations

import ctypes
import functools
from ctypes import c_bool, c_double, c_int, c_size_t, c_void_p

import numpy as np


def _function(dll, name, *argtypes):
    """`name` of the loaded library with void-pointer arguments (addresses as ints)."""
    address = ctypes.cast(getattr(dll, name), c_void_p).value
    return ctypes.CFUNCTYPE(c_int, *argtypes)(address)


def address(array: np.ndarray, index: int = 0) -> int:
    """The address of element `index` of a C-contiguous numpy array."""
    assert array.flags.c_contiguous
    return array.ctypes.data + index * array.itemsize


def value_references(vrs) -> np.ndarray:
    """Value references as the C array the functions take."""
    return np.ascontiguousarray(vrs, dtype=np.uint32)


class Direct:
    """get_real(vr, n, values), set_real(vr, n, values), get_boolean(vr, n,
    values) (addresses; Booleans as `boolean_dtype`: FMI 2.0 C ints, FMI 3.0
    bytes) and step(t, h, 1) (the 1: no FMU state will be set back) of one
    instance."""

    def __init__(self, slave):
        dll = slave.dll
        comp = slave.component.value if hasattr(slave.component, "value") else slave.component
        self.fmi3 = type(slave).__name__.startswith("FMU3")
        p, n = c_void_p, c_size_t
        if not self.fmi3:
            self.get_real = functools.partial(_function(dll, "fmi2GetReal", p, p, n, p), comp)
            self.set_real = functools.partial(_function(dll, "fmi2SetReal", p, p, n, p), comp)
            self.get_boolean = functools.partial(_function(dll, "fmi2GetBoolean", p, p, n, p), comp)
            self.step = functools.partial(_function(dll, "fmi2DoStep", p, c_double, c_double, c_int), comp)
            self.boolean_dtype = np.intc
            return
        get = _function(dll, "fmi3GetFloat64", p, p, n, p, n)
        set_ = _function(dll, "fmi3SetFloat64", p, p, n, p, n)
        get_b = _function(dll, "fmi3GetBoolean", p, p, n, p, n)
        do_step = _function(dll, "fmi3DoStep", p, c_double, c_double, c_bool, p, p, p, p)
        flags = (c_bool * 3)()
        last = c_double()
        at = [ctypes.addressof(flags) + i for i in range(3)] + [ctypes.addressof(last)]
        self.get_real = lambda vr, k, values: get(comp, vr, k, values, k)
        self.set_real = lambda vr, k, values: set_(comp, vr, k, values, k)
        self.get_boolean = lambda vr, k, values: get_b(comp, vr, k, values, k)

        def step(t, h, no_set_state):
            status = do_step(comp, t, h, no_set_state, *at)
            return 3 if (flags[0] or flags[1] or flags[2]) else status

        self.step = step
        self.boolean_dtype = np.bool_
