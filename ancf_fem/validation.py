"""Checks of user input at the public boundary, with messages that name the argument."""

import numbers

import numpy as np


def number_in(name, value, low, high=np.inf, closed_low=False):
    """Return ``value`` as float if it is a finite real in (low, high] ([low, high] if ``closed_low``)."""
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool) and np.isfinite(value)
    if ok:
        x = float(value)
        ok = (x >= low if closed_low else x > low) and x <= high
    if not ok:
        interval = ("[" if closed_low else "(") + f"{low:g}, " + (
            f"{high:g}]" if np.isfinite(high) else "inf)")
        raise ValueError(f"{name}: expected a finite number in {interval}, got {value!r}")
    return x


def positive(name, value):
    """Return ``value`` as float if it is a finite number > 0, else raise ValueError."""
    return number_in(name, value, 0.0)


def positive_int(name, value, minimum=1):
    """Return ``value`` if it is an integer >= ``minimum``, else raise ValueError."""
    if not isinstance(value, numbers.Integral) or isinstance(value, bool) \
            or value < minimum:
        raise ValueError(f"{name}: expected an integer >= {minimum}, got {value!r}")
    return int(value)


def vector(name, value, size=None):
    """Return ``value`` as a finite 1D float array, of length ``size`` if given."""
    array = np.asarray(value, dtype=float)
    if array.ndim != 1 or (size is not None and array.size != size):
        expected = "a 1D array" if size is None else f"shape ({size},)"
        raise ValueError(f"{name}: expected {expected}, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected finite entries, got non-finite ones")
    return array


def vector3(name, value):
    """Return ``value`` as a finite float array of shape (3,), else raise ValueError."""
    return vector(name, value, 3)
