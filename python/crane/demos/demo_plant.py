"""The open-loop plant demo: a valve step, a sine sweep and the Bode
diagram of u -> xP, pLe, aL from co-simulation beside the analytic one
(the report's Figures 3-5), written as CSV and PNG under out/."""
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu

from crane import paths
from crane._extras import pyplot
from crane.cosim.frequency import fit_sine, sine_window
from crane.cosim.master import write_csv
from crane.oracles import linear_model

plt = pyplot()

H = 1e-3
OUTPUTS = ["xp", "pLe", "aL"]


def simulate(u_of_t, stop, start_values=None, fmu=None):
    """Co-simulate the plant with u(t) sampled at each communication point."""
    t = np.arange(0.0, stop + H / 2, H)
    inputs = np.array(list(zip(t, u_of_t(t), np.zeros_like(t))), dtype=[("time", float), ("u", float), ("f", float)])
    fmu = fmu if fmu is not None else paths.PLANT_FMU
    return simulate_fmu(str(fmu), stop_time=t[-1], step_size=H, output_interval=H, input=inputs,
                        output=OUTPUTS, start_values=start_values or {})


def bode_from_cosimulation(ws, amplitude=0.01):
    """G(jw) of u -> (xP, pLe, aL) by fitting co-simulated sine responses."""
    G = np.empty((len(ws), 3), dtype=complex)
    for i, w in enumerate(ws):
        t0, t1 = sine_window(w)
        r = simulate(lambda t: amplitude * np.sin(w * t), t1)
        keep = r["time"] >= t0
        for j, name in enumerate(OUTPUTS):
            G[i, j] = fit_sine(r["time"][keep], r[name][keep], w, drift=(j == 0)) / amplitude
    return G


def plot_time(path, step, sweep):
    fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex="col")
    for col, (r, title) in enumerate([(step, "valve step u = 0.05 at t = 0.5 s"),
                                      (sweep, "sine sweep u = 0.01 sin, 1 to 100 rad/s")]):
        axes[0, col].set_title(title)
        for ax, (name, scale, unit) in zip(axes[:, col], [("xp", 1e3, "mm"), ("pLe", 1e-6, "MPa"),
                                                          ("aL", 1.0, "m/s²")]):
            ax.plot(r["time"], r[name] * scale)
            ax.set_ylabel(f"{name} [{unit}]")
            ax.grid(True)
        axes[-1, col].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_bode(path, ws_fine, G_fine, ws, G):
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
    names = ["u → xP [m]", "u → pLe [Pa]", "u → aL [m/s²]"]
    for j in range(3):
        axes[0, j].loglog(ws_fine, abs(G_fine[:, j]), label="analytic (report (12)-(21))")
        axes[0, j].loglog(ws, abs(G[:, j]), "o", label="co-simulated sines")
        axes[1, j].semilogx(ws_fine, np.degrees(np.unwrap(np.angle(G_fine[:, j]))))
        phase = np.degrees(np.angle(G[:, j]))
        ref = np.degrees(np.unwrap(np.angle(G_fine[:, j])))
        phase += 360 * np.round((np.interp(ws, ws_fine, ref) - phase) / 360)
        axes[1, j].semilogx(ws, phase, "o")
        axes[0, j].set_title(f"Figure {3 + j}: {names[j]}")
        axes[1, j].set_xlabel("ω [rad/s]")
        for ax in axes[:, j]:
            ax.grid(True, which="both", alpha=0.4)
    axes[0, 0].set_ylabel("|G|")
    axes[1, 0].set_ylabel("phase [deg]")
    axes[0, 0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run(out_dir: Path) -> str:
    out_dir.mkdir(parents=True, exist_ok=True)
    print("  plant: valve step and sine sweep", flush=True)
    step = simulate(lambda t: np.where(t >= 0.5, 0.05, 0.0), 3.0)
    w0, w1, T = 1.0, 100.0, 20.0  # exponential chirp
    k = np.log(w1 / w0) / T
    sweep = simulate(lambda t: 0.01 * np.sin(w0 * (np.exp(k * t) - 1) / k), T)
    write_csv(step, out_dir / "plant_step.csv")
    write_csv(sweep, out_dir / "plant_sweep.csv")
    plot_time(out_dir / "plant_time_responses.png", step, sweep)

    ws = np.array([1, 2, 3, 5, 8, 12, 16, 20.55, 25, 30, 40, 60, 100.0])
    print(f"  plant: Bode diagram from {len(ws)} co-simulated sines", flush=True)
    G = bode_from_cosimulation(ws)
    ws_fine = np.logspace(0, 2, 400)
    plot_bode(out_dir / "plant_bode.png", ws_fine, linear_model.frequency_response(ws_fine), ws, G)
    # A sine held over each step is, at its fundamental, the sine delayed by
    # h/2 and scaled by sinc(w h / 2): compare with that, not with G alone.
    zoh = np.exp(-0.5j * ws * H) * np.sinc(ws * H / (2 * np.pi))
    G_exact = linear_model.frequency_response(ws) * zoh[:, None]
    err = np.max(abs(G - G_exact) / abs(G_exact))
    w_res, z_res = linear_model.resonance()
    peak = ws[np.argmax(abs(G[:, 1]))]
    last = step["time"] >= step["time"][-1] - 0.5
    speed = np.polyfit(step["time"][last], step["xp"][last], 1)[0]
    return (f"plant: resonance {w_res:.2f} rad/s (damping {z_res:.3f}); co-simulated Bode within "
            f"{100 * err:.3f} % of the analytic one (with the zero-order hold's h/2 delay) at {len(ws)} frequencies (pLe peak at {peak} rad/s); "
            f"step u = 0.05 gives piston speed {speed:.5f} m/s "
            f"(Kx·u = {0.05 * linear_model.velocity_gain():.5f})")
