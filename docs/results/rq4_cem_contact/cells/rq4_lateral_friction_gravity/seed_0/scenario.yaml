name: rq4/lateral_friction/gravity
description: 'RQ4 multiple factors: lateral_friction in [0.1, 0.4] (group 0) vs [0.7,
  1] (group 1); gravity in [-1, -4.5] or [-8, -11.5], balanced across the groups'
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
  factor: gravity
  ranges:
  - [-4.5, -1.0]
  - [-11.5, -8.0]
seed: 3090510936
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
