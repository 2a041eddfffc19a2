# The scene before the contact study (the default until 2026-12-18): 2 ms step, the cube
# as a compliant hydroelastic box on the rigid table, the torque law evaluated at every
# plant step. `--config docs/fidelity/before_scene.yaml` runs it (cc-drake fidelity,
# experiments/time_step_study.py, cc-drake experiment).
scene:
  plant:
    time_step: 0.002
    contact_model: hydroelastic_with_fallback
    discrete_contact_approximation: lagged
  cube_contact: hydroelastic
  hold_torque: false
