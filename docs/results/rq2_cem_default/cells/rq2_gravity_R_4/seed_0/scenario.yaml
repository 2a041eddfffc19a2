name: rq2/gravity/R/4
description: 'RQ2 granularity, chain R, level 4: gravity in [-11.3704, -11.4136] (group
  0) vs [-11.4568, -11.5] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-11.41358024691358, -11.37037037037037]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -11.45679012345679]
    weight: 1.0
  when: {}
seed: 3565119171
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
