name: rq3/size/2
description: 'RQ3 gap, level 2: size in [0.05, 0.0729167] (group 0) vs [0.0770833,
  0.1] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.07291666666666667]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.07708333333333334, 0.1]
    weight: 1.0
  when: {}
seed: 3265825786
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
