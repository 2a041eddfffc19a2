name: rq2/spinning_friction/L/4
description: 'RQ2 granularity, chain L, level 4: spinning_friction in [0.001, 0.00511111]
  (group 0) vs [0.00922222, 0.0133333] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.0051111111111111105]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.009222222222222222, 0.013333333333333332]
    weight: 1.0
  when: {}
seed: 2031648550
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
