name: rq1/lateral_friction
description: 'RQ1 full range: lateral_friction in [0.1, 0.4] (group 0) vs [0.7, 1]
  (group 1)'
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
seed: 3389785040
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
