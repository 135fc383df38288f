"""Parameter studies of the closed loop on Dask: the report's experiment
(crane.scenario: reference steps every 10 s, adaptive control) run once per
point of a full grid of plant and controller parameters, each run in a Dask
worker through the closed-loop FMU (CraneClosedLoop.fmu, loaded once per
worker, its instance reset between points, and stepped at 10 ms by
crane.cosim.jacobi's loop: xr set where it
changes, the outputs read into one preallocated array; about 1.1 x the
models' own cost, docs/benchmarks.md).

    scripts/sweep [--scheduler ADDRESS] [--out DIR] [--seconds T] [--workers N]
                  [--fmu PATH | --fmu-dir DIR] --param NAME=V1,V2,... [--param ...]

NAME is a parameter of the plant or the controller, as in their FMUs (M2,
K, seed, sigma_pLe, mode, ...). A name both have (the plant's physical
parameters, which the controller also holds as the prior of its load
estimate, for its LQG design and its deformation estimate) sets the
plant's: the world, which the controller learns and is not told. To tell
the controller too, sweep `controller.<name>` beside it, or alone.
Prefix `plant.` or `controller.` to name one explicitly. Enumerations
take their names (mode=adaptive,lqg).

Without --scheduler a dask.distributed LocalCluster with one worker per core
runs the points; with --scheduler tcp://host:port they go to that cluster,
so the same study scales out unchanged. The closed-loop FMU is --fmu, else
CraneClosedLoop.fmu in --fmu-dir, CRANE_FMU_DIR or the repository's
target/fmu (crane.paths); it travels to the workers with the tasks, so they need nothing but the Python environment; each worker is
prepared (the FMU unpacked and loaded) before the points start, and the
points go to the workers in batches (`batches`).

Writes DIR/results.csv (one row per point: the parameters, the worst
settling time and overshoot over the reference steps, the final error, max
|u|, the final estimates' errors against the plant's true values, impact and
failure with its message, the worker that ran it) and DIR/<metric>.png, heat maps over the first two
swept parameters.
"""
from __future__ import annotations

import argparse
import contextlib
import csv
import hashlib
import io
import itertools
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from crane import paths, scenario
from crane._extras import need, pyplot
from crane.cosim import master

ESTIMATES = [("Kx_hat", "Kx"), ("w0_hat", "w0"), ("z0_hat", "z0"), ("Kp1_hat", "Kp1")]
METRICS = ["settling_time", "overshoot", "final_error", "max_u"] + [f"{e}_error" for e, _ in ESTIMATES]
TITLES = {
    "settling_time": "worst settling time to 1 mm over the steps [s]",
    "overshoot": "worst overshoot over the steps [fraction of the step]",
    "final_error": "final position error [m]",
    "max_u": "largest |u| [1]",
    **{f"{e}_error": f"final {e} / true - 1" for e, _ in ESTIMATES},
}


def targets(name: str, variables: dict) -> list[str]:
    """The closed-loop FMU's parameters a swept name sets: `plant.M2` itself;
    a bare name, plant.<name> if the plant has it (the controller is told
    nothing), else controller.<name>."""
    candidates = [name] if "." in name else [f"plant.{name}", f"controller.{name}"]
    found = [c for c in candidates if c in variables and variables[c].causality == "parameter"]
    if not found:
        raise ValueError(f"--param {name}: no such parameter of the plant or the controller")
    return found[:1]


def parse_param(text: str, variables: dict) -> tuple[str, list]:
    """'M2=3e4,1.2e5' -> ('M2', [30000.0, 120000.0]); the name checked against
    the closed-loop FMU's parameters (`targets`), enumeration items by name."""
    if "=" not in text:
        raise ValueError(f"--param {text}: expected NAME=V1,V2,...")
    name, values = text.split("=", 1)
    full = targets(name, variables)[0]
    items = enumeration_items(variables[full])
    out = []
    for v in values.split(","):
        v = v.strip()
        if items is not None:
            if v not in items:
                raise ValueError(f"--param {name}: {v!r} is not one of {', '.join(items)}")
            out.append(v)
        elif variables[full].type == "Boolean":
            out.append(v.lower() in ("1", "true", "yes", "on"))
        elif variables[full].type == "Integer":
            out.append(int(v))
        else:
            out.append(float(v))
    if not out or values.strip() == "":
        raise ValueError(f"--param {name}: no values")
    return name, out


