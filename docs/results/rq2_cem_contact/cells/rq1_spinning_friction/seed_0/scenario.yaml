name: rq1/spinning_friction
description: 'RQ1 full range: spinning_friction in [0.001, 0.334] (group 0) vs [0.667,
  1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.334]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.667, 1.0]
    weight: 1.0
  when: {}
seed: 1223495042
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
