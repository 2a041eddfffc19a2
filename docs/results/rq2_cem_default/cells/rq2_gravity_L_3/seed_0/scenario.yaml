name: rq2/gravity/L/3
description: 'RQ2 granularity, chain L, level 3: gravity in [-1, -1.12963] (group
  0) vs [-1.25926, -1.38889] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-1.1296296296296298, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-1.388888888888889, -1.2592592592592593]
    weight: 1.0
  when: {}
seed: 2530194674
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