def enumeration_items(variable):
    """The item names of an enumeration parameter of the closed-loop FMU, or None."""
    if variable.type != "Enumeration":
        return None
    return [item.name for item in variable.declaredType.items]


def start_values(point: dict, variables: dict) -> dict:
    """The closed-loop FMU's start values of a point: each swept name to the
    parameters it sets, enumeration names to indices."""
    out = {}
    for name, v in point.items():
        for full in targets(name, variables):
            out[full] = enumeration_items(variables[full]).index(v) + 1 if isinstance(v, str) else v
    return out


def closed_loop_inputs(xr, seconds: float, h: float) -> np.ndarray:
    """The closed-loop FMU's inputs as simulate_fmu takes them: the reference
    xr(t) at every output point, no external force, no freeze or reset."""
    t = np.arange(0.0, seconds + 1e-9, h)
    dtype = [("time", float), ("xr", float), ("f", float), ("freeze", bool), ("impact_reset", bool)]
    return np.array([(ti, xr(ti), 0.0, False, False) for ti in t], dtype=dtype)


class _Loaded:
    """The closed-loop FMU as a worker process holds it: unpacked at `path`
    and its library loaded once (`slave`, fmpy's), one instance kept from
    point to point (reset between them) and the loops over it per list of
    outputs."""

    def __init__(self, path: Path, slave):
        self.path, self.slave = path, slave
        self.instance = None  # master._Fmpy, terminated after each point
        self.loops = {}

    def start(self, starts: dict):
        """The instance initialized with the start values `starts`: made at
        the first point, reset (fmi2Reset) for each one after, which gives
        what a new instance gives (tests/test_sweep.py) without the ~0.6 ms
        of instantiating one."""
        if self.instance is None:
            self.instance = master._Fmpy("closed_loop", self.path, starts, 0.0, None, None, slave=self.slave)
        else:
            try:
                self.instance.restart(starts, 0.0)
            except BaseException:
                self._forget()  # restart freed it
                raise
        return self.instance

    def discard(self):
        """Free the instance (after a failure: it may not be reset)."""
        if self.instance is not None:
            self.instance._free()
            self._forget()

    def _forget(self):
        self.instance, self.loops = None, {}

    def loops_of(self, outputs: tuple):
        """(setting xr, holding it) Jacobi loops over the instance reading the
        Real `outputs` into columns 0.., `impact` after them, xr from the
        last column."""
        if outputs not in self.loops:
            from crane.cosim.jacobi import Call, Instance, Loop

            fmu = self.instance
            vr = lambda names: [fmu.vars[n].valueReference for n in names]  # noqa: E731
            m = len(outputs)
            gets = [Call(0, vr(outputs), 0), Call(0, vr(["impact"]), m, boolean=True)]
            instance = [Instance(fmu.fmu)]
            self.loops[outputs] = (Loop(instance, gets, [Call(0, vr(["xr"]), m + 1)]), Loop(instance, gets, []))
        return self.loops[outputs]


# Per thread of a worker process (a Dask worker may run tasks in several
# threads, and an instance is used by one at a time): the FMUs it loaded, by
# content, and the bytes it was last given with their key (a worker is given
# the same object for every point, so they are hashed once).
_THREAD = threading.local()


def _loaded(fmu_bytes: bytes) -> _Loaded:
    """The FMU unpacked and loaded once per worker thread, by its content."""
    from fmpy import extract

    if not hasattr(_THREAD, "loaded"):
        _THREAD.loaded, _THREAD.last = {}, (None, None)
    if _THREAD.last[0] is not fmu_bytes:
        _THREAD.last = fmu_bytes, hashlib.sha256(fmu_bytes).hexdigest()
    key = _THREAD.last[1]
    if key not in _THREAD.loaded:
        d = Path(tempfile.mkdtemp(prefix="crane-sweep-"))
        path = d / "CraneClosedLoop.fmu"
        path.write_bytes(fmu_bytes)
        _THREAD.loaded[key] = _Loaded(path, master.slave_of(path, extract(str(path), unzipdir=str(d / "unzipped")),
                                                            "closed_loop"))
    return _THREAD.loaded[key]


