name: rq2/spinning_friction/R/3
description: 'RQ2 granularity, chain R, level 3: spinning_friction in [0.963, 0.975333]
  (group 0) vs [0.987667, 1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.963, 0.9753333333333333]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.9876666666666667, 1.0]
    weight: 1.0
  when: {}
seed: 214446912
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
