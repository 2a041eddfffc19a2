name: rq4/size/gravity
description: 'RQ4 multiple factors: size in [0.05, 0.0666667] (group 0) vs [0.0833333,
  0.1] (group 1); gravity in [-1, -4.5] or [-8, -11.5], balanced across the groups'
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
  factor: gravity
  ranges:
  - [-4.5, -1.0]
  - [-11.5, -8.0]
seed: 1424805225
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
