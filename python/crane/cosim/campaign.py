"""A seeded random validation campaign of impact detection and the hold
after it (docs/model.md §9) over the whole envelope, on Dask
(crane.cosim.cluster.map_cases): the impact grid's requirements
(crane.cosim.impact_grid, tests/test_impact_grid.py) judged on scenarios that no
constant was tuned on.

A scenario: the nonlinear plant (model 2) lowers its load from rest at
X0 onto an obstacle of stiffness k (3e6 … 1e9 N/m, log-uniform) and
damping ratio zeta (0.05 … 0.5; d_obstacle = 2 zeta sqrt(k M2), M2 the
plant's load) lying 1 … 20 cm below the load, by a reference ramp at
20 … 150 mm/s or by a reference step (the controller's own motion makes the
approach, up to the valve's 150 mm/s at u_max = 1: the true contact speed
is recorded), both down to X_END below every obstacle. The controller at
its defaults as a user gets them (crane.scenario.CONTROLLER, u_max as the
grid's) in one of four modes: proportional (the P law: the proportional
mode, or the adaptive mode before t_adapt, which identifies meanwhile and
gives the hold its identified model), fixed (PID type, the given model),
adaptive after t_adapt (the report's kind of reference steps, above the
obstacle, for LEARN_TIME s before the approach) or lqg. The plant's M2 is
0.5 … 2.5 times the controller's prior, the controller not told; sensor
noise off or at the default levels with a drawn seed; the load-holding
valves on or off. Each run goes through the closed-loop FMU at a 1 ms
output interval until AFTER s past the later of the contact and the
detection (or stops NO_CONTACT s past the nominal arrival without one).

Requirements (pass flags): detection within LATENCY of the contact force
first exceeding F_min, no impact latched before the first contact, max
true |vp| below HOLD_SPEED from 0.3 s and from 1 s after detection, the
resting contact force at most REST_RATIO times the static load (the
plant's F0, docs/model.md §3.3), the force estimate within 15 % from
0.5 s after detection (under noise 15 % + 6 sigma_f, crane.cosim.impact_grid).

    draw(n, seed) -> list of scenarios (plain dicts)
    run_scenario(scenario) -> row (dict; never raises)
    traces(scenario) -> (row, run): the row and the recorded signals
    metrics(run, t_approach, noisy) -> dict
    summary(rows) -> markdown lines
    run(n, seed, out_dir, scheduler=None, workers=None, progress=True) -> rows
    main(argv)   # scripts/campaign --n N --seed S [--scheduler ADDR] [--workers W] [--out DIR]
                 #                  [--fmu PATH | --fmu-dir DIR]

Writes out_dir/results.csv (a row per scenario: its draw, every metric, the
pass flags), out_dir/summary.md (the pass rate of each requirement, overall
and per factor), out_dir/pass_rate.png (against k and the contact speed)
and out_dir/worst.png (the worst cases' traces, run again recording them).
The workers read the closed-loop FMU from its path (`fmu`, else
crane.paths.CLOSED_LOOP_FMU, resolved where the campaign starts).
"""
from __future__ import annotations

import argparse
import contextlib
import csv
import functools
import io
import sys
import time
from pathlib import Path

import numpy as np

from crane import paths, scenario
from crane._extras import pyplot
from crane.cosim import master, sweep
from crane.cosim import impact_grid as grid
from crane.cosim.impact_grid import FORCE_ERROR, H, HOLD_AFTER, HOLD_SPEED, LATENCY, U_MAX, X0, X_END
from crane.cosim.load_studies import PRIOR
from crane.oracles.nonlinear_model import Parameters

# The seeds: the hold's constants are tuned on TUNING_SEED's draws and
# checked on CHECK_SEED's (tests/test_campaign.py), never asserted on the
# tuning seed.
TUNING_SEED, CHECK_SEED = 1, 2

# The envelope.
K_RANGE = (3e6, 1e9)  # N/m, log-uniform: soil … steel
ZETA_RANGE = (0.05, 0.5)  # contact damping ratio
RAMP_SPEEDS = (0.02, 0.15)  # m/s
HEIGHTS = (0.01, 0.20)  # m: the load above the obstacle at the start
M2_FACTORS = (0.5, 2.5)  # the plant's M2 over the controller's prior
APPROACHES = ("ramp", "step")
MODES = ("proportional", "fixed", "adaptive", "lqg")  # the law at the contact
P_BY = ("proportional", "adaptive")  # the controller's mode for the P law (adaptive: before t_adapt)

