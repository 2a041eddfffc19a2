"""Studies that chose the defaults (time step, contact model, γ): code, so that they reproduce."""
