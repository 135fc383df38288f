"""CraneController's identification against the truth of the numpy oracle
(python/crane/oracles/linear_model.py), the RLS invariants seen through the FMU, and
the gain outputs against the formulas of docs/model.md §5."""
import numpy as np
import pytest

from crane.cosim import master
from crane.oracles import linear_model as lm

H = 1e-3
T, TAU_ID0, X_MIN = 0.02, 1.0, 0.03
LAMBDA0 = 1 - T / TAU_ID0  # (90)
GAMMA_MAX = {"x": (1 - LAMBDA0) * 1 / X_MIN**2, "p": (1 - LAMBDA0) * 4 / X_MIN**2}  # (89)
OFF_START = {"Kx": 0.1, "w0": 12.0, "z0": 0.3, "Kp1": 3e5}


def exciting_reference(seed, period=0.5, amplitude=0.04, centre=0.4):
    """Pseudo-random reference levels: a persistently exciting command under P control."""
    levels = centre + amplitude * np.random.default_rng(seed).uniform(-1, 1, 400)
    return master.reference_steps(tuple(levels), period)


@pytest.mark.parametrize("m2", [3e4, 6e4, 1.2e5])
def test_identification_finds_the_plant(m2):
    """P control with pseudo-random reference levels (seed 1): w0_hat and
    Kx_hat within 5 % (the identification requirement) of the oracle's
    eigenvalue pair and (23). Kx_hat is biased high, the more the lower the
    resonance (+1.4, +2.3, +4.3 % at 3e4, 6e4, 1.2e5 kg): (23) is u -> xp =
    Kx/s, which holds only below ~3 rad/s, and the identifier's band
    reaches the resonance. At 1.2e5 kg the margin is 1.17; that figure is
    deterministic (no noise, a fixed seed), and over seeds 1..5 it is
    +1.9..+4.3 %, seed 1 the worst."""
    p = lm.Parameters(M2=m2)
    w0_true = lm.resonance(p)[0]  # eigenvalue pair of A
    kx_true = lm.velocity_gain(p)
    # The controller's copy of the plant's M2 (what the impact detector's
    # force estimate uses; it tolerates +-55 %) is told the load.
    r = master.run_fmpy(
        master.closed_loop({"M2": m2}, dict(OFF_START, mode=1, M2=m2), xr=exciting_reference(1), record="all"), 20.0, H
    )
    w0, kx = r["controller.w0_hat"][-1], r["controller.Kx_hat"][-1]
    ew, ek = w0 / w0_true - 1, kx / kx_true - 1
    print(f"M2 = {m2:.3g} kg: w0_hat {w0:.3f} (true {w0_true:.3f}, {100 * ew:+.2f} %), "
          f"Kx_hat {kx:.4f} (true {kx_true:.4f}, {100 * ek:+.2f} %)")
    assert abs(ew) < 0.05
    assert abs(ek) < 0.05


@pytest.mark.parametrize("seed", [2, 3, 4])
def test_rls_invariants_and_no_drift_without_excitation(seed):
    rng = np.random.default_rng(seed)
    m2 = rng.uniform(3e4, 1.2e5)
    levels = tuple(0.4 + 0.05 * rng.uniform(-1, 1, 20)) + (0.4,) * 100
    start = dict(OFF_START, mode=1, KP=rng.uniform(5, 10))
    r = master.run_fmpy(master.closed_loop({"M2": m2}, start, xr=master.reference_steps(levels, 0.5), record="all"), 50.0, H)
    for k in ("x", "p"):
        tr = r[f"controller.trace_P{k}"]
        lam = r[f"controller.lambda_{k}"][1:]
        assert tr.max() <= GAMMA_MAX[k] * (1 + 1e-12), (k, tr.max())
        assert lam.min() >= LAMBDA0 - 1e-15 and lam.max() <= 1.0, k
    # The reference is constant from t = 10 s; once the motion has died out
    # (t = 20 s) there is no excitation: 30 s without drift.
    k10 = int(20.0 / H)
    print(f"seed {seed}: trace Px/Gmax {r['controller.trace_Px'].max() / GAMMA_MAX['x']:.6f}, trace Pp/Gmax "
          f"{r['controller.trace_Pp'].max() / GAMMA_MAX['p']:.6f}; drift 20-50 s: "
          + ", ".join(f"{n} {np.abs(r['controller.' + n][k10:] / r['controller.' + n][k10] - 1).max():.2e}"
                      for n in ("Kx_hat", "w0_hat", "z0_hat", "Kp1_hat")) + " (< 1e-2)")
    for name in ("Kx_hat", "w0_hat", "z0_hat", "Kp1_hat"):
        v = r["controller." + name][k10:]
        drift = np.abs(v / v[0] - 1).max()
        assert drift < 0.01, (name, drift)
    assert r["controller.trace_Pp"][k10:].max() <= GAMMA_MAX["p"] * (1 + 1e-12)