# The run.
REST = 2.0  # s at rest before the approach (every mode but adaptive)
LEARNING = master.reference_steps(levels=(X0 + 0.2, X0, X0 + 0.2, X0), period=10.0)  # adaptive: t_adapt 10 s
LEARN_TIME = 40.0  # s: the steps above, the last one settled at X0, then the approach
AFTER = 3.0  # s past the later of the contact and the detection
NO_CONTACT = 5.0  # s past the nominal arrival: a run without contact stops
CHUNK = 250  # steps between the stop tests
HOLD_LATE = 1.0  # s after detection: the hold's second bound
REST_WINDOW = 0.2  # s: the resting contact force, the mean over the run's last REST_WINDOW
REST_RATIO = 1.5  # the resting contact force over the static load, at most
STATIC_LOAD = Parameters().F0  # N: the plant's static load F0 (docs/model.md §3.3)
DEFLECTION = Parameters().F0 / Parameters().K  # m: the arm's spring at rest, xL = xP - F0/K

OUTPUTS = ["xp", "vp", "vL", "f_contact", "f_impact_hat", "f_impact_min", "M2_hat", "M2_hat_std"]
REQUIREMENTS = {
    "latency": f"detected within {1e3 * LATENCY:.0f} ms of F_min",
    "no_false_alarm": "no impact before the contact",
    "hold": f"max |vp| < {1e3 * HOLD_SPEED:g} mm/s from +{HOLD_AFTER:g} s",
    "hold_late": f"max |vp| < {1e3 * HOLD_SPEED:g} mm/s from +{HOLD_LATE:g} s",
    "rest": f"resting force <= {REST_RATIO:g} x static load",
    "force": "force estimate within 15 % (+ 6 sigma_f)",
}


# ----- the draw --------------------------------------------------------------------

def draw(n: int, seed: int) -> list[dict]:
    """n scenarios from numpy's default_rng(seed). Each scenario draws all
    its factors in one order, so draw(n, seed) is the start of
    draw(m, seed) for m > n."""
    rng = np.random.default_rng(seed)
    return [_scenario(rng, i, seed) for i in range(n)]


def _scenario(rng, index: int, seed: int) -> dict:
    lk = np.log10(K_RANGE)
    k = float(10 ** rng.uniform(*lk))
    zeta = float(rng.uniform(*ZETA_RANGE))
    approach = APPROACHES[int(rng.integers(len(APPROACHES)))]
    v_ramp = float(rng.uniform(*RAMP_SPEEDS))
    height = float(rng.uniform(*HEIGHTS))
    mode = MODES[int(rng.integers(len(MODES)))]
    p_by = P_BY[int(rng.integers(len(P_BY)))]
    m2_factor = float(rng.uniform(*M2_FACTORS))
    noise = bool(rng.integers(2))
    noise_seed = int(rng.integers(1, 2 ** 31))
    load_holding = bool(rng.integers(2))
    return {"index": index, "seed": seed, "k": k, "zeta": zeta, "approach": approach,
            "v_ramp": v_ramp if approach == "ramp" else None, "height": height, "mode": mode,
            "controller_mode": p_by if mode == "proportional" else mode,
            "m2_factor": m2_factor, "noise": noise, "noise_seed": noise_seed if noise else None,
            "load_holding": load_holding}


# ----- one run ---------------------------------------------------------------------

def t_approach(s: dict) -> float:
    """When the approach starts: after the learning steps in adaptive mode."""
    return LEARN_TIME if s["mode"] == "adaptive" else REST


def x_obstacle(s: dict) -> float:
    """The obstacle's top: the scenario's height below the load at rest at X0."""
    return X0 - DEFLECTION - s["height"]


def plant_start(s: dict) -> dict:
    m2 = s["m2_factor"] * PRIOR
    noise = ({**scenario.SENSOR_NOISE, "seed": s["noise_seed"]} if s["noise"]
             else dict.fromkeys(scenario.SENSOR_NOISE, 0.0))  # the closed-loop FMU starts noisy
    return {"model": 2, "M2": m2, "obstacle": True, "x_obstacle": x_obstacle(s), "k_obstacle": s["k"],
            "d_obstacle": 2 * s["zeta"] * np.sqrt(s["k"] * m2), "load_holding": s["load_holding"], **noise}


