name: rq3/mass/3
description: 'RQ3 gap, level 3: mass in [0.01, 0.244792] (group 0) vs [0.265208, 0.5]
  (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.24479166666666669]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.2652083333333333, 0.5]
    weight: 1.0
  when: {}
seed: 504496157
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
