name: rq2/gravity/L/1
description: 'RQ2 granularity, chain L, level 1: gravity in [-1, -2.16667] (group
  0) vs [-3.33333, -4.5] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-2.166666666666667, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-4.5, -3.333333333333333]
    weight: 1.0
  when: {}
seed: 2541370210
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
