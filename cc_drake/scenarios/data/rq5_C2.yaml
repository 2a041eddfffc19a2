# RQ5 (docs/design.md#scenarios; the paper's causal-models table and its missing figures). Indices are 1-based,
# as the paper's G1, L2. Ranges are [low, high]: gravity G1 = [-4.5, -1.0] is the paper's [-1.0, -4.5].
name: rq5/C2
description: "M1 (G -> L): index(L) = index(G) + N1, N1 uniform in {0, 1}, N1 independent of G. Cluster by lateral friction: L1 vs L3; objects drawn in L2 are not used."
causal_model:
  name: M1
  variables:
    - factor: gravity
      ranges: [[-4.5, -1.0], [-11.5, -8.0]]
    - factor: lateral_friction
      ranges: [[0.1, 0.28], [0.46, 0.64], [0.82, 1.0]]
      parent: gravity
      noise: [0, 1]
groups:
  - when: {lateral_friction: 1}
  - when: {lateral_friction: 3}
seed: 0
