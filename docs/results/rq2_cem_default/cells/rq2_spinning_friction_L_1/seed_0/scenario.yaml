name: rq2/spinning_friction/L/1
description: 'RQ2 granularity, chain L, level 1: spinning_friction in [0.001, 0.112]
  (group 0) vs [0.223, 0.334] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.112]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.22300000000000003, 0.334]
    weight: 1.0
  when: {}
seed: 893996252
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
