name: rq3/spinning_friction/2
description: 'RQ3 gap, level 2: spinning_friction in [0.001, 0.458875] (group 0) vs
  [0.542125, 1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.458875]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.542125, 1.0]
    weight: 1.0
  when: {}
seed: 3257190053
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
