name: rq2/lateral_friction/L/2
description: 'RQ2 granularity, chain L, level 2: lateral_friction in [0.1, 0.133333]
  (group 0) vs [0.166667, 0.2] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.13333333333333333]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.16666666666666669, 0.2]
    weight: 1.0
  when: {}
seed: 2081900724
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
