name: rq4/mass/spinning_friction
description: 'RQ4 multiple factors: mass in [0.01, 0.173333] (group 0) vs [0.336667,
  0.5] (group 1); spinning_friction in [0.001, 0.334] or [0.667, 1], balanced across
  the groups'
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
  factor: spinning_friction
  ranges:
  - [0.001, 0.334]
  - [0.667, 1.0]
seed: 2654633878
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
