name: rq2/spinning_friction/L/6
description: 'RQ2 granularity, chain L, level 6: spinning_friction in [0.001, 0.00145679]
  (group 0) vs [0.00191358, 0.00237037] (group 1)'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.00145679012345679]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.0019135802469135799, 0.00237037037037037]
    weight: 1.0
  when: {}
seed: 2977839183
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
