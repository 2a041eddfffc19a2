name: rq2/mass/R/5
description: 'RQ2 granularity, chain R, level 5: mass in [0.497984, 0.498656] (group
  0) vs [0.499328, 0.5] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.4979835390946502, 0.4986556927297668]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.4993278463648834, 0.5]
    weight: 1.0
  when: {}
seed: 1714451608
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
