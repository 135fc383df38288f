"""CranePlant in the frequency domain: the Bode table and the load-dependent
resonance of docs/model.md §2.2 from co-simulated sines and impulses, and M2 as a
tunable parameter during a run."""
import dataclasses

import numpy as np
import pytest

from conftest import plant_cosimulate, rel_err
from crane.oracles import linear_model as lm

# docs/model.md §2.3, "Bode values of the linear model": omega -> (|G|, phase deg)
# for u->xP, u->pLe (Pa), u->aL (m/s2). The spec, as written there.
BODE_TABLE = {
    1.0: ((0.156, -90.8), (7.68e5, 84.5), (0.156, 89.2)),
    3.0: ((0.0529, -92.5), (2.36e6, 85.9), (0.481, 87.5)),
    20.55: ((0.0283, 167.5), (1.18e8, -15.0), (24.1, -14.9)),
    30.0: ((4.67e-4, -143.0), (2.06e7, -103.0), (4.21, -103.0)),
    100.0: ((5.61e-4, 175.0), (2.50e6, -172.0), (0.520, -173.0)),
}
# docs/model.md §2.2: the resonance moves with the load.
RESONANCE_TABLE = {2.0e4: 35.6, 3.0e4: 29.1, 6.0e4: 20.6, 1.2e5: 14.5, 2.4e5: 10.3}

SIGNALS = ("xP", "pLe", "aL")
AMPLITUDE = 0.5
SETTLE = 10.0  # s; the slowest transient (ζ0 ω0 ≈ 1.4 /s) is then below 1e-6
FIGURES = {}


def phase_diff(a, b):
    """a - b in degrees, wrapped to (-180, 180]."""
    return (a - b + 180.0) % 360.0 - 180.0


def fit_sine(t, y, w):
    """Least squares y ≈ a + b t + c sin(wt) + d cos(wt) (the a + b t takes
    the integrator's offset and any drift); returns c + j d."""
    X = np.column_stack([np.ones_like(t), t - t.mean(), np.sin(w * t), np.cos(w * t)])
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    return coef[2] + 1j * coef[3]


def cosimulated_response(plant, w):
    """u = a sin(w t_k) held over each step; a whole number N of steps per
    period (h ≈ 1 ms), the transients settle, then whole periods (>= 2 s) are
    fitted. Returns (G_sampled, h): the complex gain from the samples u_k to
    the samples y_k, which for a linear plant under zero-order hold is
    G_d(e^{jwh})."""
    period = 2 * np.pi / w
    N = int(round(period / 1e-3))
    h = period / N
    settle = int(np.ceil(SETTLE / period)) * N
    fit = max(2, int(np.ceil(2.0 / period))) * N
    k = np.arange(settle + fit)
    u = AMPLITUDE * np.sin(w * k * h)
    ys = plant_cosimulate(plant, u, np.zeros_like(u), h)[: len(k)]
    t = k[settle:] * h
    G = np.array([fit_sine(t, ys[settle:, i], w) / AMPLITUDE for i in range(3)])
    return G, h


@pytest.mark.parametrize("w", list(BODE_TABLE))
def test_bode_from_cosimulated_sines(plant, w):
    G_sampled, h = cosimulated_response(plant, w)
    # 1. exactly what the oracle's discretization predicts for the samples
    Ad, Bd = lm.discretize(h)
    C = lm.state_space()[2]
    z = np.exp(1j * w * h)
    G_d = C @ np.linalg.solve(z * np.eye(8) - Ad, Bd[:, 0])
    print(f"w {w}: |G_sampled/G_d - 1| {np.max(np.abs(G_sampled / G_d - 1)):.1e}, |G/G_oracle - 1| "
          f"{np.max(np.abs(G_sampled / (np.sinc(w * h / 2 / np.pi) * np.exp(-0.5j * w * h)) / lm.frequency_response(w)[0] - 1)):.1e}")
    assert np.max(np.abs(G_sampled / G_d - 1)) < 1e-5, (G_sampled, G_d)
    # 2. the continuous response: remove the hold's sinc and half-step delay
    G = G_sampled / (np.sinc(w * h / 2 / np.pi) * np.exp(-0.5j * w * h))
    G_oracle = lm.frequency_response(w)[0]
    assert np.max(np.abs(G / G_oracle - 1)) < 1e-4, (G, G_oracle)
    # 3. docs/model.md's table: 1 % in magnitude, 1.5 degrees in phase
    for i, name in enumerate(SIGNALS):
        mag, ph = BODE_TABLE[w][i]
        dm = abs(G[i]) / mag - 1
        dp = phase_diff(np.degrees(np.angle(G[i])), ph)
        FIGURES[(w, name)] = (dm, dp)
        assert abs(dm) < 0.01, f"u->{name} at {w} rad/s: |G| = {abs(G[i]):.4g}, table {mag}"
        assert abs(dp) < 1.5, f"u->{name} at {w} rad/s: phase off by {dp:.2f} deg"


