name: rq3/gravity/4
description: 'RQ3 gap, level 4: gravity in [-1, -6.14062] (group 0) vs [-6.35938,
  -11.5] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-6.140625, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -6.359375]
    weight: 1.0
  when: {}
seed: 1217595293
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
