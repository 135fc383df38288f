"""The controller's hold after an impact against a command planned on the
nonlinear oracle (hold_bound.nonlinear_plan, beside it), both on the CranePlant
FMU: `compare` for one contact of the grid (used by
tests/test_hold_bound.py), and docs/img/hold_plan.png for the grid's
fastest approaches (150 mm/s) onto soil and timber with light contact
damping. A few minutes:

    python research/hold_plan.py [out.png]
"""
import sys
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from fmpy import simulate_fmu  # noqa: E402

import hold_bound as hb  # noqa: E402
from crane.cosim import impact_grid as ig  # noqa: E402
from crane.oracles import nonlinear_model as nm  # noqa: E402
from crane.paths import PLANT_FMU  # noqa: E402

CASES = [(3e6, 0.05, 0.15), (3e7, 0.05, 0.15)]
PLAN, CLOSED = 1.5, 1.5  # s of plan, then s of closed valve
RECORD = ig.RECORD + ["plant." + n for n in ("xp", "xL", "p1", "p2", "xv")] + ["controller.u"]


def replay(case, command):
    """The plant FMU alone under the command (one value a step)."""
    t = np.arange(len(command)) * hb.H
    signal = np.array(list(zip(t, command, np.zeros_like(t))),
                      dtype=[("time", float), ("u", float), ("f", float)])
    return simulate_fmu(str(PLANT_FMU), start_values=ig.obstacle(*case[:2]), input=signal, step_size=hb.H,
                        output_interval=hb.H, stop_time=t[-1], output=["xp", "vp", "f_contact"])


def compare(case, log=print):
    """(t from detection, the closed loop's run, the plan's replay, plan)."""
    k, zeta, _ = case
    run = ig.lower_onto(*case, after=PLAN + CLOSED, record=RECORD)
    kd = ig.figures(run)["k_detect"]
    q = nm.Parameters(obstacle=True, x_obstacle=ig.X_OBSTACLE, k_obstacle=k,
                      d_obstacle=2 * zeta * np.sqrt(k * ig.M2), load_holding=True)
    n = int(round(PLAN / hb.H))
    # From the valve closed at detection: a start that does not depend on the
    # controller's hold (from the hold's own command the local search stays
    # near it, with the load pressed on the obstacle as the hold leaves it).
    score, u, _ = hb.nonlinear_plan(hb.plant_state(run, kd), np.zeros(n), q, log=log)
    command = np.r_[run["controller.u"][:kd], u, np.zeros(int(round(CLOSED / hb.H)))]
    return run["time"][kd], run, replay(case, command), command


def main(out=Path(__file__).resolve().parents[1] / "docs" / "img" / "hold_plan.png"):
    fig, ax = plt.subplots(3, len(CASES), figsize=(11, 8), sharex=True, squeeze=False)
    for c, case in enumerate(CASES):
        print(f"planning {case}", flush=True)
        td, run, plan, command = compare(case, log=lambda s: print("  " + s, flush=True))
        t_run, t_plan = run["time"] - td, plan["time"] - td
        a = ax[0, c]
        a.plot(t_run, 1e3 * run["plant.vp"], label="the controller's hold")
        a.plot(t_plan, 1e3 * plan["vp"], label="planned command")
        a.axhspan(-1, 1, color="g", alpha=0.15, label="±1 mm/s")
        a.axvline(ig.HOLD_AFTER, color="k", lw=0.6)
        a.set_ylim(-30, 30)
        a.set_ylabel("vP (mm/s)")
        a.set_title(f"k {case[0]:.0e} N/m, ζ {case[1]}, {1e3 * case[2]:.0f} mm/s")
        a.legend(fontsize=8)
        a = ax[1, c]
        a.plot(t_run, 1e-3 * run["plant.f_contact"])
        a.plot(t_plan, 1e-3 * plan["f_contact"])
        a.set_ylabel("f_contact (kN)")
        a = ax[2, c]
        a.plot(t_run, run["controller.u"])
        a.plot(np.arange(len(command)) * hb.H - td, command)
        a.set_ylabel("u")
        a.set_xlabel("time from detection (s)")
        late = t_plan >= ig.HOLD_AFTER
        print(f"  {case}: max |vP| from +0.3 s: hold {1e3 * ig.figures(run)['v_hold']:.2f}, "
              f"plan {1e3 * np.abs(plan['vp'][late]).max():.2f} mm/s", flush=True)
    for a in ax.flat:
        a.grid(True)
        a.set_xlim(-0.1, PLAN + CLOSED)
    fig.suptitle("After the impact: the controller's hold and a command planned on the nonlinear model "
                 "(research/hold_bound.py), on the plant FMU", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=80)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*map(Path, sys.argv[1:]))
