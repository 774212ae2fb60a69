"""Linear stress-strain laws S = D : E (St. Venant-Kirchhoff type).

A law holds a 6 x 6 Voigt matrix D, order (11, 22, 33, 23, 13, 12) with
engineering shear strains, and acts either in the material frame of the
basis (``local=False``) or in a local orthonormal frame Q supplied by the
assembly keyword ``frame`` (``local=True``): E_loc = Q^T E Q,
S = Q (D E_loc) Q^T.
"""

from dataclasses import dataclass

import numpy as np

from .strain import from_voigt, to_voigt

#: Voigt rows of the transverse strains E22, E33, 2 E23 of a beam (local frame).
TRANSVERSE = (1, 2, 3)


def isotropic_voigt(E, nu):
    """Voigt matrix of the isotropic St. Venant-Kirchhoff law (lambda, mu)."""
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    D = np.zeros((6, 6))
    D[:3, :3] = lam
    D[:3, :3] += 2 * mu * np.eye(3)
    D[3:, 3:] = mu * np.eye(3)
    return D


@dataclass(frozen=True)
class LinearElasticLaw:
    """S = D E in the material frame, or in a local frame if ``local``."""

    voigt: np.ndarray
    local: bool = False

    def stress(self, E, frame=None):
        """Second Piola-Kirchhoff stress of the Green-Lagrange strain E (3, 3, ...)."""
        if not self.local:
            return from_voigt(np.tensordot(self.voigt, to_voigt(E), axes=1))
        if frame is None:
            raise ValueError("frame: a local law needs the assembly keyword "
                             "'frame' (3, 3, n_elements, n_points), got None")
        Q = np.asarray(frame)
        E_local = np.einsum('ai...,ab...,bj...->ij...', Q, E, Q)
        S_local = from_voigt(np.tensordot(self.voigt, to_voigt(E_local), axes=1))
        return np.einsum('ia...,ab...,jb...->ij...', Q, S_local, Q)

    def split(self, rows):
        """``(rest, block)``: ``block`` keeps D[rows][:, rows], ``rest`` = D - block.

        Used to integrate a group of strains with its own rule (see
        :data:`TRANSVERSE`). Both parts act in the local frame, so the law
        must be local, and the rows must be decoupled from the other strains
        so that each part stays positive semi-definite.
        """
        if not self.local:
            raise ValueError("split: the strain rows refer to the local frame, "
                             "expected a law with local=True, got local=False")
        others = [k for k in range(6) if k not in rows]
        if np.any(self.voigt[np.ix_(rows, others)] != 0):
            raise ValueError(
                f"split: D couples the strain rows {tuple(rows)} to the others (e.g. an SVK "
                "law with nu != 0); integrated with different rules the coupled parts can "
                "make the tangent indefinite: use a decoupled law (ECM, or nu = 0)")
        index = np.ix_(rows, rows)
        block = np.zeros_like(self.voigt)
        block[index] = self.voigt[index]
        return (LinearElasticLaw(self.voigt - block, local=True),
                LinearElasticLaw(block, local=True))

    def energy_density(self, E, frame=None):
        """Strain energy density E : D : E / 2."""
        return 0.5 * np.einsum('ij...,ij...->...', self.stress(E, frame), E)


def st_venant_kirchhoff(E, nu, local=False):
    """Isotropic St. Venant-Kirchhoff law S = lambda tr(E) I + 2 mu E.

    Isotropy makes the result frame-independent; ``local=True`` only
    matters when the law is :meth:`~LinearElasticLaw.split`.
    """
    return LinearElasticLaw(isotropic_voigt(E, nu), local=local)


def enhanced_continuum(E, nu, k2=1.0, k3=1.0):
    """Locking-relieved split of the SVK law (Nachbagauer, Gruber, Gerstmayr 2013).

    Returns ``(full, centre)``, both in the local beam frame (axis 1 along
    the beam): ``full`` = diag(E, E, E, G, k2 G, k3 G), integrated over the
    whole cross-section (k2, k3 are Timoshenko shear factors of the 13 and
    12 shear strains: shear in the plane of x1 and x3 / x2), and ``centre``
    = (normal block of the isotropic D) - diag(E, E, E), integrated at the
    section centre only. For uniform strain their sum is the isotropic law.
    """
    G = E / (2 * (1 + nu))
    full = np.diag([E, E, E, G, k2 * G, k3 * G])
    centre = np.zeros((6, 6))
    centre[:3, :3] = isotropic_voigt(E, nu)[:3, :3] - E * np.eye(3)
    return LinearElasticLaw(full, local=True), LinearElasticLaw(centre, local=True)
