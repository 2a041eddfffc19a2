name: rq2/size/R/1
description: 'RQ2 granularity, chain R, level 1: size in [0.0833333, 0.0888889] (group
  0) vs [0.0944444, 0.1] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.08333333333333334, 0.08888888888888889]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.09444444444444446, 0.1]
    weight: 1.0
  when: {}
seed: 1461089900
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
