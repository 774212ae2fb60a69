"""ancf_fem: absolute nodal coordinate formulation finite elements on scikit-fem."""

from .elements import (ElementBeamANCF2232, ElementBeamANCF3243, ElementBrickANCF3843,
                       ElementCableANCF2222, ElementCableANCF3223, ElementPlateANCF3433,
                       ElementPlateANCF3443, ElementShellANCF3423)
from .mapping import MappingANCF
from .model.bodies.beam import Beam
from .model.bodies.cable import Cable
from .model.bodies.plate_brick import Brick, Plate
from .model.bodies.shell import Shell, shell_coordinates
from .model.bodies.thin_plate import ThinPlate, thin_plate_coordinates
from .model.geometry import (circular_arc, curved_beam, curved_planar_beam, flat_coordinates,
                             nodal_coordinates, straight_beam, straight_planar_beam)
from .model.material import Material
from .model.bodies.planar_beam import PlanarBeam
from .model.bodies.rigid_body import RigidBody
from .model.surfaces import cylinder, hemisphere, sphere, surface_coordinates
from .model.sections.circle import CircularSection, EllipticalSection, HollowCircularSection
from .model.sections.mesh_section import MeshSection
from .model.sections.polygon import PolygonSection
from .model.sections.rectangle import PlanarSection, RectangularSection, timoshenko_shear_factor
from .model.bodies.solid import SolidBody
from .model.system.initial_conditions import rigid_motion_velocities
from .model.system.system import System

__all__ = [
    "Beam", "Brick", "Cable", "CircularSection", "ElementBeamANCF2232", "ElementBeamANCF3243",
    "ElementBrickANCF3843", "ElementCableANCF2222", "ElementCableANCF3223",
    "ElementPlateANCF3433", "ElementPlateANCF3443", "ElementShellANCF3423", "EllipticalSection",
    "HollowCircularSection", "MappingANCF", "Material", "MeshSection", "PlanarBeam",
    "PlanarSection", "Plate", "PolygonSection", "RectangularSection", "RigidBody", "Shell",
    "SolidBody", "System", "ThinPlate", "circular_arc", "curved_beam",
    "curved_planar_beam", "cylinder", "flat_coordinates", "hemisphere", "nodal_coordinates",
    "rigid_motion_velocities", "sphere", "straight_beam", "straight_planar_beam",
    "shell_coordinates", "surface_coordinates", "thin_plate_coordinates", "timoshenko_shear_factor",
]
