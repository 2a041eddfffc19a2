name: rq4/lateral_friction/size
description: 'RQ4 multiple factors: lateral_friction in [0.1, 0.4] (group 0) vs [0.7,
  1] (group 1); size in [0.05, 0.0666667] or [0.0833333, 0.1], balanced across the
  groups'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.4]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.7, 1.0]
    weight: 1.0
  when: {}
secondary:
  factor: size
  ranges:
  - [0.05, 0.06666666666666667]
  - [0.08333333333333334, 0.1]
seed: 2216320988
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
