name: rq2/size/L/3
description: 'RQ2 granularity, chain L, level 3: size in [0.05, 0.0506173] (group
  0) vs [0.0512346, 0.0518519] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.050617283950617285]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.051234567901234575, 0.05185185185185186]
    weight: 1.0
  when: {}
seed: 2090639150
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
