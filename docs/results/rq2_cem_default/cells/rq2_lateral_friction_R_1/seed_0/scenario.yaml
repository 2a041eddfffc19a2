name: rq2/lateral_friction/R/1
description: 'RQ2 granularity, chain R, level 1: lateral_friction in [0.7, 0.8] (group
  0) vs [0.9, 1] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.7, 0.7999999999999999]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.9, 1.0]
    weight: 1.0
  when: {}
seed: 2917602128
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
