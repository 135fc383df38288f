"""The main job: co-simulate the crane FMUs and write results, plots and a
summary under out/. Run through scripts/demo."""
import sys
import time

from crane import paths
from crane.demos import demo_closed_loop, demo_impact, demo_nonlinear, demo_plant, demo_sweep, regulator_plots


def main() -> int:
    try:
        fmus = paths.elements()
    except FileNotFoundError as e:  # no folder of FMUs is known
        print(e, file=sys.stderr)
        return 1
    for fmu in fmus.values():
        if not fmu.exists():
            print(paths.missing(fmu), file=sys.stderr)
            return 1
    out = paths.out_dir()
    out.mkdir(parents=True, exist_ok=True)
    parts = [
        ("open-loop plant, linear model: step, sweep, Bode diagram (Figures 3-5)", demo_plant.run),
        ("open-loop plant, nonlinear model: dead band and end stop", demo_nonlinear.run),
        ("closed loop on the nonlinear plant with sensor noise: adaptive control from t = 10 s "
         "(Figures 14-19; Figure 20: the report's RLS against instrumental variables)",
         demo_closed_loop.run),
        ("LQG regulator: F1, F2, F3 of (44)-(47) from the FMU's gains (Figures 8-10)", regulator_plots.run),
        ("impact stop on the obstacle and deformation compensation on/off", demo_impact.run),
        ("parameter study on Dask: load M2 x arm stiffness K through the closed-loop FMU", demo_sweep.run),
    ]
    summary = []
    for title, run in parts:
        print(f"== {title}", flush=True)
        start = time.perf_counter()
        summary.append(run(out))
        print(f"   done in {time.perf_counter() - start:.1f} s", flush=True)
    text = "\n".join(summary) + "\n"
    (out / "summary.txt").write_text(text)
    print("\n== summary (out/summary.txt)\n" + text)
    print("results:", ", ".join(sorted(p.name for p in out.iterdir())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
