name: rq3/lateral_friction/1
description: 'RQ3 gap, level 1: lateral_friction in [0.1, 0.475] (group 0) vs [0.625,
  1] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.475]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.625, 1.0]
    weight: 1.0
  when: {}
seed: 1836885513
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
