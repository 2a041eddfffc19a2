name: rq3/size/3
description: 'RQ3 gap, level 3: size in [0.05, 0.0739583] (group 0) vs [0.0760417,
  0.1] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.07395833333333333]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.07604166666666667, 0.1]
    weight: 1.0
  when: {}
seed: 2145483866
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
