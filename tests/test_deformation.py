"""Deformation compensation (report §6) with a static force on the load
(plant input f = 50 kN from t = 0) on the linear plant (the arm deflects by
f/K = 1 mm) and on the nonlinear plant (f on top of its static load F0 =
(A1 - A2)(ps + pt)/2: deflection (F0 + f)/K = 1.96 mm): the steady-state
error of the load position xL with the compensation on versus off, in
PID-type mode (Δx̂ = pLe/Kpx (98)(114), Kpx identified on-line) and in
LQG mode (the §6.2 disturbance state, Δx̂ = f̂/K; the observer works in
deviations from the operating point pLe0 of its first sample, f̂ = A1 pLe0
+ the deviation state).
"""
import numpy as np
import pytest

from crane.cosim import master

H = 1e-3
F = 5e4


PLANTS = {"linear": {}, "nonlinear": {"model": 2}}


def xl_error(plant, controller, stop=20.0):
    if plant:
        controller = dict(controller, u_db=0.05)
    s = master.closed_loop(plant, controller, xr=lambda t: 0.45, record="all")
    s.inputs["plant.f"] = lambda t: F
    s.record = ["plant.xL", "plant.xp", "plant.pLe", "controller.deformation_hat", "controller.f_hat",
                "controller.Kpx_hat"]
    r = master.run_fmpy(s, stop, H)
    return r["plant.xL"][-1] - 0.45, r


@pytest.mark.parametrize("plant", PLANTS)
@pytest.mark.parametrize("name,cs", [("PID type", {"mode": 2}), ("LQG", {"mode": 4})])
def test_compensation_removes_the_load_position_error(plant, name, cs):
    """The compensation removes at least 90 % of the load-position error
    (the requirement; not derived). What it leaves is the estimate's error:
    PID type, Δx̂ = pLe/Kpx_hat, so the residual is (K/A1)/Kpx_hat - 1 of
    the deflection (Kpx_hat -4.4 % on the linear plant: 4.6 % left; -8.2 %
    on the nonlinear: 8.9 % left, margin 1.12); LQG, f_hat's bias (5.4 %
    on the nonlinear plant, margin 1.86: the valve's flow gain at the
    loaded pressure drop, docs/findings.md). Deterministic runs (no noise), so these
    move between machines only at rounding level."""
    p = PLANTS[plant]
    off, r_off = xl_error(p, dict(cs, deformation_compensation=False))
    on, r = xl_error(p, dict(cs, deformation_compensation=True))
    reduction = 1 - abs(on) / abs(off)
    # The true static force on the load from the plant at rest: A1 pLe
    # (the sum of (1) and (2) with the velocities and accelerations zero).
    f_true = 1.2272e-2 * r["plant.pLe"][-1]
    kpx = 5e7 / 1.2272e-2
    print(f"{plant}, {name}: xL error off {1e3 * off:.4f} mm, on {1e3 * on:.5f} mm, reduction "
          f"{100 * reduction:.2f} %; f_hat {r['controller.f_hat'][-1]:.0f} N vs A1 pLe {f_true:.0f} N; "
          f"Kpx_hat {r['controller.Kpx_hat'][-1]:.4g} Pa/m ({100 * (r['controller.Kpx_hat'][-1] / kpx - 1):+.1f} % vs K/A1)")
    f_off = 1.2272e-2 * r_off["plant.pLe"][-1]
    print(f"  static deflection off {abs(off) / (f_off / 5e7) - 1:+.1e} against A1 pLe / K; A1 pLe / F - 1 "
          f"{f_off / F - 1:+.1e}")
    assert abs(off) == pytest.approx(f_off / 5e7, rel=1e-3)
    if not p:
        assert f_off == pytest.approx(F, rel=1e-6)
    assert reduction >= 0.9
