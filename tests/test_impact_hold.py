"""The stop action after an impact (docs/model.md §9, "The stop"): the hold
xi' = -beta aL, beta = 2 sigma_h/w0^2, u = xi'/Kx + K1 (xi - xP),
K1 = w_h/Kx, with xP and aL the hold's estimates under the controller's
default sensor noise (and the samples without noise), is stable on the crane in contact with every obstacle of the
grid (tests/test_impact_grid.py) and after the load has bounced off (no
contact), for the controller's given model and for the plant's true
low-frequency model, and with the load M2 +-50 % unknown to it; and it
damps the free resonance.

Oracle: the linear plant of python/crane/oracles/linear_model.py (written from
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

from crane.oracles import linear_model as lm
from crane.cosim.impact_grid import CASES

H = 1e-3
DECAY, W_HOLD = 10.0, 25.0  # sigma_h (1/s) and w_h (rad/s), docs/model.md §9
W_HOLD_REST = 12.0  # w_h of the second stage, from 0.5 s after detection (docs/model.md §9)
# The controller's given model (its defaults) and the plant's true one
# (docs/model.md §2.2: Kx, w0).
MODELS = {"given": (0.15, 20.0), "true": (0.1556, 20.55)}


# The hold's estimates under noise (docs/model.md §9, "The hold under
# noise"): the error rate of the velocity predicted from the command and
# the corner of the low-pass on aL; the controller's default sensor noise.
V_PREDICTION, W_ACCELERATION = 2.5e-3, 200.0  # m/s, rad/s
DAMPER_INSIDE = 0.6  # the damper's gain within its dead zone
NOISE = {"none": (0.0, 0.0), "default": (1e-4, 0.05)}  # sigma_xp (m), sigma_aL (m/s^2)


def position_gain(sigma_xp):
    """The steady-state Kalman gain of a random walk of V_PREDICTION h per
    step seen through noise sigma_xp, from the scalar Riccati recursion
    itself (iterated to its fixed point), not from the closed form."""
    if sigma_xp == 0.0:
        return 1.0
    q, r, p = (V_PREDICTION * H) ** 2, sigma_xp**2, 0.0
    for _ in range(100000):
        prior = p + q
        gain = prior / (prior + r)
        p_next = (1 - gain) * prior
        if abs(p_next - p) <= 1e-15 * p_next:
            break
        p = p_next
    return gain


def closed_loop_eigenvalues(model, k, d, m2_factor=1.0, noise="none", damper=1.0, w_hold=W_HOLD):
    """Eigenvalues of the sampled closed loop: plant (8 states) with the
    obstacle (k, d) on the load, xi, the commands of the last two steps
    (one step of computation delay: u_k acts over the step after it), and
    the hold's estimates: x_hat (predicted from the command applied over
    the step that ends, corrected by the gain g) and aL low-passed
    (critically damped at W_ACCELERATION; the sample itself without aL
    noise). The damper's dead zone on the low-passed aL makes its gain
    DAMPER_INSIDE within it and 1 beyond: `damper` is that gain. `w_hold`:
    the position loop's bandwidth (W_HOLD, W_HOLD_REST in the second stage,
    whose easing of the contact force acts only beyond the rest force and
    at a bounded rate, so it is not in this linear analysis)."""
    kx, w0 = model
    sigma_xp, sigma_al = NOISE[noise]
    p = lm.Parameters(M2=m2_factor * lm.Parameters().M2)
    A, B, C, _ = lm.state_space(p)
    A = A.copy()
    A[3, 2] -= k / p.M2
    A[3, 3] -= d / p.M2
    Ad, Bd = lm.zoh(A, B, H, lm.PRESSURE_SCALE)
    beta, g, w = 2 * DECAY / w0**2, position_gain(sigma_xp), W_ACCELERATION
    n = 8
    # State at sample k: z_k, xi_{k-1}, u_{k-1}, u_{k-2}, x_hat_{k-1}, a_{k-1}, da_{k-1}.
    XI, U1, U2, XH, A0, DA = range(n, n + 6)
    N = n + 6
    e = np.eye(N)
    zrow = lambda row: np.concatenate([row, np.zeros(N - n)])  # noqa: E731
    xp_k, al_k = zrow(np.eye(n)[0]), zrow(C[2])
    x_prior = e[XH] + H * kx * e[U2]
    x_hat = (1 - g) * x_prior + g * xp_k
    if sigma_al > 0.0:
        da = e[DA] + H * (w * w * (al_k - e[A0]) - 2 * w * e[DA])
        a = e[A0] + H * da
    else:
        da, a = np.zeros(N), al_k
    rate = -beta * a * damper
    xi = e[XI] + H * rate
    u = (rate + w_hold * (xi - x_hat)) / kx
    Z = np.zeros((N, N))
    Z[:n, :n] = Ad
    Z[:n, U1] = Bd[:, 0]
    Z[XI], Z[U1], Z[U2], Z[XH], Z[A0], Z[DA] = xi, u, e[U1], x_hat, a, da
    return np.linalg.eigvals(Z)


def decaying(ev):
    """The eigenvalues but xi's own 1 (the hold keeps any position)."""
    return ev[np.abs(ev - 1.0) > 1e-9]


