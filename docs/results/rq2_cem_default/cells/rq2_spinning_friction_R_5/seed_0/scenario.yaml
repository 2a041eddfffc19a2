name: rq2/spinning_friction/R/5
description: 'RQ2 granularity, chain R, level 5: spinning_friction in [0.995889, 0.997259]
  (group 0) vs [0.99863, 1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.9958888888888889, 0.9972592592592593]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.9986296296296296, 1.0]
    weight: 1.0
  when: {}
seed: 1116939519
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
