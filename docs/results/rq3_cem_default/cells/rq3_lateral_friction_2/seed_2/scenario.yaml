name: rq3/lateral_friction/2
description: 'RQ3 gap, level 2: lateral_friction in [0.1, 0.5125] (group 0) vs [0.5875,
  1] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.5125000000000001]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.5874999999999999, 1.0]
    weight: 1.0
  when: {}
seed: 1175217679
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
