"""Mode shapes of a reduced system in body coordinates, and their VTU export.

A :class:`~ancf_fem.solvers.modal.ModalResult` of
:func:`~ancf_fem.solvers.modal.modal_analysis` holds M-orthonormal modes phi
in the independent coordinates q of a
:class:`~ancf_fem.model.system.reduced_system.ReducedSystem`; the map e = T q + g(t)
takes them to the absolute coordinates of every body,
de = e(q + a phi, t) - e(q, t) = a T phi, zero on the eliminated (clamped,
jointed) coordinates. :func:`write_modes` draws each mode on top of the state
with the drawings of :mod:`ancf_fem.model.output.vtu`. This lives in the model layer
because the solvers see no bodies (DESIGN.md, layers).
"""

from pathlib import Path

import meshio
import numpy as np

from ...validation import number_in, positive_int, real
from .vtu import DRAWABLE, deformed_mesh, volume_mesh

__all__ = ["mode_coordinates", "write_modes"]


def mode_coordinates(reduced, result, index, amplitude=1.0):
    """Full coordinates of mode ``index`` at ``amplitude``: de = e(q + a phi, t) - e(q, t).

    ``reduced`` is the :class:`~ancf_fem.model.system.reduced_system.ReducedSystem`
    that ``result`` was computed on; de has the system's n_coordinates (its
    body blocks by ``reduced.system.block(body)``). With the linear map
    e = T q + g(t) it is a T phi to round-off, zero on every eliminated coordinate.
    """
    phi = _mode(reduced, result, index)
    a = number_in("amplitude", real("amplitude", amplitude), -np.inf)
    return reduced.coordinates(result.q + a * phi, result.t) - reduced.coordinates(result.q,
                                                                                 result.t)


def write_modes(reduced, result, folder, modes=None, fraction=0.1, name="mode",
                n_subdivisions=4):
    """Write each mode as VTU files, one per mode and drawable body: the state plus the scaled mode.

    Each mode is drawn at e(q, t) + a de_i (:func:`mode_coordinates`, one
    amplitude a for all bodies of the system) with a such that the largest
    displacement of the drawn points from the state is ``fraction`` times
    the size of the drawn system (the diagonal of the bounding box of its
    points at the state). The drawings of beams and solids are linear in e,
    so that holds exactly; a cable draws its section on the unit tangent,
    and there it holds to first order in ``fraction``. Bodies that
    :func:`~ancf_fem.model.output.vtu.write_vtu` cannot draw (rigid bodies) are
    skipped. Point data: ``displacement`` (from the reference e0, as
    ``write_vtu``) and ``mode`` (from the state e(q, t)).

    ``modes`` are mode indices (default all of ``result``); files are
    ``folder/{name}_{i:03d}_body{k}.vtu``. Returns a list of
    ``(mode index, frequency [Hz], body index, path)``.
    """
    _check(reduced, result)
    fraction = number_in("fraction", fraction, 0.0)
    n_subdivisions = positive_int("n_subdivisions", n_subdivisions)
    indices = range(result.mode_shapes.shape[1]) if modes is None else modes
    system = reduced.system
    drawn = [(k, body) for k, body in enumerate(system.bodies) if isinstance(body, DRAWABLE)]
    if not drawn:
        raise ValueError("reduced: expected a system with a body that write_vtu draws (a Beam, "
                         "PlanarBeam, Cable or SolidBody), got none")
    e = reduced.coordinates(result.q, result.t)
    state = {k: volume_mesh(body, e[system.block(body)], n_subdivisions)[0] for k, body in drawn}
    points = np.vstack(list(state.values()))
    size = float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for i in indices:
        de = mode_coordinates(reduced, result, i)
        # Drawn displacement per unit amplitude, from a probe small against the system.
        probe = 1e-4 * size / max(np.abs(de).max(), np.finfo(float).tiny)
        unit = max(np.linalg.norm(volume_mesh(body, e[system.block(body)]
                                              + probe * de[system.block(body)],
                                              n_subdivisions)[0] - state[k], axis=1).max()
                   for k, body in drawn) / probe
        if unit == 0.0:
            raise ValueError(f"modes: expected modes that move a drawn body, got mode {i}, which "
                             "moves none")
        amplitude = fraction * size / unit
        for k, body in drawn:
            block = system.block(body)
            mesh = deformed_mesh(body, e[block] + amplitude * de[block], n_subdivisions)
            mesh.point_data["mode"] = mesh.points - state[k]
            path = folder / f"{name}_{int(i):03d}_body{k}.vtu"
            meshio.write(path, mesh)
            written.append((int(i), float(result.frequencies[i]), k, path))
    return written



def _check(reduced, result):
    """Raise unless ``result`` is a modal result computed on a reduced system like ``reduced``."""
    for name in ("q", "t", "mode_shapes", "frequencies"):
        if not hasattr(result, name):
            raise TypeError(f"result: expected a ModalResult of modal_analysis (with {name}), got "
                            f"{type(result).__name__}")
    for name in ("coordinates", "system", "n_coordinates"):
        if not hasattr(reduced, name):
            raise TypeError(f"reduced: expected a ReducedSystem with {name}, got "
                            f"{type(reduced).__name__}")
    if reduced.n_coordinates != result.q.size:
        raise ValueError(f"reduced: expected the system of the result, with {result.q.size} "
                         f"coordinates, got one with {reduced.n_coordinates}")


def _mode(reduced, result, index):
    """Column ``index`` of ``result.mode_shapes``, after checking ``reduced`` and ``index``."""
    _check(reduced, result)
    count = result.mode_shapes.shape[1]
    if isinstance(index, (bool, np.bool_)) or not isinstance(index, (int, np.integer)) \
            or not 0 <= index < count:
        raise ValueError(f"index: expected a mode index in [0, {count}), got {index!r}")
    return result.mode_shapes[:, index]
