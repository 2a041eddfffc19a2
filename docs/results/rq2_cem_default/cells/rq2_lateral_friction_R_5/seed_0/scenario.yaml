name: rq2/lateral_friction/R/5
description: 'RQ2 granularity, chain R, level 5: lateral_friction in [0.996296, 0.997531]
  (group 0) vs [0.998765, 1] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.9962962962962963, 0.9975308641975309]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.9987654320987654, 1.0]
    weight: 1.0
  when: {}
seed: 997823859
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
