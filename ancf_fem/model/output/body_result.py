"""What a result says about one body: positions, velocities, strains, stresses and energies at points.

A :class:`BodyResult` holds the absolute coordinates of one body at the
stored states of a static or dynamic result (``result.body(beam)``), so that
no user indexes coordinate blocks: every point quantity is asked by the
body's own point arguments (``s`` and the section point of a beam or cable,
body coordinates ``u`` of a rigid body, a reference position X of a solid).
Positions are S(x_P) e and velocities S(x_P) e' (the position is linear in
the coordinates, :meth:`point_matrix` of each body); strains and stresses are
those of :func:`~ancf_fem.model.output.results.material_point`.
"""

import numpy as np

from .results import point_fields


class BodyResult:
    """One body's states in a result (module docstring).

    ``e`` and ``edot`` are (n_states, n_dofs) (``edot`` None for a static
    result), ``t`` the times (None for a static result) and ``gravity`` the
    system's uniform acceleration. For a static result every quantity is that
    of its one state; for a dynamic one it has a leading axis over the stored
    times.
    """

    def __init__(self, body, e, edot=None, t=None, gravity=(0.0, 0.0, 0.0)):
        self.body, self.t = body, t
        self.e = np.atleast_2d(np.asarray(e, dtype=float))
        self.edot = None if edot is None else np.atleast_2d(np.asarray(edot, dtype=float))
        self._gravity = np.asarray(gravity, dtype=float)
        self._single = t is None

    def _one(self, values):
        values = np.asarray(values)
        return values[0] if self._single else values

    def position(self, *point):
        """Position of the body point (the body's point arguments) at every state."""
        S = self.body.point_matrix(*point)
        return self._one(np.asarray(S @ self.e.T).T)

    def velocity(self, *point):
        """Velocity S(x_P) e' of the body point at every state (dynamic results only)."""
        if self.edot is None:
            raise ValueError("velocity: a static result has no velocities")
        S = self.body.point_matrix(*point)
        return self._one(np.asarray(S @ self.edot.T).T)

    def material_point(self, *point):
        """:func:`~ancf_fem.model.output.results.material_point` at the point, at every state:
        a dict of arrays (strain, stress, cauchy, von_mises; a cable's fibre values)."""
        evaluate = point_fields(self.body, *point)
        states = [evaluate(e) for e in self.e]
        return {name: self._one(np.array([state[name] for state in states]))
                for name in states[0]}

    def strain(self, *point):
        """Green-Lagrange strain at the point (a cable: its fibre's axial strain)."""
        values = self.material_point(*point)
        return values["strain" if "strain" in values else "axial_strain"]

    def stress(self, *point):
        """Second Piola-Kirchhoff stress at the point (a cable: its fibre's axial stress)."""
        return self.material_point(*point)["stress"]

    def cauchy(self, *point):
        """Cauchy stress sigma = F S F^T / det F at the point (not for a cable)."""
        return self.material_point(*point)["cauchy"]

    def von_mises(self, *point):
        """Von Mises stress of the Cauchy stress at the point (a cable: |stress|)."""
        return self.material_point(*point)["von_mises"]

    def energies(self):
        """{"strain", "gravitational" and, with velocities, "kinetic"} of this body at every
        state: U(e), -Q_g . e (zero at e = 0, as the system's) and e'^T M e' / 2."""
        energies = {"strain": self._one([self.body.strain_energy(e) for e in self.e]),
                    "gravitational": self._one(-self.e @ self.body.gravity(self._gravity))}
        if self.edot is not None:
            M = self.body.mass_matrix()
            energies["kinetic"] = 0.5 * np.einsum("ki,ki->k", self.edot, (M @ self.edot.T).T)
        return energies
