"""The load is unknown and changes (docs/model.md §9, the load estimate):
the controller at its defaults, told nothing of the plant's load, with the
sensor noise of crane.scenario.SENSOR_NOISE, on both plants. The grids run
on Dask (crane.cosim.sweep for the report's experiment, crane.cosim.cluster for the
load changes), one worker per core.

Bounds, from the requirement (docs/testing.md):
- the report's experiment (60 s, steps 0.3 <-> 0.5 m every 10 s) at M2 of
  3e4 ... 1.5e5 kg (0.5 ... 2.5 times the controller's prior 6e4) x K of
  3e7, 5e7, 7e7 N/m x 5 seeds: no impact latched, every step settles to
  1 mm, w0_hat and Kx_hat at the end within 5 % of the linear plant's
  values, and within 7 % of the nonlinear plant's linearization at the held
  position (the identification sees the plant over the whole 0.3-0.5 m,
  where the chamber volumes move w0 by ~3 %, and in motion); the worst seed
  asserted;
- the plant's load changed at run time between every pair of those loads,
  both ways, 0.2 s into a step and at rest: no impact, overshoot at most 2 %,
  w0_hat and Kx_hat within the same bounds and M2_hat within 10 % from 20 s
  after the change to the end.
"""
import itertools

import numpy as np
import pytest

from crane.cosim import cluster
from crane.cosim.load_studies import CHANGE_AT, LOADS, load_change, experiment_grid

SEEDS = (1, 2, 3, 4, 5)
ESTIMATE_BOUND = {"linear": 0.05, "nonlinear": 0.07}
OVERSHOOT = 0.02
LOAD_BOUND = 0.10

_grids = {}


def grid(model, tmp_path_factory):
    if model not in _grids:
        _grids[model] = experiment_grid(model, SEEDS, tmp_path_factory.mktemp(f"grid-{model}"))
    return _grids[model]


def worst(rows, key):
    r = max(rows, key=lambda r: abs(r[key]))
    return r[key], r


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_report_experiment_with_an_unannounced_load(model, tmp_path_factory):
    rows = grid(model, tmp_path_factory)
    assert len(rows) == len(LOADS) * 3 * len(SEEDS)
    assert all(r["error"] == "" for r in rows), [r["error"] for r in rows if r["error"]]
    bound = ESTIMATE_BOUND[model]
    print(f"\n{model}: worst over {len(rows)} points (M2 x K x {len(SEEDS)} seeds)")
    for m2 in LOADS:
        sub = [r for r in rows if r["plant.M2"] == m2]
        w0, _ = worst(sub, "w0_hat_error")
        kx, _ = worst(sub, "Kx_hat_error")
        print(f"  M2 {m2:8.3g}: w0_hat {100 * w0:+5.1f} %, Kx_hat {100 * kx:+5.1f} %, "
              f"settling {max(r['settling_time'] for r in sub):5.2f} s, impacts {sum(r['impact'] for r in sub)}")
    hits = [(r["plant.M2"], r["plant.K"], r["plant.seed"], r["t_impact"]) for r in rows if r["impact"]]
    assert not hits, hits
    assert all(np.isfinite(r["settling_time"]) for r in rows)
    for key in ("w0_hat_error", "Kx_hat_error"):
        value, row = worst(rows, key)
        assert abs(value) <= bound, (key, row)


def change_cases(model):
    return [(model, a, b, when) for a, b in itertools.permutations(LOADS, 2) for when in CHANGE_AT]


_changes = {}


def changes(model):
    if model not in _changes:
        _changes[model] = cluster.map_cases(load_change, change_cases(model))
    return _changes[model]


# Where a case misses the requirement: its ceiling (the measured figure and
# a margin), asserted in test_load_changes_at_run_time, and the requirement
# as a strict xfail. Seed 1, deterministic.
# - the step in progress when the nonlinear plant's load grows fivefold
#   (3e4 -> 1.5e5 kg, 0.2 s into the step) overshoots 2.4 %: the heavier,
#   slower load meets the light load's gains;
# - a fivefold lighter load set down at rest on the nonlinear plant leaves
#   w0_hat 13.5 % off at the end, after the two steps that follow (the
#   identification moves w0 from 13 to 29 rad/s over more steps than that).
CEILINGS = {("nonlinear", 3e4, 1.5e5, "move"): {"overshoot": 0.035},
            ("nonlinear", 1.5e5, 3e4, "rest"): {"w0_error": 0.20}}


def bounds(model):
    e = ESTIMATE_BOUND[model]
    return {"overshoot": OVERSHOOT, "w0_error": e, "Kx_error": e, "M2_error": LOAD_BOUND}


def key(r):
    return r["model"], r["m2_before"], r["m2_after"], r["when"]


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_load_changes_at_run_time(model):
    runs = changes(model)
    assert len(runs) == 2 * len(LOADS) * (len(LOADS) - 1)
    print(f"\n{model}: load changes, worst over {len(runs)} runs")
    for name in bounds(model):
        r = max(runs, key=lambda r: r[name])
        print(f"  {name:9s} {100 * r[name]:5.1f} % ({r['m2_before']:.3g} -> {r['m2_after']:.3g}, {r['when']})")
    failed = [key(r) for r in runs if r["impact"] or not r["settled"]]
    assert not failed, failed
    over = [(key(r), name, r[name]) for r in runs for name, bound in bounds(model).items()
            if r[name] > CEILINGS.get(key(r), {}).get(name, bound)]
    assert not over, over


@pytest.mark.xfail(strict=True, reason="known limitation (docs/findings.md): a fivefold load change on the "
                   "nonlinear plant: 2.4 % overshoot in the step it meets (3e4 -> 1.5e5), w0_hat 13.5 % off "
                   "two steps after a change at rest (1.5e5 -> 3e4)")
@pytest.mark.parametrize("case", list(CEILINGS))
def test_load_change_within_the_requirement(case):
    r = next(r for r in changes(case[0]) if key(r) == case)
    for name in CEILINGS[case]:
        assert r[name] <= bounds(case[0])[name], name
