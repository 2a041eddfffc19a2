name: rq3/gravity/3
description: 'RQ3 gap, level 3: gravity in [-1, -6.03125] (group 0) vs [-6.46875,
  -11.5] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-6.03125, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -6.46875]
    weight: 1.0
  when: {}
seed: 3860163887
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
