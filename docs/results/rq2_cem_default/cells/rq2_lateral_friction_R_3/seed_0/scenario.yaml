name: rq2/lateral_friction/R/3
description: 'RQ2 granularity, chain R, level 3: lateral_friction in [0.966667, 0.977778]
  (group 0) vs [0.988889, 1] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.9666666666666667, 0.9777777777777777]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.9888888888888889, 1.0]
    weight: 1.0
  when: {}
seed: 3488508179
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
