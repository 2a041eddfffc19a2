"""Identify a cube: a joint posterior over all five factors from K pushes.

- :class:`IdentifyConfig`, :func:`resolve_identify_config`: the pushes, the design
  (``random`` or ``cem``), the simulation budget, the seed.
- :func:`build_identifier`: the design's K plans, training cubes from the prior and
  their pushes, sbi's NPE trained on them; resumable. :class:`Identifier`: load a build
  folder, identify cubes (simulated) or summaries (e.g. from a recording).
- :func:`cc_drake.identify.evaluate.evaluate_identifier`: calibration on held-out cubes
  (coverage, simulation-based calibration ranks, error per factor).

See ``docs/identify.md``.
"""

from cc_drake.identify.build import (
    Identification,
    Identifier,
    build_identifier,
    check_factor_values,
    default_engines,
)
from cc_drake.identify.config import DESIGNS, IdentifyConfig, resolve_identify_config

__all__ = [
    "DESIGNS",
    "Identification",
    "IdentifyConfig",
    "Identifier",
    "build_identifier",
    "check_factor_values",
    "default_engines",
    "resolve_identify_config",
]
