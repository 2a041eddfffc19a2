name: rq3/lateral_friction/4
description: 'RQ3 gap, level 4: lateral_friction in [0.1, 0.540625] (group 0) vs [0.559375,
  1] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.540625]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.559375, 1.0]
    weight: 1.0
  when: {}
seed: 1295696996
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
