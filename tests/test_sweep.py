"""Parameter studies (scripts/sweep, crane.cosim.sweep): the grid, a row per point
with figures that agree with the project's own master, failures recorded
without stopping the study, and the same command on a Dask cluster started
by hand on localhost."""
import csv
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from crane import scenario
from crane.cosim import master, sweep
from crane.cosim.closed_loop_metrics import step_metrics, step_times
from crane.paths import CLOSED_LOOP_FMU, CONTROLLER_FMU, PLANT_FMU, ROOT

SECONDS = 20.0  # two reference steps: enough for the metrics, quick


def _sweep(tmp_path, *args):
    run = subprocess.run(
        [str(ROOT / "scripts" / "sweep"), "--out", str(tmp_path), "--seconds", str(SECONDS), *args],
        capture_output=True, text=True, timeout=600,
    )
    return run


def _rows(tmp_path):
    with open(tmp_path / "results.csv") as f:
        return list(csv.DictReader(f))


def test_a_row_agrees_with_the_master():
    """The sweep's figures for one point against the same point run by
    crane.cosim.master (fmpy, Jacobi) and evaluated by crane.cosim.closed_loop_metrics:
    the runs are bit-identical (tests/test_closed_loop_artifacts.py), the
    sweep samples at 10 ms, so the settling time may round up by one sample."""
    point = {"M2": 1.2e5, "plant.K": 3e7}  # a bare name sets the plant's: the controller is told nothing
    starts = sweep.start_values(point, sweep.closed_loop_variables())
    assert starts == {"plant.M2": 1.2e5, "plant.K": 3e7}
    row = sweep.run_point(point, starts, CLOSED_LOOP_FMU.read_bytes(), SECONDS)
    assert row["error"] == ""
    plant = dict(scenario.PLANT, M2=1.2e5, K=3e7)
    controller = dict(scenario.CONTROLLER)
    r = master.run_fmpy(master.System(
        fmus={"plant": (PLANT_FMU, plant), "controller": (CONTROLLER_FMU, controller)},
        inputs={"controller.xr": master.reference_steps()},
        record=["plant.xp", "controller.u", "controller.w0_hat", "controller.xr"]), SECONDS, scenario.STEP)
    # Evaluated on the sweep's 10 ms samples: with the demo's sensor noise
    # (crane.scenario) the extremes of xp differ between 1 ms and 10 ms samples.
    r10 = r[::10]
    ks = list(step_times(r10)) + [len(r10)]
    steps = [step_metrics(r10, k0, k1) for k0, k1 in zip(ks[:-1], ks[1:])]
    settle = max(m["settling_time"] for m in steps)  # inf: a step not settled within its window
    assert row["settling_time"] == settle or abs(row["settling_time"] - settle) <= 0.01 + 1e-9
    assert row["overshoot"] == pytest.approx(max(m["overshoot"] for m in steps), rel=1e-6, abs=1e-6)
    assert row["final_error"] == pytest.approx(steps[-1]["final_error"], rel=1e-9, abs=1e-12)
    assert row["max_u"] == pytest.approx(np.abs(r["controller.u"][::10]).max(), rel=1e-12)
    truth = sweep.true_values(starts, r["plant.xp"][-1])
    assert row["w0_hat_error"] == pytest.approx(r["controller.w0_hat"][-1] / truth["w0"] - 1, abs=1e-9)


def test_grid_rows_heat_maps_and_failures(tmp_path):
    """A 2 x 2 grid with an enumeration by name, plus a refused value that
    is recorded as a failure while the other points run."""
    run = _sweep(tmp_path, "--workers", "2", "--param", "M2=3e4,1.2e5", "--param", "mode=adaptive,lqg")
    assert run.returncode == 0, run.stderr
    rows = _rows(tmp_path)
    assert len(rows) == 4
    assert {(r["M2"], r["mode"]) for r in rows} == {
        (m, c) for m in ("30000.0", "120000.0") for c in ("adaptive", "lqg")}
    assert all(r["error"] == "" for r in rows), [r["error"] for r in rows]
    assert all(float(r["max_u"]) > 0 for r in rows)
    # The controller is not told M2 (a bare name sets the plant's): it learns
    # the load and takes none for a contact.
    assert all(r["impact"] == "False" for r in rows), [r["t_impact"] for r in rows]
    for metric in sweep.METRICS:
        assert (tmp_path / f"{metric}.png").stat().st_size > 1000, metric
    assert "points per minute" in run.stderr

    bad = _sweep(tmp_path / "bad", "--workers", "1", "--param", "plant.M2=-1,6e4")
    assert bad.returncode == 0, bad.stderr
    rows = _rows(tmp_path / "bad")
    assert len(rows) == 2
    assert rows[0]["error"] and "M2" in rows[0]["error"], rows[0]
    assert rows[1]["error"] == "" and float(rows[1]["max_u"]) > 0


@pytest.mark.parametrize("arg, message", [
    ("nonsense=1,2", "no such parameter"),
    ("mode=fast", "is not one of"),
    ("M2", "expected NAME=V1,V2"),
])
def test_bad_arguments_are_refused_clearly(tmp_path, arg, message):
    run = _sweep(tmp_path, "--param", arg)
    assert run.returncode == 2 and message in run.stderr, run.stderr


