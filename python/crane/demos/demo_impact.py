"""Demo scenario 2: impact stop and deformation compensation.

1. Impact stop (report §7): the nonlinear plant lowers its load (adaptive
   controller, xr 0.4 -> 0.25 m at t = 1 s) onto a stiff obstacle at
   xL = 0.33 m; the controller detects the impact, holds the piston
   (the stop action, docs/model.md §9), latches `impact` and estimates
   the contact force. The same descent onto the plant's default soft
   obstacle, with the acceleration criterion alone and with the
   controller's defaults (the contact-force criterion too).
2. Figures 20-22 of the report's experiment, on a timber-like obstacle
   (k = 3e7 N/m, damping ratio 0.2) with the load-holding valves, lowered
   at 50 mm/s: positions, the §7 signals (aL and its high-pass), the force
   estimate against its threshold; and the latency table of the contact
   grid (python/crane/cosim/impact_grid.py, the cases of tests/test_impact_grid.py);
   the hold on timber under the default sensor noise (three seeds) beside
   the clean run; and the pass rates of a small draw of the hold
   validation campaign (python/crane/cosim/campaign.py, its check seed).
3. Deformation compensation (report §6): the linear plant carries a static
   load force f = 50 kN (the arm deflects 1 mm); the load position error
   with the compensation off and on, PID type and LQG.

    run(out_dir) -> str   CSV + PNG per part and a summary text
"""
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from crane._extras import pyplot
from crane.cosim import impact_grid, master

H = 1e-3
OBSTACLE = {"model": 2, "obstacle": True, "x_obstacle": 0.33, "k_obstacle": 1e8, "d_obstacle": 2e6}
SOFT = {"model": 2, "obstacle": True, "x_obstacle": 0.33}  # the plant's default: F0 / 1 cm
AL_ONLY = {"impact_force_threshold": 0.0}  # the §7 acceleration criterion alone
TIMBER = (3e7, 0.2, 0.05)  # k (N/m), contact damping ratio, approach speed (m/s)
TIMBER_RECORD = ["controller.xr", "plant.xp", "plant.xL", "plant.vp", "plant.pLe", "plant.aL", "controller.aL_hp",
                 "controller.u", "controller.impact", "plant.f_contact", "controller.f_impact_hat",
                 "controller.f_impact_threshold", "controller.f_impact_min", "plant.vL", "controller.impact_cause",
                 "controller.M2_hat", "controller.M2_hat_std"]


def impact_stop(plant=OBSTACLE, **controller):
    cs = {"u_db": 0.05, "t_adapt": 0.0, **controller}
    s = master.closed_loop(plant, cs, xr=lambda t: 0.4 if t < 1 else 0.25, record="all")
    s.record = ["controller.xr", "plant.xp", "plant.xL", "plant.vp", "controller.u", "controller.aL_hp",
                "controller.impact", "plant.f_contact", "controller.f_impact_hat", "controller.impact_cause"]
    return master.run_fmpy(s, 4.0, H)


def deformation(mode, on):
    cs = {"mode": mode, "deformation_compensation": on, **({"identify": False} if mode == 2 else {})}
    s = master.closed_loop({}, cs, xr=lambda t: 0.45 if t < 5 else 0.40, record="all")
    s.inputs["plant.f"] = lambda t: 5e4
    s.record = ["controller.xr", "plant.xp", "plant.xL", "controller.deformation_hat", "controller.f_hat"]
    return master.run_fmpy(s, 15.0, H)


