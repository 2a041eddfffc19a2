name: rq4/spinning_friction/gravity
description: 'RQ4 multiple factors: spinning_friction in [0.001, 0.334] (group 0)
  vs [0.667, 1] (group 1); gravity in [-1, -4.5] or [-8, -11.5], balanced across the
  groups'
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
  factor: gravity
  ranges:
  - [-4.5, -1.0]
  - [-11.5, -8.0]
seed: 365802144
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
