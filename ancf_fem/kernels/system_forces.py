"""The internal force and tangent of a whole system of compiled bodies, callable from compiled code.

The compiled time loop (:mod:`ancf_fem.kernels.time_loop`) evaluates the
bodies of a system through one function: :func:`system_forces` calls the
cable kernels (:mod:`ancf_fem.kernels.cable`) on every planar and every 3D
cable and the continuum kernel (:mod:`ancf_fem.kernels.continuum`) on every
elastic term of every batch of continuum bodies (beams, solids), all adding
into one force vector ``f`` and the CSR values ``data`` of the system's
block-diagonal pattern (row starts ``indptr``). The bodies come as three
numba typed lists of argument tuples, one per family (a list, not a tuple,
so that the number of bodies is not part of the type: every system
compiles to the same machine code):

* a cable: (dofs, offsets, axial_rates, axial_dx, eps0, theta, EA, green,
  bending_rates, bending_dx, kappa0, EI, power) of
  :meth:`ancf_fem.model.assembly.cable.CableAssembler.force_arguments`, its
  ``dofs`` numbered in the system's coordinates;
* an elastic term: (dofs, offsets, dN, W, powers, lengths, x0, local, theta,
  kind, params) of
  :meth:`ancf_fem.model.assembly.continuum.ContinuumAssembler.term_arguments`.

:func:`system_damping` does the same for the Kelvin-Voigt components
(:class:`~ancf_fem.model.loads.damping.KelvinVoigt`), from two more lists:

* a damped planar cable: (dofs, offsets, axial_rates, axial_dx, EA, green,
  bending_rates, bending_dx, EI, power, alpha);
* a damped elastic term: (dofs, offsets, dN, W, powers, lengths, x0, local,
  D, alpha), D the law's Voigt matrix.
"""

from numba import njit
from numba.typed import List

from .cable import ADMISSIBLE, planar_cable_damping, planar_cable_forces, spatial_cable_forces
from .continuum import (DISCRETE_GRADIENT, FORCE, FORCE_AND_TANGENT, damping_forces,
                        internal_forces)

#: The family codes of the status ``info[3]``.
PLANAR_CABLE, SPATIAL_CABLE, CONTINUUM, DAMPED_CABLE = 0, 1, 2, 3


@njit(cache=True, error_model="numpy")
def _add_cables(tangent, family, cables, indptr, e, f, data, info):
    """The force (and tangent) of every cable of ``cables``, of the ``family`` PLANAR_CABLE or
    SPATIAL_CABLE; False (with ``info``) at the first inadmissible point."""
    for k in range(len(cables)):
        c = cables[k]
        if family == PLANAR_CABLE:
            _, term, element, point, aa = planar_cable_forces(tangent, e, c[0], indptr, *c[1:],
                                                              f, data)
        else:
            _, term, element, point, aa = spatial_cable_forces(tangent, e, c[0], indptr, *c[1:],
                                                               f, data)
        if term != ADMISSIBLE:
            info[0], info[1], info[2], info[3], info[4] = aa, element, point, family, k
            return False
    return True


@njit(cache=True, error_model="numpy")
def system_forces(tangent, planar, spatial, continua, indptr, e, f, data, info, previous):
    """Add the internal force (and, if ``tangent``, the tangent values) of every body into f, data.

    With coordinates ``previous`` e_n (not empty) the continuum terms give
    the discrete gradient f(e_n, e) and its tangent instead (the
    energy-conserving scheme; the caller makes sure there are no cables).

    Returns True for an admissible state. Else False with ``info`` (5,) =
    (the offending value: |r'|^2 of a cable or det F of a continuum term,
    element, point, family code, entry number in its family); ``f`` and
    ``data`` are then partly written.
    """
    if not (_add_cables(tangent, PLANAR_CABLE, planar, indptr, e, f, data, info)
            and _add_cables(tangent, SPATIAL_CABLE, spatial, indptr, e, f, data, info)):
        return False
    discrete = previous.size > 0
    mode = DISCRETE_GRADIENT if discrete else (FORCE_AND_TANGENT if tangent else FORCE)
    for k in range(len(continua)):
        c = continua[k]
        internal_forces(mode, e, previous if discrete else e, c[0], indptr, *c[1:], f, data, info)
        if info[1] >= 0:
            info[3], info[4] = CONTINUUM, k
            return False
    return True


@njit(cache=True, error_model="numpy")
def system_damping(tangent, cables, terms, indptr, e, edot, f, data_K, data_C, info):
    """Add the Kelvin-Voigt force f_d(e, e') of every damped body into f and, if ``tangent``, its
    Jacobians d f_d / d e and d f_d / d e' into the CSR values data_K and data_C.

    Returns True, or False with ``info`` as :func:`system_forces` at a
    collapsed point of a cable.
    """
    for k in range(len(cables)):
        c = cables[k]
        term, element, point, aa = planar_cable_damping(tangent, e, edot, c[0], indptr, *c[1:],
                                                        f, data_K, data_C)
        if term != ADMISSIBLE:
            info[0], info[1], info[2], info[3], info[4] = aa, element, point, DAMPED_CABLE, k
            return False
    for k in range(len(terms)):
        c = terms[k]
        damping_forces(tangent, c[9], e, edot, c[0], indptr, *c[1:9], f, data_K, data_C)
    return True


@njit(cache=True)
def typed_list(entries, keep):
    """A typed list of the argument tuples ``entries`` (a tuple of one type), or, if not ``keep``,
    an empty list of their type: one compiled call instead of one dispatch per entry (0.34 ms
    for a cable's lists from Python, measured)."""
    items = List()
    for entry in entries:
        items.append(entry)
    if not keep:
        while len(items):
            items.pop()
    return items
