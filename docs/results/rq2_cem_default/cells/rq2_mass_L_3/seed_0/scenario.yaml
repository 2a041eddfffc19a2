name: rq2/mass/L/3
description: 'RQ2 granularity, chain L, level 3: mass in [0.01, 0.0160494] (group
  0) vs [0.0220988, 0.0281481] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.01604938271604938]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.022098765432098762, 0.028148148148148144]
    weight: 1.0
  when: {}
seed: 2008709046
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
