name: rq2/size/L/2
description: 'RQ2 granularity, chain L, level 2: size in [0.05, 0.0518519] (group
  0) vs [0.0537037, 0.0555556] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.05185185185185186]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.053703703703703705, 0.05555555555555556]
    weight: 1.0
  when: {}
seed: 723636443
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
