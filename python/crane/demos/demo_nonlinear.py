"""Demo piece: the nonlinear CranePlant (model = nonlinear) in fmpy. A
command inside the valve's dead band (the piston does not move), then a
large opening that drives the piston into the end stop at xP = l, then
back. Writes nonlinear.csv and nonlinear.png into out_dir."""
from pathlib import Path

import numpy as np
from fmpy import read_model_description

from crane import paths
from crane._extras import pyplot
from crane.cosim import master

H = 1e-3
T_END = 8.0
OUTPUTS = ("xp", "pLe", "p1", "p2", "xv", "f_stop", "n_steps")


def command(t):
    """u(t): inside the dead band (overlap 0.05), then open fully into the
    end stop, then retract part way."""
    if t < 0.5:
        return 0.0
    if t < 2.5:
        return 0.04  # inside the dead band: no motion
    if t < 6.0:
        return 1.0  # full opening: into the end stop at l
    return -0.5


def simulate():
    """The scenario through the project's co-simulation master (fmpy)."""
    system = master.System(
        fmus={"plant": (paths.PLANT_FMU, {"model": "nonlinear"})},
        connections=[],
        inputs={"plant.u": command},
        record=["plant." + o for o in ("u",) + OUTPUTS],
    )
    return master.run_fmpy(system, T_END, H)


def run(out_dir: Path) -> str:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    r = simulate()
    master.write_csv(r, out_dir / "nonlinear.csv")
    start = {v.name: v.start for v in read_model_description(str(paths.PLANT_FMU)).modelVariables}
    col = {name.removeprefix("plant."): r[name] for name in r.dtype.names}
    col["t"] = r["time"]
    t = col["t"]
    overlap, stroke = float(start["overlap"]), float(start["l"])

    plt = pyplot()

    fig, ax = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    ax[0].plot(t, col["xp"], label="xp")
    ax[0].axhline(stroke, color="k", ls="--", lw=0.8, label="end stop l")
    ax[0].set_ylabel("m")
    ax[1].plot(t, col["pLe"] / 1e6, label="pLe")
    ax[1].set_ylabel("MPa")
    ax[2].plot(t, col["p1"] / 1e6, label="p1 (absolute)")
    ax[2].plot(t, col["p2"] / 1e6, label="p2 (absolute)")
    ax[2].set_ylabel("MPa")
    ax[3].plot(t, col["u"], label="u", lw=0.8)
    ax[3].plot(t, col["xv"], label="xv")
    ax[3].axhspan(-overlap, overlap, color="0.85", label="dead band")
    ax[3].set_ylabel("1")
    ax[3].set_xlabel("t (s)")
    for a in ax:
        a.legend(loc="best", fontsize=8)
        a.grid(True, lw=0.3)
    fig.suptitle("CranePlant, nonlinear: dead band, then full opening into the end stop")
    fig.tight_layout()
    fig.savefig(out_dir / "nonlinear.png", dpi=110)
    plt.close(fig)

    dead = (t >= 0.5) & (t < 2.5)
    moved_in_dead_band = float(np.ptp(col["xp"][dead]))
    stop = t >= 5.0
    return (
        "nonlinear plant: command 0.04 inside the dead band (overlap "
        f"{overlap}) moves the piston {moved_in_dead_band:.2e} m; full opening reaches the "
        f"end stop: xp max {col['xp'].max():.4f} m (l = {stroke}), stop force "
        f"{-col['f_stop'][stop].min() / 1e3:.0f} kN, p1 up to {col['p1'].max() / 1e6:.1f} MPa; "
        f"integrator steps per 1 ms doStep: median {np.median(col['n_steps'][1:]):.0f}, "
        f"max {col['n_steps'].max():.0f}. Wrote nonlinear.csv, nonlinear.png."
    )


if __name__ == "__main__":
    import sys

    print(run(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out")))
