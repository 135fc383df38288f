"""The LQG design of CraneController (Rust: fmu-controller/src/care.rs,
lqg.rs) against scipy and python-control on the report's example (48)(49)
with the default plant: the gains L (36) and K (39) the FMU reports as
outputs after initialization, recomputed here from
scipy.linalg.solve_continuous_are in the same design units (cm, MPa), and
the closed-loop eigenvalues against python-control's lqr/lqe.

L = Q2^-1 B^T S depends on S only through the row of the valve velocity
state, K = P C^T R2^-1 on P's columns along C; so S and P themselves are
compared too, through the example binary fmu-controller/examples/care.rs
(the crate's solve_care and lqg::Design as a text filter): S of (37) and P
of (40) of the report's example, and the stabilizing solutions of 50
seeded random stabilizable systems (n = 1..10), against
solve_continuous_are at 1e-8 relative (Frobenius norm), with residual,
symmetry and the closed-loop eigenvalues against python-control's
lqr/lqe."""
import subprocess
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sl

from crane.cosim import master
from crane.oracles import linear_model as lm

T_STATE = np.array([100, 100, 100, 100, 1e-6, 1e-6, 1, 1.0])  # cm, MPa
T_OUT = np.array([100, 1e-6, 100.0])
Q1 = np.diag([0, 0, 0.4, 0.04, 0, 0, 0, 0, 1.0])
R1 = np.diag([0.01, 0, 0.01, 1, 0, 0, 0, 0])
STATES = range(1, 10)
YS = ("xp", "pLe", "aL")
R2 = np.array([1e-4, 10.0, 1.0])
R1_F = 1e-2
ROOT = Path(__file__).resolve().parents[1]


@lru_cache(maxsize=None)
def care_binary():
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "fmu-controller", "--example", "care"],
                   cwd=ROOT, check=True)
    return ROOT / "target" / "release" / "examples" / "care"


def parse_matrices(text):
    """The example's output: per matrix its dimension n and n rows."""
    lines = text.split("\n")
    out, k = [], 0
    while k < len(lines) and lines[k].strip():
        if lines[k].startswith("error"):
            out.append(lines[k])
            k += 1
            continue
        n = int(lines[k])
        out.append(np.array([[float(v) for v in lines[k + 1 + i].split()] for i in range(n)]))
        k += 1 + n
    return out


def rust_care(problems):
    """solve_care on [(A, B, Q, R), ...] through the example binary."""
    text = []
    for A, B, Q, R in problems:
        text.append(f"{A.shape[0]} {B.shape[1]}")
        for M in (A, B, Q, R):
            text.extend(" ".join(repr(float(v)) for v in row) for row in M)
    r = subprocess.run([care_binary()], input="\n".join(text), capture_output=True, text=True, check=True)
    return parse_matrices(r.stdout)


def rust_design(use_al, disturbance):
    """S and P of lqg::Design for the default plant and the report's weights."""
    p = lm.Parameters()
    numbers = [p.A1, p.A2, p.l, p.beta, p.M1, p.M2, p.K, p.B, p.Bp, p.Kq, p.Kc, p.wv, p.zv]
    numbers += list(np.diag(Q1)) + [1.0] + list(np.diag(R1)) + list(R2) + [R1_F]
    numbers += [float(use_al), float(disturbance)]
    r = subprocess.run([care_binary(), "design"], input=" ".join(repr(float(v)) for v in numbers),
                       capture_output=True, text=True, check=True)
    S, P = parse_matrices(r.stdout)
    return S, P


def rel(X, Y):
    return np.linalg.norm(X - Y) / np.linalg.norm(Y)


def fmu_gains(controller_start):
    names = [f"controller.Lbar_{i}" for i in STATES] + ["controller.l0"]
    names += [f"controller.Kbar_{i}_{y}" for i in STATES for y in YS]
    system = master.closed_loop({}, dict(controller_start, mode=4), record="all")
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
    print(f"LQ poles vs lqr: max rel. difference {pole_error(ev, e_lqr):.1e}")
    assert np.allclose(np.sort_complex(ev), np.sort_complex(e_lqr), rtol=1e-8)
    K_s = K[:8, :2] * T_STATE[:, None] / T_OUT[None, :2]
    _, _, e_lqe = control.lqe(As, np.eye(8), Cs[:2], R1, np.diag([1e-4, 10.0]))
    ev = np.linalg.eigvals(As - K_s @ Cs[:2])
    print(f"observer poles vs lqe: max rel. difference {pole_error(ev, e_lqe):.1e}")
    assert np.allclose(np.sort_complex(ev), np.sort_complex(e_lqe), rtol=1e-8)
    print("LQ poles (|s|, zeta):", [(round(abs(e), 2), round(-e.real / abs(e), 3)) for e in e_lqr if e.imag >= 0])


