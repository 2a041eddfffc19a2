name: rq2/lateral_friction/R/4
description: 'RQ2 granularity, chain R, level 4: lateral_friction in [0.988889, 0.992593]
  (group 0) vs [0.996296, 1] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.9888888888888889, 0.9925925925925926]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.9962962962962963, 1.0]
    weight: 1.0
  when: {}
seed: 3484627566
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
