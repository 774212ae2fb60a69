"""Convergence and work-precision studies: the harness, the cases and the report."""
