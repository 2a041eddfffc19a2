scene:
  plant:
    time_step: 0.001
