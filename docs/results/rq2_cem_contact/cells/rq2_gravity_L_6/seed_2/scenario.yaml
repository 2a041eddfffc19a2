name: rq2/gravity/L/6
description: 'RQ2 granularity, chain L, level 6: gravity in [-1, -1.0048] (group 0)
  vs [-1.0096, -1.0144] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-1.00480109739369, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-1.01440329218107, -1.00960219478738]
    weight: 1.0
  when: {}
seed: 1108918037
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
