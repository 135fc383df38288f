"""Demo scenario 2: impact stop and deformation compensation.

1. Impact stop (report §7): the nonlinear plant lowers its load (adaptive
   controller, xr 0.4 -> 0.25 m at t = 1 s) onto a stiff obstacle at
   xL = 0.33 m; the controller detects the impact from the high-passed aL,
   closes the valve, latches `impact` and estimates the contact force.
   The same descent onto the plant's default soft obstacle, with the
   acceleration criterion alone and with the contact-force criterion.
2. Deformation compensation (report §6): the linear plant carries a static
   load force f = 50 kN (the arm deflects 1 mm); the load position error
   with the compensation off and on, PID type and LQG.

    run(out_dir) -> str   CSV + PNG per part and a summary text
"""
from pathlib import Path

import numpy as np

from crane import master

H = 1e-3
OBSTACLE = {"model": 2, "obstacle": True, "x_obstacle": 0.33, "k_obstacle": 1e8, "d_obstacle": 2e6}
SOFT = {"model": 2, "obstacle": True, "x_obstacle": 0.33}  # the plant's default: F0 / 1 cm
FORCE_THRESHOLD = 1e3  # N, impact_force_threshold of the soft-obstacle run


def impact_stop(plant=OBSTACLE, **controller):
    cs = {"u_db": 0.05, "t_adapt": 0.0, **controller}
    s = master.closed_loop(plant, cs, xr=lambda t: 0.4 if t < 1 else 0.25, record="all")
    s.record = ["controller.xr", "plant.xp", "plant.xL", "plant.vp", "controller.u", "controller.aL_hp",
                "controller.impact", "plant.f_contact", "controller.f_impact_hat"]
    return master.run_fmpy(s, 4.0, H)


def deformation(mode, on):
    cs = {"mode": mode, "deformation_compensation": on, **({"identify": False} if mode == 2 else {})}
    s = master.closed_loop({}, cs, xr=lambda t: 0.45 if t < 5 else 0.40, record="all")
    s.inputs["plant.f"] = lambda t: 5e4
    s.record = ["controller.xr", "plant.xp", "plant.xL", "controller.deformation_hat", "controller.f_hat"]
    return master.run_fmpy(s, 15.0, H)


def run(out_dir) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    lines = []
    r = impact_stop()
    master.write_csv(r, out / "impact_stop.csv")
    t = r["time"]
    k0, kd = np.argmax(r["plant.f_contact"] > 0), np.argmax(r["controller.impact"] > 0)
    late = t >= t[kd] + 1.0
    lines.append(f"Impact stop: contact at t = {t[k0]:.3f} s, detected {1e3 * (t[kd] - t[k0]):.0f} ms later "
                 f"(|aL_hp| {abs(r['controller.aL_hp']).max():.2f} m/s2 > 2.0), valve closed; "
                 f"max |vp| from +0.3 s {1e3 * abs(r['plant.vp'][t >= t[kd] + 0.3]).max():.2f} mm/s; "
                 f"contact force at +1 s {r['plant.f_contact'][late][0]:.0f} N, estimate "
                 f"{r['controller.f_impact_hat'][late][0]:.0f} N")
    for extra in ({}, {"impact_force_threshold": FORCE_THRESHOLD}):
        q = impact_stop(SOFT, **extra)
        k0 = np.argmax(q["plant.f_contact"] > 0)
        found = q["controller.impact"].any()
        kd = np.argmax(q["controller.impact"] > 0)
        how = f"contact force > {FORCE_THRESHOLD / 1e3:.0f} kN" if extra else "aL_hp alone"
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
