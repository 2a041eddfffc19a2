name: rq4/mass/size
description: 'RQ4 multiple factors: mass in [0.01, 0.173333] (group 0) vs [0.336667,
  0.5] (group 1); size in [0.05, 0.0666667] or [0.0833333, 0.1], balanced across the
  groups'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.17333333333333334]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.33666666666666667, 0.5]
    weight: 1.0
  when: {}
secondary:
  factor: size
  ranges:
  - [0.05, 0.06666666666666667]
  - [0.08333333333333334, 0.1]
seed: 2854821943
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