def timber_figures(out, plt):
    """Figures 20-22 on the timber-like obstacle, and the grid's latency table."""
    r = impact_grid.lower_onto(*TIMBER, after=2.0, record=TIMBER_RECORD)
    master.write_csv(r, out / "impact_timber.csv")
    f = impact_grid.figures(r)
    t = r["time"]
    k0, kd = f["k_contact"], f["k_detect"]
    win = (t >= t[k0] - 0.5) & (t <= t[k0] + 1.5)
    tc = t[k0]
    marks = lambda a: [a.axvline(tc, color="k", ls=":", lw=0.8), a.axvline(t[kd], color="r", ls="--", lw=0.8)]
    @contextmanager
    def two_panels(name, title):
        """A figure of two panels over the window, contact and detection marked."""
        fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        yield ax
        for a in ax:
            marks(a)
        ax[0].set_title(title, fontsize=9)
        ax[-1].set_xlabel("t (s)")
        fig.tight_layout()
        fig.savefig(out / name, dpi=110)
        plt.close(fig)

    with two_panels("fig20_impact_position.png",
                    f"Fig. 20: lowered onto timber (k = {TIMBER[0]:.0e} N/m) at {1e3 * TIMBER[2]:.0f} mm/s; "
                    "contact (dotted), detection (dashed)") as ax:
        ax[0].plot(t[win], r["controller.xr"][win], "--", t[win], r["plant.xp"][win], t[win], r["plant.xL"][win])
        ax[0].axhline(impact_grid.X_OBSTACLE, color="0.5", lw=0.8)
        ax[0].set_ylabel("m")
        ax[0].legend(["xr", "xp", "xL", "obstacle surface"])
        ax[1].plot(t[win], 1e3 * r["plant.vp"][win], t[win], r["controller.u"][win] * 100)
        ax[1].legend(["vp (mm/s)", "u (%)"])
    with two_panels("fig21_impact_acceleration.png",
                    "Fig. 21: the §7 signals, load acceleration and its high-pass (threshold dotted)") as ax:
        ax[0].plot(t[win], r["plant.aL"][win])
        ax[0].set_ylabel("aL (m/s2)")
        ax[1].plot(t[win], r["controller.aL_hp"][win])
        ax[1].axhline(2.0, ls=":", color="r")
        ax[1].axhline(-2.0, ls=":", color="r")
        ax[1].set_ylabel("aL high-passed at 60 rad/s")
    with two_panels("fig22_impact_force.png",
                    "Fig. 22: contact force, its estimate from (1)+(2) and the force criterion") as ax:
        ax[0].plot(t[win], r["plant.f_contact"][win] / 1e3, t[win], np.abs(r["controller.f_impact_hat"][win]) / 1e3,
                   t[win], r["controller.f_impact_threshold"][win] / 1e3, ":", t[win],
                   r["controller.f_impact_min"][win] / 1e3, "--")
        ax[0].set_ylabel("kN")
        ax[0].legend(["f_contact (plant)", "|f_impact_hat|", "threshold", "F_min"])
        ax[1].plot(t[win], r["plant.pLe"][win] / 1e6, t[win], r["controller.impact"][win])
        ax[1].legend(["pLe (MPa)", "impact"])
    when = "F_min passed at once" if f["at_once"] else f"{1e3 * f['from_f_min']:.0f} ms after F_min"
    lines = [f"Timber-like obstacle (k = {TIMBER[0]:.0e} N/m, zeta {TIMBER[1]}, {1e3 * f['v_contact']:.0f} mm/s): "
             f"detected by the {['-', 'aL', 'force'][f['cause']]} criterion {1e3 * f['from_contact']:.0f} ms after "
             f"contact ({when}); "
             f"max |vp| from +0.3 s {1e3 * f['v_hold']:.2f} mm/s, below 1 mm/s from +{f['t_hold']:.2f} s; "
             f"force error from +0.5 s {impact_grid.force_error(f)} %"]
    lines.append("Impact latency table (load-holding valves, the hold, no sensor noise; F_min at the contact "
                 "from the load estimate):")
    lines += impact_grid.table(impact_grid.CASES)
    return lines


NOISE_SEEDS = (1, 2, 3)  # the noisy hold's figure
CAMPAIGN_DRAW = 24  # scenarios of the demo's small draw of the campaign


def noisy_hold_figure(out, plt):
    """Fig. 22b: the true piston velocity on timber after the detection,
    without sensor noise and under the default noise of three seeds, with
    the hold's 1 mm/s band from +0.3 s."""
    fig, ax = plt.subplots(figsize=(8, 4))
    lines = []
    for seed in (None, *NOISE_SEEDS):
        r = impact_grid.lower_onto(*TIMBER, after=2.0, noise_seed=seed)
        f = impact_grid.figures(r)
        t = r["time"] - r["time"][f["k_detect"]]
        label = "no noise" if seed is None else f"noise, seed {seed}"
        ax.plot(t, 1e3 * r["plant.vp"], lw=0.8, label=f"{label}: max |vp| from +0.3 s {1e3 * f['v_hold']:.2f} mm/s")
        lines.append(f"{label} {1e3 * f['v_hold']:.2f} mm/s")
    for y in (-1.0, 1.0):
        ax.plot([impact_grid.HOLD_AFTER, t[-1]], [y, y], "k:", lw=0.8)
    ax.set(xlim=(-0.1, t[-1]), ylim=(-5, 5), xlabel="t from detection (s)", ylabel="vp (mm/s)",
           title=f"Fig. 22b: the hold on timber (k = {TIMBER[0]:.0e} N/m) under the default sensor noise")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "fig22b_noisy_hold.png", dpi=110)
    plt.close(fig)
    return ["The hold on timber, max |vp| from +0.3 s: " + ", ".join(lines)]


