name: rq2/spinning_friction/R/2
description: 'RQ2 granularity, chain R, level 2: spinning_friction in [0.889, 0.926]
  (group 0) vs [0.963, 1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.889, 0.926]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.963, 1.0]
    weight: 1.0
  when: {}
seed: 3742413935
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
