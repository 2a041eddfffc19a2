# The default identify profile: the measured build of docs/identify.md (900 episodes;
# the cem design searches 3 plans x 2 iterations on 3 + 3 fit and 3 + 3 eval objects per
# factor). Every key an IdentifyConfig has that is not set here keeps its default; the
# command line's options are laid over this.
budget: 900
cem_plans: 3
cem_iterations: 2
cem_objects: 3
# The info design simulates 8 candidate plans on 32 pool cubes (256 episodes, about the
# cem design's 252) and keeps the K that add the most information.
info_candidates: 8
info_cubes: 32
