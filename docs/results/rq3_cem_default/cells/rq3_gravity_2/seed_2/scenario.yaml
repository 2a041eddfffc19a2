name: rq3/gravity/2
description: 'RQ3 gap, level 2: gravity in [-1, -5.8125] (group 0) vs [-6.6875, -11.5]
  (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-5.8125, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -6.6875]
    weight: 1.0
  when: {}
seed: 1760915001
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
