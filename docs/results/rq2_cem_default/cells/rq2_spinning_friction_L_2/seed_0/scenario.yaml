name: rq2/spinning_friction/L/2
description: 'RQ2 granularity, chain L, level 2: spinning_friction in [0.001, 0.038]
  (group 0) vs [0.075, 0.112] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.038]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.07500000000000001, 0.112]
    weight: 1.0
  when: {}
seed: 355901983
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
