name: rq2/mass/R/3
description: 'RQ2 granularity, chain R, level 3: mass in [0.481852, 0.487901] (group
  0) vs [0.493951, 0.5] (group 1)'
groups:
- cells:
  - ranges:
      mass: [0.48185185185185186, 0.48790123456790124]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      mass: [0.4939506172839506, 0.5]
    weight: 1.0
  when: {}
seed: 3444376599
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
