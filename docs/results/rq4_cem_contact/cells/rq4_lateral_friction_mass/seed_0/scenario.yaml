name: rq4/lateral_friction/mass
description: 'RQ4 multiple factors: lateral_friction in [0.1, 0.4] (group 0) vs [0.7,
  1] (group 1); mass in [0.01, 0.173333] or [0.336667, 0.5], balanced across the groups'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.4]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.7, 1.0]
    weight: 1.0
  when: {}
secondary:
  factor: mass
  ranges:
  - [0.01, 0.17333333333333334]
  - [0.33666666666666667, 0.5]
seed: 760061903
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
