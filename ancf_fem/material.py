"""Material parameters."""

from dataclasses import dataclass

from .validation import positive


@dataclass(frozen=True)
class Material:
    """Isotropic elastic material: Young's modulus ``E``, Poisson ratio ``nu``, density ``rho``."""

    E: float
    nu: float
    rho: float

    def __post_init__(self):
        positive("E", self.E)
        positive("rho", self.rho)
        if not (isinstance(self.nu, (int, float)) and -1 < self.nu < 0.5):
            raise ValueError(f"nu: expected a number in (-1, 0.5), got {self.nu!r}")

    @property
    def shear_modulus(self):
        return self.E / (2 * (1 + self.nu))
