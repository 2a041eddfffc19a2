name: rq2/lateral_friction/R/2
description: 'RQ2 granularity, chain R, level 2: lateral_friction in [0.9, 0.933333]
  (group 0) vs [0.966667, 1] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.9, 0.9333333333333333]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.9666666666666667, 1.0]
    weight: 1.0
  when: {}
seed: 3590941990
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
