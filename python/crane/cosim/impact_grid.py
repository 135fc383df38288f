"""Impact detection across contacts (docs/model.md §9): the nonlinear plant
with its load-holding valves lowers the load from rest at 0.4 m (the
controller at its defaults, u_max = 1 so the valve reaches 150 mm/s, the
reference a ramp at the approach speed from t = 1 s) onto an obstacle at
x_obstacle = 0.3 m of stiffness k and contact damping ratio zeta
(d = 2 zeta sqrt(k M2)); the latency, hold and force figures of a run.
Used by tests/test_impact_grid.py and the demo (python/crane/demos/demo_impact.py).

    lower_onto(k, zeta, v, after=3.0, record=RECORD, m2_factor=1.0, noise_seed=None) -> run
    figures(run) -> dict
    force_noise(run, k_contact, start, end=inf) -> sigma_f
    noisy_force_ratio(run, figures, sigma_f) -> float
    table(cases, run=lower_onto) -> markdown lines
"""
import numpy as np

from crane.cosim import master

H = 1e-3
M2 = 6e4  # the plant's default load
X0, X_OBSTACLE = 0.4, 0.3  # the plant's start xp0 and default x_obstacle
HOLD_SPEED, HOLD_AFTER = 1e-3, 0.3  # m/s, s
FORCE_AFTER = 0.5  # s
LATENCY = 0.030  # s: detection from the contact force first exceeding F_min
FORCE_ERROR = 0.15  # relative, from FORCE_AFTER after detection
SIGMAS = 6.0  # standard deviations: the detection floor's, and the noisy force bound's
U_MAX = 1.0  # the controller's command limit: the valve reaches 150 mm/s
X_END = 0.1  # m: where the lowering reference ends, below every obstacle

# Both ends of each range (stiffness, damping ratio, approach speed) and four
# points inside: 12 cases.
CORNERS = [(k, z, v) for k in (3e6, 1e9) for z in (0.05, 0.5) for v in (0.02, 0.15)]
INSIDE = [(1e7, 0.3, 0.10), (3e7, 0.2, 0.08), (3e7, 0.05, 0.15), (1e8, 0.1, 0.05)]
CASES = CORNERS + INSIDE

# The sensor noise the controller's defaults assume (standard deviations
# per sample of xp, pLe, aL), as the plant's parameters.
SENSOR_NOISE = {"sigma_xp": 1e-4, "sigma_pLe": 5e4, "sigma_aL": 0.05}

RECORD = ["plant.vp", "plant.vL", "plant.f_contact", "controller.impact", "controller.impact_cause",
          "controller.f_impact_hat", "controller.f_impact_min", "controller.M2_hat", "controller.M2_hat_std"]


def obstacle(k, zeta):
    return {"model": 2, "obstacle": True, "x_obstacle": X_OBSTACLE, "k_obstacle": k,
            "d_obstacle": 2 * zeta * np.sqrt(k * M2), "load_holding": True}


def lower_onto(k, zeta, v, after=3.0, record=RECORD, m2_factor=1.0, noise_seed=None):
    """The run: from rest, a ramp at v from t = 1 s, until `after` s past
    the nominal contact; with the plant's load M2 times `m2_factor` (the
    controller not told; the obstacle the same), and with SENSOR_NOISE of
    that seed unless `noise_seed` is None."""
    t_contact = 1.0 + (X0 - 0.01 - X_OBSTACLE) / v
    plant = {**obstacle(k, zeta), "M2": m2_factor * M2}
    if noise_seed is not None:
        plant.update(SENSOR_NOISE, seed=noise_seed)
    s = master.closed_loop(plant, {"u_db": 0.05, "t_adapt": 0.0, "u_max": U_MAX},
                           xr=lambda t: X0 if t < 1.0 else max(X_END, X0 - v * (t - 1.0)))
    s.record = list(record)
    return master.run_fmpy(s, t_contact + after, H)


