name: rq2/gravity/L/5
description: 'RQ2 granularity, chain L, level 5: gravity in [-1, -1.0144] (group 0)
  vs [-1.02881, -1.04321] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-1.01440329218107, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-1.0432098765432098, -1.02880658436214]
    weight: 1.0
  when: {}
seed: 3713974696
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
