name: rq2/gravity/R/2
description: 'RQ2 granularity, chain R, level 2: gravity in [-10.3333, -10.7222] (group
  0) vs [-11.1111, -11.5] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-10.722222222222223, -10.333333333333334]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -11.11111111111111]
    weight: 1.0
  when: {}
seed: 796971762
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
