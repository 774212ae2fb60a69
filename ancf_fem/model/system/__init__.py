"""The multibody system: bodies in global coordinates, joints and supports, the reduced system the solvers see, inverse dynamics."""
