name: rq3/size/1
description: 'RQ3 gap, level 1: size in [0.05, 0.0708333] (group 0) vs [0.0791667,
  0.1] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.07083333333333333]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.07916666666666666, 0.1]
    weight: 1.0
  when: {}
seed: 2356471461
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
