name: rq2/mass/L/6
description: 'RQ2 granularity, chain L, level 6: mass in [0.01, 0.0102241] (group
  0) vs [0.0104481, 0.0106722] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.01, 0.010224051211705533]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.010448102423411066, 0.010672153635116598]
    weight: 1.0
  when: {}
seed: 2682192669
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
