"""The package's layers (crane's docstring): no library module (crane.paths,
crane.scenario, crane.oracles, crane.cosim) imports a demo or, at import,
an optional dependency (matplotlib, scipy, Dask, ...: they are imported
where used); each module is imported alone in a fresh interpreter. And a
missing optional dependency is an ImportError naming the extra."""
import json
import pkgutil
import subprocess
import sys

import pytest

import crane.cosim
import crane.oracles

LIBRARY = ["crane.paths", "crane.scenario", "crane._extras"] + [
    m.name for pkg in (crane.oracles, crane.cosim) for m in pkgutil.iter_modules(pkg.__path__, pkg.__name__ + ".")]
OPTIONAL = ("matplotlib", "PIL", "scipy", "control", "dask", "distributed", "tqdm", "libcosimpy", "ecospy",
            "fmu_manipulation_toolbox")


def _python(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)


def test_the_library_is_every_module_but_the_demos():
    assert {"crane.cosim.master", "crane.cosim.sweep", "crane.cosim.campaign", "crane.oracles.truth"} <= set(LIBRARY)
    assert not [m for m in LIBRARY if "demo" in m]


@pytest.mark.parametrize("module", LIBRARY)
def test_a_library_module_imports_no_demo_and_no_optional_dependency(module):
    run = _python(f"import importlib, json, sys; importlib.import_module({module!r}); "
                  "print(json.dumps(sorted(sys.modules)))")
    assert run.returncode == 0, run.stderr[-2000:]
    loaded = json.loads(run.stdout.splitlines()[-1])
    assert not [m for m in loaded if m.startswith("crane.demos")], module
    assert not [m for m in loaded if m.split(".")[0] in OPTIONAL], (module, [m for m in loaded if m.split(".")[0]
                                                                             in OPTIONAL])


@pytest.mark.parametrize("blocked, code, extra", [
    ("matplotlib", "import crane.demos.demo_plant", "plots"),
    ("dask", "from crane.cosim import cluster; cluster.map_cases(print, [(1,)])", "studies"),
    ("scipy", "import numpy as np; from crane.oracles import linear_model as lm; "
              "lm.zoh(np.eye(2), np.ones((2, 1)), 1e-3, np.ones(2))", "oracles"),
    ("libcosimpy", "from crane.cosim import master; master.run_libcosim(master.closed_loop(), 0.01)", "interop"),
])
def test_a_missing_extra_is_named(blocked, code, extra):
    """With the dependency made unimportable, the module that needs it
    raises an ImportError that says which extra to install."""
    run = _python(f"import sys; sys.modules[{blocked!r}] = None\n{code}")
    assert run.returncode != 0
    assert "ImportError" in run.stderr and f"pip install 'crane-fmu[{extra}]'" in run.stderr, run.stderr[-2000:]
