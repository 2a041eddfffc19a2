name: rq2/size/L/6
description: 'RQ2 granularity, chain L, level 6: size in [0.05, 0.0500229] (group
  0) vs [0.0500457, 0.0500686] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.050022862368541386]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.05004572473708276, 0.050068587105624146]
    weight: 1.0
  when: {}
seed: 3100726742
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