def controller_start(s: dict) -> dict:
    """The controller's defaults (crane.scenario, u_max as the grid's) in the
    scenario's mode; the P law of the adaptive mode with t_adapt past the
    run's end."""
    start = {**scenario.CONTROLLER, "u_max": U_MAX, "mode": s["controller_mode"]}
    if s["mode"] == "proportional" and s["controller_mode"] == "adaptive":
        start["t_adapt"] = run_limit(s)
    return start


def reference(s: dict, t: np.ndarray) -> np.ndarray:
    """xr at the times t: rest at X0 (or the learning steps), then the ramp
    or the step down to X_END."""
    ta = t_approach(s)
    before = LEARNING.sample(t) if s["mode"] == "adaptive" else np.full(len(t), X0)
    down = np.maximum(X_END, X0 - s["v_ramp"] * (t - ta)) if s["approach"] == "ramp" else np.full(len(t), X_END)
    return np.where(t < ta, before, down)


def arrival(s: dict) -> float:
    """The nominal contact time (a ramp's; a step's approach time is the
    controller's)."""
    return t_approach(s) + (s["height"] / s["v_ramp"] if s["approach"] == "ramp" else 0.0)


def _variables(fmu=None):
    return sweep.closed_loop_variables(fmu)


@functools.lru_cache(maxsize=4)
def _fmu_bytes(path: str, _mtime: int) -> bytes:
    return Path(path).read_bytes()


def start_values(s: dict, fmu=None) -> dict:
    """The closed-loop FMU's start values (enumerations by index)."""
    point = {f"plant.{k}": v for k, v in plant_start(s).items()}
    point.update({f"controller.{k}": v for k, v in controller_start(s).items()})
    return sweep.start_values(point, _variables(fmu))


def simulate(starts: dict, xr: np.ndarray, done, fmu=None) -> tuple[np.ndarray, int]:
    """The closed-loop FMU (sweep.closed_loop_path(fmu)) from t = 0 at the
    steps of H, xr[k] over step k,
    in chunks of CHUNK steps until done(rows so far) or the end of xr:
    (rows of OUTPUTS then `impact` as 0/1, impact_cause at the end). The FMU
    loaded once per process (crane.cosim.sweep), the rows in C (crane.cosim.jacobi)."""
    from crane.cosim.jacobi import Call, Instance, Loop

    path = sweep.closed_loop_path(fmu)
    loaded = sweep._loaded(_fmu_bytes(str(path), path.stat().st_mtime_ns))
    fmu = loaded.start(starts)
    try:
        vr = lambda names: [fmu.vars[n].valueReference for n in names]  # noqa: E731
        m, n = len(OUTPUTS), len(xr) - 1
        loop = Loop([Instance(fmu.fmu)], [Call(0, vr(OUTPUTS), 0), Call(0, vr(["impact"]), m, boolean=True)],
                    [Call(0, vr(["xr"]), m + 1)])
        rec = np.zeros((n + 1, m + 2))
        rec[:, m + 1] = xr
        k = 0
        while k <= n and not (k and done(rec[:k])):
            k1 = min(k + CHUNK, n + 1)
            loop.rows(rec, k, k1, n, 0.0, H)
            k = k1
        cause = int(fmu.reader(["impact_cause"])()[0])  # latched with the impact
        fmu.fmu.terminate()
    except BaseException:
        loaded.discard()
        raise
    return rec[:k], cause


def _stop_test(s: dict):
    """done(rows): AFTER past the later of the contact and the detection,
    or NO_CONTACT past the nominal arrival without a contact."""
    fc, imp = OUTPUTS.index("f_contact"), len(OUTPUTS)
    give_up = arrival(s) + NO_CONTACT

    def done(rows):
        t = (len(rows) - 1) * H
        touched = np.nonzero(rows[:, fc] > 0)[0]
        if not len(touched):
            return t >= give_up
        seen = np.nonzero(rows[:, imp])[0]
        later = max(touched[0], seen[0] if len(seen) else touched[0]) * H
        return t >= later + AFTER

    return done


