name: rq2/size/L/1
description: 'RQ2 granularity, chain L, level 1: size in [0.05, 0.0555556] (group
  0) vs [0.0611111, 0.0666667] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.05555555555555556]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.06111111111111111, 0.06666666666666667]
    weight: 1.0
  when: {}
seed: 3967272942
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
