"""The Drake scene: one diagram per factor variation (docs/design.md#scene to #episode).

- :func:`add_cube_scene` / :class:`CubeScene`: one variation's plant, scene graph,
  torque law and spinning friction added to any Drake project's ``DiagramBuilder``,
  with named ports; the built diagram's default Context is the variation
  (:mod:`cc_drake.scene.diagram`).
- :class:`Variation`: a ``CubeScene`` with its plan source, loggers and Simulator,
  reset and run plan after plan (:mod:`cc_drake.scene.variation`).
- :class:`SceneConfig`: how a variation is simulated (:mod:`cc_drake.scene.config`).
- :mod:`cc_drake.scene.friction`: Bullet's friction pair rules met in Drake.
"""

from cc_drake.scene.config import SceneConfig, default_plant_config
from cc_drake.scene.diagram import CubeScene, add_cube_scene, cube_model_text
from cc_drake.scene.variation import ARENA_RADIUS, Episode, Variation, check_cube_states

__all__ = [
    "ARENA_RADIUS",
    "CubeScene",
    "Episode",
    "SceneConfig",
    "Variation",
    "add_cube_scene",
    "check_cube_states",
    "cube_model_text",
    "default_plant_config",
]
