name: rq2/lateral_friction/L/5
description: 'RQ2 granularity, chain L, level 5: lateral_friction in [0.1, 0.101235]
  (group 0) vs [0.102469, 0.103704] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.10123456790123457]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.10246913580246915, 0.10370370370370371]
    weight: 1.0
  when: {}
seed: 3859133285
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
