name: rq2/gravity/L/4
description: 'RQ2 granularity, chain L, level 4: gravity in [-1, -1.04321] (group
  0) vs [-1.08642, -1.12963] (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-1.0432098765432098, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-1.1296296296296298, -1.08641975308642]
    weight: 1.0
  when: {}
seed: 3015765359
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
