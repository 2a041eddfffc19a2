rq: rq1
planner: cem
profile: paper
factor: mass
seed: 0
seeds: 1
scene:
  plant:
    time_step: 0.004
    use_sampled_output_ports: true
    penetration_allowance: 0.001
    stiction_tolerance: 0.0001
    contact_model: hydroelastic_with_fallback
    discrete_contact_approximation: lagged
    sap_near_rigid_threshold: 1.0
    contact_surface_representation: polygon
    adjacent_bodies_collision_filters: true
  spinning_friction: true
  spinning_model: table
  link_drag: joint
  cube_contact: spheres
  cube_stiffness: 1500.0
  hold_torque: true
  finger_stage: hulls
cem:
  n_plans: 5
  n_iterations: 100
  elite_fraction: 0.4
  sampler: uniform
  smoothing: 0.7
  init_std: 0.5
  min_std: 0.1
  horizon: 6
  action_dim: 9
  seed: 0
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
  checkpoint_every: 10
  seed: 0
objects:
  fit: [5, 5]
  eval: [5, 5]
  test: [10, 10]
scorer:
  gamma: 0.5
  clustering: tslearn
  silhouette: dtw
  silhouette_weight: 0.1
  downsample: 1
  resolution: 0.0001
