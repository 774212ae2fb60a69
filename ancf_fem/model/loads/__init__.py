"""Loads and load-like terms: generalized moments, thermal strain, damping."""
