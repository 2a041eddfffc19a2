factor: size
depth: 3
interval:
- 0.05
- 0.1
gap: 0.0
nuisance: {}
profile: quick
objects: 5
references: 10
seed: 0
assignment: nearest
search:
  n_plans: 4
  n_iterations: 4
  elite_fraction: 0.4
  sampler: gaussian
  smoothing: 0.7
  init_std: 0.5
  min_std: 0.1
  horizon: 6
  action_dim: 9
  seed: 0
scorer:
  gamma: 0.01
  clustering: kmedoids
  silhouette: divergence
  silhouette_weight: 0.1
  downsample: 1
  resolution: 0.0001
