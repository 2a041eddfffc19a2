name: rq2/spinning_friction/R/4
description: 'RQ2 granularity, chain R, level 4: spinning_friction in [0.987667, 0.991778]
  (group 0) vs [0.995889, 1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.9876666666666667, 0.9917777777777778]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.9958888888888889, 1.0]
    weight: 1.0
  when: {}
seed: 1741761126
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
