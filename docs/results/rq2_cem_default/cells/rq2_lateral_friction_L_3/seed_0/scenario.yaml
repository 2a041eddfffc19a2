name: rq2/lateral_friction/L/3
description: 'RQ2 granularity, chain L, level 3: lateral_friction in [0.1, 0.111111]
  (group 0) vs [0.122222, 0.133333] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.11111111111111112]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.12222222222222222, 0.13333333333333333]
    weight: 1.0
  when: {}
seed: 884071220
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
