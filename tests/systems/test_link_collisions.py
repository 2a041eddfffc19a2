"""Every finger link collides, through the convex hull of its mesh, as in the original."""

import numpy as np
import pytest
from pydrake.math import RigidTransform

from cc_drake import Factors
from cc_drake.scene import Variation

LINKS = [f"finger_{f}_{link}_link" for f in (0, 120, 240) for link in ("upper", "middle", "lower")]


@pytest.fixture(scope="module")
def variation():
    return Variation(Factors(size=0.05))


@pytest.mark.parametrize("link", LINKS)
def test_each_link_touches_a_cube_pressed_against_it(variation, link):
    plant, context = variation.plant, variation.plant.GetMyMutableContextFromRoot(variation.context)
    variation.reset()
    body = plant.GetBodyByName(link)
    inspector = variation.scene_graph.model_inspector()
    (geometry,) = [g for g in variation.scene._ProximityIds(variation.robot)
                   if inspector.GetFrameId(g) == plant.GetBodyFrameIdOrThrow(body.index())
                   and not inspector.GetName(g).endswith("::stage")]
    # Put the cube's centre 1 cm from the hull's centroid: the 5 cm cube overlaps the link.
    centroid_B = inspector.GetShape(geometry).GetConvexHull().centroid()
    X_WB = plant.EvalBodyPoseInWorld(context, body)
    p_WC = X_WB.multiply(centroid_B) + np.array([0.0, 0.0, 0.01])
    plant.SetFreeBodyPose(context, variation.cube_body, RigidTransform(p_WC))
    query_port = variation.scene.GetOutputPort("query_object")
    query = query_port.Eval(query_port.get_system().GetMyContextFromRoot(variation.context))
    pairs = {frozenset((p.id_A, p.id_B)) for p in query.ComputePointPairPenetration()}
    cube_geometry = variation.scene._ProximityIds(variation.cube)[0]
    assert frozenset((geometry, cube_geometry)) in pairs
    variation.reset()
