name: rq4/size/mass
description: 'RQ4 multiple factors: size in [0.05, 0.0666667] (group 0) vs [0.0833333,
  0.1] (group 1); mass in [0.01, 0.173333] or [0.336667, 0.5], balanced across the
  groups'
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
  factor: mass
  ranges:
  - [0.01, 0.17333333333333334]
  - [0.33666666666666667, 0.5]
seed: 1749583186
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
