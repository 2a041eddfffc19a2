# The default profile: our improved method (Gaussian sampler, k-medoids scorer with
# gamma 1e-2 m^2). Every key an ExperimentConfig has that is not set here keeps its
# default; the command line and a --config file are laid over this
# (docs/experiments.md#profiles).
seeds: 3
cem:
  n_plans: 5
  n_iterations: 10
  sampler: gaussian
# PPO gets CEM's simulation budget: n_plans x n_iterations batch episodes.
ppo:
  n_iterations: 50
  episodes_per_update: 5
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
