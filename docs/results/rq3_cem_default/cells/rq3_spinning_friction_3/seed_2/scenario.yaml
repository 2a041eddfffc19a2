name: rq3/spinning_friction/3
description: 'RQ3 gap, level 3: spinning_friction in [0.001, 0.479687] (group 0) vs
  [0.521313, 1] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.4796875]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.5213125000000001, 1.0]
    weight: 1.0
  when: {}
seed: 2014053240
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
