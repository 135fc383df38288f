"""The main job: co-simulate the crane FMUs and write results, plots and a
summary under out/. Run through scripts/demo."""
import sys
import time

from . import demo_plant
from .paths import OUT_DIR, PLANT_FMU


def main() -> int:
    if not PLANT_FMU.exists():
        print(f"{PLANT_FMU} is missing: run scripts/build-fmus", file=sys.stderr)
        return 1
    OUT_DIR.mkdir(parents=True, exist_ok=True)
    parts = [("open-loop plant (linear model)", demo_plant.run)]
    summary = []
    for title, run in parts:
        print(f"== {title}", flush=True)
        start = time.perf_counter()
        summary.append(run(OUT_DIR))
        print(f"   done in {time.perf_counter() - start:.1f} s", flush=True)
    text = "\n".join(summary) + "\n"
    (OUT_DIR / "summary.txt").write_text(text)
    print("\n== summary (out/summary.txt)\n" + text)
    print("results:", ", ".join(sorted(p.name for p in OUT_DIR.iterdir())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
