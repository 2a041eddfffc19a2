name: rq2/gravity/R/3
description: 'RQ2 granularity, chain R, level 3: gravity in [-11.1111, -11.2407] (group
  0) vs [-11.3704, -11.5] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-11.24074074074074, -11.11111111111111]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -11.37037037037037]
    weight: 1.0
  when: {}
seed: 1247383861
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
