name: rq2/gravity/L/2
description: 'RQ2 granularity, chain L, level 2: gravity in [-1, -1.38889] (group
  0) vs [-1.77778, -2.16667] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-1.388888888888889, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-2.166666666666667, -1.777777777777778]
    weight: 1.0
  when: {}
seed: 907069884
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
