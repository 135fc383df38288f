"""Python side of the crane FMUs: oracles, co-simulation helpers, plots."""
