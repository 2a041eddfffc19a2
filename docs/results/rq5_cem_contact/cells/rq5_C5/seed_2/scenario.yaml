name: rq5/C5
description: 'M2 (G -> L, G -> S) given G1 and S1. Cluster by lateral friction: L1
  vs L2.'
groups:
- cells: []
  when:
    gravity: 1
    lateral_friction: 1
    spinning_friction: 1
- cells: []
  when:
    gravity: 1
    lateral_friction: 2
    spinning_friction: 1
causal_model:
  name: M2
  variables:
  - factor: gravity
    ranges:
    - [-4.5, -1.0]
    - [-11.5, -8.0]
    parent: ''
    noise: []
  - factor: lateral_friction
    ranges:
    - [0.1, 0.28]
    - [0.46, 0.64]
    - [0.82, 1.0]
    parent: gravity
    noise: [0, 1]
  - factor: spinning_friction
    ranges:
    - [0.001, 0.2008]
    - [0.4006, 0.6004]
    - [0.8002, 1.0]
    parent: gravity
    noise: [0, 1]
seed: 1201064061
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
