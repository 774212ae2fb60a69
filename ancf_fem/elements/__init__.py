"""ANCF elements as scikit-fem element classes, one class per file."""

from .beam_ancf_3243 import ElementBeamANCF3243

__all__ = ["ElementBeamANCF3243"]
