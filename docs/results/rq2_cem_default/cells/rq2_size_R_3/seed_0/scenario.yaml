name: rq2/size/R/3
description: 'RQ2 granularity, chain R, level 3: size in [0.0981481, 0.0987654] (group
  0) vs [0.0993827, 0.1] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.09814814814814815, 0.09876543209876544]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.09938271604938272, 0.1]
    weight: 1.0
  when: {}
seed: 4105254286
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
