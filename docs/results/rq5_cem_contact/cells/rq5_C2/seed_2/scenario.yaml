name: rq5/C2
description: 'M1 (G -> L): index(L) = index(G) + N1, N1 uniform in {0, 1}, N1 independent
  of G. Cluster by lateral friction: L1 vs L3; objects drawn in L2 are not used.'
groups:
- cells: []
  when:
    lateral_friction: 1
- cells: []
  when:
    lateral_friction: 3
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
seed: 803288496
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
