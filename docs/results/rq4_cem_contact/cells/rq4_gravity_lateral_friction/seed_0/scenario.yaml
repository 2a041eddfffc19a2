name: rq4/gravity/lateral_friction
description: 'RQ4 multiple factors: gravity in [-1, -4.5] (group 0) vs [-8, -11.5]
  (group 1); lateral_friction in [0.1, 0.4] or [0.7, 1], balanced across the groups'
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
secondary:
  factor: lateral_friction
  ranges:
  - [0.1, 0.4]
  - [0.7, 1.0]
seed: 2227365580
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
