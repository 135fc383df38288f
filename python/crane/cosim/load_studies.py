"""The load the controller is not told, and load changes at run time
(docs/model.md §9, the load estimate M2_hat): the report's experiment over
loads and stiffnesses through the parameter study (crane.cosim.sweep), and load
changes as cases of plain arguments for crane.cosim.cluster.map_cases, with their
figures. The controller runs at its defaults (as crane.scenario sets them
for the nonlinear plant's dead band) and is told nothing of the load.

    experiment_grid(model, seeds, out_dir, workers=None) -> rows
    load_change(model, m2_before, m2_after, when, seed=1) -> figures
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from crane import scenario
from crane.cosim import master
from crane.cosim.closed_loop_metrics import step_metrics, step_times

PRIOR = 6e4  # kg: the controller's default M2, the load estimate's prior
LOADS = (3e4, 4.5e4, 9e4, 1.2e5, 1.5e5)  # kg: the plant's M2, 0.5 ... 2.5 times the prior
STIFFNESSES = (3e7, 5e7, 7e7)  # N/m: the arm's K, the default 5e7 and ±40 %
# A load change 0.2 s into the reference step at 30 s (the load moving), or
# halfway to the next one (at rest).
CHANGE_AT = {"move": 30.2, "rest": 35.0}
AFTER = 20.0  # s: the estimates are judged from the change + AFTER to the end
STOP = scenario.STOP


def starts(model: str, m2: float, seed: int, K: float | None = None) -> tuple[dict, dict]:
    """The plant's and the controller's start values: the plant's load and
    sensor noise; the controller's defaults (with crane.scenario's dead-band
    compensation on the nonlinear plant)."""
    plant = {"model": model, "M2": m2, **scenario.SENSOR_NOISE, "seed": seed}
    if K is not None:
        plant["K"] = K
    controller = dict(scenario.CONTROLLER) if scenario.is_nonlinear(plant) else {}
    return plant, controller


def experiment_grid(model: str, seeds, out_dir: Path, workers: int | None = None) -> list[dict]:
    """The report's experiment (60 s, steps every 10 s) at every load x
    stiffness x seed, the plant's only (the controller is told nothing),
    through crane.cosim.sweep: a row per point with its settling, overshoot,
    impact and the estimates' errors against the plant's truth."""
    from crane.cosim import sweep

    params = [("plant.M2", list(LOADS)), ("plant.K", list(STIFFNESSES)), ("plant.seed", list(seeds)),
              ("plant.model", [model])]
    if model != "nonlinear":
        params.append(("controller.u_db", [0.0]))  # no dead band to compensate
    return sweep.run(params, Path(out_dir), STOP, workers=workers, progress=False)


def load_change(model: str, m2_before: float, m2_after: float, when: str, seed: int = 1) -> dict:
    """The report's experiment with the plant's M2 changed at CHANGE_AT[when]
    (its tunable parameter; the controller not told). Figures: whether an
    impact was latched, the worst overshoot of the steps after the change,
    and the largest relative errors of w0_hat, Kx_hat and M2_hat at rest
    from the change + AFTER on: at the end of each reference step's hold
    (the last sample before the next step, and the run's end), against the
    plant's truth for the new load at the held position (the nonlinear
    plant's linearization there)."""
    from crane.oracles.truth import plant_values

    plant, controller = starts(model, m2_before, seed)
    t_change = CHANGE_AT[when]
    s = master.closed_loop(plant, controller, events=[(t_change, "plant.M2", m2_after)])
    s.record = ["plant.xp", "controller.xr", "controller.impact", "controller.w0_hat", "controller.Kx_hat",
                "controller.M2_hat"]
    r = master.run_fmpy(s, STOP, scenario.STEP)
    t = r["time"]
    ks = list(step_times(r)) + [len(t)]
    after = [step_metrics(r, k0, k1) for k0, k1 in zip(ks[:-1], ks[1:]) if t[k1 - 1] > t_change]
    at_rest = [k - 1 for k in ks[1:] if t[k - 1] >= t_change + AFTER]
    errors = {"w0": 0.0, "Kx": 0.0, "M2": 0.0}
    for k in at_rest:
        truth = plant_values(dict(plant, M2=m2_after), float(r["plant.xp"][k]))
        for name, true in (("w0", truth["w0"]), ("Kx", truth["Kx"]), ("M2", m2_after)):
            errors[name] = max(errors[name], abs(float(r[f"controller.{name}_hat"][k]) / true - 1.0))
    return {
        "model": model, "m2_before": m2_before, "m2_after": m2_after, "when": when, "seed": seed,
        "impact": bool(r["controller.impact"].any()),
        "overshoot": max(m["overshoot"] for m in after),
        "settled": all(np.isfinite(m["settling_time"]) for m in after),
        **{f"{name}_error": e for name, e in errors.items()},
    }
