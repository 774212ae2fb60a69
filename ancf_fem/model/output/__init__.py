"""What a run gives back: strains and stresses at points, VTU export, time series, mode shapes."""
