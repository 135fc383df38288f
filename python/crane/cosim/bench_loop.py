"""Benchmark: a 60 s closed loop (the report's experiment, 1 ms inside) by
each path, as a ratio to the floor measured in the same run, and the
parameter study's throughput as a share of what the floor allows on the
machine's cores.

The floor: CranePlant and CraneController (FMI 2.0, the linux64
libraries) stepped in Jacobi order at 1 ms by a C loop (crane/cosim/jacobi.c,
built with the C compiler), nothing recorded: the models' own cost plus
the C calls' (the instances are made by fmpy, outside the timing).

    .venv/bin/python -m crane.cosim.bench_loop [--sweep-points N] [--memory-points M] [--quick]
                                         [--repeat R] [--scaling]
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from crane import paths, scenario
from crane._extras import need
from crane.cosim import jacobi, master, sweep


def _timed(f, repeat=3):
    """The best of `repeat` wall times of f() (the VM's speed swings: the
    least disturbed run)."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def floor(seconds: float, repeat=3) -> float:
    """The C loop over the two FMUs for `seconds` of simulated time (see the
    module's docstring), best of `repeat`."""
    system = master.closed_loop(scenario.PLANT, scenario.CONTROLLER)
    workdir = tempfile.mkdtemp(prefix="crane-floor-")
    n = int(round(seconds / scenario.STEP))
    best = np.inf
    for _ in range(repeat):
        fmus = {name: master._Fmpy(name, path, start, 0.0, None, workdir) for name, (path, start) in
                system.fmus.items()}
        try:
            direct = master._Direct.of(system, fmus, [])
            rec = np.zeros((1, direct.width))
            rec[0, direct.columns["controller.xr"]] = master.reference_steps()(0.0)
            t0 = time.perf_counter()
            direct.full.rows(rec, 0, n + 1, n, 0.0, scenario.STEP, one_row=True)
            best = min(best, time.perf_counter() - t0)
        finally:
            for f in fmus.values():
                f.close()
    return best


def _ecos(T, xr):
    ssp = paths.FMU_DIR / "CraneClosedLoop.ssp"
    sim = need("ecospy").EcosSimulation(step_size=scenario.STEP, ssp_path=str(ssp))
    sim.init(parameter_set="demo")
    for k in range(int(T / scenario.STEP)):
        sim.set_real("controller::xr", xr(k * scenario.STEP))
        sim.step()
    sim.terminate()


def _simulate_fmu(T):
    """The closed-loop FMU in fmpy's simulate_fmu at 10 ms (the sweep's former path)."""
    from fmpy import simulate_fmu

    h = sweep.OUTPUT_INTERVAL
    simulate_fmu(str(paths.CLOSED_LOOP_FMU), stop_time=T, step_size=h, output_interval=h,
                 input=sweep.closed_loop_inputs(master.reference_steps(), T, h), output=["xp", "u"])


def _python_rows(f):
    """f() with crane.cosim.jacobi's rows made from Python (no C compiler)."""
    native = jacobi.native
    jacobi.native = lambda: None
    try:
        return f()
    finally:
        jacobi.native = native