def observer_model(use_al, disturbance):
    """The observer's model of lqg.rs from linear_model: the plant's 8
    states, with the disturbance force (kN) as a constant 9th state (6.2)."""
    A, B, C, D = lm.state_space()
    As, Cs, _, _ = scaled_model()
    if disturbance:
        Ao = np.zeros((9, 9))
        Ao[:8, :8] = As
        Ao[:8, 8] = B[:, 1] * T_STATE / 1e-3
        Co = np.hstack([Cs, (D[:, 1] * T_OUT / 1e-3)[:, None]])
        r1 = np.append(np.diag(R1), R1_F)
    else:
        Ao, Co, r1 = As, Cs, np.diag(R1)
    used = [0, 1, 2] if use_al else [0, 1]
    return Ao, Co[used], np.diag(r1), np.diag(R2[used])


@pytest.mark.parametrize("use_al,disturbance", [(False, False), (True, False), (False, True), (True, True)])
def test_design_s_and_p_agree_with_scipy(use_al, disturbance):
    _, _, Ab, Bb = scaled_model()
    S, P = rust_design(use_al, disturbance)
    S_s = sl.solve_continuous_are(Ab, Bb, Q1, np.eye(1))
    Ao, Cu, r1, r2 = observer_model(use_al, disturbance)
    P_s = sl.solve_continuous_are(Ao.T, Cu.T, r1, r2)
    eS, eP = rel(S, S_s), rel(P, P_s)
    print(f"aL {use_al}, f state {disturbance}: S rel. error {eS:.2e}, P rel. error {eP:.2e} "
          f"(conditioning bound: S {conditioning_bound(len(S), subspace_condition(S_s)):.1e}, "
          f"P {conditioning_bound(len(P), subspace_condition(P_s)):.1e})")
    assert eS < 1e-8 and eP < 1e-8
    assert np.array_equal(S, S.T) and np.array_equal(P, P.T)


def random_system(g, n, m):
    """A stabilizable (B random: controllable with probability 1) and
    detectable (Q positive definite, or rank 1 with a random direction:
    observable with probability 1) problem; A random, often unstable."""
    A = g.standard_normal((n, n))
    B = g.standard_normal((n, m))
    if g.random() < 0.3:
        c = g.standard_normal((1, n))
        Q = c.T @ c
    else:
        M = g.standard_normal((n, n))
        Q = M @ M.T + 0.1 * np.eye(n)
    N = g.standard_normal((m, m))
    R = N @ N.T + 0.5 * np.eye(m)
    return A, B, Q, R


def _solve_ld(M, b):
    """Gaussian elimination with partial pivoting in long double."""
    M, b = M.copy(), b.copy()
    N = len(b)
    for c in range(N):
        p = c + np.argmax(np.abs(M[c:, c]))
        M[[c, p]], b[[c, p]] = M[[p, c]], b[[p, c]]
        f = M[c + 1:, c] / M[c, c]
        M[c + 1:] -= f[:, None] * M[c]
        b[c + 1:] -= f * b[c]
    x = np.zeros(N, dtype=np.longdouble)
    for c in range(N - 1, -1, -1):
        x[c] = (b[c] - M[c, c + 1:] @ x[c + 1:]) / M[c, c]
    return x


def refined(A, G, Q, X0, steps=4):
    """Newton (Kleinman) steps in long double (64-bit mantissa) from X0: a
    reference more accurate than either double-precision solver."""
    A, G, Q, X = (M.astype(np.longdouble) for M in (A, G, Q, X0))
    n = len(A)
    eye = np.eye(n, dtype=np.longdouble)
    for _ in range(steps):
        F = A - G @ X
        res = A.T @ X + X @ A + Q - X @ G @ X
        D = _solve_ld(np.kron(F.T, eye) + np.kron(eye, F.T), -res.reshape(-1)).reshape(n, n)
        X = X + (D + D.T) / 2
    return X


EPS = np.finfo(float).eps
WORST_CHECKS = {}  # the random cases' worst residual, asymmetry, ... (printed)
SCIPY_RTOL = 1e-8


def subspace_condition(X):
    """kappa of X = U21 U11^-1 from an orthonormal basis U of the stable
    invariant subspace: (1 + ||X||) sqrt(1 + ||X||^2) / ||X|| (2-norms).

    U = [I; X] U11 with U11^T (I + X^2) U11 = I, so ||U11^-1|| =
    sqrt(1 + ||X||^2). A relative perturbation e of U (||U|| = 1) moves X
    by dX = (dU21 - X dU11) U11^-1, ||dX|| <= e (1 + ||X||) ||U11^-1||;
    divided by ||X||, this kappa. It is ~||X|| for ||X|| >> 1 and
    ~1/||X|| for ||X|| << 1, and does not depend on X's smallest
    eigenvalue: cond(X) would call the report's observer design (P of
    (40), cond 7e21, its R1 has zeros) hopeless, yet scipy and Rust agree
    on it to 2e-12."""
    x = np.linalg.norm(X, 2)
    return (1 + x) * np.sqrt(1 + x**2) / x


