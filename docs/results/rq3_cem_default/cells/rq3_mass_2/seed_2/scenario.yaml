name: rq3/mass/2
description: 'RQ3 gap, level 2: mass in [0.01, 0.234583] (group 0) vs [0.275417, 0.5]
  (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.23458333333333334]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.27541666666666664, 0.5]
    weight: 1.0
  when: {}
seed: 1276655417
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
