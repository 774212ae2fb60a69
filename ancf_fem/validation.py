"""Checks of user input at the public boundary, with messages that name the argument.

A value of the wrong type raises TypeError, a value of the right type that is
out of range or of the wrong shape raises ValueError; both messages read
``name: expected ..., got ...``. numpy scalars count as numbers.
"""

import numbers

import numpy as np


def _is_real(value):
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def real(name, value):
    """Return ``value`` as float if it is a real number (not a bool), else raise TypeError."""
    if not _is_real(value):
        raise TypeError(f"{name}: expected a real number, got {type(value).__name__} {value!r}")
    return float(value)


def number_in(name, value, low, high=np.inf, closed_low=False, low_name=None):
    """Return ``value`` as float if it is a finite real in (low, high] ([low, high] if ``closed_low``).

    ``low_name`` names a bound that is another argument (``"initial_step"``) in the message.
    """
    x = real(name, value)
    if not (np.isfinite(x) and (x >= low if closed_low else x > low) and x <= high):
        bound = f"{low_name} = {low:g}" if low_name else f"{low:g}"
        interval = ("[" if closed_low else "(") + f"{bound}, " + (
            f"{high:g}]" if np.isfinite(high) else "inf)")
        raise ValueError(f"{name}: expected a finite number in {interval}, got {value!r}")
    return x


def positive(name, value):
    """Return ``value`` as float if it is a finite number > 0."""
    return number_in(name, value, 0.0)


def flag(name, value):
    """Return ``value`` if it is a bool (numpy's included), else raise TypeError.

    A string such as "no" is truthy: taking it as a flag would silently mean True.
    """
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name}: expected True or False, got {type(value).__name__} {value!r}")
    return bool(value)


def optional_callable(name, value):
    """Return ``value`` if it is None or callable, else raise TypeError."""
    if value is not None and not callable(value):
        raise TypeError(f"{name}: expected a callable or None, got {type(value).__name__}")
    return value


def integer(name, value):
    """Return ``value`` as int if it is an integer (not a bool), else raise TypeError."""
    if not isinstance(value, numbers.Integral) or isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name}: expected an integer, got {type(value).__name__} {value!r}")
    return int(value)


def positive_int(name, value, minimum=1):
    """Return ``value`` if it is an integer >= ``minimum``."""
    value = integer(name, value)
    if value < minimum:
        raise ValueError(f"{name}: expected an integer >= {minimum}, got {value!r}")
    return value


def index_array(name, value, size, unique=True):
    """Return ``value`` as a non-empty 1D int array of indices in [0, ``size``).

    Integers only: floats (which numpy would truncate) and booleans (a mask
    is not a list of indices) raise TypeError; ``unique`` refuses repeats.
    """
    array = np.asarray(value)
    if array.ndim != 1 or array.size == 0:
        raise ValueError(f"{name}: expected a non-empty 1D array of indices, got shape "
                         f"{array.shape}")
    if array.dtype == bool or not np.issubdtype(array.dtype, np.integer):
        raise TypeError(f"{name}: expected integer indices, got dtype {array.dtype} "
                        f"({array[:4].tolist()}{'...' if array.size > 4 else ''})")
    if array.min() < 0 or array.max() >= size:
        raise ValueError(f"{name}: expected indices in [0, {size}), got values in "
                         f"[{array.min()}, {array.max()}]")
    if unique and np.unique(array).size != array.size:
        raise ValueError(f"{name}: expected unique indices, got "
                         f"{array.size - np.unique(array).size} duplicate(s)")
    return array.astype(np.intp)


def float_array(name, value):
    """Return ``value`` as a new float array; raise TypeError if it is not numeric."""
    if value is None or isinstance(value, (str, bytes, dict)):
        raise TypeError(f"{name}: expected an array of numbers, got {type(value).__name__}")
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as error:
        raise TypeError(f"{name}: expected an array of numbers, got {type(value).__name__} "
                        f"({error})") from None
    return array


def vector(name, value, size=None):
    """Return ``value`` as a new finite 1D float array, of length ``size`` if given."""
    array = float_array(name, value)
    if array.ndim != 1 or (size is not None and array.size != size):
        expected = "a 1D array" if size is None else f"shape ({size},)"
        raise ValueError(f"{name}: expected {expected}, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected finite entries, got non-finite ones")
    return array


def state_vector(name, value, size):
    """``value`` as a contiguous float vector of shape (size,), without a copy if it is one.

    The entries are not checked: a kernel reports an inadmissible state
    (a NaN included) with the element and point where it meets it.
    """
    array = np.ascontiguousarray(value, dtype=float)
    if array.shape != (size,):
        raise ValueError(f"{name}: expected a vector of shape ({size},), got shape {array.shape}")
    return array


def vector3(name, value):
    """Return ``value`` as a finite float array of shape (3,)."""
    return vector(name, value, 3)


def direction(name, value):
    """Return ``value`` as a unit 3-vector: a finite, nonzero direction."""
    d = vector3(name, value)
    length = float(np.linalg.norm(d))
    if not length > 0:
        raise ValueError(f"{name}: expected a nonzero direction, got {d.tolist()}")
    return d / length


def instance(name, value, kind, example):
    """Return ``value`` if it is an instance of ``kind``, else raise TypeError (``example`` names it)."""
    if not isinstance(value, kind):
        raise TypeError(f"{name}: expected {example}, got {type(value).__name__}")
    return value


class CheckedFunction:
    """A user's function of time whose every value is checked, naming it in the error.

    ``function(t)`` must return a finite array of ``shape`` or, with
    ``parts``, a tuple of that many (a value and its time derivatives);
    otherwise ValueError says which function, what was expected and what
    came back, instead of letting numpy broadcast a wrong shape.
    """

    def __init__(self, name, function, shape, parts=None):
        if not callable(function):
            raise TypeError(f"{name}: expected a function of t, got {type(function).__name__}")
        self.name, self.function, self.parts = name, function, parts
        self.shape = tuple(int(k) for k in shape)

    def __call__(self, t):
        value = self.function(t)
        if self.parts is None:
            return self._checked(value, "", t)
        if not isinstance(value, (tuple, list)) or len(value) != self.parts:
            raise ValueError(f"{self.name}: expected a function of t returning {self.parts} arrays "
                             f"of shape {self.shape} (the value and its time derivatives), got "
                             f"{type(value).__name__} {value!r} at t = {t!r}")
        return tuple(self._checked(part, f" (part {k})", t) for k, part in enumerate(value))

    def _checked(self, value, part, t):
        try:
            array = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            array = None
        if array is None or array.shape != self.shape or not np.all(np.isfinite(array)):
            got = (f"{type(value).__name__} {value!r}" if array is None else
                   f"shape {array.shape}" + ("" if array.shape != self.shape else
                                              " with non-finite entries"))
            raise ValueError(f"{self.name}: expected a function of t returning a finite array of "
                             f"shape {self.shape}{part}, got {got} at t = {t!r}")
        return array
