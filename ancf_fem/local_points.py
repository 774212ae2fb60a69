"""Local point arrays of the ANCF beams: rows (xi, x2, x3), or (xi, x2) for a planar beam."""

import numpy as np


def local_points(X, rows=3):
    """Return local points with ``rows`` rows: (xi, x2, x3) (3, default) or (xi, x2) (2).

    scikit-fem builds some point sets (DOF locations, probes) with the
    reference dimension only, i.e. a single row xi: those points lie on the
    centreline, so the section coordinates are padded with zeros.
    """
    X = np.asarray(X, dtype=float)
    if X.shape[0] == rows:
        return X
    if X.shape[0] == 1:
        return np.concatenate([X, np.zeros((rows - 1,) + X.shape[1:])])
    names = "(xi, x2, x3)" if rows == 3 else "(xi, x2)"
    raise ValueError(f"local points must have 1 (xi) or {rows} {names} rows, "
                     f"got an array of shape {X.shape}")
