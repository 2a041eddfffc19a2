name: rq2/gravity/R/1
description: 'RQ2 granularity, chain R, level 1: gravity in [-8, -9.16667] (group
  0) vs [-10.3333, -11.5] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-9.166666666666666, -8.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -10.333333333333334]
    weight: 1.0
  when: {}
seed: 1416340879
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
