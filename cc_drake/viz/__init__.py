"""Seeing what happens: Drake diagrams, Meshcat replays and result plots.

- :mod:`cc_drake.viz.diagram`: the Graphviz picture of one variation's Drake
  diagram (``cc-drake diagram``).
- :mod:`cc_drake.viz.replay`: a self-contained HTML Meshcat recording of a
  result's best plan on objects of both groups (``cc-drake replay``).
- :mod:`cc_drake.viz.plots`: matplotlib plots written into a results folder
  (:func:`cc_drake.viz.plots.write_result_plots`).
- :mod:`cc_drake.viz.results`: reading a results folder.

The two groups have the same colours everywhere (plots and replays):
group 0 blue, group 1 orange (Okabe-Ito, readable with colour blindness).
Importing this package imports neither pydrake nor matplotlib.
"""

from __future__ import annotations

GROUP_COLOURS: tuple[str, str] = ("#0072B2", "#E69F00")
"""Colour of group 0 (blue) and group 1 (orange), as hex RGB."""

GROUP_COLOUR_NAMES: tuple[str, str] = ("blue", "orange")


def hex_to_rgb(colour: str) -> tuple[float, float, float]:
    """``"#RRGGBB"`` -> (r, g, b) in [0, 1].

    >>> hex_to_rgb("#FF8000")
    (1.0, 0.5019607843137255, 0.0)
    """
    value = colour.lstrip("#")
    if len(value) != 6:
        raise ValueError(f"colour {colour!r} is not '#RRGGBB'")
    return tuple(int(value[i : i + 2], 16) / 255.0 for i in (0, 2, 4))
