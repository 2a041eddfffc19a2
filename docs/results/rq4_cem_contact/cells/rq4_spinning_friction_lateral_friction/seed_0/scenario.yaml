name: rq4/spinning_friction/lateral_friction
description: 'RQ4 multiple factors: spinning_friction in [0.001, 0.334] (group 0)
  vs [0.667, 1] (group 1); lateral_friction in [0.1, 0.4] or [0.7, 1], balanced across
  the groups'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.334]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.667, 1.0]
    weight: 1.0
  when: {}
secondary:
  factor: lateral_friction
  ranges:
  - [0.1, 0.4]
  - [0.7, 1.0]
seed: 2720637991
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
