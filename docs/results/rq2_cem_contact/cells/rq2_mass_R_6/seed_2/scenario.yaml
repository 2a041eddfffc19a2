name: rq2/mass/R/6
description: 'RQ2 granularity, chain R, level 6: mass in [0.499328, 0.499552] (group
  0) vs [0.499776, 0.5] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.4993278463648834, 0.49955189757658897]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.49977594878829446, 0.5]
    weight: 1.0
  when: {}
seed: 603380194
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
