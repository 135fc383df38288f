"""The optional dependencies by the extra of crane-fmu that installs them:
a module that needs one and lacks it says which extra to install."""
import importlib

EXTRAS = {
    "matplotlib": "plots", "PIL": "plots",
    "scipy": "oracles", "control": "oracles",
    "dask": "studies", "distributed": "studies", "tqdm": "studies",
    "libcosimpy": "interop", "ecospy": "interop", "fmu_manipulation_toolbox": "interop",
}


def need(module: str):
    """importlib.import_module(module), or an ImportError naming the extra."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        extra = EXTRAS[module.split(".")[0]]
        raise ImportError(f"{module} is not installed; it comes with crane-fmu's extra "
                          f"'{extra}': pip install 'crane-fmu[{extra}]'") from e


def pyplot():
    """matplotlib.pyplot, drawing to files (the Agg backend)."""
    need("matplotlib").use("Agg")
    return need("matplotlib.pyplot")
