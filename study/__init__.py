"""Population studies of the ActiveArm FMU on Dask (study/README.md)."""
