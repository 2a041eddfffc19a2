name: rq3/lateral_friction/3
description: 'RQ3 gap, level 3: lateral_friction in [0.1, 0.53125] (group 0) vs [0.56875,
  1] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.53125]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.56875, 1.0]
    weight: 1.0
  when: {}
seed: 1270247109
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
