name: rq2/size/L/4
description: 'RQ2 granularity, chain L, level 4: size in [0.05, 0.0502058] (group
  0) vs [0.0504115, 0.0506173] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.05020576131687243]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.050411522633744855, 0.050617283950617285]
    weight: 1.0
  when: {}
seed: 4082725330
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