OUTPUT_INTERVAL = 0.01  # s: the closed-loop FMU steps the two FMUs at 1 ms inside


def simulate(fmu_bytes: bytes, starts: dict, xr: np.ndarray, h: float, outputs: list[str]) -> np.ndarray:
    """The closed-loop FMU from t = 0 in len(xr) - 1 steps of h, xr[k] the
    reference over step k: a row per point of the Real outputs `outputs`,
    then the Boolean `impact` as 0/1 (one get of each per step, into one
    preallocated array, crane.cosim.jacobi); an error status raises."""
    loaded = _loaded(fmu_bytes)
    fmu = loaded.start(starts)
    try:
        setting, holding = loaded.loops_of(tuple(outputs))
        m, n = len(outputs), len(xr) - 1
        rec = np.zeros((n + 1, m + 2))
        rec[:, m + 1] = xr
        changes = [0] + list(np.nonzero(np.diff(xr[:n]))[0] + 1) + [n + 1]
        for k0, k1 in zip(changes[:-1], changes[1:]):  # xr set where it changes, held between
            setting.rows(rec, k0, k0 + 1, n, 0.0, h)
            holding.rows(rec, k0 + 1, k1, n, 0.0, h)
        fmu.fmu.terminate()
    except BaseException:
        loaded.discard()
        raise
    return rec[:, :m + 1]


def run_point(point: dict, starts: dict, fmu_bytes: bytes, seconds: float) -> dict:
    """One closed-loop run of a point (its row's parameters) with the
    closed-loop FMU's start values `starts`; never raises: a failure is a
    row with its message."""
    from crane.cosim.closed_loop_metrics import step_metrics, step_times
    from crane.oracles.truth import plant_values

    row = dict(point)
    row.update({m: np.nan for m in METRICS}, impact=False, t_impact=np.nan, error="", worker=_worker())
    # What the embedded FMUs log reaches fmpy's default logger, which prints
    # it; it is read from there. (A logger callback of our own must not be
    # given: the container keeps the first instance's callback after that
    # instance is freed and calls it from the next, which then crashes.)
    log = io.StringIO()
    try:
        h = OUTPUT_INTERVAL
        t = np.arange(int(round(seconds / h)) + 1) * h
        xr = master.reference_steps().sample(t)
        outputs = ["xp", "u"] + [e for e, _ in ESTIMATES]
        with contextlib.redirect_stdout(log):
            y = simulate(fmu_bytes, starts, xr, h, outputs)
        r = dict(zip(outputs, y[:, :-1].T))
        impact = y[:, -1] != 0
        res = {"time": t, "controller.xr": xr, "plant.xp": r["xp"]}
        ks = list(step_times(res)) + [len(t)]
        steps = [step_metrics(res, k0, k1) for k0, k1 in zip(ks[:-1], ks[1:])]
        row["settling_time"] = max(m["settling_time"] for m in steps)
        row["overshoot"] = max(m["overshoot"] for m in steps)
        row["final_error"] = steps[-1]["final_error"]
        row["max_u"] = float(np.abs(r["u"]).max())
        hit = np.nonzero(impact)[0]
        if len(hit):
            row["impact"], row["t_impact"] = True, float(t[hit[0]])
        truth = plant_values(_plant_start(starts), float(r["xp"][-1]))
        for est, key in ESTIMATES:
            row[f"{est}_error"] = float(r[est][-1] / truth[key] - 1.0)
    except Exception as e:  # noqa: BLE001 - a failed point is a result, not an abort
        problems = [line.split("] ", 1)[-1] for line in log.getvalue().splitlines()
                    if line.startswith(("[WARNING]", "[ERROR]", "[FATAL]"))]
        said = f" ({'; '.join(problems)})" if problems else ""
        row["error"] = f"{type(e).__name__}: {e}{said}".replace("\n", " ")[:500]
    return row


