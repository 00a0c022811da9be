"""floerheo: rheology of sea-ice floes from discrete-element simulations on LAMMPS.

Stages, one module each, data flowing one way:
config -> fsd -> packing -> lammps_run (decks in inputs/) -> stress/reduce -> fit -> figures.
"""

__version__ = "0.1.0"