CONTACTS = sorted({(k, z) for k, z, _ in CASES}) + [(0.0, 0.0)]


@pytest.mark.parametrize("w_hold", [W_HOLD, W_HOLD_REST])
@pytest.mark.parametrize("noise, damper", [("none", 1.0), ("default", 1.0), ("default", DAMPER_INSIDE)])
@pytest.mark.parametrize("model", list(MODELS))
@pytest.mark.parametrize("m2_factor", [0.5, 1.0, 1.5, 2.5])
def test_hold_is_stable_on_every_contact(model, m2_factor, noise, damper, w_hold):
    radii = {}
    for k, zeta in CONTACTS:
        d = 2 * zeta * np.sqrt(k * m2_factor * lm.Parameters().M2)
        ev = closed_loop_eigenvalues(MODELS[model], k, d, m2_factor, noise, damper, w_hold)
        radii[(k, zeta)] = np.abs(decaying(ev)).max()
    print(f"\n{model} model, M2 x {m2_factor}, {noise} noise, damper gain {damper}, w_h {w_hold}: "
          "largest |eigenvalue| per (k, zeta): "
          + ", ".join(f"({k:.0e}, {z}) {r:.6f}" for (k, z), r in radii.items()))
    assert max(radii.values()) < 1.0


@pytest.mark.parametrize("w_hold", [W_HOLD, W_HOLD_REST])
@pytest.mark.parametrize("noise", list(NOISE))
def test_hold_damps_the_free_resonance(noise, w_hold):
    """After a bounce (no contact) the load rings at the free resonance:
    the hold decays it at near sigma_h (the ideal of a piston on xi: the
    force -2 sigma_h M2 vL through the stiffness M2 w0^2; the position
    loop's finite bandwidth and the valve's lag take some of it: asserted
    at least half), where a closed valve leaves the plant's own
    zeta_0 w0 = 1.4 1/s."""
    ev = closed_loop_eigenvalues(MODELS["true"], 0.0, 0.0, noise=noise, w_hold=w_hold)
    s = np.log(decaying(ev)[np.abs(decaying(ev)) > 1e-9].astype(complex)) / H
    pair = [e for e in s if e.imag > 0 and 10 < abs(e) < 40]
    decay = min(-e.real for e in pair)
    print(f"free resonance with the hold, {noise} noise, w_h {w_hold}: decay rate {decay:.2f} 1/s (design {DECAY})")
    assert decay > 0.5 * DECAY


def test_without_the_damper_the_position_loop_alone_is_unstable():
    """Why the damper keeps a gain within its dead zone: with none, the
    position loop around xi alone lets the free resonance grow (the
    sampled loop's largest eigenvalue beyond 1), so a hold that dropped the
    damper at rest would ring at the size of the dead zone."""
    ev = closed_loop_eigenvalues(MODELS["true"], 0.0, 0.0, noise="default", damper=0.0)
    assert np.abs(decaying(ev)).max() > 1.0
