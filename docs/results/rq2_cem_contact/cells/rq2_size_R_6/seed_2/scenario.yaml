name: rq2/size/R/6
description: 'RQ2 granularity, chain R, level 6: size in [0.0999314, 0.0999543] (group
  0) vs [0.0999771, 0.1] (group 1)'
groups:
- cells:
  - ranges:
      size: [0.09993141289437586, 0.09995427526291724]
    weight: 1.0
  when: {}
- cells:
  - ranges:
      size: [0.09997713763145863, 0.1]
    weight: 1.0
  when: {}
seed: 2975451574
objects:
  fit: [10, 10]
  eval: [10, 10]
  test: [10, 10]
