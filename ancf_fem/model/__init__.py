"""Models: bodies (ANCF beams, ...), their reference geometry, sections, materials, supports."""