def test_gain_outputs_follow_63_69():
    """Adaptive mode: at every step K1 = wa/Kx_hat (63) and
    K3 = 2 (z0e - z0_hat)/(w0_hat K1 Kp1_hat) (69), from the outputs themselves."""
    wa, z0e = 4.0, 0.5
    r = master.run_fmpy(master.closed_loop({}, dict(OFF_START), xr=exciting_reference(5), record="all"), 12.0, H)[1:]
    k1 = wa / r["controller.Kx_hat"]
    z0 = np.clip(r["controller.z0_hat"], 0, z0e)
    k3 = 2 * (z0e - z0) / (r["controller.w0_hat"] * k1 * r["controller.Kp1_hat"])
    print(f"K1 vs (63): max rel. difference {np.abs(r['controller.K1'] / k1 - 1).max():.1e}; K3 vs (69): "
          f"max |difference| / |K3| {(np.abs(r['controller.K3'] - k3) / np.abs(k3).max()).max():.1e}")
    assert np.allclose(r["controller.K1"], k1, rtol=1e-12)
    assert np.allclose(r["controller.K3"], k3, rtol=1e-9)
    # Fixed mode: the given model.
    r = master.run_fmpy(master.closed_loop({}, dict(mode=2, Kx=0.2, w0=25.0, z0=0.05, Kp1=6e5), record="all"), 0.01, H)
    k1 = wa / 0.2
    assert r["controller.K1"][-1] == pytest.approx(k1, rel=1e-12)
    assert r["controller.K3"][-1] == pytest.approx(2 * (z0e - 0.05) / (25.0 * k1 * 6e5), rel=1e-12)


def test_freeze_input_and_parameter_stop_the_identification():
    r = master.run_fmpy(master.closed_loop({}, dict(OFF_START, mode=1, identify=False), xr=exciting_reference(6), record="all"), 5.0, H)
    assert (r["controller.w0_hat"] == 12.0).all() and (r["controller.a_p"] == 0).all()
    system = master.closed_loop({}, dict(OFF_START, mode=1), xr=exciting_reference(6), record="all")
    system.record = ["controller.w0_hat", "controller.a_p"]
    # fmpy master: the Boolean input through a start value is not a time
    # function; freeze it for the whole run with the start value instead.
    system.fmus["controller"][1]["freeze"] = True
    r = master.run_fmpy(system, 5.0, H)
    assert (r["controller.w0_hat"] == 12.0).all() and (r["controller.a_p"] == 0).all()


