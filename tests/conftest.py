"""Shared set-up of the pytest suite: the FMUs under test, their extraction,
instances with a log-capturing logger, and small co-simulation helpers.

Run from the repository root:  .venv/bin/python -m pytest tests
"""
import sys
from ctypes import byref, c_void_p
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
# The research code the tests use (research/README.md), by bare module names.
sys.path.insert(0, str(ROOT / "research"))

from crane.paths import CONTROLLER_FMU, CONTROLLER_FMU3, PLANT_FMU, PLANT_FMU3  # noqa: E402

from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException, printLogMessage  # noqa: E402
from fmpy.fmi2 import (  # noqa: E402
    FMU2Slave,
    defaultCallbacks,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi3 import FMU3Slave  # noqa: E402
from fmpy.logging import addLoggerProxy  # noqa: E402

FMI2_ERROR = 3


@dataclass(frozen=True)
class FmuCase:
    """One FMU and what the FMI-generic tests need to drive it."""

    id: str
    path: Path
    # Inputs set before every step, name -> typical magnitude (the generic
    # run drives each as a smooth signal of that size).
    inputs: dict
    # Outputs read after every step.
    outputs: tuple
    # A tunable parameter and a legal new value for it (set during a run).
    tunable: tuple
    # A fixed (non-tunable) parameter and a legal value for it.
    fixed_parameter: tuple
    # A parameter value refused at fmi2SetReal: (name, value).
    bad_parameter: tuple
    extra: dict = field(default_factory=dict)
    # The FMI version of the FMU at `path` (2, or 3 for target/fmu/fmi3/).
    version: int = 2

    @property
    def label(self):
        """The test id: the model, and the FMI version for FMI 3.0."""
        return self.id if self.version == 2 else f"{self.id}-fmi3"


# The FMUs every FMI-generic test runs on. The controller FMU is appended
# here once it exists; it must then pass the same checks.
FMI_FMUS = [
    FmuCase(
        id="CranePlant",
        path=PLANT_FMU,
        inputs={"u": 0.3, "f": 2.0e4},
        outputs=("xp", "pLe", "aL", "xL", "vp", "vL", "p1", "p2", "xv"),
        tunable=("M2", 1.2e5),
        fixed_parameter=("M1", 120.0),
        bad_parameter=("M1", -1.0),
    ),
    FmuCase(
        id="CraneController",
        path=CONTROLLER_FMU,
        inputs={"xr": 0.05, "xp": 0.05, "pLe": 1.0e5, "aL": 0.5},
        outputs=("u", "Kx_hat", "w0_hat", "z0_hat", "Kp1_hat", "Kp2_hat", "lambda_p", "trace_Pp", "K1", "K3"),
        tunable=("wa", 3.0),
        fixed_parameter=("tau_id0", 2.0),
        bad_parameter=("tau_id0", -1.0),
    ),
]

# The same models as FMI 3.0 FMUs (the same binaries inside): the tests that
# are version-independent run on FMI_FMUS + FMI3_FMUS, through `Fmi3Slave`.
FMI3_FMUS = [
    replace(c, path={PLANT_FMU: PLANT_FMU3, CONTROLLER_FMU: CONTROLLER_FMU3}[c.path], version=3)
    for c in FMI_FMUS
]
BOTH_VERSIONS = FMI_FMUS + FMI3_FMUS

for _case in BOTH_VERSIONS:
    if not _case.path.is_file():
        pytest.exit(
            f"{_case.path} is missing: run scripts/build-fmus first "
            "(and scripts/venv for the Python environment)",
            returncode=4,
        )

# ----- logging ---------------------------------------------------------------


class Log:
    """The messages an FMU instance sent to its logger callback."""

    def __init__(self):
        self.messages = []  # (status, category, text)

    def texts(self):
        return [m for _, _, m in self.messages]

    def since(self, n):
        return [m for _, _, m in self.messages[n:]]

    def clear(self):
        self.messages.clear()


# fmpy's logger proxy (a small C library) formats the variadic message and
# calls one Python function kept in a single C global. So all instances share
# one dispatcher that finds the right Log by componentEnvironment; the
# process's other instances (fmpy's default logger, e.g. a campaign's) get
# fmpy's own printing, which the library reads their errors from.
_LOGS = {}


def _dispatch(env, instance_name, status, category, message):
    log = _LOGS.get(env)
    if log is None:
        printLogMessage(env, instance_name, status, category, message)
        return
    text = message.decode("utf-8", "replace") if message else ""
    log.messages.append((status, (category or b"").decode(), text))


_DISPATCH = fmi2CallbackLoggerTYPE(_dispatch)
_CALLBACKS = []  # keep every struct alive for the whole session


def callbacks_for(log: Log):
    """fmi2CallbackFunctions whose logger appends to `log`."""
    key = len(_CALLBACKS) + 1
    _LOGS[key] = log
    cb = fmi2CallbackFunctions()
    cb.logger = _DISPATCH
    cb.allocateMemory = defaultCallbacks.allocateMemory
    cb.freeMemory = defaultCallbacks.freeMemory
    cb.componentEnvironment = c_void_p(key)
    addLoggerProxy(byref(cb))
    _CALLBACKS.append(cb)
    return cb


def log_message_for(log: Log):
    """An fmi3LogMessageCallback (a Python function for fmpy) appending to
    `log`; each instance has its own, as fmpy passes no instance environment."""

    def log_message(env, status, category, message):
        text = message.decode("utf-8", "replace") if message else ""
        log.messages.append((status, (category or b"").decode(), text))

    return log_message


# ----- FMUs and instances ----------------------------------------------------


class Fmi3Slave(FMU3Slave):
    """fmpy's FMU3Slave answering to the FMI 2.0 names that the
    version-independent tests call, each one the FMI 3.0 function that does
    the same: setupExperiment's arguments go to fmi3EnterInitializationMode,
    getReal/setReal are fmi3Get/SetFloat64, doStep checks that the FMU asks
    for no event, termination or early return."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._experiment = {}

    def instantiate(self, callbacks=None, **kwargs):
        super().instantiate(logMessage=callbacks, **kwargs)

    def setupExperiment(self, tolerance=None, startTime=0.0, stopTime=None):
        self._experiment = dict(tolerance=tolerance, startTime=startTime, stopTime=stopTime)

    def enterInitializationMode(self):
        super().enterInitializationMode(**self._experiment)

    def getReal(self, vr):
        return self.getFloat64(vr)

    def setReal(self, vr, values):
        return self.setFloat64(vr, values)

    def doStep(self, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint=True):
        event, terminate, early, _ = super().doStep(
            currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint)
        assert not (event or terminate or early)

    def getFMUstate(self):
        return self.getFMUState()

    def setFMUstate(self, state):
        return self.setFMUState(state)

    def freeFMUstate(self, state):
        return self.freeFMUState(state)

    def serializeFMUstate(self, state):
        return self.serializeFMUState(state)

    def deSerializeFMUstate(self, data):
        return self.deserializeFMUState(data)


class Unpacked:
    """An extracted FMU with its model description."""

    def __init__(self, case: FmuCase, directory: str):
        self.case = case
        self.dir = directory
        self.md = read_model_description(str(case.path))
        self.by_name = {v.name: v for v in self.md.modelVariables}
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def slave(self, name="instance", guid=None, log=None, instantiate=True):
        """An FMU2Slave, or an Fmi3Slave for an FMI 3.0 FMU (instantiated
        unless told otherwise) logging into `log`."""
        v3 = self.case.version == 3
        fmu = (Fmi3Slave if v3 else FMU2Slave)(
            guid=(self.md.instantiationToken if v3 else self.md.guid) if guid is None else guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        fmu.log = Log() if log is None else log
        fmu.cb = (log_message_for if v3 else callbacks_for)(fmu.log)
        if instantiate:
            fmu.instantiate(callbacks=fmu.cb)
        return fmu

    def input_vrs(self):
        return [self.vr[n] for n in self.case.inputs]

    def output_vrs(self):
        return [self.vr[n] for n in self.case.outputs]

    def input_values(self, t):
        """The generic run's inputs at time t: smooth, non-trivial, bounded."""
        return [
            mag * (0.5 + 0.5 * np.sin(3.0 * t + i) + 0.2 * np.sin(17.0 * t))
            for i, mag in enumerate(self.case.inputs.values())
        ]


_UNPACKED = {}


@pytest.fixture(scope="session")
def unpacked(tmp_path_factory):
    """unpacked(case) -> Unpacked, extracting each FMU once per session."""

    def get(case: FmuCase) -> Unpacked:
        if case.label not in _UNPACKED:
            d = tmp_path_factory.mktemp(case.label)
            _UNPACKED[case.label] = Unpacked(case, extract(str(case.path), unzipdir=str(d)))
        return _UNPACKED[case.label]

    return get


@pytest.fixture(scope="session")
def plant(unpacked):
    return unpacked(FMI_FMUS[0])


def initialize(fmu, start=0.0, stop=None, params=None, vr=None):
    """setupExperiment, enter/exit initialization mode (params set in between)."""
    fmu.setupExperiment(startTime=start, stopTime=stop)
    fmu.enterInitializationMode()
    for name, value in (params or {}).items():
        fmu.setReal([vr[name]], [value])
    fmu.exitInitializationMode()


def generic_run(u: Unpacked, fmu, n, h, k0=0):
    """Drive `fmu` from t = k0 h for n steps of h with the generic inputs;
    the outputs after each step, shape (n, n_outputs), exactly as returned."""
    ins, outs = u.input_vrs(), u.output_vrs()
    ys = np.empty((n, len(outs)))
    for k in range(n):
        t = (k0 + k) * h
        fmu.setReal(ins, u.input_values(t))
        fmu.doStep(t, h)
        ys[k] = fmu.getReal(outs)
    return ys


def plant_cosimulate(plant, u, f, h, params=None, retune=None, outputs=("xp", "pLe", "aL")):
    """Our stepping loop over CranePlant, in linear_model.simulate's
    convention: at t_k set u[k], f[k], read the outputs, doStep(t_k, h);
    after the last step read once more (with the last input). `retune` =
    (k, {name: value}) sets parameters at t_k, before that step's inputs and
    outputs. Returns shape (n + 1, len(outputs))."""
    fmu = plant.slave()
    vr = plant.vr
    initialize(fmu, params=params, vr=vr)
    ins, outs = [vr["u"], vr["f"]], [vr[n] for n in outputs]
    n = len(u)
    ys = np.empty((n + 1, len(outs)))
    for k in range(n):
        if retune is not None and k == retune[0]:
            for name, value in retune[1].items():
                fmu.setReal([vr[name]], [value])
        fmu.setReal(ins, [u[k], f[k]])
        ys[k] = fmu.getReal(outs)
        fmu.doStep(k * h, h)
    ys[n] = fmu.getReal(outs)
    fmu.terminate()
    fmu.freeInstance()
    return ys


def expect_error(fmu, call, *texts, status=FMI2_ERROR):
    """`call()` fails with `status` and logs a message containing every text."""
    n = len(fmu.log.messages)
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == status, f"expected status {status}, got {e.value.status}"
    new = fmu.log.since(n)
    assert new, "the failing call logged nothing"
    joined = " | ".join(new)
    for t in texts:
        assert t.lower() in joined.lower(), f"{t!r} not in the log: {joined}"
    return joined


def rel_err(actual, expected):
    """Norm-based relative error of one signal."""
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    return np.linalg.norm(actual - expected) / np.linalg.norm(expected)
