name: rq3/gravity/1
description: 'RQ3 gap, level 1: gravity in [-1, -5.375] (group 0) vs [-7.125, -11.5]
  (group 1)'
groups:
- cells:
  - ranges:
      gravity: [-5.375, -1.0]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      gravity: [-11.5, -7.125]
    weight: 1.0
  when: {}
seed: 2991278673
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