def oracle_params(**kw):
    return dataclasses.replace(lm.Parameters(), **kw)


def prony_modes(y, h, order=4):
    """Continuous-time eigenvalues in a sampled free response, by linear
    prediction (Prony): y[k] = sum_i a_i y[k - i]."""
    X = np.column_stack([y[order - i - 1 : len(y) - i - 1] for i in range(order)])
    a, *_ = np.linalg.lstsq(X, y[order:], rcond=None)
    z = np.roots(np.concatenate([[1.0], -a]))
    return np.log(z.astype(complex)) / h


@pytest.mark.parametrize("M2", list(RESONANCE_TABLE))
def test_resonance_moves_with_load_mass(plant, M2):
    """The free oscillation of pLe after a valve impulse: once the valve and
    the stiff M1 mode have died out (t > 0.5 s) only the mechanical pair and
    the real pole remain; Prony gives their eigenvalues."""
    h, n = 0.01, 400
    u = np.zeros(n)
    u[0] = 1.0
    ys = plant_cosimulate(plant, u, np.zeros(n), h, params={"M2": M2})
    s = prony_modes(ys[50:, 1], h)
    pair = [e for e in s if e.imag > 0 and 1 < abs(e) < 90]
    assert pair, s
    w0 = abs(pair[0])
    z0 = -pair[0].real / w0
    w_oracle, z_oracle = lm.resonance(oracle_params(M2=M2))
    FIGURES[("w0", M2)] = w0
    print(f"M2 {M2:.3g}: w0 {w0:.4f} (table {RESONANCE_TABLE[M2]}, {w0 / RESONANCE_TABLE[M2] - 1:+.2e}), "
          f"vs oracle w0 {w0 / w_oracle - 1:+.1e}, z0 {z0 / z_oracle - 1:+.1e}")
    assert w0 == pytest.approx(RESONANCE_TABLE[M2], rel=0.01)
    assert w0 == pytest.approx(w_oracle, rel=1e-6)
    assert z0 == pytest.approx(z_oracle, rel=1e-4)


def test_m2_is_tunable_during_a_run(plant):
    """Set M2 after fmi2ExitInitializationMode: the plant continues from its
    current state with the new load, as the oracle predicts."""
    h, n1, n2 = 1e-3, 800, 1200
    t = np.arange(n1 + n2) * h
    u = 0.3 * np.sin(2 * np.pi * 2.0 * t)
    f = np.zeros_like(u)
    ys = plant_cosimulate(plant, u, f, h, retune=(n1, {"M2": 1.2e5}))
    p0, p1 = lm.Parameters(), oracle_params(M2=1.2e5)
    first, x1 = lm.simulate_from(lm.initial_state(p0), u[:n1], f[:n1], h, p0)
    second, _ = lm.simulate_from(x1, u[n1:], f[n1:], h, p1)
    ref = np.vstack([first[:n1], second])
    print("M2 retuned: relative errors", rel_err(ys[:, 0] - p0.xp0, ref[:, 0] - p0.xp0), rel_err(ys[:, 1], ref[:, 1]),
          rel_err(ys[:, 2], ref[:, 2]))
    assert rel_err(ys[:, 0] - p0.xp0, ref[:, 0] - p0.xp0) < 1e-9
    assert rel_err(ys[:, 1], ref[:, 1]) < 1e-9
    assert rel_err(ys[:, 2], ref[:, 2]) < 1e-9
    # and the change matters: not the response with M2 left alone
    unchanged = lm.simulate(u, f, h, p0)
    assert rel_err(ys[n1:, 1], unchanged[n1:, 1]) > 0.05


def teardown_module():
    for key, v in sorted(FIGURES.items(), key=str):
        print(key, v)
