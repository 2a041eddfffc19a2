name: rq2/lateral_friction/L/1
description: 'RQ2 granularity, chain L, level 1: lateral_friction in [0.1, 0.2] (group
  0) vs [0.3, 0.4] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.2]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.3, 0.4]
    weight: 1.0
  when: {}
seed: 2590268472
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
