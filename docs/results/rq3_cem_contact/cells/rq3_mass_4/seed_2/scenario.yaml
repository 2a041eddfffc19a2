name: rq3/mass/4
description: 'RQ3 gap, level 4: mass in [0.01, 0.249896] (group 0) vs [0.260104, 0.5]
  (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.24989583333333334]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.2601041666666667, 0.5]
    weight: 1.0
  when: {}
seed: 515090076
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
