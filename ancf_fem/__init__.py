"""ancf_fem: absolute nodal coordinate formulation finite elements on scikit-fem."""

from .beam import Beam
from .elements import ElementBeamANCF3243
from .geometry import circular_arc, curved_beam, straight_beam
from .mapping import MappingANCF
from .material import Material
from .section import RectangularSection, timoshenko_shear_factor

__all__ = [
    "Beam", "ElementBeamANCF3243", "MappingANCF", "Material", "RectangularSection",
    "circular_arc", "curved_beam", "straight_beam", "timoshenko_shear_factor",
]
