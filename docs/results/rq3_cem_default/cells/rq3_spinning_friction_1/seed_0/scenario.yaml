name: rq3/spinning_friction/1
description: 'RQ3 gap, level 1: spinning_friction in [0.001, 0.41725] (group 0) vs
  [0.58375, 1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.41725]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.58375, 1.0]
    weight: 1.0
  when: {}
seed: 894889659
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
