name: rq2/mass/L/2
description: 'RQ2 granularity, chain L, level 2: mass in [0.01, 0.0281481] (group
  0) vs [0.0462963, 0.0644444] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.028148148148148144]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.046296296296296294, 0.06444444444444444]
    weight: 1.0
  when: {}
seed: 3543456539
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
