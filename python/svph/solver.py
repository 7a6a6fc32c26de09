"""The solver: :class:`Solver` (a scene set up from PETSc options, solved, its particles, Voronoi dual
and report at hand, on one or N ranks), :func:`run` and :func:`field_names`."""

import ctypes
import json
import math
import os
import sys

import numpy as np

from .capi import (DivergedError, Error, PETSc, PetscBool, PetscInt, PetscReal, _Handle, _IntDtype, _PyPetscComm_Get, _PyPetscDM_New,
                   _PyPetscTS_New, _PyPetscVec_New, _RealDtype, _call, _copy, _flush_c_stdout, _pInt, _pReal, _vp)
from .comm import _Agreement, _petsc_comm
from .domain import Domain
from .options import flatten_options, parse_options_file


class Solver(_Handle):
    """An svph solver: a scene (problem) set up from PETSc options, ready to :meth:`solve`.

    :arg options: a (nested) dict of PETSc options without the leading dash, e.g.
        ``{"svph_problem_type": "noh", "svph_problem_n": 100, "svph_xsvph": True}``; see
        :func:`flatten_options` for the conversion. Options already in the PETSc options database
        (in particular everything given on the command line) win: they are not overwritten.
    :kwarg prefix: an options prefix for this solver: the options of ``options`` are inserted as
        ``-<prefix><name>`` and the solver (and its TS) read their options with that prefix, so
        that command-line options for another solver do not apply.
    :kwarg comm: the communicator: an mpi4py one (``MPI.COMM_WORLD``, a ``Split`` of it, ...) or a
        petsc4py ``Comm``; default ``PETSc.COMM_WORLD``. The solver's particles are partitioned over
        its ranks; a one-rank communicator (``MPI.COMM_SELF``, a singleton ``Split``) is an
        independent one-rank solver.
    :kwarg particles: a custom scene: a dict of numpy arrays ``x`` (n, dim), ``m``, ``rho``, ``eps``
        (n) and optionally ``v`` (n, dim; default at rest) and ``mat`` (n; default 0) that replace the
        chosen problem's particles; the problem still sets the domain, the boundaries and its defaults
        (e.g. ``svph_problem_type: points`` with ``svph_points_bc: periodic`` for a periodic box). Every
        rank passes the same arrays. The set-up refuses, naming the particle (its row, which becomes its
        id), a NaN or infinite entry, m <= 0, rho <= 0, eps < 0, a point outside the domain and two
        particles at one position. The report then has no errors against an exact solution.
    :raises Error: if the options are invalid or the set-up fails (on every rank, see below).

    The constructor (collective) calls ``SVPHCreate``, ``SVPHSetFromOptions`` and ``SVPHSetUp``
    (which builds and partitions the particles and the first tessellation), then removes the options
    it inserted from the database again (everything is read by then), so a second :class:`Solver`
    with other options is not polluted.

    On N ranks (``mpiexec -n N /usr/bin/python3 script.py``): the constructor, :meth:`solve`,
    :meth:`view`, :meth:`report_view`, :meth:`interpolate` and the ``gather`` /
    ``total`` forms of :meth:`field`, :meth:`cell_geometry` and :meth:`tessellation_stats` are
    *collective*: every rank of ``comm`` calls them, in the same order. An error in one of them on
    any rank is raised on every rank (:class:`Error` with :attr:`Error.ranks`), unless a rank failed
    inside the C code while the others wait for it in a collective call (then that rank aborts the
    job after :data:`MPI_ERROR_TIMEOUT` s). The other methods are local: :meth:`field`,
    :meth:`faces`, :meth:`cell_geometry`, :meth:`cell_polygons`, :meth:`cell_polyhedra`,
    :meth:`geometry`, :attr:`tessellation` and :meth:`tessellation_stats` give this rank's particles
    and cells; :attr:`n_global` and :meth:`report` are the same on every rank.

    The solver owns C memory: use it as a context manager or call :meth:`destroy`. The PETSc
    objects returned by :attr:`ts`, :attr:`swarm` and :attr:`tessellation` hold their own PETSc
    reference and may outlive the solver, but they point into it (the TS's callbacks use the
    solver): do not use them after :meth:`destroy`.
    """

    def __init__(self, options=None, prefix=None, comm=None, particles=None):
        self._h = _vp()
        self._inserted = []
        self._agree = None
        self._solved = False
        self.prefix = prefix or ""
        self._comm_ref = comm  # an mpi4py communicator must outlive the solver: keep it
        self._pcomm = _petsc_comm(comm)
        try:
            self._agree = _Agreement(self._pcomm)  # collective (a duplicate of comm) on N ranks
            # each phase is agreed: a rank must not enter a C collective that another rank left
            self._agree.run(self._insert_options, options)
            self._agree.run(self._create)
            if particles is not None:
                self._agree.run(self._set_particles, particles)
            self._agree.run(_call, "SVPHSetUp", self._h)
            n = self.n_local  # the partition is made at set-up; no particle is added or removed later
            self._n_global = n if self._agree.comm is None else int(self._agree.comm.allreduce(n))
        except BaseException:
            self.destroy()
            raise
        finally:
            self._remove_options()

    def _insert_options(self, options):
        db = PETSc.Options()
        for key, value in flatten_options(options).items():
            name = self.prefix + key  # PETSc semantics: the prefix is prepended as is
            if db.hasName(name):
                continue  # the command line (or an enclosing setting) wins
            db.setValue(name, value)
            self._inserted.append(name)

    def _create(self):
        _call("SVPHCreate", _PyPetscComm_Get(self._pcomm), ctypes.byref(self._h))
        if self.prefix:
            _call("PetscObjectSetOptionsPrefix", self._h, self.prefix.encode())
        _call("SVPHSetFromOptions", self._h)
        if self.prefix:  # the TS is created (unprefixed) by SVPHSetFromOptions
            ts = _vp()
            _call("SVPHGetTS", self._h, ctypes.byref(ts))
            _call("TSSetOptionsPrefix", ts, self.prefix.encode())
            _call("TSSetFromOptions", ts)

    def _set_particles(self, particles):
        """SVPHSetInitialParticles() from the arrays of a custom scene (see the class documentation)."""
        unknown = set(particles) - {"x", "v", "m", "rho", "eps", "mat"}
        if unknown:
            raise Error(62, f"particles: unknown arrays {sorted(unknown)} (x, v, m, rho, eps, mat)", function="Solver")
        for k in ("x", "m", "rho", "eps"):
            if k not in particles:
                raise Error(62, f"particles: the array {k!r} is missing (x, m, rho, eps are needed; v and mat are optional)", function="Solver")
        dim = PetscInt()
        _call("SVPHGetDimension", self._h, ctypes.byref(dim))
        d = int(dim.value)
        x = np.ascontiguousarray(particles["x"], dtype=_RealDtype)
        x = x.reshape(-1, 1) if (d == 1 and x.ndim == 1) else x
        n = x.shape[0]
        if x.ndim != 2 or x.shape[1] != d:
            raise Error(62, f"particles: x has shape {np.shape(particles['x'])}, not (n, {d}) for this {d}D problem", function="Solver")
        arrs = {}
        for k, shape in (("v", (n, d)), ("m", (n,)), ("rho", (n,)), ("eps", (n,))):
            if k not in particles or particles[k] is None:
                arrs[k] = None
                continue
            a = np.ascontiguousarray(particles[k], dtype=_RealDtype)
            a = a.reshape(n, 1) if (k == "v" and d == 1 and a.shape == (n,)) else a
            if a.shape != shape:
                raise Error(62, f"particles: {k} has shape {a.shape}, not {shape}", function="Solver")
            arrs[k] = a
        mat = None
        if particles.get("mat") is not None:
            mat = np.ascontiguousarray(particles["mat"], dtype=_IntDtype)
            if mat.shape != (n,):
                raise Error(62, f"particles: mat has shape {mat.shape}, not ({n},)", function="Solver")
        ptr = lambda a, t: a.ctypes.data_as(t) if a is not None else None
        self._particles_keep = (x, arrs, mat)  # the C copies them; keep until the call returned anyway
        _call("SVPHSetInitialParticles", self._h, PetscInt(n), ptr(x, _pReal), ptr(arrs["v"], _pReal), ptr(arrs["m"], _pReal),
              ptr(arrs["rho"], _pReal), ptr(arrs["eps"], _pReal), ptr(mat, _pInt))

    def _remove_options(self):
        """Remove the options this solver inserted into the PETSc database."""
        if PETSc.Sys.isFinalized():
            return
        db = PETSc.Options()
        for name in self._inserted:
            db.delValue(name)
        self._inserted = []

    # ---------------------------------------------------------------- life cycle
    @property
    def handle(self):
        """The C ``SVPH`` handle as an int (0 after :meth:`destroy`)."""
        return self._h.value or 0

    def _check(self):
        if not self._h:
            raise ValueError("the solver has been destroyed")
        return self._h

    @property
    def comm(self):
        """The solver's communicator as a :class:`petsc4py.PETSc.Comm` (``.tompi4py()`` gives mpi4py's)."""
        return self._pcomm

    @property
    def rank(self):
        """This process's rank in :attr:`comm`."""
        return self._pcomm.getRank()

    @property
    def size(self):
        """The number of ranks of :attr:`comm`."""
        return self._pcomm.getSize()

    def _collective(self, fn, *args):
        """``fn(*args)`` on every rank, its error raised on every rank (see the class notes)."""
        if self._agree is None:
            raise ValueError("the solver has been destroyed")
        return self._agree.run(fn, *args)

    def solve(self, t_final=None, steps=None):
        """Advance the run (``SVPHSolveTo``): to ``t_final`` or by ``steps`` steps, whichever comes
        first; with neither, to the run's final time (``SVPHSolve``). Builds the report of the state
        reached; at the run's final time it also writes the outputs. Collective.

        Call it repeatedly to advance in chunks and look at the fields in between::

            with svph.Solver(opts) as s:
                while s.time < s.t_final:
                    s.solve(steps=100)
                    print(s.time, s.steps, s.field("rho").max())

        :kwarg t_final: the time to stop at (the last step is cut to land on it); ``None``: the run's
            final time; a time beyond it extends the run.
        :kwarg steps: the most steps to take in this call; ``None``: no bound.
        :returns: ``self``.
        :raises DivergedError: the run stopped (time step collapse, stall, rejected states, a
            non-finite state), with the time, step and particle; the report up to that point is built.
        :raises Error: bad arguments, another failure.

        Chunks by steps continue bitwise as the uninterrupted run; a chunk ending on a time cuts one
        step to land on it (the next chunk grows from that step's CFL vote). The report's wall time
        and timings are those of all chunks so far.
        """
        t_stop = -1.0 if t_final is None else float(t_final)  # PETSC_DETERMINE
        nstep = -1 if steps is None else int(steps)
        if t_final is not None and not math.isfinite(t_stop):
            raise Error(63, f"solve(t_final={t_final!r}): the stop time must be a finite number", function="Solver.solve")
        if t_final is not None and t_stop < self.time:
            raise Error(63, f"solve(t_final={t_final!r}): the stop time lies before the current time {self.time!r} "
                        f"(step {self.steps})", function="Solver.solve")
        if steps is not None and nstep < 0:
            raise Error(63, f"solve(steps={steps!r}): the step count must be >= 0", function="Solver.solve")

        def _solve():
            try:
                _call("SVPHSolveTo", self._check(), PetscReal(t_stop), PetscInt(nstep))
            except Error as e:
                div, t, step, pid = PetscBool(), PetscReal(), PetscInt(), PetscInt()
                _call("SVPHGetDivergence", self._h, ctypes.byref(div), ctypes.byref(t), ctypes.byref(step), ctypes.byref(pid))
                if div.value:
                    raise DivergedError(e.code, e.message, t.value, step.value, pid.value, function=e.function, text=e.text) from None
                raise
            finally:
                self._remove_options()
        self._collective(_solve)
        self._solved = True
        return self

    @property
    def time(self):
        """The time of the current state (``TSGetTime``)."""
        t = PetscReal()
        _call("TSGetTime", self._ts_handle(), ctypes.byref(t))
        return t.value

    @property
    def t_final(self):
        """The run's final time (``-ts_max_time``, default from the problem; a later ``solve(t_final=...)``
        extends it)."""
        t = PetscReal()
        _call("TSGetMaxTime", self._ts_handle(), ctypes.byref(t))
        return t.value

    @property
    def steps(self):
        """The steps taken so far (``TSGetStepNumber``)."""
        n = PetscInt()
        _call("TSGetStepNumber", self._ts_handle(), ctypes.byref(n))
        return int(n.value)

    def _ts_handle(self):
        ts = _vp()
        _call("SVPHGetTS", self._check(), ctypes.byref(ts))
        return ts

    def report(self):
        """The run report of the last :meth:`solve` (errors against the exact solution,
        conservation, timings, problem diagnostics) parsed from ``SVPHReportGetJSON``.

        On N ranks the report is global and the same dict on every rank (sums, maxima or minima over
        the ranks, built collectively by :meth:`solve`; ``wall_s`` and the timings are the slowest
        rank's; ``n_ranks`` is the rank count). Not collective.

        :returns: a dict (JSON ``null``, e.g. for a non-finite number, is ``None``).
        :raises Error: before :meth:`solve`.
        """
        s = ctypes.c_char_p()
        _call("SVPHReportGetJSON", self._check(), ctypes.byref(s))
        return json.loads(s.value.decode())

    def report_view(self):
        """Print the short human-readable report (``SVPHReportView``) on stdout (rank 0 prints).
        Collective."""
        sys.stdout.flush()
        self._collective(_call, "SVPHReportView", self._check(), None)
        _flush_c_stdout()

    def view(self, viewer=None):
        """Print the chosen types and parameters (``SVPHView``; rank 0 prints). Collective.

        :kwarg viewer: a :class:`petsc4py.PETSc.Viewer` on the solver's communicator; default
            PETSc's stdout.
        """
        sys.stdout.flush()
        self._collective(_call, "SVPHView", self._check(), None if viewer is None else viewer.handle)
        _flush_c_stdout()

    def destroy(self):
        """Destroy the C solver (``SVPHDestroy``); idempotent. Call it on every rank (it sends no
        message, so garbage collection at different times on different ranks is harmless)."""
        if getattr(self, "_h", None) and not PETSc.Sys.isFinalized():
            _call("SVPHDestroy", ctypes.byref(self._h))
        self._h = _vp()
        if getattr(self, "_agree", None) is not None:
            self._agree.free()
            self._agree = None
        if getattr(self, "_inserted", None):
            self._remove_options()

    def __repr__(self):
        if not self._h:
            return "<svph.Solver (destroyed)>"
        ranks = f" rank {self.rank} of {self.size}" if self.size > 1 else ""
        return f"<svph.Solver dim={self.dim} n_local={self.n_local}{ranks}{' solved' if self._solved else ''}>"

    # ---------------------------------------------------------------- PETSc objects
    def _petsc_object(self, getter, new):
        h = _vp()
        _call(getter, self._check(), ctypes.byref(h))
        return new(h.value) if h.value else None

    @property
    def ts(self):
        """The :class:`petsc4py.PETSc.TS` of the solver (a new reference to it; see the class notes)."""
        return self._petsc_object("SVPHGetTS", _PyPetscTS_New)

    @property
    def swarm(self):
        """The particle :class:`petsc4py.PETSc.DMSwarm` (a new reference), on the solver's
        communicator, holding this rank's particles.

        The swarm owns the particle fields (named as :func:`field_names`: ``x``, ``v``, ``rho``, ``P``,
        ``eps``, ``m``, ``vol``, ``h``, ``H``, ``cs``, ``id``, ``mat``). The solver gives them back before
        returning it, so ``getField``/``restoreField`` work and the swarm holds exactly the local
        particles; the solver takes the fields again when it next computes (a field still held then is a
        clear error).
        """
        return self._petsc_object("SVPHGetSwarm", _PyPetscDM_New)

    @property
    def tessellation(self):
        """The :class:`petsc4py.PETSc.DMPlex` of the current Voronoi dual (a new reference), or
        ``None`` if there is none yet. On N ranks each rank has its own plex (on ``PETSC_COMM_SELF``)
        of its own cells.

        The plex is replaced when the topology of the tessellation changes: fetch it again after
        :meth:`solve` rather than keeping an old one.
        """
        return self._petsc_object("SVPHGetTessellation", _PyPetscDM_New)

    # ---------------------------------------------------------------- sizes and data
    @property
    def n_local(self):
        """The number of this rank's particles (``SVPHGetLocalSize``)."""
        n = PetscInt()
        _call("SVPHGetLocalSize", self._check(), ctypes.byref(n))
        return int(n.value)

    @property
    def n_global(self):
        """The number of particles over all ranks (the sum of :attr:`n_local`; counted at set-up,
        particles are neither added nor removed during a run). Not collective."""
        self._check()
        return self._n_global

    def gather(self, values, root=None):
        """Gather a per-particle array of every rank into one array in particle-id order. Collective.

        :arg values: this rank's values, one row per local particle in the order of :meth:`field`
            (e.g. the result of :meth:`interpolate`, or anything computed from the fields); shape
            ``(n_local,)`` or ``(n_local, ...)``, any numeric dtype.
        :kwarg root: ``None`` (default): the result on every rank; a rank number: on that rank,
            ``None`` on the others.
        :returns: shape ``(n_global, ...)``, row ``k`` for the particle of the ``k``-th smallest id
            (on one rank too: the local order is not the id order).
        :raises ValueError: (on every rank) if a rank's ``values`` do not have ``n_local`` rows or
            ``root`` is not a rank.
        """
        def prepare():
            rows = np.ascontiguousarray(values)
            if rows.ndim == 0 or rows.shape[0] != self.n_local:
                raise ValueError(f"gather: {rows.shape[0] if rows.ndim else 'a scalar'} rows for {self.n_local} local particles")
            if root is not None and not 0 <= int(root) < self.size:
                raise ValueError(f"gather: root {root} is not a rank of the solver's communicator ({self.size} ranks)")
            return rows, self.field("id")
        rows, ids = self._collective(prepare)
        comm = self._agree.comm
        if comm is None:
            return rows[np.argsort(ids, kind="stable")]
        width = int(np.prod(rows.shape[1:], dtype=np.int64))
        meta = comm.allgather((rows.shape[0], rows.shape[1:], rows.dtype.str))
        if any(m[1:] != meta[0][1:] for m in meta):  # every rank sees the same list: raised on all
            raise ValueError(f"gather: the ranks' values differ in row shape or dtype: {[m[1:] for m in meta]}")
        counts = np.array([m[0] for m in meta], dtype=np.int64)
        displs = np.concatenate([[0], np.cumsum(counts)[:-1]])
        here = root is None or comm.rank == int(root)
        n = int(counts.sum())
        gids = np.empty(n, dtype=ids.dtype) if here else None
        vals = np.empty((n,) + rows.shape[1:], dtype=rows.dtype) if here else None
        ids = np.ascontiguousarray(ids)
        if root is None:
            comm.Allgatherv(ids, [gids, (counts, displs)])
            comm.Allgatherv(rows.reshape(-1), [vals.reshape(-1), (counts * width, displs * width)])
        else:
            comm.Gatherv(ids, [gids, (counts, displs)] if here else None, root=int(root))
            comm.Gatherv(rows.reshape(-1), [vals.reshape(-1), (counts * width, displs * width)] if here else None,
                         root=int(root))
        return vals[np.argsort(gids, kind="stable")] if here else None

    @property
    def dim(self):
        """The space dimension (``SVPHGetDimension``)."""
        d = PetscInt()
        _call("SVPHGetDimension", self._check(), ctypes.byref(d))
        return int(d.value)

    def domain(self):
        """The solver's :class:`Domain` (``SVPHGetDomain``), as the problem set it at set-up; it
        belongs to the solver (and keeps it alive)."""
        h = _vp()
        _call("SVPHGetDomain", self._check(), ctypes.byref(h))
        return Domain(_handle=h, _owner=self)

    _copy = staticmethod(_copy)  # (kept for callers of Solver._copy)

    def field(self, name, gather=False, root=None):
        """A copy of a field of the local particles, by its one name (:func:`field_names`: ``id``, ``x``,
        ``v``, ``rho``, ``P``, ``eps``, ``m``, ``vol``, ``h``, ``H``, ``cs``, ``mat``, ...; the same names as
        the CSV/HDF5 columns and the VTU cell data).

        :kwarg gather: ``False`` (default): this rank's particles, in the solver's local order (with
            ``field("id")`` giving their ids); not collective. ``True``: every particle of every rank,
            ordered by id (``field("id", gather=True)`` is the sorted ids); collective.
        :kwarg root: with ``gather``: ``None`` (default) gives the array on every rank; a rank
            number gives it on that rank and ``None`` on the others.
        :returns: a numpy array of shape ``(n,)`` for a field with one component per particle
            (including ``x`` and ``v`` in 1D), else ``(n, bs)``; integers for ``id`` and ``mat``;
            ``n`` is :attr:`n_local`, or :attr:`n_global` when gathered.
        :raises Error: for an unknown name, or a field this run does not use.
        """
        if gather:
            return self.gather(self._collective(self.field, name), root)
        n = self.n_local
        if field_names().get(name, (0, False))[1]:
            ptr = _pInt()
            _call("SVPHGetParticleIntField", self._check(), name.encode(), ctypes.byref(ptr))
            return self._copy(ptr, n, _IntDtype)
        bs, ptr = PetscInt(), _pReal()
        _call("SVPHGetParticleField", self._check(), name.encode(), ctypes.byref(bs), ctypes.byref(ptr))
        bs = int(bs.value)
        a = self._copy(ptr, n * bs, _RealDtype)
        return a if bs == 1 else a.reshape(n, bs)

    def faces(self):
        """A copy of the face list of the current tessellation (``SVPHGetFaces``): this rank's faces.
        Not collective.

        On N ranks the ghosts (``b >= n_local``) include the halo: copies of other ranks' particles
        near this rank. A face between cells of two ranks is listed once, by the rank whose cell has
        the smaller particle id (``b`` is then the halo copy of the other cell), as a periodic face
        is listed once; so the face lists of the ranks together are the one-rank face list and their
        lengths add up to the report's ``n_faces``.

        :returns: a dict of numpy arrays over the ``nf`` faces:

            * ``"a"`` (nf,): the local particle (cell) owning the face;
            * ``"b"`` (nf,): the generator on the other side: a local particle (``< n_local``), a
              ghost image (``>= n_local``: wall mirror or periodic image), or ``-1`` for an open
              face;
            * ``"area"`` (nf, dim): the area vector, oriented from ``a`` to ``b`` (in 1D ``±1``);
              a face shared by two local cells is listed once and used with both signs;
            * ``"point"`` (nf, dim): the face point;
            * ``"tag"`` (nf,): for an open face the side of the clip polygon it lies on, else -1.
        """
        nf = PetscInt()
        fa, fb, fA, fx = _pInt(), _pInt(), _pReal(), _pReal()
        h = self._check()
        _call("SVPHGetFaces", h, ctypes.byref(nf), ctypes.byref(fa), ctypes.byref(fb), ctypes.byref(fA), ctypes.byref(fx))
        nf, dim = int(nf.value), self.dim
        return {
            "a": self._copy(fa, nf, _IntDtype),
            "b": self._copy(fb, nf, _IntDtype),
            "area": self._copy(fA, nf * dim, _RealDtype).reshape(nf, dim),
            "point": self._copy(fx, nf * dim, _RealDtype).reshape(nf, dim),
            "tag": self._tags(nf),
        }

    def _tags(self, nf):
        tag = _pInt()
        _call("SVPHGetFaceTags", self._check(), ctypes.byref(tag))
        return self._copy(tag, nf, _IntDtype)

    def cell_polygons(self):
        """A copy of the 2D Voronoi cells of the local particles (``SVPHGetCellPolygons``); on N
        ranks this rank's cells, numbered in its own vertex list. Not collective.

        :returns: ``(vertices, cells)``: the (m, 2) vertex coordinates (the DMPlex vertices of
            :attr:`tessellation`, in order) and a list with, per local particle, the array of its
            cell's vertex numbers, counter-clockwise.
        """
        nv, vx, off, cv = PetscInt(), _pReal(), _pInt(), _pInt()
        _call("SVPHGetCellPolygons", self._check(), ctypes.byref(nv), ctypes.byref(vx), ctypes.byref(off), ctypes.byref(cv))
        n = self.n_local
        offs = self._copy(off, n + 1, _IntDtype)
        verts = self._copy(cv, int(offs[-1]), _IntDtype)
        return (self._copy(vx, 2 * int(nv.value), _RealDtype).reshape(-1, 2),
                [verts[offs[c]:offs[c + 1]] for c in range(n)])

    def cell_polyhedra(self):
        """A copy of the 3D Voronoi cells of the local particles (``SVPHGetCellPolyhedra``), the 3D
        analogue of :meth:`cell_polygons`; on N ranks this rank's cells, numbered in its own vertex
        list. Not collective.

        :returns: ``(vertices, cells)``: the (m, 3) vertex coordinates (the DMPlex vertices of
            :attr:`tessellation`, in order) and a list with, per local particle, the list of its
            cell's faces, each an array of vertex numbers counter-clockwise seen from outside the cell
            (the right-hand rule gives the outward normal); a face between two local cells is in
            both, once each way round.
        """
        nv, vx, cf, fv, vert = PetscInt(), _pReal(), _pInt(), _pInt(), _pInt()
        _call("SVPHGetCellPolyhedra", self._check(), ctypes.byref(nv), ctypes.byref(vx), ctypes.byref(cf), ctypes.byref(fv),
              ctypes.byref(vert))
        n = self.n_local
        cfoff = self._copy(cf, n + 1, _IntDtype)
        fvoff = self._copy(fv, int(cfoff[-1]) + 1, _IntDtype)
        verts = self._copy(vert, int(fvoff[-1]), _IntDtype)
        faces = [verts[fvoff[k]:fvoff[k + 1]] for k in range(int(cfoff[-1]))]
        return (self._copy(vx, 3 * int(nv.value), _RealDtype).reshape(-1, 3),
                [faces[cfoff[c]:cfoff[c + 1]] for c in range(n)])

    def geometry(self):
        """The geometry of the current Voronoi dual as petsc4py Vecs on the DMPlex
        (``SVPHGetGeometry``): ``(cellgeom, facegeom)``, with ``1 + dim`` values per cell (volume,
        centroid) and ``2 dim`` per plex face (area vector, face point); on N ranks this rank's
        (sequential Vecs on its own plex; not collective). ``vec.getDM()`` is a clone
        of :attr:`tessellation` whose local section gives the point-to-offset map. The Vecs point
        into the solver's current tessellation: use them before the next step. (petsc4py 3.18
        can crash at exit when the DM or a Section taken from such a Vec outlives it: ``destroy()``
        what you take from them.)"""
        cg, fg = _vp(), _vp()
        _call("SVPHGetGeometry", self._check(), ctypes.byref(cg), ctypes.byref(fg))
        return _PyPetscVec_New(cg), _PyPetscVec_New(fg)

    def tessellation_stats(self, total=False):
        """Counts of the current tessellation (``SVPHGetTessellationStats``): a dict with
        ``n_faces``, ``n_open_faces``, ``n_merged_edges`` and ``volume`` (sum of the cell volumes).

        :kwarg total: ``False`` (default): this rank's cells and faces (see :meth:`faces`); not
            collective. ``True``: the sums over the ranks (collective), as the report's
            ``tessellation`` counts them: ``n_faces``, ``n_open_faces`` and ``volume`` are then the
            one-rank ones (up to round-off and faces of zero length), while ``n_merged_edges``
            counts an edge merged by two ranks twice.
        """
        def local():
            nf, no, nm, vol = PetscInt(), PetscInt(), PetscInt(), PetscReal()
            _call("SVPHGetTessellationStats", self._check(), ctypes.byref(nf), ctypes.byref(no), ctypes.byref(nm),
                  ctypes.byref(vol))
            return {"n_faces": int(nf.value), "n_open_faces": int(no.value), "n_merged_edges": int(nm.value),
                    "volume": float(vol.value)}
        if not total:
            return local()
        st = self._collective(local)
        if self._agree.comm is None:
            return st
        from mpi4py import MPI
        ints = self._agree.comm.allreduce(np.array([st["n_faces"], st["n_open_faces"], st["n_merged_edges"]]), op=MPI.SUM)
        vol = self._agree.comm.allreduce(st["volume"], op=MPI.SUM)
        return {"n_faces": int(ints[0]), "n_open_faces": int(ints[1]), "n_merged_edges": int(ints[2]), "volume": float(vol)}

    def cell_geometry(self, gather=False, root=None):
        """Copies of the Voronoi cell volumes and centroids of the local particles
        (``SVPHGetCellGeometry``).

        :kwarg gather: ``False`` (default): this rank's cells, in the order of :meth:`field`; not
            collective. ``True``: every rank's, ordered by particle id (collective).
        :kwarg root: with ``gather``, as for :meth:`field`: every rank (``None``) or only ``root``
            (the others get ``None``).
        :returns: ``(vol, centroid)``, of shapes ``(n,)`` and ``(n, dim)``, ``n`` = :attr:`n_local`
            (or :attr:`n_global` gathered).
        """
        def local():
            vol, cen = _pReal(), _pReal()
            _call("SVPHGetCellGeometry", self._check(), ctypes.byref(vol), ctypes.byref(cen))
            n, dim = self.n_local, self.dim
            return self._copy(vol, n, _RealDtype), self._copy(cen, n * dim, _RealDtype).reshape(n, dim)
        if not gather:
            return local()
        vol, cen = self._collective(local)
        rows = self.gather(np.column_stack([vol, cen]), root)
        return None if rows is None else (np.ascontiguousarray(rows[:, 0]), np.ascontiguousarray(rows[:, 1:]))

    def write_vtu(self, filename):
        """Write the current Voronoi dual as a VTU file of polyhedra (3D), polygons (2D) or lines (1D),
        one cell per local particle with its fields as cell data (``SVPHVoronoiViewVTU``); read it with
        meshio or ParaView. Collective: on N ranks every rank writes its cells as ``STEM_pRRRR.vtu`` and rank 0
        the ``STEM.pvtu`` listing them (``STEM``: ``filename`` without a trailing ``.vtu``).

        :arg filename: the file to write (a ``str`` or path-like; ``.vtu`` is not appended).
        :returns: ``self``.
        :raises Error: on every rank, if a rank cannot open or write its file.
        """
        _call("SVPHVoronoiViewVTU", self._check(), os.fsencode(filename))
        return self

    def checkpoint(self, filename):
        """Write a checkpoint of the current state (``SVPHCheckpointWrite``; docs/checkpoint.md): the
        file that ``-svph_restart`` (or the option ``svph_restart`` of a new :class:`Solver`) continues
        from. Collective; written atomically (``filename.tmp``, then renamed).

        :arg filename: the file to write (a ``str`` or path-like), e.g. ``"run_000100.h5"``.
        :returns: ``self``.
        :raises Error: on every rank, if the file cannot be written.
        """
        _call("SVPHCheckpointWrite", self._check(), os.fsencode(filename))
        return self

    def interpolate(self, values, rk=False):
        """The SVPH point interpolant and its gradient at the local particles
        (``SVPHInterpolateAtParticles``). Collective: on N ranks every rank passes its own
        particles' values (in the order of :meth:`field`) and gets its own particles' results; the
        neighbours on other ranks take their values through the halo, so the results are the
        one-rank ones.

        :arg values: the field at the local particles, an array of ``n_local`` numbers, or a
            callable evaluated at the particle positions (``values(solver.field("x"))``).
        :kwarg rk: apply the linear reproducing-kernel correction (reproduces linear fields).
        :returns: ``(f_hat, grad)``: the interpolant, shape ``(n_local,)``, and its gradient, shape
            ``(n_local,)`` in 1D else ``(n_local, dim)`` (as :meth:`field` shapes ``x``).
        :raises ValueError: (on every rank) if a rank's values do not match its particles.
        """
        def prepare(values):
            n = self.n_local
            if callable(values):
                values = values(self.field("x"))
            f = np.ascontiguousarray(values, dtype=_RealDtype).reshape(-1)
            if f.size != n:
                raise ValueError(f"interpolate: {f.size} values for {n} local particles")
            return f
        f = self._collective(prepare, values)  # no rank enters the C call if one rank's values are wrong
        h, n, dim = self._check(), f.size, self.dim
        out = np.empty(n, dtype=_RealDtype)
        grad = np.empty(n * dim, dtype=_RealDtype)
        self._collective(_call, "SVPHInterpolateAtParticles", h, 1 if rk else 0, f.ctypes.data_as(_pReal),
                         out.ctypes.data_as(_pReal), grad.ctypes.data_as(_pReal))
        return out, (grad if dim == 1 else grad.reshape(n, dim))


