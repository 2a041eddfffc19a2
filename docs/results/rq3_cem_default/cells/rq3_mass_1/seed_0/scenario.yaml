name: rq3/mass/1
description: 'RQ3 gap, level 1: mass in [0.01, 0.214167] (group 0) vs [0.295833, 0.5]
  (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.21416666666666667]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.29583333333333334, 0.5]
    weight: 1.0
  when: {}
seed: 1016047089
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
