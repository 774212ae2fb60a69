"""Solvers that see a model only through callbacks: static Newton, time integrators, eigenproblems."""

from .buckling import BucklingResult, linear_buckling
from .dynamics_result import Checkpoint, DynamicsResult
from .energy_conserving import EnergyConserving
from .explicit import integrate_explicit
from .implicit import integrate
from .modal import ModalResult, modal_analysis
from .scheme import Scheme
from .static import solve_static

__all__ = ["BucklingResult", "Checkpoint", "DynamicsResult", "EnergyConserving", "ModalResult",
           "Scheme", "integrate", "integrate_explicit", "linear_buckling", "modal_analysis",
           "solve_static"]
