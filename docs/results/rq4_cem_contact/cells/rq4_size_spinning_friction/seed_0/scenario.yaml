name: rq4/size/spinning_friction
description: 'RQ4 multiple factors: size in [0.05, 0.0666667] (group 0) vs [0.0833333,
  0.1] (group 1); spinning_friction in [0.001, 0.334] or [0.667, 1], balanced across
  the groups'
groups:
- cells:
  - ranges:
      size: [0.05, 0.06666666666666667]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.08333333333333334, 0.1]
    weight: 1.0
  when: {}
secondary:
  factor: spinning_friction
  ranges:
  - [0.001, 0.334]
  - [0.667, 1.0]
seed: 2391817498
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
