"""The report's experiment (§5, Figures 14-19) in co-simulation: the
adaptive controller on the nonlinear plant with the sensors' noise on (as on
the real crane, crane.scenario.SENSOR_NOISE), reference steps every 10 s for
60 s, identification from t = 0 under P control and the adaptive regulator
from t = 10 s. The same run with the report's RLS (identification =
report) beside the default instrumental variables (iv) gives the added
figure identification_noise.png. Writes CSV, PNG plots and a text
summary under out_dir."""
from pathlib import Path

import numpy as np

from crane._extras import pyplot
from crane.cosim import master
from crane.cosim.closed_loop_metrics import step_metrics, step_times
from crane.oracles.truth import plant_values as true_values
from crane.scenario import CONTROLLER, SENSOR_NOISE, STOP, is_nonlinear
from crane.scenario import PLANT as NONLINEAR
from crane.scenario import STEP as H

plt = pyplot()


def noise_levels(plant_start, short=False):
    """The sensor noise of a plant's start values, in words."""
    sigma = {k: plant_start.get(k, 0.0) for k in SENSOR_NOISE}
    if not any(sigma.values()):
        return "off"
    levels = f"xp {sigma['sigma_xp'] * 1e3:g} mm, pLe {sigma['sigma_pLe'] * 1e-6:g} MPa, aL {sigma['sigma_aL']:g} m/s2"
    return levels if short else f"white, per 1 ms sample, sigma {levels} (seed {plant_start.get('seed', 1)})"


