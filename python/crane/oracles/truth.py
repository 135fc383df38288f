"""The true small-signal values of the nonlinear plant (docs/model.md §3) that
the identifiers (report §4.6) estimate: the nonlinear oracle
(python/crane/oracles/nonlinear_model.py) linearized at rest at a piston position,
by a numerical Jacobian of its right-hand side.

The chamber volumes V1 = V01 + A1 xP, V2 = V02 + A2 (l - xP), the dead
volumes and the orifice law at the pressures that carry the static load F0
make the resonance depend on the position, unlike the linear model's
C1 = C2-style half-stroke capacitances (6).

The valve's overlap is a dead band, flat at rest; the controller's dead-band
compensation (u_db = overlap) moves small commands to the edge of the
overlap, so the plant is linearized with the overlap removed: the flow gain
just past it. The two metering directions have different gains when
p1 != (ps + pt)/2; the central difference averages them.
"""
from dataclasses import replace

import numpy as np

from crane.oracles import linear_model as lm
from crane.oracles import nonlinear_model as nl
from crane.scenario import is_nonlinear


def linearize(xp: float, p: nl.Parameters = nl.Parameters(), f: float = 0.0):
    """(A, b, C): dx/dt ≈ A dx + b du at rest at piston position xp with
    the external force f, outputs (xP, pLe) = C dx. Central differences with
    steps scaled to each state."""
    q = replace(p, xp0=xp, overlap=0.0)
    cv = nl.orifice_coefficient(q)
    x0 = nl.rest_state(q, f)
    A, b = nl.jacobian(x0, 0.0, f, q, cv)
    n = len(x0)
    C = np.zeros((2, n))
    C[0, 0] = 1.0
    C[1, 4], C[1, 5] = 1.0, -q.A2 / q.A1
    return A, b, C


def true_values(xp: float, p: nl.Parameters = nl.Parameters(), f: float = 0.0):
    """The values of the low-frequency models (23)(24) for the nonlinear
    plant linearized at xp: ω0, ζ0 from the lightly damped eigenvalue pair
    (between 1 and 90 rad/s), Kx = lim s G_xp(s), and from the low-frequency
    expansion of G_pLe(jω) ≈ Kp2 + Kp1 jω the pressure gains."""
    A, b, C = linearize(xp, p, f)
    ev = np.linalg.eigvals(A)
    pair = [e for e in ev if e.imag > 0 and 1 < abs(e) < 90]
    e = min(pair, key=lambda e: -e.real / abs(e))
    w = 1e-3
    g = C @ np.linalg.solve(1j * w * np.eye(len(b)) - A, b)
    return dict(w0=abs(e), z0=-e.real / abs(e), Kx=(g[0] * 1j * w).real,
                Kp1=g[1].imag / w, Kp2=g[1].real)


def plant_values(plant_start: dict, xp: float | None = None) -> dict:
    """The values the identifiers estimate for a plant's start values: for
    the nonlinear plant `true_values` at piston position xp; for the linear
    model its own (lm), which do not depend on xp."""
    if is_nonlinear(plant_start):
        names = nl.Parameters.__dataclass_fields__
        return true_values(xp, nl.Parameters(**{k: v for k, v in plant_start.items() if k in names}))
    names = lm.Parameters.__dataclass_fields__
    p = lm.Parameters(**{k: v for k, v in plant_start.items() if k in names})
    w0, z0 = lm.resonance(p)
    g = lm.frequency_response([0.2], p)[0][1] / 0.2j  # pLe/U ≈ Kp1 + Kp2/s at low frequency
    return dict(w0=w0, z0=z0, Kx=lm.velocity_gain(p), Kp1=g.real, Kp2=-(g.imag * 0.2))
