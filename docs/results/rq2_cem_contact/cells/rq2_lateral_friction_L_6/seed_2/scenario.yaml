name: rq2/lateral_friction/L/6
description: 'RQ2 granularity, chain L, level 6: lateral_friction in [0.1, 0.100412]
  (group 0) vs [0.100823, 0.101235] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.1, 0.10041152263374487]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.10082304526748971, 0.10123456790123457]
    weight: 1.0
  when: {}
seed: 1406294405
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
