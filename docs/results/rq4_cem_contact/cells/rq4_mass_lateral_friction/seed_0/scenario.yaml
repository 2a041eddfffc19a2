name: rq4/mass/lateral_friction
description: 'RQ4 multiple factors: mass in [0.01, 0.173333] (group 0) vs [0.336667,
  0.5] (group 1); lateral_friction in [0.1, 0.4] or [0.7, 1], balanced across the
  groups'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.17333333333333334]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.33666666666666667, 0.5]
    weight: 1.0
  when: {}
secondary:
  factor: lateral_friction
  ranges:
  - [0.1, 0.4]
  - [0.7, 1.0]
seed: 323568655
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