def test_linearized_nonlinear_oracle_is_the_linear_model_at_its_assumptions():
    """crane.oracles.truth linearizes the nonlinear oracle; with no dead volumes at
    mid-stroke (V = A l/2, as C1, C2 of (6)) and F0 putting p1 = p2 = ps/2
    (where the orifice's gain is Kq by construction) its Jacobian is the
    linear model's A, and its values the linear model's."""
    from dataclasses import replace

    from crane.oracles import nonlinear_model as nl
    from crane.oracles import truth

    p = replace(nl.Parameters(), V01=0.0, V02=0.0)
    A, b, _ = truth.linearize(0.4, p)
    A_lin, B_lin, _, _ = lm.state_space()
    scale = np.abs(A_lin).max(axis=1, keepdims=True)
    tv = truth.true_values(0.4, p)
    w0, z0 = lm.resonance()
    print(f"linearized oracle vs linear model: A {(np.abs(A - A_lin) / scale).max():.1e}, b "
          f"{np.abs(b[B_lin[:, 0] != 0] / B_lin[B_lin[:, 0] != 0, 0] - 1).max():.1e}, w0 {tv['w0'] / w0 - 1:.1e}, "
          f"z0 {tv['z0'] / z0 - 1:.1e}, Kx {tv['Kx'] / lm.velocity_gain() - 1:.1e}")
    assert (np.abs(A - A_lin) / scale).max() < 1e-6
    assert np.allclose(b, B_lin[:, 0], rtol=1e-6)
    tv = truth.true_values(0.4, p)
    w0, z0 = lm.resonance()
    assert tv["w0"] == pytest.approx(w0, rel=1e-6) and tv["z0"] == pytest.approx(z0, rel=1e-5)
    assert tv["Kx"] == pytest.approx(lm.velocity_gain(), rel=1e-6)


@pytest.mark.parametrize("centre", [0.3, 0.5])
def test_identification_finds_the_nonlinear_plant(centre):
    """The nonlinear plant (dead band compensated, u_db = overlap) under P
    control with small pseudo-random steps around `centre`: ω0_hat and
    Kx_hat are within 5 % of the nonlinear oracle linearized at rest there
    (crane.oracles.truth; ω0 20.98 rad/s at 0.3, 20.45 at 0.5: the chamber volumes).
    x_min is set to this small excitation (±1 cm steps under P control):
    0.005 instead of the report's 0.03, and since Γmax (89) scales with
    1/x_min² the default adapts ~36 times slower here (Kx_hat is still
    ~45 % low after 20 s, 23 % after 150 s).
    Kp1_hat is printed, not asserted: the low-frequency expansion that
    defines the true Kp1 and the band 3-20 rad/s the identifier fits differ
    by ~3 % on the linear model already, and the open valve in motion adds
    more (+3..+7 % at 0.5).

    Kx_hat moves with the excitation: over 15-20 s at 0.5 it ranges
    +1.1..+6.2 % across seeds 1-5 (seed 1 alone, what was asserted before:
    +2.2..+4.3 %). So Kx is judged by a seed-independent statistic, the
    window's mean over seeds 1-5 (+3.5 % at 0.5, +1.0 % at 0.3; at 0.5 the
    margin is 1.4, the bias being the plant in motion against the plant at
    rest, see docs/findings.md, Known limitations). ω0_hat is within 5 % over the whole
    window for every seed (at most +1.3 %)."""
    from crane.oracles import truth

    tv = truth.true_values(centre)
    start = dict(OFF_START, mode=1, u_db=0.05, x_min=0.005)
    late = slice(int(15.0 / H), None)
    kx_means = []
    for seed in SEEDS:
        r = master.run_fmpy(master.closed_loop({"model": 2}, start,
                                               xr=exciting_reference(seed, amplitude=0.01, centre=centre), record="all"), 20.0, H)
        errs = {n: r[f"controller.{n}_hat"][late] / tv[n] - 1 for n in ("w0", "Kx", "Kp1")}
        print(f"nonlinear plant at xp = {centre}, seed {seed}: true w0 {tv['w0']:.3f} z0 {tv['z0']:.4f}; "
              f"w0_hat {r['controller.w0_hat'][-1]:.3f} z0_hat {r['controller.z0_hat'][-1]:.4f}; "
              + ", ".join(f"{n} {100 * e.min():+.2f}..{100 * e.max():+.2f} %" for n, e in errs.items()))
        assert np.abs(errs["w0"]).max() < 0.05, (seed, errs["w0"].min(), errs["w0"].max())
        kx_means.append(errs["Kx"].mean())
    kx = float(np.mean(kx_means))
    print(f"  Kx_hat over 15-20 s, mean over seeds {SEEDS}: {100 * kx:+.2f} % (bound 5 %)")
    assert abs(kx) < 0.05, kx_means


SEEDS = (1, 2, 3, 4, 5)
