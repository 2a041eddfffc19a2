"""Studies that chose the defaults (time step, contact model): code, so that they reproduce."""
