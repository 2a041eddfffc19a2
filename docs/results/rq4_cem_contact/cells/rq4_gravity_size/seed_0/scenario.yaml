name: rq4/gravity/size
description: 'RQ4 multiple factors: gravity in [-1, -4.5] (group 0) vs [-8, -11.5]
  (group 1); size in [0.05, 0.0666667] or [0.0833333, 0.1], balanced across the groups'
groups:
- cells:
  - ranges:
      gravity: [-4.5, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -8.0]
    weight: 1.0
  when: {}
secondary:
  factor: size
  ranges:
  - [0.05, 0.06666666666666667]
  - [0.08333333333333334, 0.1]
seed: 907031162
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
