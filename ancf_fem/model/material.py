"""Material parameters."""

from dataclasses import dataclass

from ..validation import number_in, positive


@dataclass(frozen=True)
class Material:
    """Isotropic elastic material: Young's modulus ``E``, Poisson ratio ``nu``, density ``rho``."""

    E: float
    nu: float
    rho: float

    def __post_init__(self):
        positive("E", self.E)
        positive("rho", self.rho)
        if number_in("nu", self.nu, -1.0, 0.5) == 0.5:
            raise ValueError(f"nu: expected a finite number in (-1, 0.5), got {self.nu!r}")

    @property
    def shear_modulus(self):
        return self.E / (2 * (1 + self.nu))