_field_names = None


def field_names():
    """The particle fields of the field table (``SVPHFieldTable``): ``{name: (shape, is_int)}`` with shape
    0 (scalar), 1 (vector, dim components) or 2 (tensor, dim x dim), in table order."""
    global _field_names
    if _field_names is None:
        n = PetscInt()
        _call("SVPHGetNumFields", ctypes.byref(n))
        out = {}
        for k in range(n.value):
            name, shape, isint = ctypes.c_char_p(), PetscInt(), PetscBool()
            _call("SVPHGetFieldInfo", k, ctypes.byref(name), ctypes.byref(shape), ctypes.byref(isint))
            out[name.value.decode()] = (int(shape.value), bool(isint.value))
        _field_names = out
    return dict(_field_names)


def run(options_file=None, comm=None, **options):
    """Set up, solve and report one run, like the ``svph`` executable. Collective: under
    ``mpiexec -n N`` every rank calls it and gets the same report.

    :kwarg options_file: a PETSc options file (e.g. ``"options/sod-1d.opts"``), read with
        :func:`parse_options_file` (PETSc itself reads ``-options_file`` only at initialisation).
    :kwarg comm: the communicator, as for :class:`Solver` (default ``PETSc.COMM_WORLD``).
    :kwarg options: further options (names without the dash), overriding the file; as for
        :class:`Solver`, the command line wins over both.
    :returns: the report dict (:meth:`Solver.report`).
    """
    opts = parse_options_file(options_file) if options_file else {}
    opts.update(flatten_options(options))
    with Solver(opts, comm=comm) as solver:
        solver.solve()
        return solver.report()
