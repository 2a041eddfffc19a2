name: rq1/mass
description: 'RQ1 full range: mass in [0.01, 0.173333] (group 0) vs [0.336667, 0.5]
  (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.17333333333333334]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.33666666666666667, 0.5]
    weight: 1.0
  when: {}
seed: 473652062
objects:
  fit: [5, 5]
  eval: [5, 5]
  test: [10, 10]
