"""ANCF elements as scikit-fem element classes, one class per file."""

from .beam_ancf_2232 import ElementBeamANCF2232
from .beam_ancf_3243 import ElementBeamANCF3243
from .beam_ancf_3333 import ElementBeamANCF3333
from .brick_ancf_3843 import ElementBrickANCF3843
from .cable_ancf_2222 import ElementCableANCF2222
from .cable_ancf_3223 import ElementCableANCF3223
from .hermite_cubic import ElementLineHermiteCubic, cable_coordinates, cable_quadrature
from .plate_ancf_3433 import ElementPlateANCF3433
from .plate_ancf_3443 import ElementPlateANCF3443
from .shell_ancf_3423 import ElementShellANCF3423

__all__ = ["ElementBeamANCF2232", "ElementBeamANCF3243", "ElementBeamANCF3333", "ElementCableANCF2222", "ElementCableANCF3223",
           "ElementLineHermiteCubic", "cable_coordinates", "cable_quadrature",
           "ElementPlateANCF3433", "ElementPlateANCF3443", "ElementShellANCF3423",
           "ElementBrickANCF3843"]
