"""Run a LAMMPS deck through LAMMPS's Python interface on an mpi4py communicator:

    mpiexec -n 2 python -m floerheo.lammps_mpi -in deck.lmp -log log.lammps -var name value ...

the same command line as the wheel's ``lmp`` (``lammps_run.command(..., driver="mpi4py")``
builds it). Every rank holds a ``lammps.lammps(comm=MPI.COMM_WORLD)`` and reads the deck,
so Python on each rank sees the same LAMMPS state between commands: the place where a
driver can take decisions between chunks of a run (every rank the same, from values
LAMMPS reduces over the ranks). It runs a deck as ``lmp`` would and gives the same results
(tests/test_lammps_run.py). A deck that leaves the string variable ``driver_continue`` naming a
file has more to run with decisions inside its runs: the driver sets the callback of its
``fix window_stats external`` (statistics-driven windows, floerheo/windows.py) and runs that file.

mpi4py is imported first: it loads the MPICH library of the ``mpich`` wheel, which
``liblammps.so`` then finds loaded (the ``lmp`` wrapper puts it on LD_LIBRARY_PATH
instead, too late for a running interpreter). The plugin folders come from the
``lammps.plugins`` entry points, as ``lmp`` finds them.
"""

from __future__ import annotations

import sys


def _deck_and_args(argv: list[str]) -> tuple[str, list[str]]:
    """The deck of ``-in`` and the other LAMMPS command-line arguments."""
    for flag in ("-in", "-i"):
        if flag in argv:
            k = argv.index(flag)
            return argv[k + 1], argv[:k] + argv[k + 2:]
    raise SystemExit("floerheo.lammps_mpi: give the deck with -in FILE")


def _set_window_stats(lmp, comm) -> None:
    """The statistics-driven windows' callback, with the rules the deck was given."""
    import os

    from floerheo import windows

    rules = windows.Rules.from_deck(lmp.extract_variable)
    callback = windows.WindowStats(lmp, comm, os.getcwd(), rules)
    lmp.set_fix_external_callback("window_stats", callback)
    lmp._floerheo_window_stats = callback  # kept alive as long as LAMMPS may call it


def main(argv: list[str] | None = None) -> int:
    deck, args = _deck_and_args(list(sys.argv[1:] if argv is None else argv))
    from mpi4py import MPI

    import lammps.executable  # noqa: F401  (sets LAMMPS_PLUGIN_PATH from the entry points)
    from lammps import lammps

    comm = MPI.COMM_WORLD
    lmp = lammps(cmdargs=args, comm=comm)
    try:
        lmp.file(deck)
        follow_on = lmp.extract_variable("driver_continue") if lmp.has_id("variable", "driver_continue") else None
        if follow_on:
            _set_window_stats(lmp, comm)
            lmp.file(follow_on)
    except Exception as exc:  # a LAMMPS error (logged by LAMMPS), on one rank or all
        print(f"floerheo.lammps_mpi: rank {comm.Get_rank()}: {exc}", file=sys.stderr)
        sys.stderr.flush()
        if comm.Get_size() > 1:
            comm.Abort(1)  # ranks without the error would wait for it forever
        return 1
    finally:
        lmp.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
