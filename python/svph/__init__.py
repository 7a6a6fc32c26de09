"""Python interface to svph, the PETSc-based particle hydrodynamics solver (SVPH and SPH).

The module is a thin layer over the public C API of ``libsvph.so`` (``src/include/svph.h``):
PETSc is initialised and driven through :mod:`petsc4py`, the solver itself is called through
:mod:`ctypes`. Importing the module

* initialises PETSc with ``sys.argv`` (``petsc4py.init``), unless :mod:`petsc4py.PETSc` has already
  been imported, in which case the existing initialisation is used;
* switches PETSc's default logging on (``PETSc.Log.begin()``), so the timings of the run report are
  filled in;
* loads ``libsvph.so`` from ``$SVPH_BUILD_DIR``, or else from ``<repo>/build``, with
  ``RTLD_GLOBAL``.

A typical use::

    import svph

    with svph.Solver({"svph_problem_type": "noh", "svph_problem_n": 100}) as solver:
        solver.solve()
        report = solver.report()
        rho = solver.field("rho")

or, from an options file as used by the ``svph`` executable::

    report = svph.run("options/sod-1d.opts", svph_method_type="sph")

N ranks
-------
Under ``mpiexec -n N /usr/bin/python3 script.py`` every rank runs the script; a :class:`Solver` (on
``PETSC_COMM_WORLD`` by default, or ``comm=MPI.COMM_WORLD``, a sub-communicator, a petsc4py
``Comm``) spans the ranks of its communicator and each rank owns a part of the particles::

    from mpi4py import MPI
    with svph.Solver(options, comm=MPI.COMM_WORLD) as s:
        s.solve()
        rho_local = s.field("rho")               # this rank's particles
        rho = s.field("rho", gather=True)        # every particle, ordered by id, on every rank
        report = s.report()                      # the same dict on every rank

Methods marked *collective* must be called by every rank of the solver's communicator, in the same
order. An error in a collective method on some ranks is raised on every rank: the failing ranks
raise their own exception, the others an :class:`Error` with the message of the lowest failing
rank (:attr:`Error.rank`, :attr:`Error.ranks`). If the other ranks cannot reach that agreement
(a rank failed inside the C code while the others wait in a collective call that needs it, e.g. a
particle leaving the domain during :meth:`Solver.solve`), the failing rank prints its error and
calls ``MPI_Abort`` after :data:`MPI_ERROR_TIMEOUT` seconds (``$SVPH_MPI_ERROR_TIMEOUT``, default
30): the job ends as the ``svph`` executable's does, never hangs. See docs/parallel.md.

Errors
------
Every C function returns a ``PetscErrorCode``; a nonzero code raises :class:`Error`, carrying the
code and the message of the ``SETERRQ``/``PetscCheck`` that failed; a run that stops (time-step
collapse, stall, rejected states) raises its subclass :class:`DivergedError`, which also carries the
time, step and particle. With the error handler that
:mod:`petsc4py` installs nothing is printed and nothing aborts: the C function just returns the
code (with PETSc's ``traceback`` handler, e.g. after ``PETSc.Sys.pushErrorHandler("traceback")``,
the traceback is also printed on stderr; ``-on_error_abort`` makes every error fatal).

Modules
-------
:mod:`svph.capi` (PETSc's initialisation, ``libsvph.so`` and the prototypes of every C function called,
:class:`Error`), :mod:`svph.options` (options dicts and files), :mod:`svph.comm` (communicators, the
error agreement on N ranks), :mod:`svph.kernels` (registries, kernels), :mod:`svph.solver`
(:class:`Solver`, :func:`run`), :mod:`svph.domain` (:class:`Domain`), :mod:`svph.tessellation`
(:func:`voronoi2d`, :func:`voronoi3d`), :mod:`svph.runner` (runs of the executable) and :mod:`svph.study` (convergence and
cost studies: ``python -m svph.study``). The public names are re-exported here.
"""

from .capi import PETSc, PetscBool, PetscInt, PetscReal, MPI_Comm, Error, DivergedError, lib, _call  # noqa: F401
from .comm import MPI_ERROR_TIMEOUT
from .options import flatten_options, parse_options_file
from .kernels import Kernel, kernel, registered
from .domain import BOUNDARY_TYPES, REGIONS, Domain
from .solver import Solver, field_names, run
from .tessellation import voronoi2d, voronoi3d

__all__ = ["Error", "DivergedError", "Solver", "Kernel", "kernel", "registered", "run", "parse_options_file", "field_names",
           "flatten_options", "lib", "PETSc", "MPI_ERROR_TIMEOUT", "Domain", "BOUNDARY_TYPES", "REGIONS", "voronoi2d", "voronoi3d",
           "PetscInt", "PetscReal", "PetscBool", "MPI_Comm"]
