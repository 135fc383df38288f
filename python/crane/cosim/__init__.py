"""The co-simulation library: the closed-loop master, the SSP and
closed-loop FMU builders, figures of merit, parameter studies and campaigns
on Dask (see crane's docstring)."""
