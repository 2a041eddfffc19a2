name: rq2/lateral_friction/L/4
description: 'RQ2 granularity, chain L, level 4: lateral_friction in [0.1, 0.103704]
  (group 0) vs [0.107407, 0.111111] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.10370370370370371]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.10740740740740741, 0.11111111111111112]
    weight: 1.0
  when: {}
seed: 1796406479
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
