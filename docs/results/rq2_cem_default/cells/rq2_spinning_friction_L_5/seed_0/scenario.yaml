name: rq2/spinning_friction/L/5
description: 'RQ2 granularity, chain L, level 5: spinning_friction in [0.001, 0.00237037]
  (group 0) vs [0.00374074, 0.00511111] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.00237037037037037]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.0037407407407407407, 0.0051111111111111105]
    weight: 1.0
  when: {}
seed: 832464597
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
