name: rq2/size/L/5
description: 'RQ2 granularity, chain L, level 5: size in [0.05, 0.0500686] (group
  0) vs [0.0501372, 0.0502058] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.050068587105624146]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.05013717421124829, 0.05020576131687243]
    weight: 1.0
  when: {}
seed: 2963733788
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
