"""The report's experiment (§5, Figures 14-19) as settings, used by the demo,
the SSP package, the closed-loop FMU and the parameter studies alike."""

STOP, STEP = 60.0, 1e-3  # s: six reference steps of 10 s, 1 ms communication step

# Nonlinear plant: dead band (spool overlap 5 %) compensated in the controller;
# every other setting the controller's default. (The large-command freeze,
# u_id 0.3 with t_id_hold 1 s, stays an option: it outlasts the ring of a
# light load, whose identification it starves: docs/findings.md.)
# Sensor noise as on the real crane (§5), white per communication point:
# ordinary industrial transducers — 0.1 mm on the position, 0.05 MPa on the
# load pressure (a 25 MPa sensor at 0.2 % FS), 0.05 m/s² on the
# acceleration; the plant's default seed.
SENSOR_NOISE = {"sigma_xp": 1e-4, "sigma_pLe": 5e4, "sigma_aL": 0.05}
PLANT = {"model": "nonlinear", **SENSOR_NOISE}
CONTROLLER = {"u_db": 0.05}


def is_nonlinear(plant_start: dict) -> bool:
    """Whether start values select the nonlinear plant (by name or index)."""
    return plant_start.get("model") in ("nonlinear", 2)