def _worker() -> str:
    """The address of the Dask worker running this task ('' outside Dask)."""
    try:
        from dask.distributed import get_worker

        return get_worker().address
    except ValueError:
        return ""


def _plant_start(starts: dict) -> dict:
    """The plant's start values of the closed-loop FMU's start values `starts`."""
    plant = dict(scenario.PLANT)
    plant.update({k.split(".", 1)[1]: v for k, v in starts.items() if k.startswith("plant.")})
    return plant


def true_values(starts: dict, xp: float) -> dict:
    """The plant's true values for the closed-loop FMU's start values (the
    linear model's, or the nonlinear plant's linearization at xp)."""
    from crane.oracles.truth import plant_values

    return plant_values(_plant_start(starts), xp)


def grid(params: list[tuple[str, list]]) -> list[dict]:
    names = [n for n, _ in params]
    return [dict(zip(names, combo)) for combo in itertools.product(*[v for _, v in params])]


# Cells up to which each heat map writes its value in the cell (beyond,
# the numbers would not be legible; the colour bar reads them).
ANNOTATED_CELLS = 64


def heat_maps(rows: list[dict], params: list[tuple[str, list]], out_dir: Path):
    """DIR/<metric>.png over the first two swept parameters (the others
    averaged over, as the title says). The means come from numpy over all
    rows at once; one figure is drawn and each metric saved from it."""
    plt = pyplot()
    Image = need("PIL.Image")

    (xn, xv), (yn, yv) = params[0], params[1] if len(params) > 1 else ("", [None])
    ix = np.array([xv.index(r[xn]) for r in rows])
    iy = np.array([yv.index(r[yn]) for r in rows]) if yn else np.zeros(len(rows), dtype=int)
    cell = iy * len(xv) + ix
    others = [n for n, _ in params[2:]]
    label = lambda v: v if isinstance(v, str) else f"{v:g}"  # noqa: E731
    fig, ax = plt.subplots(figsize=(min(2.6 + 1.1 * len(xv), 10), min(1.6 + 0.8 * len(yv), 6)))
    im = ax.imshow(np.zeros((len(yv), len(xv))), origin="lower", aspect="auto", cmap="viridis",
                   interpolation="nearest")
    # At most about ten labelled ticks per axis: text is most of a figure's drawing.
    xs, ys = range(0, len(xv), -(-len(xv) // 10)), range(0, len(yv), -(-len(yv) // 10))
    ax.set_xticks(xs, [label(xv[j]) for j in xs])
    ax.set_yticks(ys, [label(yv[i]) for i in ys] if yn else [""])
    ax.set_xlabel(xn)
    ax.set_ylabel(yn)
    bar = fig.colorbar(im, ax=ax)
    annotate = len(xv) * len(yv) <= ANNOTATED_CELLS
    texts = [[ax.text(j, i, "", ha="center", va="center", fontsize=8) for j in range(len(xv))]
             for i in range(len(yv))] if annotate else []
    ax.set_title("\n" if others else "", fontsize=9)
    fig.tight_layout()
    # What all maps share (axes, ticks, labels) is drawn once; each map
    # draws its image, numbers, title and colour bar over it.
    changing = [im, ax.title, bar.ax] + [t for row in texts for t in row]
    for a in changing:
        a.set_visible(False)
    fig.canvas.draw()
    background = fig.canvas.copy_from_bbox(fig.bbox)
    renderer = fig.canvas.get_renderer()
    for a in changing:
        a.set_visible(True)
    written = []
    for metric in METRICS:
        values = np.array([r[metric] for r in rows], dtype=float)
        ok = np.isfinite(values)
        total = np.bincount(cell[ok], values[ok], minlength=len(xv) * len(yv))
        count = np.bincount(cell[ok], minlength=len(xv) * len(yv))
        with np.errstate(invalid="ignore", divide="ignore"):
            z = np.where(count > 0, total / np.maximum(count, 1), np.nan).reshape(len(yv), len(xv))
        im.set_data(z)
        finite = z[np.isfinite(z)]
        im.set_clim(*(finite.min(), finite.max()) if finite.size else (0, 1))
        bar.update_normal(im)
        for i, row in enumerate(texts):
            for j, t in enumerate(row):
                bright = np.isfinite(z[i, j]) and im.norm(z[i, j]) > 0.6  # viridis runs from dark to bright
                t.set_text(f"{z[i, j]:.3g}" if np.isfinite(z[i, j]) else "")
                t.set_color("k" if bright else "w")
        ax.set_title(TITLES[metric] + (f"\n(mean over {', '.join(others)})" if others else ""), fontsize=9)
        fig.canvas.restore_region(background)
        for a in changing:
            a.draw(renderer)
        path = out_dir / f"{metric}.png"
        Image.fromarray(np.asarray(fig.canvas.buffer_rgba())).save(path, compress_level=1)
        written.append(path)
    plt.close(fig)
    return written


def write_csv(rows: list[dict], path: Path):
    columns = list(rows[0])
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)


def closed_loop_path(fmu=None) -> Path:
    """The closed-loop FMU: `fmu`, else the one in crane.paths' folder; a
    FileNotFoundError saying where to point if it is not there."""
    path = Path(fmu) if fmu is not None else paths.CLOSED_LOOP_FMU
    if not path.is_file():
        raise FileNotFoundError(paths.missing(path))
    return path


def closed_loop_variables(fmu=None) -> dict:
    """The closed-loop FMU's variables by name (`closed_loop_path(fmu)`'s)."""
    return master._variables(closed_loop_path(fmu))[1]


def run_points(points: list[dict], starts: list[dict], fmu_bytes: bytes, seconds: float) -> list[dict]:
    """`run_point` for each of a batch of points: one Dask task."""
    return [run_point(p, s, fmu_bytes, seconds) for p, s in zip(points, starts)]


# Tasks per worker a study is cut into. Fewer tasks spare the client and the
# scheduler (on a LocalCluster they share the cores with the workers) a
# message, a state change and a result's round trip per point; more keep the
# workers equally busy up to the last point.
TASKS_PER_WORKER = 16


def batches(n_points: int, n_workers: int) -> list[range]:
    """The points' indices cut into about TASKS_PER_WORKER batches per worker."""
    size = max(1, n_points // (TASKS_PER_WORKER * max(1, n_workers)))
    return [range(i, min(i + size, n_points)) for i in range(0, n_points, size)]


def prepare(fmu_bytes: bytes) -> None:
    """Makes a worker ready for points: the modules a point imports, and the
    FMU unpacked and its library loaded (otherwise its first point's work)."""
    import crane.cosim.closed_loop_metrics  # noqa: F401
    import crane.oracles.truth  # noqa: F401

    _loaded(fmu_bytes)


def _prepare_workers(client, fmu) -> int:
    """`prepare` on every worker of the cluster at once; their number."""
    workers = list(client.scheduler_info()["workers"])
    client.gather([client.submit(prepare, fmu, workers=[w], allow_other_workers=False, pure=False)
                   for w in workers])
    return len(workers)


# Dask's periodic self-monitoring on a LocalCluster, which shares the cores
# with the points: the workers' profiler off, the event-loop and resource
# checks less often (docs/benchmarks.md).
QUIET_CLUSTER = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "1s",
}


def run(params, out_dir: Path, seconds: float, scheduler: str | None = None, workers: int | None = None,
        progress=True, timing: dict | None = None, fmu=None) -> list[dict]:
    """Runs the study on the closed-loop FMU `closed_loop_path(fmu)`;
    returns the rows in grid order. `timing`, if given,
    receives the wall times [s] of the workers' preparation (`prepare`), of
    the points (from submission to the last row) and of the heat maps, and
    the CPU time [s] this process (client, and a LocalCluster's scheduler)
    spent during the points."""
    need("dask.distributed")
    need("tqdm")
    import dask
    from dask.distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm

    # The tasks' functions from the module as imported, also when this file
    # runs as __main__ (scripts/sweep): __main__'s would travel by value with
    # their globals, so a worker's loaded FMU would not outlive a task.
    from crane.cosim.sweep import _prepare_workers, run_points

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    points = grid(params)
    variables = closed_loop_variables(fmu)
    starts = [start_values(p, variables) for p in points]
    fmu_bytes = closed_loop_path(fmu).read_bytes()
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        n = workers or os.cpu_count() or 1
        with dask.config.set(QUIET_CLUSTER):
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
    try:
        t_prepare = time.perf_counter()
        fmu = client.scatter(fmu_bytes, broadcast=True)
        n_workers = _prepare_workers(client, fmu)
        t0 = time.perf_counter()
        where = scheduler or f"a LocalCluster of {n_workers} workers"
        print(f"{len(points)} points of {seconds:g} s on {where}", file=sys.stderr)
        cpu0 = time.process_time()
        futures = {client.submit(run_points, [points[i] for i in b], [starts[i] for i in b], fmu, seconds,
                                 pure=False): b for b in batches(len(points), n_workers)}
        rows = [None] * len(points)
        bar = tqdm(total=len(points), unit="point", disable=not progress, file=sys.stderr)
        for fut in as_completed(futures):
            for i, row in zip(futures[fut], fut.result()):
                rows[i] = row
            bar.update(len(futures[fut]))
        bar.close()
        wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
        print(f"{len(points)} points in {wall:.1f} s: {60 * len(points) / wall:.0f} points per minute",
              file=sys.stderr)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    write_csv(rows, out_dir / "results.csv")
    t_maps = time.perf_counter()
    heat_maps(rows, params, out_dir)
    if timing is not None:
        timing.update(prepare=t0 - t_prepare, points=wall, client_cpu=cpu, heat_maps=time.perf_counter() - t_maps)
    failed = [r for r in rows if r["error"]]
    print(f"wrote {out_dir / 'results.csv'} ({len(rows)} rows, {len(failed)} failed) and "
          f"{len(METRICS)} heat maps", file=sys.stderr)
    return rows


def fmu_options(ap: argparse.ArgumentParser) -> None:
    """--fmu PATH and --fmu-dir DIR: where the closed-loop FMU is."""
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--fmu", metavar="PATH", help="the closed-loop FMU (default: CraneClosedLoop.fmu of "
                       "--fmu-dir, of CRANE_FMU_DIR, or of the repository's target/fmu)")
    where.add_argument("--fmu-dir", metavar="DIR", help="the folder of the built FMUs (as CRANE_FMU_DIR)")


def chosen_fmu(ap: argparse.ArgumentParser, a) -> Path:
    """The closed-loop FMU the options name (`fmu_options`), checked: a
    missing one ends the command with the message of where to point."""
    try:
        return closed_loop_path(a.fmu if a.fmu else paths.fmu_dir(a.fmu_dir) / paths.FMUS["CLOSED_LOOP_FMU"])
    except FileNotFoundError as e:
        ap.error(str(e))


def main(argv=None):
    ap = argparse.ArgumentParser(prog="crane-sweep", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:port)")
    ap.add_argument("--out", help="output folder (default: sweep/ in CRANE_OUT_DIR, else in the repository's "
                    "out/, else in ./out)")
    ap.add_argument("--seconds", type=float, default=scenario.STOP, help="simulated time per point (default 60)")
    ap.add_argument("--workers", type=int, help="LocalCluster workers (default: one per core)")
    ap.add_argument("--param", action="append", required=True, metavar="NAME=V1,V2,...")
    fmu_options(ap)
    a = ap.parse_args(argv)
    fmu = chosen_fmu(ap, a)
    if a.seconds <= 0:
        ap.error("--seconds must be positive")
    variables = closed_loop_variables(fmu)
    try:
        params = [parse_param(p, variables) for p in a.param]
    except ValueError as e:
        ap.error(str(e))
    names = [n for n, _ in params]
    if len(set(names)) != len(names):
        ap.error("a parameter is given twice")
    run(params, Path(a.out) if a.out else paths.out_dir() / "sweep", a.seconds, a.scheduler, a.workers, fmu=fmu)

if __name__ == "__main__":
    main()
