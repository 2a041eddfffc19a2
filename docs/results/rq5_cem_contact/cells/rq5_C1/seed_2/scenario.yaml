name: rq5/C1
description: 'M1 (G -> L): index(L) = index(G) + N1, N1 uniform in {0, 1}, N1 independent
  of G. Cluster by gravity: G1 vs G2 (lateral friction follows the model).'
groups:
- cells: []
  when:
    gravity: 1
- cells: []
  when:
    gravity: 2
causal_model:
  name: M1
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
seed: 799591122
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
