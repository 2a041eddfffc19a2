name: rq2/mass/L/4
description: 'RQ2 granularity, chain L, level 4: mass in [0.01, 0.0120165] (group
  0) vs [0.0140329, 0.0160494] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.012016460905349793]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.014032921810699588, 0.01604938271604938]
    weight: 1.0
  when: {}
seed: 2142216938
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
