"""The bodies: ANCF beams and cables, rigid bodies (ANCF reference nodes) and Lagrange solids."""
