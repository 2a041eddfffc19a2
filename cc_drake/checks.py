"""Type checks shared by the config validators: a Python or NumPy number, never a bool.

>>> is_int(3), is_int(np.int64(3)), is_int(True), is_int(3.0)
(True, True, False, False)
>>> is_number(0.5), is_number(np.float32(2)), is_number(float("inf")), is_number("1")
(True, True, False, False)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["is_int", "is_number"]


def is_int(value: Any) -> bool:
    """An ``int`` or NumPy integer (a bool is not one)."""
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def is_number(value: Any) -> bool:
    """A finite ``int``, ``float`` or NumPy real (a bool is not one)."""
    return (isinstance(value, int | float | np.integer | np.floating)
            and not isinstance(value, bool) and math.isfinite(value))