def test_the_same_command_runs_on_a_dask_cluster_started_by_hand(tmp_path):
    """`dask scheduler` and `dask worker` on localhost, as a user starts
    them on their machines; every point must run on that worker."""
    env = dict(os.environ)
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    sched_file = tmp_path / "scheduler.json"
    scheduler = subprocess.Popen(
        dask + ["--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(sched_file)],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = None
    try:
        for _ in range(300):
            if sched_file.exists() and sched_file.stat().st_size:
                break
            time.sleep(0.1)
        import json

        address = json.loads(sched_file.read_text())["address"]
        worker = subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nworkers", "1",
             "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1", "--name", "by-hand"],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        from dask.distributed import Client

        with Client(address, timeout=60) as c:
            c.wait_for_workers(1, timeout=120)
            workers = set(c.scheduler_info()["workers"])
        out = tmp_path / "study"
        run = _sweep(out, "--scheduler", address, "--param", "M2=3e4,1.2e5", "--param", "K=3e7,5e7")
        assert run.returncode == 0, run.stderr
        rows = _rows(out)
        assert len(rows) == 4 and all(r["error"] == "" for r in rows)
        assert {r["worker"] for r in rows} <= workers and all(r["worker"] for r in rows), (rows, workers)
        assert address in run.stderr
    finally:
        for p in (worker, scheduler):
            if p is not None:
                p.terminate()
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()


def test_a_point_leaves_the_process_fit_for_the_next_simulation():
    """The container of the closed-loop FMU keeps the first instance's logger
    callback after that instance is freed and calls it from the next one; a
    point must therefore not hand it a callback of its own (it once crashed
    the next simulate_fmu in the same process). Run apart, in a subprocess."""
    code = (
        "from fmpy import simulate_fmu\n"
        "from crane.cosim import master, sweep\n"
        "from crane.paths import CLOSED_LOOP_FMU\n"
        "v = sweep.closed_loop_variables()\n"
        "row = sweep.run_point({'plant.M2': -1.0}, sweep.start_values({'plant.M2': -1.0}, v),\n"
        "                      CLOSED_LOOP_FMU.read_bytes(), 1.0)\n"
        "assert 'M2 = -1 is out of range' in row['error'], row['error']\n"
        "sweep.run_point({}, {}, CLOSED_LOOP_FMU.read_bytes(), 1.0)\n"
        "r = simulate_fmu(str(CLOSED_LOOP_FMU), stop_time=1.0, output_interval=0.01,\n"
        "                 input=sweep.closed_loop_inputs(master.reference_steps(), 1.0, 0.01), output=['xp'])\n"
        "print('fine', r['xp'][-1])\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0 and "fine" in run.stdout, (run.returncode, run.stderr[-2000:])


def test_an_instance_reset_between_points_gives_what_a_new_one_gives():
    """A worker keeps one instance and resets it (fmi2Reset) between points:
    a point after others, a refused start value among them, gives the
    same outputs, bit for bit, as on a new instance."""
    fmu = CLOSED_LOOP_FMU.read_bytes()
    h = sweep.OUTPUT_INTERVAL
    xr = np.where(np.arange(501) * h < 2.0, 0.5, 0.3)  # a step at 2 s
    outputs = ["xp", "u", "w0_hat", "Kx_hat"]
    loaded = sweep._loaded(fmu)
    loaded.discard()
    fresh = sweep.simulate(fmu, {}, xr, h, outputs)
    assert loaded.instance is not None  # kept for the next point
    other = sweep.start_values({"M2": 1.2e5, "seed": 7, "mode": "lqg"}, sweep.closed_loop_variables())
    assert not np.array_equal(sweep.simulate(fmu, other, xr, h, outputs), fresh)  # left with other values
    assert np.array_equal(sweep.simulate(fmu, {}, xr, h, outputs), fresh)
    with pytest.raises(Exception, match="fmi2SetReal"):
        sweep.simulate(fmu, {"plant.M2": -1.0}, xr, h, outputs)
    assert loaded.instance is None  # a failed point's instance is freed, not reset
    sweep.simulate(fmu, other, xr, h, outputs)
    assert np.array_equal(sweep.simulate(fmu, {}, xr, h, outputs), fresh)
    assert np.ptp(fresh[:, 0]) > 0.1  # the run does something


@pytest.mark.parametrize("n_points, n_workers", [(1, 1), (7, 2), (96, 1), (96, 2), (300, 2), (1000, 3)])
def test_batches_cover_every_point_once_in_order(n_points, n_workers):
    b = sweep.batches(n_points, n_workers)
    assert [i for r in b for i in r] == list(range(n_points))
    assert all(len(r) > 0 for r in b)
    assert len(b) >= min(n_points, sweep.TASKS_PER_WORKER * n_workers)  # enough to keep every worker busy


def test_points_in_threads_of_one_worker_each_have_their_own_instance():
    """A Dask worker may run tasks in several threads: each thread gets its
    own instance, so points run side by side give what they give alone."""
    from concurrent.futures import ThreadPoolExecutor

    fmu = CLOSED_LOOP_FMU.read_bytes()
    h = sweep.OUTPUT_INTERVAL
    xr = np.where(np.arange(301) * h < 1.0, 0.5, 0.3)
    v = sweep.closed_loop_variables()
    starts = [sweep.start_values({"M2": m}, v) for m in (3e4, 6e4, 9e4, 1.2e5)] * 2
    alone = [sweep.simulate(fmu, s, xr, h, ["xp", "u"]) for s in starts]
    with ThreadPoolExecutor(2) as pool:
        side_by_side = list(pool.map(lambda s: sweep.simulate(fmu, s, xr, h, ["xp", "u"]), starts))
    assert all(np.array_equal(a, b) for a, b in zip(alone, side_by_side))
    assert not np.array_equal(alone[0], alone[3])
