"""Python side of the crane FMUs, in layers; each imports only from those
above it in this list:

- `crane.paths`, `crane.scenario`: where the FMUs and results are, and the
  report's experiment as settings (shared by every layer).
- `crane.oracles`: the independent models the FMUs are checked against
  (`linear_model`, `nonlinear_model`) and the plant's true small-signal
  values (`truth`). numpy; scipy and control for some functions (extra
  `oracles`).
- `crane.cosim`: the co-simulation library: the master (`master`, with the
  C loop `jacobi`), the SSP and closed-loop FMU builders (`ssp`,
  `closed_loop_fmu`), the figures of merit of a run (`closed_loop_metrics`,
  `frequency`), parameter studies and campaigns on Dask (`sweep`,
  `cluster`, `campaign`, `impact_grid`, `load_studies`) and the benchmark
  of its paths (`bench_loop`). fmpy and numpy; Dask for the studies (extra
  `studies`), matplotlib for their figures (`plots`), libcosim, Ecos and
  fmucontainer for the other importers (`interop`).
- `crane.demos`: the main job (`python -m crane.demos.demo`, scripts/demo)
  and its parts, with their plots (extra `plots`). Nothing above imports
  a demo (tests/test_layers.py).

Research code that is not part of the package (the hold's lower bound and
its planned command) lives in the repository's research/.
"""