def run_limit(s: dict) -> float:
    """The longest a run can last (s)."""
    return arrival(s) + NO_CONTACT + 2 * AFTER


def record(s: dict, log: io.StringIO | None = None, fmu=None) -> dict:
    """The run of a scenario as crane.cosim.impact_grid.figures takes it: time
    and the signals by their plant./controller. names. What the FMUs log
    (through fmpy's default logger, crane.cosim.sweep.run_point) goes to `log`."""
    t = np.arange(int(round(run_limit(s) / H)) + 1) * H
    with contextlib.redirect_stdout(log if log is not None else io.StringIO()):
        rows, cause = simulate(start_values(s, fmu), reference(s, t), _stop_test(s), fmu)
    r = {"time": t[:len(rows)], "controller.xr": rows[:, -1]}
    for i, name in enumerate(OUTPUTS):
        side = "plant" if name in ("xp", "vp", "vL", "f_contact") else "controller"
        r[f"{side}.{name}"] = rows[:, i]
    r["controller.impact"] = rows[:, len(OUTPUTS)]
    r["controller.impact_cause"] = cause * r["controller.impact"]
    return r


# ----- the metrics -----------------------------------------------------------------

def metrics(r: dict, t_approach: float, noisy: bool) -> dict:
    """The figures of a run (crane.cosim.impact_grid.figures, and the hold from
    +HOLD_LATE, the resting force, the false alarm) and a pass flag per
    requirement. σ_f is measured in the second at rest before the approach
    (crane.cosim.impact_grid.force_noise; during the approach the unknown load's
    error times aL adds to the estimate's noise). A contact whose force
    never exceeds F_min need not be detected (the latency), but then has
    no hold either."""
    t, fc, impact = r["time"], r["plant.f_contact"], r["controller.impact"] > 0
    out = dict.fromkeys(["cause", "v_contact", "f_min", "from_f_min", "t_contact", "t_detect", "v_hold",
                         "v_hold_late", "rest_ratio", "force_ratio", "sigma_f"], np.nan)
    contact, detected = bool((fc > 0).any()), bool(impact.any())
    out.update(contact=contact, detected=detected, passes_f_min=False,
               false_alarm=detected and (not contact or np.argmax(impact) < np.argmax(fc > 0)))
    if contact:
        out["t_contact"] = t[np.argmax(fc > 0)]
        out["rest_ratio"] = fc[t >= t[-1] - REST_WINDOW + 1e-9].mean() / STATIC_LOAD
    if contact and detected:
        f = grid.figures(r)
        late = t >= t[f["k_detect"]] + HOLD_LATE
        sigma = grid.force_noise(r, f["k_contact"], start=t_approach - 1.0, end=t_approach)
        out.update(cause=f["cause"], v_contact=f["v_contact"], f_min=f["f_min"], t_detect=t[f["k_detect"]],
                   from_f_min=f["from_f_min"] if f["passes_f_min"] else np.nan, v_hold=f["v_hold"],
                   v_hold_late=np.abs(r["plant.vp"][late]).max() if late.any() else np.nan, sigma_f=sigma,
                   force_ratio=(grid.noisy_force_ratio(r, f, sigma) if noisy else f["force_error"] / FORCE_ERROR))
        out["passes_f_min"] = f["passes_f_min"]
    elif contact:
        k0 = np.argmax(fc > 0)
        out.update(v_contact=-r["plant.vL"][k0], f_min=r["controller.f_impact_min"][k0],
                   passes_f_min=bool((fc > r["controller.f_impact_min"][k0]).any()))
    out.update(_passes(out))
    return {k: _plain(v) for k, v in out.items()}


def _passes(m: dict) -> dict:
    """A flag per requirement (metrics says what counts)."""
    seen = m["contact"] and m["detected"] and not m["false_alarm"]
    below = lambda x, bound: bool(np.isfinite(x) and x < bound)  # noqa: E731
    if not m["passes_f_min"]:
        in_time = m["contact"] and not m["false_alarm"]  # nothing to detect
    else:
        in_time = seen and m["from_f_min"] <= LATENCY + 1e-9
    return {
        "pass_latency": bool(in_time),
        "pass_no_false_alarm": not m["false_alarm"],
        "pass_hold": seen and below(m["v_hold"], HOLD_SPEED),
        "pass_hold_late": seen and below(m["v_hold_late"], HOLD_SPEED),
        "pass_rest": seen and bool(m["rest_ratio"] <= REST_RATIO),
        "pass_force": seen and below(m["force_ratio"], 1.0),
    }


