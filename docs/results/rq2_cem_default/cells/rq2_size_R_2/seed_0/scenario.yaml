name: rq2/size/R/2
description: 'RQ2 granularity, chain R, level 2: size in [0.0944444, 0.0962963] (group
  0) vs [0.0981481, 0.1] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.09444444444444446, 0.09629629629629631]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.09814814814814815, 0.1]
    weight: 1.0
  when: {}
seed: 510621486
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
