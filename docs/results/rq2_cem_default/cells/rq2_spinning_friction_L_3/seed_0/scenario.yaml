name: rq2/spinning_friction/L/3
description: 'RQ2 granularity, chain L, level 3: spinning_friction in [0.001, 0.0133333]
  (group 0) vs [0.0256667, 0.038] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.013333333333333332]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.025666666666666664, 0.038]
    weight: 1.0
  when: {}
seed: 1858512845
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
