"""The stop action after an impact (docs/model.md §9, "The stop"): the hold
u = K1 (x_hold - xP - F3 pLe), K1 = w_h/Kx, F3 the pressure feedback (65)
with K3 (69) for the damping zeta_h, is stable on the crane in contact with
every obstacle of the grid (tests/test_impact_grid.py) and after the load
has bounced off (no contact), for the controller's given model and for the
plant's true low-frequency model, and with the load M2 +-50 % unknown to it.

Oracle: the linear plant of python/crane/linear_model.py (written from
docs/model.md §1.4) with the obstacle's spring and damper on the load
(linearized while in contact), discretized exactly (zero-order hold) at
the communication step h, with the controller's one step of computation
delay (docs/model.md, the controller's sampling) and F3 as the continuous
filter (65) discretized the same way; the hold's equations restated from
docs/model.md §9, not from the Rust code. The dead band is left out (the
dead-band compensation restores the gain outside it). Asserted: every
eigenvalue of the sampled closed loop inside the unit circle.
"""
import numpy as np
import pytest
from scipy.linalg import expm

from crane import linear_model as lm
from crane.impact_grid import CASES

H = 1e-3
W_HOLD, Z_HOLD, SPREAD = 2.0, 0.4, 2.0  # docs/model.md §9
# The controller's given model (its defaults) and the plant's true one
# (docs/model.md §2.2: Kx, w0, z0; Kp1 of (24) for the default plant).
MODELS = {"given": (0.15, 20.0, 0.1, 7.5e5), "true": (0.1556, 20.55, 0.069, 7.7e5)}


def closed_loop_eigenvalues(model, k, d, m2_factor=1.0):
    """Eigenvalues of the sampled closed loop: plant (8 states) with the
    obstacle (k, d) on the load, F3 (q, q'), and the command held one step."""
    kx, w0, z0, kp1 = model
    p = lm.Parameters(M2=m2_factor * lm.Parameters().M2)
    A, B, C, _ = lm.state_space(p)
    A = A.copy()
    A[3, 2] -= k / p.M2
    A[3, 3] -= d / p.M2
    k1 = W_HOLD / kx
    k3 = 2 * (Z_HOLD - z0) / (w0 * k1 * kp1)
    a = SPREAD / w0 + 1 / (w0 * SPREAD)
    # F3 (65): q'' + a w0^2 q' + w0^2 q = w0^2 pLe; output K3 a q'.
    n = 8 + 2
    Ac = np.zeros((n, n))
    Bc = np.zeros((n, 1))
    Ac[:8, :8] = A
    Bc[:8, 0] = B[:, 0]
    Ac[8, 9] = 1.0
    Ac[9, 8], Ac[9, 9] = -w0**2, -a * w0**2
    Ac[9, :8] = w0**2 * C[1]
    # Exact ZOH discretization, pressures scaled to MPa for expm's accuracy.
    s = np.ones(n + 1)
    s[4:6] = 1e6
    s[8:10] = 1e6
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n:] = Ac * H, Bc * H
    E = expm(M * s[None, :] / s[:, None]) * s[:, None] / s[None, :]
    Ad, Bd = E[:n, :n], E[:n, n:]
    # u_k = K1 (x_hold - xP_k - K3 a q'_k) is applied over the next step:
    # state (z, u_applied).
    Kfb = np.zeros(n)
    Kfb[0] = -k1
    Kfb[9] = -k1 * k3 * a
    Z = np.zeros((n + 1, n + 1))
    Z[:n, :n] = Ad
    Z[:n, n] = Bd[:, 0]
    Z[n, :n] = Kfb
    return np.linalg.eigvals(Z)


CONTACTS = sorted({(k, z) for k, z, _ in CASES}) + [(0.0, 0.0)]


@pytest.mark.parametrize("model", list(MODELS))
@pytest.mark.parametrize("m2_factor", [0.5, 1.0, 1.5])
def test_hold_is_stable_on_every_contact(model, m2_factor):
    radii = {}
    for k, zeta in CONTACTS:
        d = 2 * zeta * np.sqrt(k * m2_factor * lm.Parameters().M2)
        radii[(k, zeta)] = np.abs(closed_loop_eigenvalues(MODELS[model], k, d, m2_factor)).max()
    print(f"\n{model} model, M2 x {m2_factor}: largest |eigenvalue| per (k, zeta): "
          + ", ".join(f"({k:.0e}, {z}) {r:.6f}" for (k, z), r in radii.items()))
    assert max(radii.values()) < 1.0


def test_hold_damps_the_free_resonance():
    """After a bounce (no contact) the load rings at the free resonance:
    the hold gives it damping near zeta_h (the design (67)-(69) is a
    low-frequency approximation: asserted at least half of it), where a
    closed valve leaves the plant's own zeta_0 = 0.069."""
    ev = closed_loop_eigenvalues(MODELS["true"], 0.0, 0.0)
    s = np.log(ev[np.abs(ev) > 1e-9].astype(complex)) / H
    pair = [e for e in s if e.imag > 0 and 10 < abs(e) < 40]
    zeta = max(-e.real / abs(e) for e in pair)
    print(f"free resonance with the hold: zeta {zeta:.3f} (design {Z_HOLD})")
    assert zeta > 0.5 * Z_HOLD
