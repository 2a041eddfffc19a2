name: rq2/lateral_friction/R/6
description: 'RQ2 granularity, chain R, level 6: lateral_friction in [0.998765, 0.999177]
  (group 0) vs [0.999588, 1] (group 1)'
groups:
- cells:
  - ranges:
      lateral_friction: [0.9987654320987654, 0.9991769547325103]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      lateral_friction: [0.9995884773662551, 1.0]
    weight: 1.0
  when: {}
seed: 1401291658
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
