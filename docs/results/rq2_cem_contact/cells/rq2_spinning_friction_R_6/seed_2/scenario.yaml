name: rq2/spinning_friction/R/6
description: 'RQ2 granularity, chain R, level 6: spinning_friction in [0.99863, 0.999086]
  (group 0) vs [0.999543, 1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.9986296296296296, 0.9990864197530864]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.9995432098765432, 1.0]
    weight: 1.0
  when: {}
seed: 3864390480
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
