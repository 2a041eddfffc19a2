name: rq1/gravity
description: 'RQ1 full range: gravity in [-1, -4.5] (group 0) vs [-8, -11.5] (group
  1)'
groups:
- cells:
  - ranges:
      gravity: [-4.5, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -8.0]
    weight: 1.0
  when: {}
seed: 2031459825
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
