name: rq2/gravity/R/5
description: 'RQ2 granularity, chain R, level 5: gravity in [-11.4568, -11.4712] (group
  0) vs [-11.4856, -11.5] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-11.47119341563786, -11.45679012345679]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -11.48559670781893]
    weight: 1.0
  when: {}
seed: 3726454061
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
