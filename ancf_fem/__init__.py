"""ancf_fem: absolute nodal coordinate formulation finite elements on scikit-fem."""

from .elements import ElementBeamANCF3243
from .mapping import MappingANCF
from .model.beam import Beam
from .model.geometry import circular_arc, curved_beam, straight_beam
from .model.material import Material
from .model.rigid_body import RigidBody
from .model.section import RectangularSection, timoshenko_shear_factor
from .model.solid import SolidBody
from .model.system import System

__all__ = [
    "Beam", "ElementBeamANCF3243", "MappingANCF", "Material", "RectangularSection", "RigidBody",
    "SolidBody", "System", "circular_arc", "curved_beam", "straight_beam",
    "timoshenko_shear_factor",
]
