"""The domain of a scene (:class:`Domain`: box, boundary kinds, tessellation box, convex polygon or polyhedron)."""

import ctypes

import numpy as np

from .capi import PETSc, PetscBool, PetscInt, PetscReal, _Handle, _RealDtype, _call, _copy, _pReal, _vp


BOUNDARY_TYPES = ("wall", "periodic", "open")
"""The boundary kinds of a side of the domain box (``SVPHBoundaryType``), in enum order."""
REGIONS = ("domain", "tessellation")
"""The regions :meth:`Domain.locate` tests against (``SVPHDomainRegion``), in enum order."""


class Domain(_Handle):
    """The domain of a scene (``SVPHDomain``, src/interface/domain.c): the box ``[lo, hi]`` with a
    boundary kind per side, the tessellation box and an optional convex polygon (2D) or polyhedron
    (3D, given as half-spaces), whose sides (or the tessellation box's) are kept as half-spaces
    ``n . x <= c``.

    :kwarg dim: the dimension (1, 2 or 3) of a new domain.
    :kwarg box: ``(lo, hi)`` of the box (default the unit box).
    :kwarg boundary: one kind for every side, or per axis a kind or a ``(lo, hi)`` pair of kinds
        (names of :data:`BOUNDARY_TYPES`; default ``"wall"``).
    :kwarg tessellation_box: ``(lo, hi)`` (default the box).
    :kwarg polygon: (k, 2) convex polygon (2D), clockwise or counter-clockwise.
    :kwarg polyhedron: (k, 4) planes ``(n_x, n_y, n_z, c)`` of a convex polyhedron (3D), inside
        ``n . x <= c`` (``SVPHDomainSetPolyhedron``).
    :raises Error: bad dimension, sides, polygon (not strictly convex, zero area) or polyhedron
        (unbounded, empty, a plane that is not a face; the message names the plane).

    :meth:`Solver.domain` gives the solver's own (read it; the problem sets it).
    """

    def __init__(self, dim=2, box=None, boundary=None, tessellation_box=None, polygon=None, polyhedron=None,
                 _handle=None, _owner=None):
        self._owner = _owner
        if _handle is not None:
            self._h, self._owned = _handle, False
            return
        self._h, self._owned = _vp(), True
        _call("SVPHDomainCreate", PetscInt(int(dim)), ctypes.byref(self._h))
        if box is not None:
            lo, hi = (np.ascontiguousarray(b, dtype=_RealDtype).reshape(-1) for b in box)
            _call("SVPHDomainSetBox", self._h, lo.ctypes.data_as(_pReal), hi.ctypes.data_as(_pReal))
            if tessellation_box is None:
                tessellation_box = box
        if tessellation_box is not None:
            lo, hi = (np.ascontiguousarray(b, dtype=_RealDtype).reshape(-1) for b in tessellation_box)
            _call("SVPHDomainSetTessellationBox", self._h, lo.ctypes.data_as(_pReal), hi.ctypes.data_as(_pReal))
        if boundary is not None:
            per_axis = [boundary] * int(dim) if isinstance(boundary, str) else list(boundary)
            for d, b in enumerate(per_axis):
                for side, kind in enumerate((b, b) if isinstance(b, str) else b):
                    _call("SVPHDomainSetBoundary", self._h, PetscInt(d), PetscInt(side), BOUNDARY_TYPES.index(kind))
        if polygon is not None:
            xy = np.ascontiguousarray(polygon, dtype=_RealDtype).reshape(-1, 2)
            _call("SVPHDomainSetPolygon", self._h, PetscInt(xy.shape[0]), xy.ctypes.data_as(_pReal))
        if polyhedron is not None:
            pl = np.ascontiguousarray(polyhedron, dtype=_RealDtype).reshape(-1, 4)
            _call("SVPHDomainSetPolyhedron", self._h, PetscInt(pl.shape[0]), pl.ctypes.data_as(_pReal))

    def _check(self):
        if not self._h:
            raise ValueError("Domain has been destroyed")
        return self._h

    def destroy(self):
        """Free a domain created here (idempotent; the solver's own is left to the solver)."""
        if getattr(self, "_h", None) and getattr(self, "_owned", False) and not PETSc.Sys.isFinalized():
            _call("SVPHDomainDestroy", ctypes.byref(self._h))
        self._h, self._owner = _vp(), None

    @property
    def dim(self):
        """The dimension."""
        d = PetscInt()
        _call("SVPHDomainGetDimension", self._check(), ctypes.byref(d))
        return int(d.value)

    def _pair(self, getter):
        lo, hi = _pReal(), _pReal()
        _call(getter, self._check(), ctypes.byref(lo), ctypes.byref(hi))
        return _copy(lo, self.dim, _RealDtype), _copy(hi, self.dim, _RealDtype)

    @property
    def box(self):
        """``(lo, hi)``, arrays of the box corners."""
        return self._pair("SVPHDomainGetBox")

    @property
    def tessellation_box(self):
        """``(lo, hi)``, arrays of the tessellation box corners."""
        return self._pair("SVPHDomainGetTessellationBox")

    @property
    def boundaries(self):
        """Per axis the ``(lo, hi)`` boundary kinds, names of :data:`BOUNDARY_TYPES`."""
        k = ctypes.c_int()
        out = []
        for d in range(self.dim):
            pair = []
            for side in (0, 1):
                _call("SVPHDomainGetBoundary", self._check(), PetscInt(d), PetscInt(side), ctypes.byref(k))
                pair.append(BOUNDARY_TYPES[k.value])
            out.append(tuple(pair))
        return out

    def _vertices(self, getter):
        n, xy = PetscInt(), _pReal()
        _call(getter, self._check(), ctypes.byref(n), ctypes.byref(xy))
        return _copy(xy, 2 * int(n.value), _RealDtype).reshape(-1, 2)

    @property
    def polygon(self):
        """(k, 2) the polygon, counter-clockwise; (0, 2) if none."""
        return self._vertices("SVPHDomainGetPolygon")

    @property
    def clip_polygon(self):
        """(k, 2) what the 2D tessellation is clipped to: the polygon, else the tessellation box."""
        return self._vertices("SVPHDomainGetClipPolygon")

    def _planes(self, getter, *extra):
        n, pl = PetscInt(), _pReal()
        _call(getter, self._check(), ctypes.byref(n), ctypes.byref(pl), *extra)
        return _copy(pl, 4 * int(n.value), _RealDtype).reshape(-1, 4)

    @property
    def polyhedron(self):
        """(k, 4) the polyhedron's planes ``(n_x, n_y, n_z, c)``, unit normals; (0, 4) if none."""
        return self._planes("SVPHDomainGetPolyhedron", ctypes.POINTER(PetscInt)())

    @property
    def polyhedron_nvert(self):
        """The number of vertices of the polyhedron (0 if none)."""
        n, nv = PetscInt(), PetscInt()
        _call("SVPHDomainGetPolyhedron", self._check(), ctypes.byref(n), ctypes.POINTER(_pReal)(), ctypes.byref(nv))
        return int(nv.value)

    @property
    def polyhedron_faces(self):
        """Per plane of the polyhedron its face, an (m, 3) array of vertices counter-clockwise seen
        from outside (``SVPHDomainGetPolyhedronFace``)."""
        out = []
        for s in range(self.polyhedron.shape[0]):
            m, xyz = PetscInt(), _pReal()
            _call("SVPHDomainGetPolyhedronFace", self._check(), PetscInt(s), ctypes.byref(m), ctypes.byref(xyz))
            out.append(_copy(xyz, 3 * int(m.value), _RealDtype).reshape(-1, 3))
        return out

    @property
    def clip_planes(self):
        """(k, 4) what the 3D tessellation is clipped to (``SVPHDomainGetClipPlanes``): the
        polyhedron's planes, else the tessellation box's six; (0, 4) unless 3D."""
        return self._planes("SVPHDomainGetClipPlanes")

    @property
    def volume(self):
        """The measure of the domain (``SVPHDomainGetVolume``): the polyhedron's volume (3D), the
        polygon's area (2D), else the box's length, area or volume."""
        v = PetscReal()
        _call("SVPHDomainGetVolume", self._check(), ctypes.byref(v))
        return float(v.value)

    @property
    def half_spaces(self):
        """``(normals, offsets)`` of the clip polygon's sides (2D) or the clip planes (3D): unit
        outward normals (k, dim) and offsets (k,), inside is ``normals @ x <= offsets``."""
        dim = self.dim
        k = self.clip_planes.shape[0] if dim == 3 else self.clip_polygon.shape[0]
        normals, offsets = np.empty((k, dim), dtype=_RealDtype), np.empty(k, dtype=_RealDtype)
        c = PetscReal()
        for s in range(k):
            _call("SVPHDomainGetHalfSpace", self._check(), PetscInt(s), normals[s].ctypes.data_as(_pReal), ctypes.byref(c))
            offsets[s] = c.value
        return normals, offsets

    @property
    def tolerance(self):
        """The on-the-side distance of the tessellation and the domain checks (64 eps times the
        diameter of the clip polygon, of the polyhedron's bounding box or of the 3D tessellation box;
        0 in 1D)."""
        t = PetscReal()
        _call("SVPHDomainGetTolerance", self._check(), ctypes.byref(t))
        return float(t.value)

    def locate(self, x, region="domain", tol=None):
        """The point-inside test of the solver (``SVPHDomainLocate``).

        :arg x: a point (dim numbers).
        :kwarg region: ``"domain"`` (the polygon or polyhedron, else the box at its wall sides) or
            ``"tessellation"`` (the polygon or polyhedron, else the tessellation box, every side).
        :kwarg tol: distance beyond a side still inside (default :attr:`tolerance`).
        :returns: ``(inside, side, dist)``: the first side ``x`` lies beyond (a polygon side or a
            polyhedron plane, else ``2 axis + (0 lo, 1 hi)``; -1 if inside) and how far beyond it
            (0 if inside).
        """
        p = np.ascontiguousarray(x, dtype=_RealDtype).reshape(-1)
        inside, side, dist = PetscBool(), PetscInt(), PetscReal()
        t = self.tolerance if tol is None else float(tol)
        _call("SVPHDomainLocate", self._check(), REGIONS.index(region), p.ctypes.data_as(_pReal), PetscReal(t),
              ctypes.byref(inside), ctypes.byref(side), ctypes.byref(dist))
        return bool(inside.value), int(side.value), float(dist.value)

    def __repr__(self):
        return (f"svph.Domain(dim={self.dim}, box={tuple(a.tolist() for a in self.box)}, boundaries={self.boundaries}, "
                f"polygon vertices={self.polygon.shape[0]}, polyhedron planes={self.polyhedron.shape[0]})")
