"""floerheo: rheology of sea-ice floes from discrete-element simulations on LAMMPS.

Stages, one module each, data flowing one way:
config (+ fidelity) -> fsd -> packing -> prepare (inputs/prepare.lmp)
-> shear (wall-driven, inputs/shear_wall.lmp) | lees_edwards (inputs/shear_lees_edwards.lmp)
-> reduce (stress, blocking) -> fit (rheologies) -> figures.
``stages`` has one function per workflow stage; ``lammps_run`` runs every deck.
"""

__version__ = "0.1.0"
