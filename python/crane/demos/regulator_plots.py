"""The LQG regulator as transfer functions (report (41)-(47), Figs. 8-10):
F_Xr(s) = l0 - L (sI - A + B L + K C)^-1 (B l0 + Br) and
F_y(s) = L (sI - A + B L + K C)^-1 K = (F_Xp, F_p, F_A), rearranged as in
Fig. 7: F1 = F_Xr, F2 = F_Xp/F_Xr, F3 = F_p/F_Xr. The gains L, l0, K are
read from CraneController's outputs after initialization (mode = lqg, the
report's example weights by default); the model is the numpy oracle
(crane.oracles.linear_model) of the same plant parameters. Evaluated in the
design units (cm, MPa) and reported in SI.

    run(out_dir) -> str   writes out_dir/lqg_regulator.png and .csv
"""
from pathlib import Path

import numpy as np

from crane._extras import pyplot
from crane.cosim import master
from crane.oracles import linear_model as lm

T_STATE = np.array([100, 100, 100, 100, 1e-6, 1e-6, 1, 1.0])
T_OUT = np.array([100, 1e-6, 100.0])
YS = ("xp", "pLe", "aL")


def fmu_gains(controller_start=None):
    names = [f"controller.Lbar_{i}" for i in range(1, 10)] + ["controller.l0"]
    names += [f"controller.Kbar_{i}_{y}" for i in range(1, 10) for y in YS]
    system = master.closed_loop({}, dict(controller_start or {}, mode="lqg"), record="all")
    system.record = names
    r = master.run_fmpy(system, 0.002, 1e-3)[0]
    L = np.array([r[f"controller.Lbar_{i}"] for i in range(1, 10)])
    K = np.array([[r[f"controller.Kbar_{i}_{y}"] for y in YS] for i in range(1, 10)])
    return L, float(r["controller.l0"]), K


def transfer_functions(w, p=lm.Parameters(), controller_start=None):
    """F1 (1/m), F2 (1), F3 (m/Pa) at the frequencies w (rad/s)."""
    L, l0, K = fmu_gains(controller_start)
    A, B, C, _ = lm.state_space(p)
    ts = np.append(T_STATE, 100.0)
    Ab = np.zeros((9, 9))
    Ab[:8, :8] = A * T_STATE[:, None] / T_STATE[None, :]
    Ab[8, 0] = -1.0
    Bb = np.zeros(9)
    Bb[:8] = B[:, 0] * T_STATE
    Br = np.zeros(9)
    Br[8] = 1.0
    Cb = np.zeros((3, 9))
    Cb[:, :8] = C * T_OUT[:, None] / T_STATE[None, :]
    Ls = L / ts
    Ks = K * ts[:, None] / T_OUT[None, :]
    l0s = l0 / 100.0
    M0 = -Ab + np.outer(Bb, Ls) + Ks @ Cb
    F1, F2, F3 = [], [], []
    for wi in w:
        M = 1j * wi * np.eye(9) + M0
        fxr = l0s - Ls @ np.linalg.solve(M, Bb * l0s + Br)
        fy = Ls @ np.linalg.solve(M, Ks)
        F1.append(fxr * 100.0)  # per m
        F2.append(fy[0] / fxr)
        F3.append(fy[1] / fxr * 1e-2 * 1e-6)  # cm/MPa -> m/Pa
    return np.array(F1), np.array(F2), np.array(F3)


def run(out_dir) -> str:
    plt = pyplot()

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    w = np.logspace(-1, 3, 400)
    F1, F2, F3 = transfer_functions(w)
    np.savetxt(out / "lqg_regulator.csv", np.column_stack([w, abs(F1), abs(F2), abs(F3)]), delimiter=",",
               header="w_rad_s,abs_F1_per_m,abs_F2,abs_F3_m_per_Pa", comments="")
    fig, ax = plt.subplots(3, 1, figsize=(7, 9), sharex=True)
    for a, F, label in zip(ax, (F1, F2, F3), ("|F1| (1/m)  (Fig. 8)", "|F2|  (Fig. 9)", "|F3| (m/Pa)  (Fig. 10)")):
        a.loglog(w, abs(F))
        a.set_ylabel(label)
        a.grid(True, which="both", alpha=0.3)
    ax[-1].set_xlabel("omega (rad/s)")
    fig.suptitle("LQG regulator (41)-(47), report example weights (48)(49)")
    fig.tight_layout()
    fig.savefig(out / "lqg_regulator.png", dpi=120)
    plt.close(fig)
    i0 = np.argmin(abs(w - 20.55))
    return (f"LQG regulator transfer functions -> {out / 'lqg_regulator.png'}: |F1| at 0.1 rad/s "
            f"{abs(F1[0]):.3g} 1/m (integrator), |F2(0.1)| = {abs(F2[0]):.4f}, |F3| peak "
            f"{abs(F3).max():.3g} m/Pa at {w[np.argmax(abs(F3))]:.1f} rad/s (|F3(w0)| = {abs(F3[i0]):.3g})")


if __name__ == "__main__":
    print(run(Path("out")))