def conditioning_bound(n, kappa):
    """The relative (Frobenius) error, growing with the conditioning, that
    a correct double-precision solution of an n x n CARE may have:
    n * kappa * eps, kappa = subspace_condition(X).

    Why: both solvers take X from a basis of the stable invariant subspace
    of the Hamiltonian (scipy: X = U21 U11^-1 from the ordered Schur form;
    Rust: [W12; W22 + I] X = -[W11 + I; W21] after the sign iteration). A
    backward-stable solve of order n perturbs its coefficients by gamma_n ~
    n u (u = eps/2) relatively, which moves X by up to gamma_n kappa
    relatively (subspace_condition); the other factor 2 (n u -> n eps) is
    for the basis itself, taken as accurate to the same order (its own
    sensitivity, ||H|| over the gap between H's stable and unstable
    eigenvalues, is not in the bound), and the symmetrization. Newton
    refinement in double (Rust) cannot do better than its residual's
    rounding noise, which is of that size again. Where this bound is small
    the basis's own sensitivity dominates (scipy at n = 1: 2.5e-15; the
    report's S, poles from 2 to 1000 rad/s: 2.6e-13 between the solvers,
    against a bound of 5.7e-15), so it is used only where it is large (>
    5e-9); below, scipy within 1e-8 is the judge (measured at most 1.6e-11:
    that 1e-8 is not derived, its margin is 650).
    Measured on the seeded cases below: at most 0.04 of the bound for the
    Rust solver with the reference's spread, 0.017 for scipy's (on this
    machine; scipy's moves with the CPU's BLAS kernels)."""
    return n * kappa * EPS


def pole_error(a, b):
    """max |a_i - b_j| / max |b| over the best one-to-one pairing (sorting
    complex numbers splits conjugate pairs whose real parts differ in the
    last bits)."""
    from scipy.optimize import linear_sum_assignment

    d = np.abs(a[:, None] - b[None, :])
    i, j = linear_sum_assignment(d)
    return d[i, j].max() / np.abs(b).max()


def poles_agree(M, b, rtol=1e-8):
    """The eigenvalues of M against b: each within the first-order bound of
    a relative perturbation rtol of M, |d lambda_i| <= rtol ||M|| kappa_i
    (kappa_i = ||y_i|| ||x_i|| / |y_i^H x_i|, the eigenvalue's condition
    number; the random closed loops are far from normal, kappa up to ~1e2).
    Returns the largest |d lambda_i| / (||M|| kappa_i)."""
    from scipy.optimize import linear_sum_assignment

    w, vl, vr = sl.eig(M, left=True, right=True)
    kappa = np.linalg.norm(vl, axis=0) * np.linalg.norm(vr, axis=0) / np.abs(np.sum(vl.conj() * vr, axis=0))
    d = np.abs(w[:, None] - b[None, :])
    i, j = linear_sum_assignment(d)
    worst = (d[i, j] / (np.linalg.norm(M, 2) * kappa[i])).max()
    assert worst < rtol, worst
    return worst


