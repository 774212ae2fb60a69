"""Solvers that see a model only through callbacks: static Newton, time integrators."""
