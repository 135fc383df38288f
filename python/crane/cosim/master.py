"""The one co-simulation master of the closed loop (used by the demo and the
tests): CranePlant and CraneController connected by one connection list,
stepped with a fixed communication step in Jacobi order — read all outputs
at t, set all inputs, step all FMUs from t to t + h — through fmpy, or the
same system through libcosimpy.

External inputs (the reference xr) are functions of time evaluated by the
master at each communication point; parameter events (e.g. a load change,
the plant's tunable M2) are set at the communication point where they fall.

Start values and events take Enumeration values by name (`{"model":
"nonlinear"}`, `{"mode": "lqg"}`) or by index.

Both FMI versions: `closed_loop(..., fmi_version=3)` takes the FMI 3.0 FMUs
of the same models (target/fmu/fmi3/, the same binaries), which run_fmpy
drives through fmpy's FMU3Slave with the same calls in the same order.

Results: a numpy structured array with `time` and one field per recorded
signal, named "<fmu>.<variable>"; `write_csv` writes it with that header.
By default the signals of the loop are recorded (the connections and the
external inputs); `record=[...]` names others, `record="all"` takes every
input and output of both FMUs. Where all recorded signals and the loop's
are scalar Reals, the steps run in C (crane.cosim.jacobi, about the models' own
cost); otherwise (record="all": Booleans and Integers) through fmpy's
calls, tens of times slower.
"""
from __future__ import annotations

import ctypes
import functools
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from crane import paths
from crane._extras import need

# The closed loop of the report (Fig. 12): measurements to the controller,
# the valve command back to the plant.
CONNECTIONS = [
    ("plant.xp", "controller.xp"),
    ("plant.pLe", "controller.pLe"),
    ("plant.aL", "controller.aL"),
    ("controller.u", "plant.u"),
]


