name: rq2/mass/L/1
description: 'RQ2 granularity, chain L, level 1: mass in [0.01, 0.0644444] (group
  0) vs [0.118889, 0.173333] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.06444444444444444]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.1188888888888889, 0.17333333333333334]
    weight: 1.0
  when: {}
seed: 68039614
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
