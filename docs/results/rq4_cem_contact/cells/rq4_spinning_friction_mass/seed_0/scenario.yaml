name: rq4/spinning_friction/mass
description: 'RQ4 multiple factors: spinning_friction in [0.001, 0.334] (group 0)
  vs [0.667, 1] (group 1); mass in [0.01, 0.173333] or [0.336667, 0.5], balanced across
  the groups'
groups:
- cells:
  - ranges:
      spinning_friction: [0.001, 0.334]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      spinning_friction: [0.667, 1.0]
    weight: 1.0
  when: {}
secondary:
  factor: mass
  ranges:
  - [0.01, 0.17333333333333334]
  - [0.33666666666666667, 0.5]
seed: 2567756522
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