def each_path(T: float, quick: bool):
    fmus = {"plant": (paths.PLANT_FMU, scenario.PLANT), "controller": (paths.CONTROLLER_FMU, scenario.CONTROLLER)}
    xr = master.reference_steps()
    loop = master.System(fmus=fmus, inputs={"controller.xr": xr})
    everything = master.System(fmus=fmus, inputs={"controller.xr": xr}, record="all")
    fmu, container = paths.CLOSED_LOOP_FMU.read_bytes(), paths.CONTAINER_FMU.read_bytes()
    for f in (fmu, container):
        sweep.run_point({}, {}, f, 1.0)  # unpack once, as a worker does
    rows = [
        ("crane.cosim.master, the loop's signals (C rows)", lambda: master.run_fmpy(loop, T), 3),
        ("crane.cosim.master, the loop's signals, rows from Python (ctypes)",
         lambda: _python_rows(lambda: master.run_fmpy(loop, T)), 1),
        ("CraneClosedLoop.fmu (crane-closed-loop), one sweep point (10 ms, C rows)",
         lambda: sweep.run_point({}, {}, fmu, T), 3),
        ("container/CraneClosedLoop.fmu (fmucontainer), the same point", lambda: sweep.run_point({}, {}, container, T), 3),
        ("CraneClosedLoop.fmu in fmpy's simulate_fmu (10 ms)", lambda: _simulate_fmu(T), 1),
    ]
    if not quick:
        rows += [
            ("crane.cosim.master through fmpy's calls, record=\"all\"", lambda: master.run_fmpy(everything, T), 1),
            ("crane.cosim.master through libcosim, the loop's signals", lambda: master.run_libcosim(loop, T), 1),
            ("CraneClosedLoop.ssp in Ecos, xr set every step from Python", lambda: _ecos(T, xr), 1),
        ]
    return [(name, _timed(f, repeat)) for name, f, repeat in rows]


def study(params, workers: int, T: float) -> dict:
    """A study over `params` on a LocalCluster of `workers`: points per
    minute from submission to the last row (`rate`), the same with the
    cluster's start, the workers' preparation and the heat maps
    (`with_start`), the heat maps' share of that whole wall time (`maps`)
    and the CPU time this process (client and scheduler) spent per point
    during the points (`client_cpu`, s)."""
    n_points = len(sweep.grid(params))
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        timing = {}
        sweep.run(params, Path(d), T, workers=workers, progress=False, timing=timing)
        wall = time.perf_counter() - t0
    return dict(rate=60 * n_points / timing["points"], with_start=60 * n_points / wall,
                maps=timing["heat_maps"] / wall, client_cpu=timing["client_cpu"] / n_points)


def scaling(n_points: int, T: float, repeat: int, t_floor: float, cores: int) -> list[float]:
    """1 -> 2 workers on a study of `n_points` points of T s: the two
    studies in turn, `repeat` times (a burst of load elsewhere hits both
    alike); prints each and the ratio of each pair, returns the ratios."""
    m2 = [("M2", list(np.linspace(3e4, 1.2e5, n_points)))]
    ratios = []
    for _ in range(repeat):
        rates = {}
        for workers in (1, 2):
            r = study(m2, workers, T)
            rates[workers] = r["rate"]
            print(f"study of {n_points} points of {T:.0f} s, {workers} worker(s): {r['rate']:.0f} "
                  f"points/min ({r['with_start']:.0f} with the cluster's start), "
                  f"{100 * r['rate'] / (60 * workers / t_floor):.0f} % of {workers} x floor, "
                  f"{100 * r['rate'] / (60 * cores / t_floor):.0f} % of {cores} cores x floor; "
                  f"client and scheduler {1e3 * r['client_cpu']:.1f} ms CPU per point")
        ratios.append(rates[2] / rates[1])
        print(f"1 -> 2 workers: {ratios[-1]:.2f} x (load average {os.getloadavg()[0]:.1f})")
    if repeat > 1:
        print(f"1 -> 2 workers, median of {repeat}: {np.median(ratios):.2f} x")
    return ratios