def _plot(path, t, curves, ylabel, title):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for y, label, style in curves:
        ax.plot(t, y, style, label=label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(out_dir: Path, plant_start: dict = NONLINEAR, controller_start: dict = CONTROLLER) -> str:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    r = master.run_fmpy(master.closed_loop(plant_start, controller_start, record="all"), STOP, H)
    master.write_csv(r, out_dir / "closed_loop.csv")
    # The same experiment with the report's RLS, for the comparison under noise.
    report = master.closed_loop(plant_start, dict(controller_start, identification=1))
    report.record = ["controller.w0_hat", "controller.Kx_hat", "controller.Kp1_hat", "plant.xp"]
    rr = master.run_fmpy(report, STOP, H)
    t = r["time"]
    c = lambda n: r["controller." + n]  # noqa: E731
    nonlinear = is_nonlinear(plant_start)
    # The true values at the position each reference level holds (the
    # nonlinear plant's resonance depends on it), and at the final one.
    xr = r["controller.xr"]
    truth_t = {k: np.empty_like(t) for k in ("w0", "z0", "Kx", "Kp1", "Kp2")}
    for level in np.unique(xr):
        tv = true_values(plant_start, level)
        for k in truth_t:
            truth_t[k][xr == level] = tv[k]
    truth = true_values(plant_start, r["plant.xp"][-1])
    label = "linearized at xr" if nonlinear else "linear model"

    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, r["controller.xr"], "k--", label="xr")
    ax.plot(t, r["plant.xp"], label="xp")
    ax.set_ylabel("xp, xr [m]")
    ax2 = ax.twinx()
    ax2.plot(t, r["plant.pLe"] * 1e-6, "C3", lw=0.7, label="pLe")
    ax2.set_ylabel("pLe [MPa]")
    ax.set_xlabel("time [s]")
    ax.set_title("Fig. 14: reference, piston position and effective load pressure")
    ax.legend(loc="upper left")
    ax2.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(out_dir / "fig14_position_pressure.png", dpi=110)
    plt.close(fig)
    _plot(out_dir / "fig15_command.png", t, [(c("u"), "u", "C0")], "u [1]", "Fig. 15: valve command")
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    a1.plot(t, c("w0_hat"), label="w0_hat")
    a1.plot(t, truth_t["w0"], "k--", label=f"w0 ({label})")
    a1.set_ylabel("w0 [rad/s]")
    a1.legend()
    a2.plot(t, c("Kx_hat"), label="Kx_hat")
    a2.plot(t, truth_t["Kx"], "k--", label=f"Kx ({label})")
    a2.set_ylabel("Kx [m/s]")
    a2.set_xlabel("time [s]")
    a2.legend()
    a1.set_title("Fig. 16: estimated resonance frequency and velocity gain")
    fig.tight_layout()
    fig.savefig(out_dir / "fig16_w0_Kx.png", dpi=110)
    plt.close(fig)
    _plot(out_dir / "fig17_bandwidths.png", t, [(c("w_idp"), "w_idp", "C0"), (c("w_idx"), "w_idx", "C1")],
          "(1 - lambda)/T [1/s]", "Fig. 17: identification bandwidths")
    _plot(out_dir / "fig18_forgetting.png", t, [(c("lambda_p"), "lambda_p", "C0"), (c("lambda_x"), "lambda_x", "C1")],
          "lambda", "Fig. 18: forgetting factors")
    _plot(out_dir / "fig19_pressure_gains.png", t,
          [(c("Kp1_hat") * 1e-6, "Kp1_hat", "C0"), (truth_t["Kp1"] * 1e-6, f"Kp1 ({label})", "C0--"),
           (c("Kp2_hat") * 1e-6, "Kp2_hat", "C1"), (truth_t["Kp2"] * 1e-6, f"Kp2 ({label})", "C1--")],
          "[MPa.s], [MPa]", "Fig. 19: estimated pressure gains")

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    a1.plot(t, rr["controller.w0_hat"], "C1", label="w0_hat, report's RLS")
    a1.plot(t, c("w0_hat"), "C0", label="w0_hat, instrumental variables (iv)")
    a1.plot(t, truth_t["w0"], "k--", label=f"w0 ({label})")
    a1.set_ylabel("w0 [rad/s]")
    a1.legend(fontsize=8)
    a2.plot(t, rr["controller.Kx_hat"], "C1", lw=3, label="Kx_hat, report's RLS")
    a2.plot(t, c("Kx_hat"), "C0", label="Kx_hat, iv (the command is its own instrument: as the RLS)")
    a2.plot(t, truth_t["Kx"], "k--", label=f"Kx ({label})")
    a2.set_ylabel("Kx [m/s]")
    a2.set_xlabel("time [s]")
    a2.legend(fontsize=8)
    a1.set_title("Identification under sensor noise: " + noise_levels(plant_start, short=True))
    fig.tight_layout()
    fig.savefig(out_dir / "identification_noise.png", dpi=110)
    plt.close(fig)

    lines = [f"Closed loop, adaptive mode (P control until t_adapt = 10 s), plant {plant_start or 'linear'}, "
             f"controller {controller_start}; {STOP:.0f} s at h = {H * 1e3:.0f} ms"]
    ks = list(step_times(r)) + [len(r)]
    for k0, k1 in zip(ks[:-1], ks[1:]):
        m = step_metrics(r, k0, k1)
        lines.append(f"  step at {m['t']:4.1f} s of {m['step'] * 1e3:+6.1f} mm: settling (1 mm) {m['settling_time']:.2f} s, "
                     f"overshoot {100 * m['overshoot']:.2f} %, final error {m['final_error'] * 1e3:+.3f} mm")
    where = f"the nonlinear plant linearized at xp = {r['plant.xp'][-1]:.3f}" if nonlinear else "the linear model"
    lines.append(f"  sensor noise: {noise_levels(plant_start)}")
    lines.append(f"  final estimates (identification = iv, the default) vs {where}:")
    for name, key, scale, unit in [("Kx_hat", "Kx", 1, "m/s"), ("w0_hat", "w0", 1, "rad/s"), ("z0_hat", "z0", 1, ""),
                                   ("Kp1_hat", "Kp1", 1e-6, "MPa.s"), ("Kp2_hat", "Kp2", 1e-6, "MPa")]:
        v = c(name)[-1]
        lines.append(f"    {name:8s} {v * scale:10.4g} {unit:6s} true {truth[key] * scale:10.4g} ({100 * (v / truth[key] - 1):+.1f} %)")
    truth_r = true_values(plant_start, rr["plant.xp"][-1])
    lines.append("  final estimate errors, the same run with each estimator (identification_noise.png):")
    for label_m, res in (("report (RLS)", rr), ("iv          ", r)):
        lines.append(f"    {label_m} " + ", ".join(
            f"{n}_hat {100 * (res[f'controller.{n}_hat'][-1] / truth_r[n] - 1):+.1f} %" for n in ("w0", "Kx", "Kp1")))
    lines.append(f"  max |u| {np.abs(c('u')).max():.3f}, command limited {100 * c('limited').mean():.1f} % of the time")
    text = "\n".join(lines)
    (out_dir / "closed_loop_summary.txt").write_text(text + "\n")
    return text


if __name__ == "__main__":
    from crane.paths import OUT_DIR

    print(run(OUT_DIR / "closed_loop"))
