name: rq2/gravity/R/6
description: 'RQ2 granularity, chain R, level 6: gravity in [-11.4856, -11.4904] (group
  0) vs [-11.4952, -11.5] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-11.49039780521262, -11.48559670781893]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -11.49519890260631]
    weight: 1.0
  when: {}
seed: 1867586352
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
