"""The LQG design of CraneController (Rust: fmu-controller/src/care.rs,
lqg.rs) against scipy and python-control on the report's example (48)(49)
with the default plant: the gains L (36) and K (39) the FMU reports as
outputs after initialization, recomputed here from
scipy.linalg.solve_continuous_are in the same design units (cm, MPa), and
the closed-loop eigenvalues against python-control's lqr/lqe.

L = Q2^-1 B^T S depends on S only through the row of the valve velocity
state, K = P C^T R2^-1 on P's columns along C; so these checks compare
those parts of S and P. The Riccati residual, symmetry and stability on
randomized systems are Rust unit tests (care.rs)."""
import numpy as np
import pytest
import scipy.linalg as sl

from crane import linear_model as lm
from crane import master

T_STATE = np.array([100, 100, 100, 100, 1e-6, 1e-6, 1, 1.0])  # cm, MPa
T_OUT = np.array([100, 1e-6, 100.0])
Q1 = np.diag([0, 0, 0.4, 0.04, 0, 0, 0, 0, 1.0])
R1 = np.diag([0.01, 0, 0.01, 1, 0, 0, 0, 0])
STATES = range(1, 10)
YS = ("xp", "pLe", "aL")


def fmu_gains(controller_start):
    names = [f"controller.Lbar_{i}" for i in STATES] + ["controller.l0"]
    names += [f"controller.Kbar_{i}_{y}" for i in STATES for y in YS]
    system = master.closed_loop({}, dict(controller_start, mode=4))
    system.record = names
    r = master.run_fmpy(system, 0.002, 1e-3)[0]
    L = np.array([r[f"controller.Lbar_{i}"] for i in STATES])
    K = np.array([[r[f"controller.Kbar_{i}_{y}"] for y in YS] for i in STATES])
    return L, r["controller.l0"], K


def scaled_model():
    A, B, C, _ = lm.state_space()
    As = A * T_STATE[:, None] / T_STATE[None, :]
    Bs = B[:, :1] * T_STATE[:, None]
    Cs = C * T_OUT[:, None] / T_STATE[None, :]
    Ab = np.zeros((9, 9))
    Ab[:8, :8] = As
    Ab[8, 0] = -1
    Bb = np.vstack([Bs, [[0.0]]])
    return As, Cs, Ab, Bb


@pytest.mark.parametrize("use_al", [False, True])
def test_gains_agree_with_scipy(use_al):
    As, Cs, Ab, Bb = scaled_model()
    S = sl.solve_continuous_are(Ab, Bb, Q1, np.eye(1))
    L_s = (Bb.T @ S).ravel()
    L_si = L_s * np.append(T_STATE, 100.0)
    used = [0, 1, 2] if use_al else [0, 1]
    R2 = np.diag([1e-4, 10.0, 1.0])[np.ix_(used, used)]
    Cu = Cs[used]
    P = sl.solve_continuous_are(As.T, Cu.T, R1, R2)
    K_s = P @ Cu.T @ np.linalg.inv(R2)
    K_si = np.zeros((9, 3))
    K_si[:8, used] = K_s * T_OUT[used][None, :] / T_STATE[:, None]
    K_si[8, 0] = -1.0
    L, l0, K = fmu_gains({"lqg_aL": use_al})
    rel_L = np.abs(L - L_si).max() / np.abs(L_si).max()
    print(f"aL {use_al}: max rel. difference L {rel_L:.2e}")
    assert rel_L < 1e-8
    for j in used:
        rel = np.abs(K[:, j] - K_si[:, j]).max() / np.abs(K_si[:, j]).max()
        print(f"  K column {YS[j]}: {rel:.2e}")
        assert rel < 1e-8
    if not use_al:
        assert (K[:, 2] == 0).all()
    assert l0 == pytest.approx(L[0] + L[2], rel=1e-12)


def test_closed_loop_eigenvalues_agree_with_python_control():
    import control

    As, Cs, Ab, Bb = scaled_model()
    L, _, K = fmu_gains({})
    L_s = L / np.append(T_STATE, 100.0)
    _, _, e_lqr = control.lqr(Ab, Bb, Q1, np.eye(1))
    ev = np.linalg.eigvals(Ab - Bb @ L_s[None, :])
    assert np.allclose(np.sort_complex(ev), np.sort_complex(e_lqr), rtol=1e-8)
    K_s = K[:8, :2] * T_STATE[:, None] / T_OUT[None, :2]
    _, _, e_lqe = control.lqe(As, np.eye(8), Cs[:2], R1, np.diag([1e-4, 10.0]))
    ev = np.linalg.eigvals(As - K_s @ Cs[:2])
    assert np.allclose(np.sort_complex(ev), np.sort_complex(e_lqe), rtol=1e-8)
    print("LQ poles (|s|, zeta):", [(round(abs(e), 2), round(-e.real / abs(e), 3)) for e in e_lqr if e.imag >= 0])
