name: rq2/size/R/5
description: 'RQ2 granularity, chain R, level 5: size in [0.0997942, 0.0998628] (group
  0) vs [0.0999314, 0.1] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.09979423868312758, 0.09986282578875172]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.09993141289437586, 0.1]
    weight: 1.0
  when: {}
seed: 1297339985
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
