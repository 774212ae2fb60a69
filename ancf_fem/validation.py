"""Checks of user input at the public boundary, with messages that name the argument."""

import numbers

import numpy as np


def positive(name, value):
    """Return ``value`` as float if it is a finite number > 0, else raise ValueError."""
    if (not isinstance(value, numbers.Real) or isinstance(value, bool)
            or not np.isfinite(value) or value <= 0):
        raise ValueError(f"{name}: expected a finite number > 0, got {value!r}")
    return float(value)


def positive_int(name, value, minimum=1):
    """Return ``value`` if it is an integer >= ``minimum``, else raise ValueError."""
    if not isinstance(value, numbers.Integral) or isinstance(value, bool) \
            or value < minimum:
        raise ValueError(f"{name}: expected an integer >= {minimum}, got {value!r}")
    return int(value)


def vector3(name, value):
    """Return ``value`` as a finite float array of shape (3,), else raise ValueError."""
    array = np.asarray(value, dtype=float)
    if array.shape != (3,) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected 3 finite numbers, got {value!r}")
    return array