def fixed_cost(fmu: bytes, t_floor: float, T: float, repeat: int = 5) -> None:
    """The cost per simulated second of one sweep point at 10, 60 and 300 s
    (best of `repeat`, the lengths in turn) and the fixed part of a point:
    the intercept of the cost through the 10 s and the 60 s point. Wall
    time, and the process's CPU time, which load elsewhere inflates less."""
    lengths = (10.0, 60.0, 300.0)
    wall, cpu = dict.fromkeys(lengths, np.inf), dict.fromkeys(lengths, np.inf)
    for _ in range(repeat):
        for seconds in lengths:
            t0, c0 = time.perf_counter(), time.process_time()
            sweep.run_point({}, {}, fmu, seconds)
            wall[seconds] = min(wall[seconds], time.perf_counter() - t0)
            cpu[seconds] = min(cpu[seconds], time.process_time() - c0)
    for seconds, t in wall.items():
        print(f"one sweep point of {seconds:5.0f} s: {1e3 * t / seconds:.2f} ms per simulated second "
              f"({t / seconds / (t_floor / T):.2f} x floor; CPU {1e3 * cpu[seconds] / seconds:.2f} ms)")
    for name, best in (("wall", wall), ("CPU", cpu)):
        per_second = [t / s for s, t in best.items()]
        print(f"{name}: cost per simulated second, largest / smallest: {max(per_second) / min(per_second):.3f}; "
              f"fixed cost of a point {1e3 * (60 * best[10.0] - 10 * best[60.0]) / 50:.2f} ms")


def _rss_mib() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def memory(n_points: int, T: float, every: int = 50) -> dict:
    """Each worker's resident memory (MiB) after every `every` points of an
    n-point study on a LocalCluster of two workers."""
    need("dask.distributed")
    from dask.distributed import Client, LocalCluster, as_completed

    variables = sweep.closed_loop_variables()
    fmu_bytes = paths.CLOSED_LOOP_FMU.read_bytes()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        fmu = client.scatter(fmu_bytes, broadcast=True)
        points = [{"M2": m} for m in np.linspace(3e4, 1.2e5, n_points)]
        futures = [client.submit(sweep.run_point, p, sweep.start_values(p, variables), fmu, T, pure=False)
                   for p in points]
        samples = {}
        for done, fut in enumerate(as_completed(futures), 1):
            assert fut.result()["error"] == ""
            if done % every == 0:
                for w, rss in client.run(_rss_mib).items():
                    samples.setdefault(w, []).append((done, rss))
    return samples


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sweep-points", type=int, default=96)
    ap.add_argument("--memory-points", type=int, default=0, help="also a study of this many points, "
                    "sampling each worker's memory")
    ap.add_argument("--quick", action="store_true", help="leave out record=all, libcosim and Ecos")
    ap.add_argument("--repeat", type=int, default=1, help="pairs of 1- and 2-worker studies (default 1)")
    ap.add_argument("--scaling", action="store_true", help="only the floor and the 1 -> 2 workers studies")
    a = ap.parse_args()
    T = scenario.STOP
    cores = os.cpu_count() or 1
    print(f"load average at the start: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    t_floor = floor(T)
    print(f"floor: {t_floor:.3f} s per {T:.0f} s run; {cores} cores x floor = "
          f"{60 * cores / t_floor:.0f} points/min")
    if a.scaling:
        scaling(a.sweep_points, T, a.repeat, t_floor, cores)
        print(f"(floor re-measured at the end: {floor(T):.3f} s)")
        return
    print(f"{'path':72s} {'wall [s]':>9s} {'x floor':>8s}")
    for name, t in each_path(T, a.quick):
        print(f"{name:72s} {t:9.3f} {t / t_floor:8.2f}")
    fixed_cost(paths.CLOSED_LOOP_FMU.read_bytes(), t_floor, T)
    scaling(a.sweep_points, T, a.repeat, t_floor, cores)
    grid = [("M2", list(np.linspace(3e4, 1.2e5, 20))), ("K", list(np.linspace(3e7, 8e7, 15)))]
    r = study(grid, 2, T)
    print(f"study of 300 points (20 x 15 grid), 2 workers: {r['rate']:.0f} points/min, the heat maps "
          f"{100 * r['maps']:.1f} % of its wall time (cluster start included)")
    if a.memory_points:
        for w, s in memory(a.memory_points, T).items():
            after = [r for done, r in s if done >= 50]
            print(f"worker {w}: RSS {', '.join(f'{r:.0f}' for _, r in s)} MiB; growth after the first 50 "
                  f"points {after[-1] - after[0]:+.1f} MiB")
    print(f"(floor re-measured at the end: {floor(T):.3f} s)")


if __name__ == "__main__":
    main()
