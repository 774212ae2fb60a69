"""Local point arrays of the ANCF beam: rows (xi, x2, x3)."""

import numpy as np


def local_points(X):
    """Return local points with three rows (xi, x2, x3).

    scikit-fem builds some point sets (DOF locations, probes) with the
    reference dimension only, i.e. a single row xi: those points lie on the
    centreline, so x2 = x3 = 0 is padded.
    """
    X = np.asarray(X, dtype=float)
    if X.shape[0] == 3:
        return X
    if X.shape[0] == 1:
        return np.concatenate([X, np.zeros((2,) + X.shape[1:])])
    raise ValueError("local points must have 1 (xi) or 3 (xi, x2, x3) rows, "
                     f"got an array of shape {X.shape}")
