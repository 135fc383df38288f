"""Deformation compensation (report §6) on the linear plant with a static
force on the load (plant input f = 50 kN from t = 0: the arm deflects by
f/K = 1 mm): the steady-state error of the load position xL with the
compensation on versus off, in PID-type mode (Δx̂ = pLe/Kpx (98)(114),
low-passed) and in LQG mode (the §6.2 disturbance state, Δx̂ = f̂/K).

In PID-type mode the G_xp identifier is frozen (identify = false), so Kpx
= K/A1 from the given parameters: identified on-line, the step of the
external force (a pressure not caused by xP) biases Kpx_hat by ~50 %
(open issue, see the report of issue 5)."""
import numpy as np
import pytest

from crane import master

H = 1e-3
F = 5e4


def xl_error(controller, stop=20.0):
    s = master.closed_loop({}, controller, xr=lambda t: 0.45)
    s.inputs["plant.f"] = lambda t: F
    s.record = ["plant.xL", "plant.xp", "controller.deformation_hat", "controller.f_hat"]
    r = master.run_fmpy(s, stop, H)
    return r["plant.xL"][-1] - 0.45, r


@pytest.mark.parametrize("name,cs", [("PID type", {"mode": 2, "identify": False}), ("LQG", {"mode": 4})])
def test_compensation_removes_the_load_position_error(name, cs):
    off, _ = xl_error(dict(cs, deformation_compensation=False))
    on, r = xl_error(dict(cs, deformation_compensation=True))
    reduction = 1 - abs(on) / abs(off)
    print(f"{name}: xL error off {1e3 * off:.4f} mm, on {1e3 * on:.6f} mm, reduction {100 * reduction:.2f} %; "
          f"deformation_hat {1e3 * r['controller.deformation_hat'][-1]:.4f} mm, f_hat {r['controller.f_hat'][-1]:.1f} N")
    assert abs(off) == pytest.approx(F / 5e7, rel=1e-3)
    assert reduction >= 0.9
    assert r["controller.f_hat"][-1] == pytest.approx(F, rel=0.01)
