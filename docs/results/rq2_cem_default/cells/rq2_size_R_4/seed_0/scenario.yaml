name: rq2/size/R/4
description: 'RQ2 granularity, chain R, level 4: size in [0.0993827, 0.0995885] (group
  0) vs [0.0997942, 0.1] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.09938271604938272, 0.09958847736625515]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.09979423868312758, 0.1]
    weight: 1.0
  when: {}
seed: 2826266862
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
