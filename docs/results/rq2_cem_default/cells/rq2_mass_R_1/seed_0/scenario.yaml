name: rq2/mass/R/1
description: 'RQ2 granularity, chain R, level 1: mass in [0.336667, 0.391111] (group
  0) vs [0.445556, 0.5] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.33666666666666667, 0.39111111111111113]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.44555555555555554, 0.5]
    weight: 1.0
  when: {}
seed: 2488079146
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