def _plain(v):
    """numpy scalars as Python's (CSV and JSON friendly)."""
    return v.item() if isinstance(v, np.generic) else v


def run_scenario(s: dict, fmu=None) -> dict:
    """The row of one scenario: its draw, its metrics, `error` (empty, or
    the failure's message: a failure is a row, never a raise) and the
    wall time `seconds`."""
    t0 = time.perf_counter()
    log = io.StringIO()
    try:
        row = {**s, **metrics(record(s, log, fmu), t_approach(s), s["noise"]), "error": ""}
    except Exception as e:  # noqa: BLE001 - a failed scenario is a result
        problems = [line.split("] ", 1)[-1] for line in log.getvalue().splitlines()
                    if line.startswith(("[WARNING]", "[ERROR]", "[FATAL]"))]
        said = f" ({'; '.join(problems)})" if problems else ""
        row = {**s, **dict.fromkeys([f"pass_{q}" for q in REQUIREMENTS], False),
               "error": f"{type(e).__name__}: {e}{said}".replace("\n", " ")[:500]}
    row["seconds"] = time.perf_counter() - t0
    return row


def traces(s: dict, fmu=None) -> tuple[dict, dict]:
    """(row, run) of a scenario: its metrics and its recorded signals."""
    r = record(s, fmu=fmu)
    return {**s, **metrics(r, t_approach(s), s["noise"])}, r


# ----- the campaign ----------------------------------------------------------------

COLUMNS = (list(draw(1, 0)[0]) + ["contact", "detected", "false_alarm", "cause", "t_contact", "t_detect",
           "v_contact", "f_min", "passes_f_min", "from_f_min", "v_hold", "v_hold_late", "rest_ratio",
           "sigma_f", "force_ratio"] + [f"pass_{q}" for q in REQUIREMENTS] + ["error", "seconds"])


