name: rq1/size
description: 'RQ1 full range: size in [0.05, 0.0666667] (group 0) vs [0.0833333, 0.1]
  (group 1)'
groups:
- cells:
  - ranges:
      size: [0.05, 0.06666666666666667]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.08333333333333334, 0.1]
    weight: 1.0
  when: {}
seed: 3969590047
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
