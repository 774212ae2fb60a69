"""Weak forms of ANCF and continuum elements (element-agnostic physics).

Every form is a scikit-fem ``BilinearForm``, ``LinearForm`` or ``Functional``
built by a factory from its parameters. The nonlinear state enters as the
assembly keyword ``position`` (the interpolated position field r, so that
grad(position) = F), and the optional keyword ``frame`` (d, d, n_elements,
n_points) holds the local orthonormal frame that local material laws use
(d = 3, or 2 for a planar body with plane-stress laws).
The two-state forms of the energy-conserving integrator also take the field
of the previous state as ``previous``, the Kelvin-Voigt damping forms
(:mod:`.damping`) the velocity field as ``velocity``.
The same forms assemble on an ANCF beam basis and on a scikit-fem Lagrange
solid basis such as ``ElementVector(ElementHex2())``. The cable forms
(:mod:`.cable`) take r' and r'' of the centreline instead of F.
The thin-plate forms (:mod:`.thin_plate`) take r_a and r_ab of the mid-surface;
the Kirchhoff-Love point functions they are built on are in that module.
"""

from .cable import (axial_damping_force, axial_internal_force, axial_strain_energy, axial_tangent,
                    bending_damping_force, bending_internal_force, bending_strain_energy,
                    bending_tangent)
from .damping import damping_force, damping_matrix, damping_tangent, dissipation
from .elasticity import (discrete_gradient_force, discrete_gradient_tangent, internal_force,
                         mechanical_strain, strain_energy, tangent)
from .inertia import mass
from .loads import distributed_force, gravity, point_force, traction
from .materials import (LinearElasticLaw, NeoHookean, enhanced_continuum,
                        planar_enhanced_continuum, plate_enhanced_continuum, st_venant_kirchhoff)
from .strain import green_lagrange
from .thin_plate import thin_plate_energy, thin_plate_force, thin_plate_tangent

__all__ = [
    "LinearElasticLaw", "NeoHookean", "axial_damping_force", "axial_internal_force",
    "axial_strain_energy", "axial_tangent", "bending_damping_force", "bending_internal_force",
    "bending_strain_energy", "bending_tangent", "damping_force", "damping_matrix",
    "damping_tangent", "discrete_gradient_force", "discrete_gradient_tangent", "dissipation",
    "distributed_force", "enhanced_continuum", "gravity", "green_lagrange", "internal_force",
    "mass", "mechanical_strain", "planar_enhanced_continuum", "plate_enhanced_continuum",
    "point_force", "st_venant_kirchhoff",
    "thin_plate_energy", "thin_plate_force", "thin_plate_tangent",
    "strain_energy", "tangent", "traction"
]
