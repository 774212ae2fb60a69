"""Beam cross-sections: geometry, section properties and transverse quadrature rules."""