def figures(r):
    """Latencies from the first contact and from the F_min crossing, the
    hold (max |vp| from HOLD_AFTER after detection, and from when on |vp|
    stays below HOLD_SPEED) and the force estimate's largest relative error
    from FORCE_AFTER after detection: relative to f_contact, or to F_min
    where the contact carries less (no estimate resolves a force below the
    detectability floor; a load that has left the obstacle is judged by
    how close to 0 its estimate is against F_min)."""
    t, fc = r["time"], r["plant.f_contact"]
    k0 = np.argmax(fc > 0)
    kd = np.argmax(r["controller.impact"] > 0)
    f_min = r["controller.f_impact_min"][k0]
    km = np.argmax(fc > f_min)
    vp = np.abs(r["plant.vp"])
    late = t >= t[kd] + FORCE_AFTER
    err = np.abs(r["controller.f_impact_hat"][late] - fc[late]) / np.maximum(fc[late], f_min)
    moving = np.nonzero(vp[kd:] >= HOLD_SPEED)[0]
    return {
        "detected": bool(r["controller.impact"].any()),
        "cause": int(r["controller.impact_cause"][min(kd + 1, len(t) - 1)]),
        "v_contact": -r["plant.vL"][k0],
        "f_min": f_min,
        "passes_f_min": bool((fc > f_min).any()),
        "at_once": bool((fc > f_min).any()) and t[km] - t[k0] <= H,
        "m2_hat": r["controller.M2_hat"][k0],
        "m2_hat_std": r["controller.M2_hat_std"][k0],
        "from_contact": t[kd] - t[k0],
        "from_f_min": t[kd] - t[km],
        "k_contact": k0,
        "k_detect": kd,
        "v_hold": vp[t >= t[kd] + HOLD_AFTER].max(),
        "t_hold": (moving[-1] + 1) * H if len(moving) else 0.0,
        "force_error": err.max(),
        "lifts_off": bool(fc[late].min() <= 0.0),
    }


def force_noise(r, k_contact, start, end=np.inf):
    """sigma_f, the force estimate's noise: the standard deviation of
    f_impact_hat from `start` to 50 ms before the contact (sample
    k_contact), or to `end` where that is earlier, where the estimate of a
    free load is noise alone ((1)+(2) are exact on the plant)."""
    t = r["time"]
    free = (t >= start) & (t < end) & (np.arange(len(t)) < k_contact - int(0.05 / H))
    return r["controller.f_impact_hat"][free].std()


def noisy_force_ratio(r, f, sigma_f):
    """The force bound under noise as a ratio, passed below 1: the largest
    |f_hat - f_c| / (FORCE_ERROR f_c + SIGMAS sigma_f) from FORCE_AFTER
    after detection (f: the run's figures). The relative bound is reachable
    only where the contact force exceeds SIGMAS sigma_f / FORCE_ERROR."""
    late = r["time"] >= r["time"][f["k_detect"]] + FORCE_AFTER
    fc, fh = r["plant.f_contact"][late], r["controller.f_impact_hat"][late]
    return (np.abs(fh - fc) / (FORCE_ERROR * fc + SIGMAS * sigma_f)).max()


HEADER = ["| k (N/m) | zeta | v (mm/s) set (at contact) | F_min (kN) | criterion | latency from contact (ms) | "
          "from F_min (ms) | max abs(vp) from +0.3 s (mm/s) | abs(vp) < 1 mm/s from (s) | "
          "force error from +0.5 s (%) |",
          "|---|---|---|---|---|---|---|---|---|---|"]


def row(case, f):
    k, zeta, v = case
    from_f_min = "at once" if f["at_once"] else f"{1e3 * f['from_f_min']:.0f}"
    return (f"| {k:.0e} | {zeta} | {1e3 * v:.0f} ({1e3 * f['v_contact']:.0f}) | {1e-3 * f['f_min']:.1f} | "
            f"{['-', 'aL', 'force'][f['cause']]} | {1e3 * f['from_contact']:.0f} | {from_f_min} | "
            f"{1e3 * f['v_hold']:.2f} | {f['t_hold']:.2f} | {force_error(f)} |")


def force_error(f):
    """The force error as the table gives it: in %, and whether the load
    leaves the obstacle (f_contact 0 at some time from FORCE_AFTER)."""
    return f"{100 * f['force_error']:.1f}" + (" (leaves it)" if f["lifts_off"] else "")


def table(cases, run=lower_onto):
    """The table's lines (markdown) for the cases."""
    return list(HEADER) + [row(c, figures(run(*c))) for c in cases]
