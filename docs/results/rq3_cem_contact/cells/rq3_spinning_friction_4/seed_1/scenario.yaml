name: rq3/spinning_friction/4
description: 'RQ3 gap, level 4: spinning_friction in [0.001, 0.490094] (group 0) vs
  [0.510906, 1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.49009375]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.51090625, 1.0]
    weight: 1.0
  when: {}
seed: 1792103324
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
