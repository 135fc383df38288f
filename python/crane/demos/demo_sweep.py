"""A parameter study of the report's experiment on Dask (crane.cosim.sweep): the
load M2 against the arm's stiffness K, 3 x 3 points of 60 s, through the
closed-loop FMU. Writes out_dir/sweep/results.csv and heat maps."""
from pathlib import Path

from crane import paths
from crane.cosim import sweep

M2 = [3e4, 6e4, 1.2e5]  # kg: the plant's load, which the controller is not told
K = [3e7, 5e7, 7e7]  # N/m: the default 5e7 and ±40 %


def run(out_dir: Path) -> str:
    if not paths.CLOSED_LOOP_FMU.is_file():
        return "Parameter study: skipped, CraneClosedLoop.fmu is missing (scripts/build-fmus)"
    params = [("plant.M2", M2), ("plant.K", K)]  # the plant's: the controller learns the load
    rows = sweep.run(params, Path(out_dir) / "sweep", 60.0, progress=False)
    lines = ["Parameter study (scripts/sweep --param plant.M2=3e4,6e4,1.2e5 --param plant.K=3e7,5e7,7e7), "
             "adaptive control on the nonlinear plant, the controller not told the load, 60 s each; out/sweep/"]
    lines.append(f"  {'M2 [kg]':>9s} {'K [N/m]':>9s} {'settling [s]':>12s} {'overshoot':>9s} "
                 f"{'w0_hat err':>10s} {'Kx_hat err':>10s}")
    for r in rows:
        if r["error"]:
            lines.append(f"  {r['plant.M2']:9.3g} {r['plant.K']:9.3g} failed: {r['error']}")
            continue
        lines.append(f"  {r['plant.M2']:9.3g} {r['plant.K']:9.3g} {r['settling_time']:12.2f} "
                     f"{100 * r['overshoot']:8.2f}% {100 * r['w0_hat_error']:+9.1f}% {100 * r['Kx_hat_error']:+9.1f}%")
    hits = [r for r in rows if r["impact"]]
    lines.append(f"  impact detected in {len(hits)} of {len(rows)} runs")
    return "\n".join(lines)