class reference_steps:
    """xr(t): a staircase, level k from t = k*period (the last one holds);
    `sample(times)` gives it at a whole array of times at once, equal to
    calling it at each."""

    def __init__(self, levels=(0.5, 0.3, 0.5, 0.3, 0.5, 0.3), period=10.0):
        self.levels, self.period = tuple(levels), period

    def __call__(self, t):
        return self.levels[min(int((t + 1e-9) // self.period), len(self.levels) - 1)]

    def sample(self, times):
        k = np.minimum(((np.asarray(times) + 1e-9) // self.period).astype(int), len(self.levels) - 1)
        return np.asarray(self.levels, dtype=float)[k]


def sample(fn, times) -> np.ndarray:
    """An external input's values at `times`: at once where it offers
    `sample`, else one call per time."""
    if hasattr(fn, "sample"):
        return np.asarray(fn.sample(times), dtype=float)
    return np.array([fn(t) for t in times], dtype=float)


@dataclass
class System:
    """FMUs by name with their start values, the connections between them,
    external inputs as time functions and parameter events."""

    fmus: dict  # name -> (path, {variable: start value})
    connections: list = field(default_factory=lambda: list(CONNECTIONS))
    inputs: dict = field(default_factory=dict)  # "fmu.var" -> f(t)
    events: list = field(default_factory=list)  # (t, "fmu.var", value)
    record: list | str | None = None  # "fmu.var" names; None: the loop's signals; "all"


def closed_loop(plant_start=None, controller_start=None, xr: Callable | None = None, events=(), record=None,
                fmi_version=2, fmu_dir=None):
    """The crane's closed loop: plant and controller with the given start
    values, as FMI 2.0 or (fmi_version=3) FMI 3.0 FMUs from `fmu_dir`
    (crane.paths.fmu_dir)."""
    suffix, d = {2: "", 3: "3"}[fmi_version], paths.fmu_dir(fmu_dir)
    plant, controller = (d / paths.FMUS[f"{n}_FMU{suffix}"] for n in ("PLANT", "CONTROLLER"))
    return System(
        fmus={
            "plant": (plant, dict(plant_start or {})),
            "controller": (controller, dict(controller_start or {})),
        },
        inputs={"controller.xr": xr or reference_steps()},
        events=list(events),
        record=record,
    )


def enumeration_index(variable, value):
    """An Enumeration's value by item name or by index (1-based, as in FMI)."""
    if not isinstance(value, str):
        return int(value)
    items = [item.name for item in variable.declaredType.items]
    if value not in items:
        raise ValueError(f"{variable.name} = {value!r}: not one of {', '.join(items)}")
    return items.index(value) + 1


def _split(name):
    fmu, var = name.split(".", 1)
    return fmu, var


def _variables(path):
    """(model description, variables by name) of an FMU, read once per
    version of the file."""
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(paths.missing(p))
    return _read_variables(str(p), p.stat().st_mtime_ns)


@functools.lru_cache(maxsize=32)
def _read_variables(path, _mtime):
    from fmpy import read_model_description

    md = read_model_description(path)
    return md, {v.name: v for v in md.modelVariables}


def _record_list(system, variables):
    if system.record is None:
        loop = [s for c in system.connections for s in c] + list(system.inputs)
        return list(dict.fromkeys(loop))
    if system.record != "all":
        return list(system.record)
    names = []
    for fmu, vs in variables.items():
        for v in vs.values():
            if v.causality in ("output", "input") and v.type in (
                    "Real", "Integer", "Boolean", "Enumeration", "Float64", "Int32"):
                n = _size(v)
                names.extend([f"{fmu}.{v.name}"] if n == 1 else [f"{fmu}.{v.name}[{i}]" for i in range(n)])
    return names


def _size(v):
    """The number of values of variable `v`: an FMI 3.0 array's elements (row-major), else 1."""
    return int(np.prod([int(d.start) for d in v.dimensions])) if getattr(v, "dimensions", None) else 1


def _element(name):
    """("Kbar", 4) for the element name "Kbar[4]" of an FMI 3.0 array, (name, None) for a scalar."""
    if name.endswith("]") and "[" in name:
        base, i = name[:-1].split("[", 1)
        return base, int(i)
    return name, None


def _dtype(record):
    return np.dtype([("time", "f8")] + [(n, "f8") for n in record])


def write_csv(result: np.ndarray, path: Path):
    """CSV with a header line of the field names."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = result.dtype.names
    data = np.column_stack([result[n] for n in names])
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.10g")


def slave_of(path, unzipped, name):
    """fmpy's FMU2Slave or FMU3Slave of the FMU at `path`, extracted in
    `unzipped`: its library loaded and its functions bound (~15 ms, so a
    process running many instances makes it once)."""
    md, _ = _variables(path)
    if md.fmiVersion.startswith("3"):
        from fmpy.fmi3 import FMU3Slave as Slave
    else:
        from fmpy.fmi2 import FMU2Slave as Slave
    return Slave(guid=md.instantiationToken if md.fmiVersion.startswith("3") else md.guid,
                 unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)


class _Fmpy:
    """One FMU through fmpy (FMU2Slave, or FMU3Slave for an FMI 3.0 FMU),
    with batched get/set by type."""

    def __init__(self, name, path, start, t0, stop, workdir, unzipped=None, slave=None):
        """`unzipped`: the FMU already extracted there (else into workdir/name);
        `slave`: an fmpy slave of it to instantiate again (`slave_of`)."""
        from fmpy import extract

        self.md, self.vars = _variables(path)
        self.v3 = self.md.fmiVersion.startswith("3")
        self.fmu = slave or slave_of(path, unzipped or extract(str(path), unzipdir=str(Path(workdir) / name)), name)
        self.owns_library = slave is None
        self.fmu.instantiate()
        self.functions = self._functions()
        self._initialize(start, t0)
        self.step = self._stepper()

    def _initialize(self, start, t0):
        """Set up the experiment from t0 with the start values `start` and
        initialize; a refused start value frees the instance."""
        try:
            if self.v3:
                self.fmu.enterInitializationMode(startTime=t0)
            else:
                self.fmu.setupExperiment(startTime=t0)
                self.fmu.enterInitializationMode()
            for k, v in start.items():
                self.set(k, v)
            self.fmu.exitInitializationMode()
        except BaseException:
            self._free()
            raise

    def restart(self, start, t0):
        """The same instance, terminated, from the start again (fmi2Reset,
        fmi3Reset) with the start values `start`: what a new instance would
        give, without instantiating one. A refused start value frees the
        instance, as in __init__."""
        try:
            self.fmu.reset()
        except BaseException:
            self._free()
            raise
        self._initialize(start, t0)

    def _functions(self):
        """Per type of the get/set functions: (value type, conversion, get, set)."""
        f = self.fmu
        if self.v3:
            from fmpy.fmi3 import fmi3Boolean, fmi3Float64, fmi3Int32, fmi3Int64

            return {
                "Float64": (fmi3Float64, float, f.fmi3GetFloat64, f.fmi3SetFloat64),
                "Int32": (fmi3Int32, int, f.fmi3GetInt32, f.fmi3SetInt32),
                "Int64": (fmi3Int64, int, f.fmi3GetInt64, f.fmi3SetInt64),
                "Boolean": (fmi3Boolean, bool, f.fmi3GetBoolean, f.fmi3SetBoolean),
            }
        from fmpy.fmi2 import fmi2Boolean, fmi2Integer, fmi2Real

        return {
            "Real": (fmi2Real, float, f.fmi2GetReal, f.fmi2SetReal),
            "Integer": (fmi2Integer, int, f.fmi2GetInteger, f.fmi2SetInteger),
            "Boolean": (fmi2Boolean, bool, f.fmi2GetBoolean, f.fmi2SetBoolean),
        }

    def kind(self, var):
        """The type of the functions that get and set `var`: an Enumeration
        goes through Integer (FMI 2.0) or Int64 (FMI 3.0)."""
        t = self.vars[_element(var)[0]].type
        return ("Int64" if self.v3 else "Integer") if t == "Enumeration" else t

    def _call(self, fn, vr, buf, n, n_values=None):
        """fn(instance, vr, n, buf) (FMI 3.0: and nValues, n unless arrays are among the vr)."""
        if self.v3:
            return fn(self.fmu.component, vr, n, buf, n if n_values is None else n_values)
        return fn(self.fmu.component, vr, n, buf)

    def _vrs(self, names):
        from fmpy.fmi2 import fmi2ValueReference  # unsigned int, as fmi3ValueReference

        return (fmi2ValueReference * len(names))(*[self.vars[n].valueReference for n in names])

    def set(self, var, value):
        v = self.vars[var]
        if v.type == "Enumeration":
            value = enumeration_index(v, value)
        ctype, convert, _, setter = self.functions[self.kind(var)]
        self._call(setter, self._vrs([var]), (ctype * 1)(convert(value)), 1)

    def reader(self, names):
        """A function returning the values of `names` (batched per type; an
        FMI 3.0 array element `name[i]` read with its whole array)."""
        groups = {}
        for i, n in enumerate(names):
            groups.setdefault(self.kind(n), []).append((i, n))
        calls = []
        for kind, items in groups.items():
            variables = list(dict.fromkeys(_element(n)[0] for _, n in items))
            offset = np.cumsum([0] + [_size(self.vars[v]) for v in variables])
            at = {v: o for v, o in zip(variables, offset)}
            idx = np.array([i for i, _ in items])
            pos = np.array([at[b] + (k or 0) for b, k in (_element(n) for _, n in items)])
            ctype, _, getter, _ = self.functions[kind]
            calls.append((getter, idx, pos, self._vrs(variables), (ctype * int(offset[-1]))(),
                          len(variables), int(offset[-1])))
        out = np.empty(len(names))
        call = self._call

        def read():
            for f, idx, pos, vr, buf, n, n_values in calls:
                call(f, vr, buf, n, n_values)
                out[idx] = np.asarray(buf[:])[pos]
            return out

        return read

    def writer(self, names):
        """A function setting the Real (Float64) inputs `names` from a sequence."""
        real = "Float64" if self.v3 else "Real"
        assert all(self.kind(n) == real for n in names), names
        ctype, _, _, setter = self.functions[real]
        vr, buf, n, call = self._vrs(names), (ctype * len(names))(), len(names), self._call

        def write(values):
            buf[:] = list(values)
            call(setter, vr, buf, n)

        return write

    def _stepper(self):
        """A function doing one step from t by h (an error status raises)."""
        comp, name = self.fmu.component, self.fmu.instanceName
        if self.v3:
            from ctypes import byref

            from fmpy.fmi3 import fmi3Boolean, fmi3Float64

            flags = [fmi3Boolean() for _ in range(3)]
            last = fmi3Float64()
            refs = [byref(b) for b in flags] + [byref(last)]
            do_step = self.fmu.fmi3DoStep

            def step(t, h):
                status = do_step(comp, t, h, fmi3Boolean(True), *refs)
                if status > 1 or any(b.value for b in flags):
                    raise RuntimeError(f"{name}: fmi3DoStep at t = {t} returned {status}, flags {flags}")
        else:
            do_step = self.fmu.fmi2DoStep

            def step(t, h):
                status = do_step(comp, t, h, 1)
                if status > 1:
                    raise RuntimeError(f"{name}: fmi2DoStep at t = {t} returned {status}")

        return step

    def _free(self):
        """Free the instance; unload the library too unless the slave is
        someone else's, who will instantiate it again (fmpy's freeInstance
        unloads it)."""
        if self.owns_library:
            self.fmu.freeInstance()
        else:
            (self.fmu.fmi3FreeInstance if self.v3 else self.fmu.fmi2FreeInstance)(self.fmu.component)

    def close(self):
        self.fmu.terminate()
        self._free()


def run_fmpy(system: System, stop_time: float, step: float = 1e-3, start_time: float = 0.0) -> np.ndarray:
    """The closed loop through fmpy, Jacobi order, fixed step. Where every
    signal of the loop and every recorded one is a scalar Real (the loop's
    signals, the default), the loop calls the FMUs' C functions directly
    and they read into and set from one preallocated array (`_Direct`);
    otherwise (record="all", Booleans, FMI 3.0 array elements) each step
    goes through fmpy's calls. Both give the same rows."""
    workdir = tempfile.mkdtemp(prefix="crane-master-")
    fmus = {}
    try:
        for name, (path, start) in system.fmus.items():
            fmus[name] = _Fmpy(name, path, start, start_time, stop_time, workdir)
        record = _record_list(system, {n: f.vars for n, f in fmus.items()})
        n_steps = int(round((stop_time - start_time) / step))
        direct = _Direct.of(system, fmus, record)
        if direct is not None:
            return direct.run(start_time, step, n_steps)
        return _run_calls(system, fmus, record, start_time, step, n_steps)
    finally:
        for f in fmus.values():
            f.close()
        shutil.rmtree(workdir, ignore_errors=True)


class _Direct:
    """The Jacobi loop as rows of one preallocated array (crane.cosim.jacobi: in
    C where a compiler is at hand): a row per communication point holds each
    FMU's inputs as one block (the external inputs, sampled beforehand,
    then the connections' values, grouped by source FMU) and the other
    recorded outputs; each source FMU reads its connected outputs straight
    into the blocks they feed, each FMU is set from its block in one call.
    At a point with parameter events the row is split: gets, the events
    (through fmpy), sets and steps."""

    def __init__(self, system, fmus, record, columns, width, gets, sets):
        from crane.cosim.jacobi import Instance, Loop

        self.system, self.fmus, self.record, self.columns, self.width = system, fmus, record, columns, width
        instances = [Instance(f.fmu) for f in fmus.values()]
        self.full = Loop(instances, gets, sets)
        self.reads, self.writes = Loop(instances, gets, []), Loop(instances, [], sets)

    @classmethod
    def of(cls, system, fmus, record):
        """The loop for this system, or None where it cannot take it."""
        from crane.cosim.jacobi import Call

        def real(name):
            f, v = _split(name)
            return f in fmus and v in fmus[f].vars and _size(fmus[f].vars[v]) == 1 and \
                fmus[f].kind(v) == ("Float64" if fmus[f].v3 else "Real")

        names = [s for c in system.connections for s in c] + list(system.inputs) + list(record)
        sources = [src for src, _ in system.connections]
        if not all(real(n) for n in names) or len(set(sources)) != len(sources):
            return None
        columns = {}  # signal -> column; a connection's source shares its target's
        blocks = {}  # target FMU -> [(source FMU or None, [target variable])]
        for dst in system.inputs:
            f, v = _split(dst)
            blocks.setdefault(f, [(None, [])])[0][1].append(v)
        for src, dst in system.connections:
            (sf, _), (df, dv) = _split(src), _split(dst)
            groups = blocks.setdefault(df, [(None, [])])
            group = next((g for g in groups if g[0] == sf), None)
            if group is None:
                groups.append(group := (sf, []))
            group[1].append(dv)
        sets, pending, width = [], [], 0
        for df, groups in blocks.items():
            first = width
            for sf, variables in groups:
                src_of = {_split(d)[1]: s for s, d in system.connections
                          if _split(d)[0] == df and _split(s)[0] == sf}
                if sf is not None:
                    pending.append((sf, [_split(src_of[v])[1] for v in variables], width))
                for v in variables:
                    columns[f"{df}.{v}"] = width
                    if sf is not None:
                        columns[src_of[v]] = width
                    width += 1
            sets.append((df, [v for _, vs in groups for v in vs], first))
        for r in record:
            if r not in columns:
                f, v = _split(r)
                pending.append((f, [v], width))
                columns[r] = width
                width += 1
        # Reads of one FMU into consecutive columns: one get.
        merged = []
        for f, variables, col in pending:
            if merged and merged[-1][0] == f and merged[-1][2] + len(merged[-1][1]) == col:
                merged[-1][1].extend(variables)
            else:
                merged.append((f, list(variables), col))
        index = {n: i for i, n in enumerate(fmus)}

        def call(f, variables, col):
            return Call(index[f], [fmus[f].vars[v].valueReference for v in variables], col)

        return cls(system, fmus, record, columns, width, [call(*g) for g in merged],
                   [call(*c) for c in sets if c[1]])

    def run(self, start_time, step, n_steps):
        times = start_time + np.arange(n_steps + 1) * step
        rec = np.zeros((n_steps + 1, self.width))
        for dst, fn in self.system.inputs.items():
            rec[:, self.columns[dst]] = sample(fn, times)
        events = sorted(self.system.events, key=lambda e: e[0])
        # Each event at the first point at or after its time (half a step's tolerance).
        at = [int(np.searchsorted(times + 0.5 * step, te)) for te, _, _ in events]
        args = (n_steps, start_time, step)
        k = 0
        for ke in sorted(set(a for a in at if a <= n_steps)):
            self.full.rows(rec, k, ke, *args)
            self.reads.rows(rec, ke, ke + 1, ke, start_time, step)  # gets only: no step
            for (_, name, value), a in zip(events, at):
                if a == ke:
                    f, v = _split(name)
                    self.fmus[f].set(v, value)
            self.writes.rows(rec, ke, ke + 1, *args)
            k = ke + 1
        self.full.rows(rec, k, n_steps + 1, *args)
        out = np.zeros(n_steps + 1, dtype=_dtype(self.record))
        out["time"] = times
        for r in self.record:
            out[r] = rec[:, self.columns[r]]
        return out


def _run_calls(system, fmus, record, start_time, step, n_steps) -> np.ndarray:
    """The Jacobi loop through fmpy's calls, for any system."""
    # What each FMU must give at every point: connection sources and recorded signals.
    wanted = {n: [] for n in fmus}
    for src, _ in system.connections:
        wanted[_split(src)[0]].append(_split(src)[1])
    for r in record:
        f, v = _split(r)
        if v not in wanted[f]:
            wanted[f].append(v)
    readers = {n: fmus[n].reader(vs) for n, vs in wanted.items()}
    where = {f"{n}.{v}": (n, i) for n, vs in wanted.items() for i, v in enumerate(vs)}
    # Inputs per FMU: connections and external inputs, set in one call.
    targets = {n: [] for n in fmus}
    sources = {n: [] for n in fmus}
    for src, dst in system.connections:
        targets[_split(dst)[0]].append(_split(dst)[1])
        sources[_split(dst)[0]].append(where[src])
    for dst, fn in system.inputs.items():
        targets[_split(dst)[0]].append(_split(dst)[1])
        sources[_split(dst)[0]].append(fn)
    writers = {n: fmus[n].writer(vs) for n, vs in targets.items() if vs}
    events = sorted(system.events, key=lambda e: e[0])

    out = np.zeros(n_steps + 1, dtype=_dtype(record))
    rec_where = [where[r] for r in record]
    inputs_of = {r: (n, v) for r in record for n, v in [_split(r)] if v in targets[n]}
    order = list(fmus)
    for k in range(n_steps + 1):
        t = start_time + k * step
        values = {n: readers[n]() for n in order}
        while events and events[0][0] <= t + 0.5 * step:
            _, name, value = events.pop(0)
            f, v = _split(name)
            fmus[f].set(v, value)
        set_now = {}
        for n, w in writers.items():
            vals = [values[s[0]][s[1]] if isinstance(s, tuple) else s(t) for s in sources[n]]
            set_now[n] = vals
            w(vals)
        row = out[k]
        row["time"] = t
        for r, (n, i) in zip(record, rec_where):
            row[r] = values[n][i]
        for r, (n, v) in inputs_of.items():
            row[r] = set_now[n][targets[n].index(v)]
        if k == n_steps:
            break
        for n in order:
            fmus[n].step(t, step)
    return out


def run_libcosim(system: System, stop_time: float, step: float = 1e-3, start_time: float = 0.0) -> np.ndarray:
    """The same system through libcosimpy (fixed-step algorithm, times in ns).
    External inputs and events go through an override manipulator, set
    before each step from the master's time functions. Rows as in run_fmpy;
    the inputs recorded are the values set for the step starting at t."""
    need("libcosimpy")
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    assert start_time == 0.0, "libcosim runs start at 0"
    log_output_level(CosimLogLevel.ERROR)
    ns = int(round(step * 1e9))
    ex = CosimExecution.from_step_size(step_size=ns)
    index, variables = {}, {}
    for name, (path, start) in system.fmus.items():
        index[name] = ex.add_local_slave(CosimLocalSlave(fmu_path=str(path), instance_name=name))
        _, variables[name] = _variables(path)
        for k, v in start.items():
            var = variables[name][k]
            if var.type == "Enumeration":
                # libcosim ignores Enumeration variables; the FMUs give each
                # one an Integer alias <name>_code for such importers.
                if k + "_code" not in variables[name]:
                    raise ValueError(f"libcosim cannot set the Enumeration {name}.{k}")
                v = enumeration_index(var, v)
                var = variables[name][k + "_code"]
            if var.type == "Real":
                ok = ex.real_initial_value(index[name], var.valueReference, float(v))
            elif var.type == "Integer":
                ok = ex.integer_initial_value(index[name], var.valueReference, int(v))
            else:
                ok = ex.boolean_initial_value(index[name], var.valueReference, bool(v))
            if not ok:
                raise ValueError(f"libcosim refused the start value {name}.{var.name} = {v}")
    for src, dst in system.connections:
        (sf, sv), (df, dv) = _split(src), _split(dst)
        ex.connect_real_variables(
            index[sf], variables[sf][sv].valueReference, index[df], variables[df][dv].valueReference
        )
    manipulator = CosimManipulator.create_override()
    ex.add_manipulator(manipulator=manipulator)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer=observer)
    record = _record_list(system, variables)
    conn_src = {dst: src for src, dst in system.connections}
    getters = []
    for r in record:
        f, v = _split(r)
        var = variables[f][v]
        if r in system.inputs:
            getters.append(("ext", r))
        elif r in conn_src:
            getters.append(("conn", conn_src[r]))
        else:
            getters.append(("obs", (index[f], var.valueReference, var.type)))
    # Group observer reads per slave and type.
    groups = {}
    for j, (kind, what) in enumerate(getters):
        if kind == "obs":
            s, vr, typ = what
            groups.setdefault((s, "Real" if typ == "Real" else ("Boolean" if typ == "Boolean" else "Integer")), []).append((j, vr))
    for src in conn_src.values():
        f, v = _split(src)
        groups.setdefault((index[f], "Real"), [])
    events = sorted(system.events, key=lambda e: e[0])
    n_steps = int(round(stop_time / step))
    out = np.zeros(n_steps + 1, dtype=_dtype(record))
    ext = {dst: (index[_split(dst)[0]], variables[_split(dst)[0]][_split(dst)[1]].valueReference)
           for dst in system.inputs}

    def observe(k, t, ext_now):
        row = out[k]
        row["time"] = t
        for (s, typ), items in groups.items():
            if not items:
                continue
            vrs = [vr for _, vr in items]
            if typ == "Real":
                vals = observer.last_real_values(slave_index=s, variable_references=vrs)
            elif typ == "Integer":
                vals = observer.last_integer_values(slave_index=s, variable_references=vrs)
            else:
                vals = observer.last_boolean_values(slave_index=s, variable_references=vrs)
            for (j, _), val in zip(items, vals):
                row[record[j]] = float(val)
        for j, (kind, what) in enumerate(getters):
            if kind == "ext":
                row[record[j]] = ext_now[what]
            elif kind == "conn":
                f, v = _split(what)
                var = variables[f][v]
                row[record[j]] = observer.last_real_values(slave_index=index[f], variable_references=[var.valueReference])[0]

    for k in range(n_steps + 1):
        t = k * step
        ext_now = {dst: fn(t) for dst, fn in system.inputs.items()}
        if k > 0:
            observe(k, t, ext_now)
        if k == n_steps:
            break
        while events and events[0][0] <= t + 0.5 * step:
            _, name, value = events.pop(0)
            f, v = _split(name)
            manipulator.slave_real_values(index[f], [variables[f][v].valueReference], [float(value)])
        for dst, value in ext_now.items():
            s, vr = ext[dst]
            manipulator.slave_real_values(s, [vr], [float(value)])
        ex.step()
    out[0] = np.nan
    out[0]["time"] = 0.0
    return out
