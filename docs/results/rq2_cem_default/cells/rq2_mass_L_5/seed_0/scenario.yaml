name: rq2/mass/L/5
description: 'RQ2 granularity, chain L, level 5: mass in [0.01, 0.0106722] (group
  0) vs [0.0113443, 0.0120165] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.010672153635116598]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.011344307270233195, 0.012016460905349793]
    weight: 1.0
  when: {}
seed: 1806387722
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
