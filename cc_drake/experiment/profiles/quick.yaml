# The quick profile: a smoke run of seconds to minutes per cell. Every key an
# ExperimentConfig has that is not set here keeps its default; the command line and a
# --config file are laid over this (docs/experiments.md#profiles).
seeds: 1
cem:
  n_plans: 4
  n_iterations: 4
  sampler: gaussian
# PPO gets CEM's simulation budget: n_plans x n_iterations batch episodes.
ppo:
  n_iterations: 16
  episodes_per_update: 4
objects:
  fit: [5, 5]
  eval: [5, 5]
  test: [5, 5]
