"""Benchmark: the wall time of a 60 s closed loop (the report's experiment,
1 ms communication step) by each path, all in this one run, and the
parameter study's throughput with 1 and 2 workers.

    .venv/bin/python -m crane.bench_loop [--sweep-points N]
"""
import argparse
import time
from pathlib import Path
import tempfile

import numpy as np

from crane import master, scenario, sweep
from crane.paths import CONTROLLER_FMU, FMU_DIR, PLANT_FMU


def _timed(f, repeat=3):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sweep-points", type=int, default=24)
    a = ap.parse_args()
    T = scenario.STOP
    fmus = {"plant": (PLANT_FMU, scenario.PLANT), "controller": (CONTROLLER_FMU, scenario.CONTROLLER)}
    xr = master.reference_steps()
    rows = []
    two = master.System(fmus=fmus, inputs={"controller.xr": xr}, record=["plant.xp", "controller.u"])
    rows.append(("crane.master through fmpy, 2 variables recorded", _timed(lambda: master.run_fmpy(two, T))))
    loop = master.System(fmus=fmus, inputs={"controller.xr": xr})
    rows.append(("crane.master through fmpy, the loop's signals (default)", _timed(lambda: master.run_fmpy(loop, T))))
    everything = master.System(fmus=fmus, inputs={"controller.xr": xr}, record="all")
    rows.append(("crane.master through fmpy, record=\"all\"", _timed(lambda: master.run_fmpy(everything, T), 1)))
    rows.append(("crane.master through libcosim, the loop's signals", _timed(lambda: master.run_libcosim(loop, T), 1)))

    def ecos():
        from ecospy import EcosSimulation

        sim = EcosSimulation(step_size=scenario.STEP, ssp_path=str(FMU_DIR / "CraneClosedLoop.ssp"))
        sim.init(parameter_set="demo")
        for k in range(int(T / scenario.STEP)):
            sim.set_real("controller::xr", xr(k * scenario.STEP))
            sim.step()
        sim.terminate()

    rows.append(("CraneClosedLoop.ssp in Ecos, xr set every step from Python", _timed(ecos, 1)))
    fmu = sweep.CLOSED_LOOP_FMU.read_bytes()
    sweep.run_point({}, {}, fmu, 1.0)  # unpack once, as a worker does
    rows.append(("CraneClosedLoop.fmu in simulate_fmu, 10 ms output (one sweep point)",
                 _timed(lambda: sweep.run_point({}, {}, fmu, T))))
    print(f"{'path':72s} wall [s]")
    for name, t in rows:
        print(f"{name:72s} {t:8.2f}")
    n = a.sweep_points
    params = [("M2", list(np.linspace(3e4, 1.2e5, n)))]
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            sweep.run(params, Path(d), T, workers=workers, progress=False)
            wall = time.perf_counter() - t0
        print(f"sweep of {n} points of {T:.0f} s, {workers} worker(s), cluster start included: "
              f"{wall:.1f} s, {60 * n / wall:.0f} points per minute")


if __name__ == "__main__":
    main()
