"""The scene's models as data: SDF files and a ``package.xml`` (package ``cc_drake``).

Any Drake project can load them through ``package://cc_drake/...`` after one
call to :func:`configure_parser`::

    from pydrake.multibody.parsing import Parser
    from cc_drake.models import configure_parser

    parser = Parser(plant)
    configure_parser(parser)
    parser.AddModels(url="package://cc_drake/trifinger_edu.sdf")

The files load with a plain ``Parser`` too (``parser.AddModels(file_name)``):
they use no package URIs themselves.
"""

from __future__ import annotations

from pathlib import Path

PACKAGE_NAME = "cc_drake"
MODELS_DIR = Path(__file__).resolve().parent
"""The folder holding ``package.xml`` and the SDF files."""

TRIFINGER_URL = "package://cc_drake/trifinger_edu.sdf"
STAGE_URL = "package://cc_drake/stage.sdf"
CUBE_URL = "package://cc_drake/cube.sdf"


def configure_parser(parser) -> None:
    """Registers the ``cc_drake`` package with a Drake ``Parser``.

    Args:
        parser: a ``pydrake.multibody.parsing.Parser``. Registering twice is
            harmless (the same path is kept).
    """
    package_map = parser.package_map()
    if not package_map.Contains(PACKAGE_NAME):
        package_map.AddPackageXml(str(MODELS_DIR / "package.xml"))


def model_path(name: str) -> Path:
    """The file path of one of the models, e.g. ``model_path("cube.sdf")``."""
    path = MODELS_DIR / name
    if not path.is_file():
        available = sorted(p.name for p in MODELS_DIR.glob("*.sdf"))
        raise FileNotFoundError(f"no model {name!r} in {MODELS_DIR}; available: {available}")
    return path
