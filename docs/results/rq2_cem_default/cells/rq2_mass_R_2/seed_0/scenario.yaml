name: rq2/mass/R/2
description: 'RQ2 granularity, chain R, level 2: mass in [0.445556, 0.463704] (group
  0) vs [0.481852, 0.5] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.44555555555555554, 0.4637037037037037]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.48185185185185186, 0.5]
    weight: 1.0
  when: {}
seed: 3489356943
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
