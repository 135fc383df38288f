"""The stop action after an impact (docs/model.md §9, "The stop"): the hold
xi' = -beta aL, beta = 2 sigma_h/w0^2, u = xi'/Kx + K1 (xi - xP),
K1 = w_h/Kx, is stable on the crane in contact with every obstacle of the
grid (tests/test_impact_grid.py) and after the load has bounced off (no
contact), for the controller's given model and for the plant's true
low-frequency model, and with the load M2 +-50 % unknown to it; and it
damps the free resonance.

Oracle: the linear plant of python/crane/linear_model.py (written from
docs/model.md §1.4) with the obstacle's spring and damper on the load
(linearized while in contact), discretized exactly (zero-order hold) at
the communication step h, with the controller's one step of computation
delay (docs/model.md, the controller's sampling) and xi summed with the
sampled aL; the hold's equations restated from docs/model.md §9, not from
the Rust code. The dead band is left out (the dead-band compensation
restores the gain outside it). Asserted: every eigenvalue of the sampled
closed loop inside the unit circle, but for xi's own eigenvalue 1 (the
hold keeps any position: xi is where the load came to rest).
"""
import numpy as np
import pytest

from crane import linear_model as lm
from crane.impact_grid import CASES

H = 1e-3
DECAY, W_HOLD = 10.0, 25.0  # sigma_h (1/s) and w_h (rad/s), docs/model.md §9
# The controller's given model (its defaults) and the plant's true one
# (docs/model.md §2.2: Kx, w0).
MODELS = {"given": (0.15, 20.0), "true": (0.1556, 20.55)}


def closed_loop_eigenvalues(model, k, d, m2_factor=1.0):
    """Eigenvalues of the sampled closed loop: plant (8 states) with the
    obstacle (k, d) on the load, xi, and the command held one step."""
    kx, w0 = model
    p = lm.Parameters(M2=m2_factor * lm.Parameters().M2)
    A, B, C, _ = lm.state_space(p)
    A = A.copy()
    A[3, 2] -= k / p.M2
    A[3, 3] -= d / p.M2
    Ad, Bd = lm.zoh(A, B, H, lm.PRESSURE_SCALE)
    beta = 2 * DECAY / w0**2
    # xi_k = xi_{k-1} - beta h aL_k;  u_k = (-beta aL_k + W_HOLD (xi_k - xP_k))/Kx,
    # applied over the next step: state (z, xi_{k-1}, u_applied).
    aL = C[2]
    n = 8
    Z = np.zeros((n + 2, n + 2))
    Z[:n, :n] = Ad
    Z[:n, n + 1] = Bd[:, 0]
    Z[n, :n] = -beta * H * aL  # xi_k from z_k (aL_k), below from xi_{k-1}
    Z[n, n] = 1.0
    # u_k = (-beta aL_k + W_HOLD (xi_{k-1} - beta h aL_k - xP_k)) / Kx
    Z[n + 1, :n] = (-beta * aL * (1 + W_HOLD * H) - W_HOLD * np.eye(n)[0]) / kx
    Z[n + 1, n] = W_HOLD / kx
    return np.linalg.eigvals(Z)


def decaying(ev):
    """The eigenvalues but xi's own 1 (the hold keeps any position)."""
    return ev[np.abs(ev - 1.0) > 1e-9]


CONTACTS = sorted({(k, z) for k, z, _ in CASES}) + [(0.0, 0.0)]


@pytest.mark.parametrize("model", list(MODELS))
@pytest.mark.parametrize("m2_factor", [0.5, 1.0, 1.5])
def test_hold_is_stable_on_every_contact(model, m2_factor):
    radii = {}
    for k, zeta in CONTACTS:
        d = 2 * zeta * np.sqrt(k * m2_factor * lm.Parameters().M2)
        radii[(k, zeta)] = np.abs(decaying(closed_loop_eigenvalues(MODELS[model], k, d, m2_factor))).max()
    print(f"\n{model} model, M2 x {m2_factor}: largest |eigenvalue| per (k, zeta): "
          + ", ".join(f"({k:.0e}, {z}) {r:.6f}" for (k, z), r in radii.items()))
    assert max(radii.values()) < 1.0


def test_hold_damps_the_free_resonance():
    """After a bounce (no contact) the load rings at the free resonance:
    the hold decays it at near sigma_h (the ideal of a piston on xi: the
    force -2 sigma_h M2 vL through the stiffness M2 w0^2; the position
    loop's finite bandwidth and the valve's lag take some of it: asserted
    at least half), where a closed valve leaves the plant's own
    zeta_0 w0 = 1.4 1/s."""
    ev = closed_loop_eigenvalues(MODELS["true"], 0.0, 0.0)
    s = np.log(decaying(ev)[np.abs(decaying(ev)) > 1e-9].astype(complex)) / H
    pair = [e for e in s if e.imag > 0 and 10 < abs(e) < 40]
    decay = min(-e.real for e in pair)
    print(f"free resonance with the hold: decay rate {decay:.2f} 1/s (design {DECAY})")
    assert decay > 0.5 * DECAY
