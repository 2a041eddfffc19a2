name: rq3/size/4
description: 'RQ3 gap, level 4: size in [0.05, 0.0744792] (group 0) vs [0.0755208,
  0.1] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.07447916666666667]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.07552083333333334, 0.1]
    weight: 1.0
  when: {}
seed: 3681513710
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
