"""The plate and shell elements of the studies by their digit codes: one body builder for all.

The benchmarks (strip, cylindrical shells, hemisphere) name an element by its
code and build it from the 3443's reference coordinates of the surface
(:mod:`ancf_fem.model.surfaces`, :func:`~ancf_fem.model.geometry.flat_coordinates`),
taken down to the element's nodal vectors.
"""

from ..model.bodies.plate_brick import Plate
from ..model.bodies.shell import Shell, shell_coordinates
from ..model.bodies.thin_plate import ThinPlate, thin_plate_coordinates

#: The elements: the thin plate 3433, the plate 3443, the shell 3423.
ELEMENTS = ("3433", "3443", "3423")


def surface_body(element, mesh, e0, thickness, material, **options):
    """The body of ``element`` on ``mesh``: "3433" a ThinPlate, "3443" a Plate, "3423" a Shell.

    ``e0`` the 3443's coordinates of the surface, ``options`` the body's (a
    Plate's ``thickness_strain``, a Shell's ``strains``).
    """
    if element not in ELEMENTS:
        raise ValueError(f"element: expected one of {ELEMENTS}, got {element!r}")
    if element == "3433":
        return ThinPlate(mesh, thin_plate_coordinates(e0), thickness, material, **options)
    if element == "3423":
        return Shell(mesh, shell_coordinates(e0), thickness, material, **options)
    return Plate(mesh, e0, thickness, material, **options)