def check_against_scipy(A, B, Q, R, X, closed_loop_poles):
    """X from the Rust solver for 0 = A'X + XA + Q - X B R^-1 B' X against
    scipy and the poles of A - G X against python-control's
    (closed_loop_poles()). Returns (relative difference to scipy,
    ill-conditioned record or None).

    Well conditioned (2 * conditioning_bound < SCIPY_RTOL: two correct
    double-precision solvers agree within 1e-8): X within 1e-8 of scipy.
    Otherwise scipy is no judge (its answer differs between CPUs by about
    cond * eps), and X must be within conditioning_bound of a long-double
    Newton refinement of scipy's solution. That reference sits at its own
    (long-double) noise floor, which for ||X|| ~ 1e8 is ~1e-9..1e-8
    relative, not 1e-19: so it is refined from the Rust solution too, the
    two references must agree within 0.1 of the bound, and their distance
    counts against the Rust solution (e_r + e_ref < bound)."""
    X_s = sl.solve_continuous_are(A, B, Q, R)
    G = B @ np.linalg.solve(R, B.T)
    e = rel(X, X_s)
    n = A.shape[0]
    xn = np.linalg.norm(X)
    res = A.T @ X + X @ A + Q - X @ G @ X
    rr = np.linalg.norm(res) / (np.linalg.norm(Q) + 2 * np.linalg.norm(A) * xn + np.linalg.norm(G) * xn**2)
    WORST_CHECKS["residual"] = max(WORST_CHECKS.get("residual", 0.0), rr)
    WORST_CHECKS["asymmetry"] = max(WORST_CHECKS.get("asymmetry", 0.0), np.linalg.norm(X - X.T) / xn)
    WORST_CHECKS["negative eigenvalue"] = max(WORST_CHECKS.get("negative eigenvalue", 0.0),
                                              -np.linalg.eigvalsh((X + X.T) / 2).min() / xn)
    assert rr < 1e-12
    assert np.linalg.norm(X - X.T) <= 1e-12 * xn
    assert np.linalg.eigvalsh((X + X.T) / 2).min() > -1e-10 * xn
    ev = np.linalg.eigvals(A - G @ X)
    assert ev.real.max() < 0
    e_c = np.asarray(closed_loop_poles())
    kappa = float(subspace_condition(X_s))
    bound = conditioning_bound(n, kappa)
    if 2 * bound < SCIPY_RTOL:
        assert e < SCIPY_RTOL, (A.shape, e)
        WORST_CHECKS["poles"] = max(WORST_CHECKS.get("poles", 0.0), poles_agree(A - G @ X, e_c))
        return e, None
    X_t = refined(A, G, Q, X_s)
    X_t2 = refined(A, G, Q, X)
    e_ref = float(np.linalg.norm(X_t2 - X_t) / np.linalg.norm(X_t))
    assert e_ref < 0.1 * bound, (A.shape, e_ref, bound)
    e_r, e_s = (float(np.linalg.norm(Y - X_t) / np.linalg.norm(X_t)) for Y in (X, X_s))
    assert e_r + e_ref < bound, (A.shape, kappa, e_r, e_ref, bound)
    d_r = poles_agree(A - G @ X, e_c)
    d_c = poles_agree((A - G @ X_t).astype(float), e_c)
    return e, (n, kappa, e, e_r, bound, e_r / bound, e_s / bound, e_ref, d_r, d_c)


def test_random_systems_agree_with_scipy_and_python_control():
    """50 seeded random problems (n = 1..10, m = 1..3) as LQ problems (vs
    lqr) and, transposed, as Kalman problems (vs lqe). Well-conditioned
    ones (n kappa eps < 5e-9, kappa = subspace_condition) within 1e-8 of
    scipy; the others (3 of the 100, kappa up to 1.1e8) within n kappa eps
    (conditioning_bound) of a long-double refinement, since there two
    correct double-precision solvers may differ by more than 1e-8 (on an
    Intel Xeon scipy's answer for the n = 7 case, kappa 1.1e8, cond(X)
    1.5e8, is 1.3e-8 from the Rust one). Both kinds must occur, so neither
    judge is vacuous."""
    import control

    g = np.random.default_rng(20261213)
    problems = []
    for k in range(50):
        n = 1 + k % 10
        problems.append(random_system(g, n, int(g.integers(1, min(n, 3) + 1))))
    duals = [(A.T, B, Q, R) for A, B, Q, R in problems]
    worst, ill = 0.0, []
    for (A, B, Q, R), X in zip(problems, rust_care(problems)):
        assert not isinstance(X, str), X
        e, bad = check_against_scipy(A, B, Q, R, X, lambda: control.lqr(A, B, Q, R)[2])
        worst = max(worst, e) if bad is None else worst
        ill += [("LQ",) + bad] if bad else []
    # Kalman: P of (A', C', R1, R2) through the same solver; A - P C' R2^-1 C
    # has the poles of (A' - C' R2^-1 C P)', python-control's lqe(A, I, C, R1, R2).
    for (At, Ct, R1r, R2r), P in zip(duals, rust_care(duals)):
        assert not isinstance(P, str), P
        e, bad = check_against_scipy(At, Ct, R1r, R2r, P,
                                     lambda: control.lqe(At.T, np.eye(len(At)), Ct.T, R1r, R2r)[2])
        worst = max(worst, e) if bad is None else worst
        ill += [("Kalman",) + bad] if bad else []
    print(f"50 random systems as LQ and Kalman problems, n = 1..10: max rel. difference to scipy "
          f"{worst:.2e} where 2 n kappa eps < {SCIPY_RTOL:.0e} ({100 - len(ill)} of 100)")
    for c in ill:
        print("  ill-conditioned %s n %d kappa %.1e: vs scipy %.1e, rust vs refined %.1e, bound n kappa eps %.1e "
              "(rust %.1e of it, scipy %.1e); references agree to %.1e; poles rust %.1e, python-control %.1e" % c)
    print("  worst over all cases (bounds 1e-12, 1e-12, 1e-10, 1e-8):",
          {k: f"{v:.1e}" for k, v in WORST_CHECKS.items()})
    assert ill and len(ill) < 100
