"""The MALE UAV modelled in JSBSim, its Python wrapper, trim and performance model."""
