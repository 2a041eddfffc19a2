"""The README's "scene in your own Drake diagram" example runs and pushes the cube."""

import re
from pathlib import Path

import numpy as np
import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


@pytest.mark.slow  # 2 s of simulated time with a Python controller in the loop
def test_the_readme_example_pushes_the_cube_in_ones_own_diagram():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)
    (example,) = [b for b in blocks if "add_cube_scene" in b]
    namespace = {}
    exec(compile(example, str(README), "exec"), namespace)  # noqa: S102 (the README's own code)
    scene, simulator = namespace["scene"], namespace["simulator"]
    plant_context = scene.plant.GetMyContextFromRoot(simulator.get_context())
    p_WC = scene.plant.GetPositions(plant_context, scene.cube)[4:]
    assert np.hypot(p_WC[0], p_WC[1]) > 0.02 and p_WC[2] == pytest.approx(0.0375, abs=1e-3)