def campaign_rates(out) -> list[str]:
    """The pass rates of a small draw of the hold validation campaign."""
    from crane.cosim import campaign

    rows = campaign.run(CAMPAIGN_DRAW, campaign.CHECK_SEED, out / "campaign", progress=False)
    rates = campaign.overall_rates(rows)
    return [f"Hold validation campaign, {CAMPAIGN_DRAW} scenarios (seed {campaign.CHECK_SEED}; "
            f"scripts/campaign --n 400 for the full table): "
            + "; ".join(f"{text} {rate} %" for text, rate in zip(campaign.REQUIREMENTS.values(), rates))]


def run(out_dir) -> str:
    plt = pyplot()

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    lines = []
    r = impact_stop()
    master.write_csv(r, out / "impact_stop.csv")
    t = r["time"]
    k0, kd = np.argmax(r["plant.f_contact"] > 0), np.argmax(r["controller.impact"] > 0)
    late = t >= t[kd] + 1.0
    lines.append(f"Impact stop: contact at t = {t[k0]:.3f} s, detected {1e3 * (t[kd] - t[k0]):.0f} ms later "
                 f"({['-', 'aL_hp', 'force'][int(r['controller.impact_cause'][-1])]} criterion; max |aL_hp| "
                 f"{abs(r['controller.aL_hp']).max():.2f} m/s2, threshold 2.0), piston held; "
                 f"max |vp| from +0.3 s {1e3 * abs(r['plant.vp'][t >= t[kd] + 0.3]).max():.2f} mm/s; "
                 f"contact force at +1 s {r['plant.f_contact'][late][0]:.0f} N, estimate "
                 f"{r['controller.f_impact_hat'][late][0]:.0f} N")
    for extra in (AL_ONLY, {}):
        q = impact_stop(SOFT, **extra)
        k0 = np.argmax(q["plant.f_contact"] > 0)
        found = q["controller.impact"].any()
        kd = np.argmax(q["controller.impact"] > 0)
        how = "controller's defaults (force criterion)" if not extra else "aL_hp alone"
        lines.append(f"Soft default obstacle, {how}: " + (
            f"detected {1e3 * (q['time'][kd] - q['time'][k0]):.0f} ms after contact" if found else
            f"not detected (max |aL_hp| after contact {abs(q['controller.aL_hp'][k0:]).max():.2f} m/s2 < 2.0)"))
    fig, ax = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    ax[0].plot(t, r["controller.xr"], "--", t, r["plant.xp"], t, r["plant.xL"])
    ax[0].set_ylabel("m")
    ax[0].legend(["xr", "xp", "xL"])
    ax[1].plot(t, r["controller.u"], t, r["controller.impact"])
    ax[1].legend(["u", "impact"])
    ax[2].plot(t, r["controller.aL_hp"])
    ax[2].axhline(2.0, ls=":")
    ax[2].set_ylabel("aL_hp m/s2")
    ax[3].plot(t, r["plant.f_contact"] / 1e3, t, r["controller.f_impact_hat"] / 1e3)
    ax[3].set_ylabel("kN")
    ax[3].legend(["f_contact (plant)", "f_impact_hat"])
    ax[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(out / "impact_stop.png", dpi=110)
    plt.close(fig)
    lines += timber_figures(out, plt)
    lines += noisy_hold_figure(out, plt)
    lines += campaign_rates(out)

    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for a, (mode, name) in zip(ax, [(2, "PID type"), (4, "LQG")]):
        errs = []
        for on in (False, True):
            r = deformation(mode, on)
            master.write_csv(r, out / f"deformation_{name.replace(' ', '_')}_{'on' if on else 'off'}.csv")
            a.plot(r["time"], 1e3 * (r["plant.xL"] - r["controller.xr"]), label=f"compensation {'on' if on else 'off'}")
            errs.append(r["plant.xL"][-1] - r["controller.xr"][-1])
        a.set_ylabel(f"{name}: xL - xr (mm)")
        a.set_ylim(-3, 3)
        a.legend()
        lines.append(f"Deformation compensation, {name}, f = 50 kN: xL error off {1e3 * errs[0]:.3f} mm, "
                     f"on {1e3 * errs[1]:.4f} mm ({100 * (1 - abs(errs[1]) / abs(errs[0])):.1f} % less)")
    ax[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(out / "deformation.png", dpi=110)
    plt.close(fig)
    text = "\n".join(lines)
    (out / "impact_summary.txt").write_text(text + "\n")
    return text


if __name__ == "__main__":
    print(run(Path("out")))
