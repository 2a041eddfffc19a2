# The quick identify profile: a smoke build, seconds of simulation for a random design.
# Every key an IdentifyConfig has that is not set here keeps its default; the command
# line's options are laid over this (docs/identify.md).
budget: 240
cem_plans: 2
cem_iterations: 1
cem_objects: 2
info_candidates: 4
info_cubes: 10
