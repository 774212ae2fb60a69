"""The model side of the kernels: stock scikit-fem assembly (the reference) and the tables and calls of the compiled kernels."""
