name: rq2/mass/R/4
description: 'RQ2 granularity, chain R, level 4: mass in [0.493951, 0.495967] (group
  0) vs [0.497984, 0.5] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.4939506172839506, 0.4959670781893004]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.4979835390946502, 0.5]
    weight: 1.0
  when: {}
seed: 1193222125
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