def write_csv(rows: list[dict], path: Path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


def k_decade(r):
    lo = 10 ** np.floor(np.log10(r["k"]))
    return f"{lo:.0e} … {10 * lo:.0e}"


def speed_band(r, edges=(0.05, 0.10)):
    """The true contact speed's band (mm/s)."""
    v = r.get("v_contact")
    if v is None or not np.isfinite(v):
        return "no contact"
    i = int(np.searchsorted(edges, v))
    if i == len(edges):
        return f"{1e3 * edges[-1]:.0f} mm/s and above"
    return f"{1e3 * ([0.0, *edges][i]):.0f} … {1e3 * edges[i]:.0f} mm/s"


def m2_band(r, edges=(1.0, 1.5, 2.0)):
    i = int(np.searchsorted(edges, r["m2_factor"]))
    bounds = [M2_FACTORS[0], *edges, M2_FACTORS[1]]
    return f"{bounds[i]:g} … {bounds[i + 1]:g}"


FACTORS = {
    "mode": lambda r: r["mode"] + (" (adaptive before t_adapt)" if r["controller_mode"] != r["mode"] else ""),
    "approach": lambda r: r["approach"],
    "noise": lambda r: "on" if r["noise"] else "off",
    "load holding": lambda r: "on" if r["load_holding"] else "off",
    "k (N/m)": k_decade,
    "contact speed": speed_band,
    "M2 / prior": m2_band,
}


def overall_rates(rows):
    """The pass rate (%, as text) of each requirement over `rows`."""
    return [f"{100 * np.mean([r[f'pass_{q}'] for r in rows]):.0f}" for q in REQUIREMENTS]


def summary(rows: list[dict], command: str = "") -> list[str]:
    """The pass rates (%) of each requirement, overall and per factor level,
    as markdown lines."""
    head = "| factor | level | n | " + " | ".join(q.replace("|", "\\|") for q in REQUIREMENTS.values()) + " |"
    lines = ["# Hold validation campaign", "", *([f"`{command}`", ""] if command else []),
             f"{len(rows)} scenarios, {sum(bool(r['error']) for r in rows)} failed runs. "
             "Pass rates in %:", "", head, "|" + "---|" * (3 + len(REQUIREMENTS)),
             f"| all | | {len(rows)} | " + " | ".join(overall_rates(rows)) + " |"]
    for name, level in FACTORS.items():
        groups = {}
        for r in rows:
            groups.setdefault(level(r), []).append(r)
        for value in sorted(groups, key=_level_order):
            lines.append(f"| {name} | {value} | {len(groups[value])} | " + " | ".join(overall_rates(groups[value])) + " |")
    lines += ["", *figures_line(rows)]
    errors = [r for r in rows if r["error"]]
    if errors:
        lines += ["", "Failed runs:", *[f"- {r['index']}: {r['error']}" for r in errors]]
    return lines


def _level_order(label: str):
    """Levels by their leading number where they have one ("50 … 100 mm/s"
    after "0 … 50 mm/s"), else by name."""
    head = label.split(" ", 1)[0]
    try:
        return (0, float(head), label)
    except ValueError:
        return (1, 0.0, label)


def figures_line(rows):
    """The worst figures over the detected runs."""
    ok = [r for r in rows if not r["error"] and r["detected"]]
    if not ok:
        return ["No detected contact."]
    worst = lambda key: max(ok, key=lambda r: _finite(r[key]))  # noqa: E731
    parts = [f"max |vp| from +{HOLD_AFTER:g} s {1e3 * worst('v_hold')['v_hold']:.2f} mm/s "
             f"(scenario {worst('v_hold')['index']})",
             f"from +{HOLD_LATE:g} s {1e3 * worst('v_hold_late')['v_hold_late']:.2f} mm/s",
             f"resting force {worst('rest_ratio')['rest_ratio']:.2f} x static load",
             f"force ratio {worst('force_ratio')['force_ratio']:.2f}",
             f"latency from F_min {1e3 * worst('from_f_min')['from_f_min']:.0f} ms"]
    return ["Worst: " + "; ".join(parts) + "."]


def _finite(x):
    return x if x is not None and np.isfinite(x) else -np.inf


def worst_cases(rows, count=4):
    """The scenarios of the largest |vp| from +HOLD_AFTER (the hold's
    margin), failed runs left out."""
    ok = [r for r in rows if not r["error"] and r["detected"]]
    return sorted(ok, key=lambda r: -_finite(r["v_hold"]))[:count]


def plot_pass_rates(rows, path: Path, bins=8):
    """Pass rate of each requirement against k and the contact speed."""
    plt = pyplot()

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8), sharey=True)
    speeds = np.array([_finite(r.get("v_contact")) for r in rows])
    xs = {"k": (np.array([r["k"] for r in rows]), np.geomspace(*K_RANGE, bins + 1), "k (N/m)", True),
          "v": (speeds, np.linspace(0.0, max(0.16, 1.01 * speeds.max()), bins + 1), "true contact speed (m/s)",
                False)}
    for ax, (x, edges, label, log) in zip(axes, xs.values()):
        which = np.clip(np.searchsorted(edges, x) - 1, 0, bins - 1)
        centres = np.sqrt(edges[:-1] * edges[1:]) if log else (edges[:-1] + edges[1:]) / 2
        for q, title in REQUIREMENTS.items():
            passed = np.array([r[f"pass_{q}"] for r in rows], dtype=float)
            rate = [passed[which == b].mean() if (which == b).any() else np.nan for b in range(bins)]
            ax.plot(centres, 100 * np.array(rate), "o-", label=title)
        ax.set_xscale("log" if log else "linear")
        ax.set_xlabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("pass rate (%)")
    fig.legend(*axes[0].get_legend_handles_labels(), fontsize=7, loc="lower center", ncol=3)
    fig.suptitle(f"{len(rows)} scenarios, pass rate per bin", fontsize=10)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_worst(cases, path: Path):
    """The worst cases' traces from 0.2 s before the contact: vp (its axis
    on the hold's scale, the approach clipped), f_contact, f_impact_hat and
    the impact latch."""
    plt = pyplot()

    fig, axes = plt.subplots(2, max(1, len(cases)), figsize=(4 * max(1, len(cases)), 6), squeeze=False)
    for j, (row, r) in enumerate(cases):
        t = r["time"]
        shown = t >= row["t_contact"] - 0.2
        top, bottom = axes[0, j], axes[1, j]
        top.plot(t[shown], 1e3 * r["plant.vp"][shown], lw=0.8)
        top.axhspan(-1e3 * HOLD_SPEED, 1e3 * HOLD_SPEED, color="g", alpha=0.15)
        top.axvline(row["t_detect"] + HOLD_AFTER, color="k", ls=":", lw=0.8)
        scale = 1.3e3 * max(row["v_hold"], 4 * HOLD_SPEED)
        top.set_ylim(-scale, scale)
        top.set_ylabel("vp (mm/s)")
        top.set_title(f"#{row['index']}: k {row['k']:.1e}, zeta {row['zeta']:.2f}, {row['mode']},\n"
                      f"{row['approach']} at {1e3 * row['v_contact']:.0f} mm/s, M2 x{row['m2_factor']:.2f}, "
                      f"noise {'on' if row['noise'] else 'off'}, LHV {'on' if row['load_holding'] else 'off'}",
                      fontsize=8)
        bottom.plot(t[shown], 1e-3 * r["plant.f_contact"][shown], lw=0.8, label="f_contact")
        bottom.plot(t[shown], 1e-3 * r["controller.f_impact_hat"][shown], lw=0.8, label="f_impact_hat")
        peak = 1e-3 * max(r["plant.f_contact"][shown].max(), 1.0)
        bottom.fill_between(t[shown], 0, peak * r["controller.impact"][shown], color="r", alpha=0.1,
                            label="impact")
        bottom.set_ylabel("force (kN)")
        bottom.set_xlabel("t (s)")
        bottom.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(n: int, seed: int, out_dir: Path, scheduler: str | None = None, workers: int | None = None,
        progress: bool = True, command: str = "", fmu=None) -> list[dict]:
    """The campaign: draw(n, seed) on Dask through the closed-loop FMU
    sweep.closed_loop_path(fmu), then results.csv, summary.md,
    pass_rate.png and worst.png in out_dir; the rows in draw order."""
    from crane.cosim.cluster import map_cases

    fmu = str(sweep.closed_loop_path(fmu))  # a missing FMU said before the cluster starts
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    scenarios = draw(n, seed)
    say = (lambda text: print(text, file=sys.stderr)) if progress else (lambda text: None)
    say(f"campaign: {n} scenarios of seed {seed} on {scheduler or 'a LocalCluster'}")
    t0 = time.perf_counter()
    rows = map_cases(run_scenario, [(s, fmu) for s in scenarios], workers=workers, scheduler=scheduler,
                     progress=progress, label="scenarios")
    say(f"campaign: {n} scenarios in {time.perf_counter() - t0:.1f} s "
        f"({np.mean([r['seconds'] for r in rows]):.2f} s each on a worker)")
    write_csv(rows, out_dir / "results.csv")
    (out_dir / "summary.md").write_text("\n".join(summary(rows, command)) + "\n")
    plot_pass_rates(rows, out_dir / "pass_rate.png")
    worst = worst_cases(rows)
    plot_worst([traces({k: r[k] for k in scenarios[0]}, fmu) for r in worst], out_dir / "worst.png")
    say(f"campaign: wrote {out_dir}/results.csv, summary.md, pass_rate.png, worst.png")
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(prog="crane-campaign", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, required=True, help="number of scenarios")
    ap.add_argument("--seed", type=int, required=True, help="the draw's seed")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:port)")
    ap.add_argument("--workers", type=int, help="LocalCluster workers (default: one per core)")
    ap.add_argument("--out", help="output folder (default: campaign/ in CRANE_OUT_DIR, else in the "
                    "repository's out/, else in ./out)")
    sweep.fmu_options(ap)
    a = ap.parse_args(argv)
    if a.n < 1:
        ap.error("--n must be at least 1")
    fmu = sweep.chosen_fmu(ap, a)
    command = f"scripts/campaign --n {a.n} --seed {a.seed}"
    out = Path(a.out) if a.out else paths.out_dir() / "campaign"
    rows = run(a.n, a.seed, out, scheduler=a.scheduler, workers=a.workers, command=command, fmu=fmu)
    print("\n".join(summary(rows, command)))


if __name__ == "__main__":
    main()
