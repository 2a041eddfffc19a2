name: rq2/spinning_friction/R/1
description: 'RQ2 granularity, chain R, level 1: spinning_friction in [0.667, 0.778]
  (group 0) vs [0.889, 1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.667, 0.778]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.889, 1.0]
    weight: 1.0
  when: {}
seed: 3178669555
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
