"""The benchmark runs (docs/benchmarks.md is written from it): each of its
paths and the floor on a short run. Nothing about speed is asserted; a
path that breaks (a renamed module, a moved FMU) fails here instead of in
the next measurement."""
import math

from crane.cosim import bench_loop

T = 1.0  # s simulated per path


def test_every_path_and_the_floor_run():
    rows = bench_loop.each_path(T, quick=False)
    assert len(rows) == 8, [name for name, _ in rows]
    for name, t in rows + [("floor", bench_loop.floor(T, repeat=1))]:
        assert math.isfinite(t) and t > 0, name
