"""Temperature changes of a body: the thermal strain theta = alpha_T dT at a basis' points.

The continuum laws take the mechanical strain E_m = E - theta I
(:func:`ancf_fem.forms.mechanical_strain`: a Green-Lagrange eigenstrain, so
a free body heated by dT stretches by sqrt(1 + 2 alpha_T dT)); the cables
take eps_m = eps - theta of their axial measure (a free cable stretches by
1 + alpha_T dT with the engineering strain, sqrt(1 + 2 alpha_T dT) with the
Green strain). dT is given per body as a number, one number per element, or
a function of the reference position.
"""

import numpy as np

from ...validation import float_array


def temperature_at(change, basis, name="change"):
    """dT at the points of ``basis`` (n_elements, n_points).

    ``change``: a number (uniform), an array (n_elements,) (one value per
    element), or a callable dT(X) of the reference positions X (dim,
    n_elements, n_points) returning values of shape (n_elements, n_points).
    """
    shape = basis.dx.shape
    n_elements = basis.mesh.t.shape[1]
    # the basis' elements (tind, None for all): a point basis holds one element of the mesh
    elements = np.arange(n_elements) if basis.tind is None else basis.tind
    if callable(change):
        X = np.asarray(basis.mapping.F(basis.X, tind=basis.tind))
        values = float_array(f"{name}(X)", change(X))
        if values.shape != shape:
            raise ValueError(f"{name}: expected dT(X) of shape {shape} for X of shape {X.shape}, "
                             f"got shape {values.shape}")
    else:
        values = np.asarray(change, dtype=float)
        if values.shape == (n_elements,):
            values = values[elements, None]
        elif values.shape != ():
            raise ValueError(f"{name}: expected a number, one value per element (shape "
                             f"({n_elements},)) or a function of the reference position, got an "
                             f"array of shape {values.shape}")
        values = np.broadcast_to(values, shape)
    if not np.all(np.isfinite(values)):
        raise ValueError(f"{name}: expected finite temperature changes, got non-finite values")
    return np.array(values)
