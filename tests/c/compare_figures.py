"""Compare the closed-loop figures of the linux64 and the win64 runs of
closed_loop_test.c ("figure NAME HEXFLOAT DECIMAL SCALE" lines), or of the
linux64 run and the aarch64-linux run of closed_loop_test3.c under qemu.

  compare_figures.py LINUX_OUTPUT OTHER_OUTPUT [OTHER_LABEL]

- `proportional.*` (the linear plant under P control) must be equal bit for
  bit: its arithmetic is + - * / and sqrt only (the matrix exponential of the
  exact discretization included), which IEEE 754 rounds the same on every
  platform, and both binaries come from the same sources.
- `adaptive.*` (the nonlinear plant with noise, adaptive control) also calls
  exp, log, pow, sin, cos, atan2, hypot, sinh, cosh. Those come from the
  platform's C library (glibc on Linux; msvcrt and MinGW's libmingwex on
  Windows), which are accurate to about 1 ulp but round differently for some
  arguments. Each such call can differ by ~1e-16 relative; the closed loop is
  stable, so over the 3e4 steps these perturbations add up rather than grow:
  at most ~3e4 steps x 1e-16 x a loop gain of O(100) (the RLS covariance, the
  controller's gains) ~ 3e-10 of each variable's scale. The bound 1e-9 of
  the scale allows that with a margin. A difference beyond it would be a real
  discrepancy between the two binaries, not rounding.
"""
import sys

ADAPTIVE_BOUND = 1e-9  # of the figure's scale; derivation above


def figures(path):
    out = {}
    with open(path) as f:
        for line in f:
            if line.startswith("figure "):
                _, name, hexfloat, _, scale = line.split()
                out[name] = (float.fromhex(hexfloat), float(scale))
    return out


def main(linux_path, windows_path, label="win64"):
    """`label` names the second run (win64, or aarch64-linux: glibc on Arm,
    whose libm also rounds some calls differently; the same bounds hold)."""
    linux, windows = figures(linux_path), figures(windows_path)
    if not linux or set(linux) != set(windows):
        print(f"the runs printed different figures: {sorted(linux)} against {sorted(windows)}")
        return 1
    failures = 0
    for name, (a, scale) in sorted(linux.items()):
        b = windows[name][0]
        d = abs(a - b) / scale
        bound = 0.0 if name.startswith("proportional.") else ADAPTIVE_BOUND
        ok = d <= bound
        failures += not ok
        print(f"  {name:22s} linux64 {a:.17g}  {label} {b:.17g}  |diff|/scale {d:.1e} "
              f"(bound {bound:.0e}) {'ok' if ok else 'FAILED'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
