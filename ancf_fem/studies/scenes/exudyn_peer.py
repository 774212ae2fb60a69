"""The peer code Exudyn (the optional extra ``peers``): loading it, its planar cable cantilever.

Exudyn's planar ANCF cable ``ObjectANCFCable2D`` (:data:`PEER_ELEMENT`), with
the same measures as our cables (Exudyn's documentation: axial strain
eps = |r'| - 1, curvature K = e3 . r' x r'' / |r'|^2), in two integration
variants (:data:`PEER_VARIANTS`, name -> ``useReducedOrderIntegration``):
``"default"`` (5 Gauss points for the axial term, 3 for bending) and
``"useReducedOrderIntegration=2"`` (3 Lobatto points axial, 2 Gauss bending).
The default is the rule of the pendulum scene's cable (``axial_rule="gauss5"``,
3 Gauss bending), so there the two codes integrate the same discrete model.

* :func:`load_exudyn`: the ``exudyn`` module or None (not installed), and
  :func:`peer_skipped_row`, the row that says so;
* :func:`build_cantilever`: the clamped cable under a dead tip force in its
  ``SystemContainer`` (the beam of the k = 3 cantilever of
  :mod:`~ancf_fem.studies.scenes.cantilever`, or docs/benchmarks.rst sec. 1's), and
  :func:`static_solve`: ``SolveStatic`` with its defaults
  (:data:`STATIC_SETTINGS`) and the sparse LU.

Exudyn's flexible pendulum is :func:`ancf_fem.studies.peers.build_exudyn_pendulum`.
"""

__all__ = ["PEER_ELEMENT", "PEER_VARIANTS", "STATIC_SETTINGS", "build_cantilever",
           "load_exudyn", "peer_skipped_row", "static_solve"]

PEER_ELEMENT = "ObjectANCFCable2D"
#: Exudyn variants: name -> useReducedOrderIntegration
PEER_VARIANTS = {"default": 0, "useReducedOrderIntegration=2": 2}
STATIC_SETTINGS = ("SolveStatic defaults (numberOfLoadSteps=1, adaptiveStep, full Newton, "
                   "relativeTolerance=1e-8 of the adapted initial residual, "
                   "absoluteTolerance=1e-10), EigenSparse")


def load_exudyn():
    """The ``exudyn`` module, or None if it is not installed (the optional extra ``peers``)."""
    try:
        import exudyn
    except ImportError:
        return None
    return exudyn


def peer_skipped_row():
    return {"peer": "exudyn", "skipped": True,
            "reason": "exudyn is not installed (pip install -e .[peers]); only ancf_fem rows"}


def build_cantilever(exu, n_elements, integration, length, EA, EI, tip_force, mass_per_length):
    """(system container, mbs, tip node) of Exudyn's planar cable cantilever, assembled.

    ``integration`` is ``useReducedOrderIntegration``; the cable runs along +x
    from a clamp at the origin (a ``CoordinateConstraint`` on each of the 4
    coordinates of node 0) and carries the dead force (0, -``tip_force``) at
    its tip.
    """
    from exudyn.beams import GenerateBeamElementsAlongLine
    from exudyn.itemInterface import LoadForceVector, MarkerNodePosition, ObjectANCFCable2D
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    template = ObjectANCFCable2D(massPerLength=mass_per_length, bendingStiffness=EI,
                                 axialStiffness=EA, useReducedOrderIntegration=integration)
    # groundConstraintsStart: a CoordinateConstraint on each of r_x, r_y, r'_x, r'_y of node 0
    cable = GenerateBeamElementsAlongLine(mbs, [0.0, 0.0, 0.0], [length, 0.0, 0.0], n_elements,
                                          template, groundConstraintsStart=[1, 1, 1, 1])
    tip = cable["nodes"][-1]
    marker = mbs.AddMarker(MarkerNodePosition(nodeNumber=tip))
    mbs.AddLoad(LoadForceVector(markerNumber=marker, loadVector=[0.0, -tip_force, 0.0]))
    mbs.Assemble()
    return container, mbs, tip


def static_solve(exu, mbs):
    """Exudyn's static solve with its defaults and the sparse LU; (converged, newton iterations)."""
    settings = exu.SimulationSettings()
    settings.staticSolver.verboseMode = 0
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    settings.solution.file.write = False
    printing = exu.config.printToConsole
    exu.config.printToConsole = False  # its failure message would break the JSON lines
    try:
        converged = bool(exu.SolveStatic(mbs, settings))
    except exu.SolverError:
        converged = False
    finally:
        exu.config.printToConsole = printing
    return converged, int(mbs.sys["staticSolver"].it.newtonStepsCount)
