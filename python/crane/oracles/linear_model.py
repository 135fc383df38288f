"""An independent numpy/scipy implementation of docs/model.md §1.4 (report
§2.2, eqs. (12)-(21)): the oracle the FMU is tested against and the
analytic Bode diagram of the demo. Written from docs/model.md, not from the
Rust code.

State x = (xP, vP, xL, vL, p1, p2, xV, vV); inputs (u, f);
outputs y = (xP, pLe, aL).
"""
from dataclasses import dataclass, asdict

import numpy as np

from crane._extras import need

@dataclass(frozen=True)
class Parameters:
    """docs/model.md §2, SI units."""
    A1: float = 1.2272e-2
    A2: float = 8.4234e-3
    l: float = 0.80
    beta: float = 1.0e9
    M1: float = 100.0
    M2: float = 6.0e4
    K: float = 5.0e7
    B: float = 1.0e5
    Bp: float = 5.0e3
    Kq: float = 1.667e-3
    Kc: float = 2.0e-11
    wv: float = 100.0
    zv: float = 0.7
    xp0: float = 0.4

    def as_start_values(self):
        """The parameters as FMU start values (names as in the FMU)."""
        return asdict(self)


def state_space(p: Parameters = Parameters()):
    """(A, B, C, D) with B = [B_u, B_f] and D = [0, Df] (12)-(21)."""
    C1 = p.A1 * p.l / (2 * p.beta)
    C2 = p.A2 * p.l / (2 * p.beta)
    A = np.zeros((8, 8))
    A[0, 1] = 1
    A[1, :6] = [-p.K / p.M1, -(p.B + p.Bp) / p.M1, p.K / p.M1, p.B / p.M1, p.A1 / p.M1, -p.A2 / p.M1]
    A[2, 3] = 1
    A[3, :4] = [p.K / p.M2, p.B / p.M2, -p.K / p.M2, -p.B / p.M2]
    A[4, [1, 4, 6]] = [-p.A1 / C1, -p.Kc / C1, p.Kq / C1]
    A[5, [1, 5, 6]] = [p.A2 / C2, -p.Kc / C2, -p.Kq / C2]
    A[6, 7] = 1
    A[7, 6:] = [-p.wv**2, -2 * p.zv * p.wv]
    B = np.zeros((8, 2))
    B[7, 0] = p.wv**2
    B[3, 1] = -1 / p.M2
    C = np.zeros((3, 8))
    C[0, 0] = 1
    C[1, 4], C[1, 5] = 1, -p.A2 / p.A1
    C[2, :4] = [p.K / p.M2, p.B / p.M2, -p.K / p.M2, -p.B / p.M2]
    D = np.zeros((3, 2))
    D[2, 1] = -1 / p.M2
    return A, B, C, D


def initial_state(p: Parameters = Parameters()):
    """At rest at xp0, spring relaxed, pressures at the operating point."""
    x = np.zeros(8)
    x[0] = x[2] = p.xp0
    return x


def simulate(u, f, h, p: Parameters = Parameters()):
    """Outputs y[k] = (xP, pLe, aL) at t = k h, k = 0..n, for inputs u[k], f[k]
    held over [k h, (k+1) h) (zero-order hold, exact by expm). The output at
    t = k h uses the input of the step that starts there (f feeds through to
    aL); the last output uses the last input."""
    return simulate_from(initial_state(p), u, f, h, p)[0]


def zoh(A, B, h, scale):
    """(Ad, Bd) = the exact zero-order hold of dx/dt = A x + B w over h,
    expm([[A, B], [0, 0]] h), computed in the states' units divided by
    `scale` (a diagonal similarity: in SI units the matrix spans
    ~1e-2..1e10, which costs expm digits)."""
    expm = need("scipy.linalg").expm  # imported here: a sweep point's truth needs no scipy (~0.2 s to import)
    n, m = B.shape
    s = np.r_[scale, np.ones(m)]
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = A * h, B * h
    E = expm(M * s[None, :] / s[:, None]) * s[:, None] / s[None, :]
    return E[:n, :n], E[:n, n:]


# The pressures in MPa, every other state in SI units.
PRESSURE_SCALE = np.array([1, 1, 1, 1, 1e6, 1e6, 1, 1], dtype=float)


def discretize(h, p: Parameters = Parameters()):
    """(Ad, Bd): the exact zero-order-hold discretization for step h."""
    A, B, _, _ = state_space(p)
    return zoh(A, B, h, PRESSURE_SCALE)


def simulate_from(x0, u, f, h, p: Parameters = Parameters()):
    """As `simulate`, from the state x0 (e.g. after a parameter change);
    returns (y, x_end), x_end the state at t = n h."""
    _, _, C, D = state_space(p)
    Ad, Bd = discretize(h, p)
    n = len(u)
    x = np.array(x0, dtype=float)
    ys = np.empty((n + 1, 3))
    for k in range(n):
        w = np.array([u[k], f[k]])
        ys[k] = C @ x + D @ w
        x = Ad @ x + Bd @ w
    ys[n] = C @ x + D @ np.array([u[-1], f[-1]])
    return ys, x


def frequency_response(w, p: Parameters = Parameters()):
    """Complex G(jw) of u -> (xP, pLe, aL), shape (len(w), 3)."""
    A, B, C, _ = state_space(p)
    I = np.eye(8)
    return np.array([C @ np.linalg.solve(1j * wk * I - A, B[:, 0]) for wk in np.atleast_1d(w)])


def resonance(p: Parameters = Parameters()):
    """(omega0, zeta0): the lightly damped mechanical eigenvalue pair of A
    (the one between 1 and 90 rad/s)."""
    ev = np.linalg.eigvals(state_space(p)[0])
    ev = [e for e in ev if e.imag > 0 and 1 < abs(e) < 90]
    e = min(ev, key=lambda e: -e.real / abs(e))
    return abs(e), -e.real / abs(e)


def velocity_gain(p: Parameters = Parameters()):
    """Kx = Kq (A1 + A2) / (A1^2 + A2^2 + Kc Bp) (docs/model.md §1.5)."""
    return p.Kq * (p.A1 + p.A2) / (p.A1**2 + p.A2**2 + p.Kc * p.Bp)
