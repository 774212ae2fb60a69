"""Material parameters."""

from dataclasses import dataclass

import numpy as np

from ..validation import number_in, positive


@dataclass(frozen=True)
class Material:
    """Isotropic elastic material: Young's modulus ``E``, Poisson ratio ``nu``, density ``rho``.

    ``thermal_expansion`` alpha_T (default 0) scales a body's temperature
    change into its thermal strain (:mod:`ancf_fem.model.loads.thermal`).
    """

    E: float
    nu: float
    rho: float
    thermal_expansion: float = 0.0

    def __post_init__(self):
        positive("E", self.E)
        positive("rho", self.rho)
        number_in("thermal_expansion", self.thermal_expansion, -np.inf)
        if number_in("nu", self.nu, -1.0, 0.5) == 0.5:
            raise ValueError(f"nu: expected a finite number in (-1, 0.5), got {self.nu!r}")

    @property
    def shear_modulus(self):
        return self.E / (2 * (1 + self.nu))
