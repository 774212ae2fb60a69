"""Local point arrays of the ANCF elements: rows (xi, x2, x3) of a beam, (xi, x2) of a planar beam,
(xi1, xi2, x3) of a plate, (xi1, xi2, xi3) of a brick."""

import numpy as np


def local_points(X, rows=3, base=1):
    """Return local points with ``rows`` rows: (xi, x2, x3) (3, default) or (xi, x2) (2).

    scikit-fem builds some point sets (DOF locations, probes) with the
    reference dimension ``base`` only (1 for a line, the beams' xi; 2 for a
    plate's (xi1, xi2)): those points lie on the centreline or mid-surface,
    so the physical coordinates after them are padded with zeros.
    """
    X = np.asarray(X, dtype=float)
    if X.shape[0] == rows:
        return X
    if X.shape[0] == base:
        return np.concatenate([X, np.zeros((rows - base,) + X.shape[1:])])
    raise ValueError(f"local points must have {base} or {rows} rows, got an array of shape "
                     f"{X.shape}")
