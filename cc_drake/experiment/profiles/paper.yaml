# The paper profile: the paper's method as far as it is known (docs/experiments.md#profiles):
# its CEM (5 plans x 100 iterations, elite ratio 0.4, the original's uniform-bounds refit),
# 20 environments per plan (5 + 5 fit and 5 + 5 eval objects) and the original's scorer.
# Every key an ExperimentConfig has that is not set here keeps its default; the command
# line and a --config file are laid over this.
seeds: 5
cem:
  n_plans: 5
  n_iterations: 100
  elite_fraction: 0.4
  sampler: uniform
# The paper's PPO settings (the "paper" PPO preset, docs/design.md#planners) with CEM's
# simulation budget: n_plans x n_iterations batch episodes.
ppo:
  n_iterations: 500
  episodes_per_update: 1
  n_epochs: 4
  learning_rate: 5.0e-05
  gamma: 0.9995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 10.0
  normalize_advantage: false
  net_arch: [256, 128]
  init_std: 1.0
  observation: batch
  report: policy
objects:
  fit: [5, 5]
  eval: [5, 5]
  test: [10, 10]
# The original's scorer (ScorerConfig.original()): tslearn soft-DTW k-means, gamma 0.5,
# DTW silhouette; the 0.1 mm rounding stays.
scorer:
  gamma: 0.5
  clustering: tslearn
  silhouette: dtw
  silhouette_weight: 0.1
  resolution: 0.0001
