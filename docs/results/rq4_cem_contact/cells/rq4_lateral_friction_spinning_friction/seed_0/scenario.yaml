name: rq4/lateral_friction/spinning_friction
description: 'RQ4 multiple factors: lateral_friction in [0.1, 0.4] (group 0) vs [0.7,
  1] (group 1); spinning_friction in [0.001, 0.334] or [0.667, 1], balanced across
  the groups'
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
  factor: spinning_friction
  ranges:
  - [0.001, 0.334]
  - [0.667, 1.0]
seed: 4113252593
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
