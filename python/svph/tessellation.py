"""The bare tessellators (:func:`voronoi2d`, :func:`voronoi3d`): the clipped Voronoi cells of any point
set, straight from the solver's tessellators, without a scene."""

import ctypes

import numpy as np

from .capi import (Error, PetscBool, PetscInt, PetscReal, _IntDtype, _RealDtype, _Voronoi2DCells, _Voronoi3DCells, _call, _pInt,
                   _pReal, _vp)
from .domain import Domain


def voronoi2d(points, clip=None, nlocal=None, gid=None, tol=None):
    """The clipped 2D Voronoi cells of a point set, straight from the tessellator of the solver
    (``SVPHVoronoi2DCompute``, src/tess/voronoi2d.cxx), without a scene: for tests and plots.

    :arg points: (n, 2) generators; the first ``nlocal`` (default all) get cells, the others only
        shape them (as ghosts do in the solver).
    :kwarg clip: (k, 2) strictly convex clip polygon, clockwise or counter-clockwise (default the
        unit square), or a 2D :class:`Domain` (its :attr:`Domain.clip_polygon`); side ``s`` is the
        counter-clockwise side from vertex ``s``.
    :kwarg gid: ids used in error messages (default 0..n-1).
    :kwarg tol: on-the-side band of the clipping (default 64 eps times the clip diameter, as the
        solver uses: :attr:`Domain.tolerance`).
    :returns: a dict: ``cells`` (list of vertex-index arrays, counter-clockwise), ``neighbours``
        (list of arrays: the generator across each edge of the cell, ``-1 - s`` for clip side s),
        ``vertices`` (m, 2), ``edges`` (e, 2) vertex pairs, ``ea``/``eb`` (the cell each edge is
        counter-clockwise for, and the other side), ``area`` (per cell), ``merged`` (edges
        collapsed by the degeneracy rule).
    :raises Error: duplicate points, points outside the clip polygon (named by id and position),
        a clip polygon that is not strictly convex.
    """
    x = np.ascontiguousarray(points, dtype=_RealDtype).reshape(-1, 2)
    n = x.shape[0]
    nl = n if nlocal is None else int(nlocal)
    g = np.ascontiguousarray(np.arange(n) if gid is None else gid, dtype=_IntDtype)
    if isinstance(clip, Domain):
        dom, own = clip, False
    else:
        c = np.ascontiguousarray([[0, 0], [1, 0], [1, 1], [0, 1]] if clip is None else clip,
                                 dtype=_RealDtype).reshape(-1, 2)
        dom, own = Domain(dim=2, polygon=c), True
    try:
        if tol is None:
            tol = dom.tolerance
        # the solver checks "inside the domain" before tessellating, with the same test
        for i in range(nl):
            inside, side, dist = dom.locate(x[i], "tessellation", tol)
            if not inside:
                raise Error(63, f"Particle {int(g[i])} at ({x[i, 0]!r}, {x[i, 1]!r}) lies outside the clip polygon, "
                            f"{dist:g} beyond side {side}", function="voronoi2d")
        ctx = _vp()
        _call("SVPHVoronoi2DCreate", ctypes.byref(ctx))
        try:
            out = _Voronoi2DCells()
            _call("SVPHVoronoi2DCompute", ctx, PetscInt(n), PetscInt(nl), x.ctypes.data_as(_pReal),
                  g.ctypes.data_as(_pInt), dom._check(), PetscReal(tol), ctypes.byref(out))
            nc, nv, ne = int(out.ncell), int(out.nvert), int(out.nedge)
            cp = lambda ptr, k, dt: np.ctypeslib.as_array(ptr, shape=(k,)).astype(dt, copy=True) if k else np.empty(0, dt)
            cstart = cp(out.cstart, nc + 1, _IntDtype)
            cslot = cp(out.cslot, nc, _IntDtype)
            cedge = cp(out.cedge, int(cstart[-1]), _IntDtype)
            ev = cp(out.ev, 2 * ne, _IntDtype).reshape(ne, 2)
            ea, eb = cp(out.ea, ne, _IntDtype), cp(out.eb, ne, _IntDtype)
            vx = cp(out.vx, 2 * nv, _RealDtype).reshape(nv, 2)
            merged = int(out.nmerged)
        finally:
            _call("SVPHVoronoi2DDestroy", ctypes.byref(ctx))
    finally:
        if own:
            dom.destroy()
    cells, nbrs, area = [], [], np.empty(nc)
    for k in range(nc):
        es = cedge[cstart[cslot[k]]:cstart[cslot[k] + 1]]
        fwd = ea[es] == k
        cells.append(np.where(fwd, ev[es, 0], ev[es, 1]))
        nbrs.append(np.where(fwd, eb[es], ea[es]))
        p, q = vx[cells[-1]], vx[np.roll(cells[-1], -1)]
        area[k] = 0.5 * np.sum(p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0])
    return {"cells": cells, "neighbours": nbrs, "vertices": vx, "edges": ev, "ea": ea, "eb": eb,
            "area": area, "merged": merged}


def box_planes(lo=(0.0, 0.0, 0.0), hi=(1.0, 1.0, 1.0)):
    """The six half-spaces ``n . x <= c`` of the box [lo, hi] as a (6, 4) array (n, c), in the order
    -x, +x, -y, +y, -z, +z (plane ``2 d + 0/1`` is the lo/hi side of axis d, as the solver numbers the
    sides of its tessellation box)."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    p = np.zeros((6, 4))
    for d in range(3):
        p[2 * d, d], p[2 * d, 3] = -1.0, -lo[d]
        p[2 * d + 1, d], p[2 * d + 1, 3] = 1.0, hi[d]
    return p


def voronoi3d(points, planes=None, nlocal=None, gid=None, tol=None, append=None, appendable=True):
    """The clipped 3D Voronoi polyhedra of a point set, straight from the tessellator of the solver
    (``SVPHVoronoi3DCompute``, src/tess/voronoi3d.cxx), without a scene: for tests and plots.

    :arg points: (n, 3) generators; the first ``nlocal`` (default all) get cells, the others only
        shape them (as ghosts do in the solver).
    :kwarg planes: the convex clip polyhedron as half-spaces ``n . x <= c``: a (k, 4) array of rows
        (n_x, n_y, n_z, c) (normals of any length), or a pair (lo, hi) for a box (:func:`box_planes`);
        default the unit cube. Face ``-1 - s`` of a cell lies on plane s.
    :kwarg gid: ids used in error messages (default 0..n-1).
    :kwarg tol: on-the-plane band of the clipping (default 64 eps times the diagonal of the
        polyhedron's bounding box).
    :kwarg append: compute the cells of the first ``append`` points, then insert the others into the
        kept triangulation (``SVPHVoronoi3DComputeAppend``, the solver's pass with the void generators;
        ``append`` must be at least ``nlocal``); the cells are those of all the points.
    :kwarg appendable: with ``append``, whether the first compute keeps its tetrahedra's circumcentres for
        the append to take over (``SVPHVoronoi3DSetAppendable``, as the solver with ``-svph_voids``); False
        computes them all again.
    :returns: a dict: ``faces`` (list of vertex-index loops, counter-clockwise seen from outside cell
        ``fa[f]``), ``fa``/``fb`` (the cell each face is oriented for, and the generator on the other
        side or ``-1 - s`` for clip plane s), ``cells`` (per cell the array of its face numbers),
        ``neighbours`` (per cell, parallel to ``cells``: the generator or ``-1 - s`` across each face),
        ``signs`` (per cell, parallel: +1 if the face's area vector points out of the cell, else -1),
        ``vertices`` (m, 3), ``edges`` (e, 2) vertex pairs, ``face_edges`` (per face, the edge from
        each loop vertex to the next), ``areas`` (f, 3) area vectors S_f from fa to fb, ``centroids``
        (f, 3) face area centroids, ``volumes`` and ``cell_centroids`` (per cell), ``merged`` (Voronoi
        edges collapsed by the degeneracy rule) and ``tol``; flat forms of the same: ``face_start`` and
        ``face_vertices`` (the loop of face f is ``face_vertices[face_start[f]:face_start[f + 1]]``),
        ``cell_start`` and ``cell_faces`` (the faces of cell k, in the order of ``cells[k]``).
    :raises Error: duplicate points (both ids named), points outside the polyhedron (named by id,
        position and plane), planes that bound no finite region.
    """
    x = np.ascontiguousarray(points, dtype=_RealDtype).reshape(-1, 3)
    n = x.shape[0]
    nl = n if nlocal is None else int(nlocal)
    g = np.ascontiguousarray(np.arange(n) if gid is None else gid, dtype=_IntDtype)
    if planes is None:
        pl = box_planes()
    elif isinstance(planes, tuple) and len(planes) == 2:
        pl = box_planes(*planes)
    else:
        pl = np.asarray(planes, dtype=float).reshape(-1, 4)
    pl = np.ascontiguousarray(pl, dtype=_RealDtype)
    ctx = _vp()
    _call("SVPHVoronoi3DCreate", ctypes.byref(ctx))
    try:
        out = _Voronoi3DCells()
        args = (x.ctypes.data_as(_pReal), g.ctypes.data_as(_pInt), PetscInt(len(pl)), pl.ctypes.data_as(_pReal),
                PetscReal(-1.0 if tol is None else tol), ctypes.byref(out))
        if append is None:
            _call("SVPHVoronoi3DCompute", ctx, PetscInt(n), PetscInt(nl), *args)
        else:
            _call("SVPHVoronoi3DSetAppendable", ctx, PetscBool(bool(appendable)))
            _call("SVPHVoronoi3DCompute", ctx, PetscInt(int(append)), PetscInt(nl), *args)
            _call("SVPHVoronoi3DComputeAppend", ctx, PetscInt(n), PetscInt(nl), PetscInt(int(append)), *args)
        nc, nv, nf, ne = int(out.ncell), int(out.nvert), int(out.nface), int(out.nedge)
        cp = lambda ptr, k, dt: np.ctypeslib.as_array(ptr, shape=(k,)).astype(dt, copy=True) if k else np.empty(0, dt)
        cstart = cp(out.cstart, nc + 1, _IntDtype)
        cslot = cp(out.cslot, nc, _IntDtype)
        cface = cp(out.cface, int(cstart[-1]), _IntDtype)
        fstart = cp(out.fstart, nf + 1, _IntDtype)
        fvert = cp(out.fvert, int(fstart[-1]), _IntDtype)
        fedge = cp(out.fedge, int(fstart[-1]), _IntDtype)
        fa, fb = cp(out.fa, nf, _IntDtype), cp(out.fb, nf, _IntDtype)
        ev = cp(out.ev, 2 * ne, _IntDtype).reshape(ne, 2)
        fA = cp(out.fA, 3 * nf, _RealDtype).reshape(nf, 3)
        fx = cp(out.fx, 3 * nf, _RealDtype).reshape(nf, 3)
        vx = cp(out.vx, 3 * nv, _RealDtype).reshape(nv, 3)
        vol = cp(out.vol, nc, _RealDtype)
        cen = cp(out.cen, 3 * nc, _RealDtype).reshape(nc, 3)
        merged, used_tol = int(out.nmerged), float(out.tol)
    finally:
        _call("SVPHVoronoi3DDestroy", ctypes.byref(ctx))
    # flat views: the faces of cell k (particle order) are cell_faces[cell_start[k]:cell_start[k + 1]]
    counts = np.diff(cstart)[cslot]
    cell_start = np.r_[0, np.cumsum(counts)].astype(_IntDtype)
    cell_faces = np.concatenate([cface[cstart[cslot[k]]:cstart[cslot[k] + 1]] for k in range(nc)]) if nc else np.empty(0, _IntDtype)
    faces = [fvert[fstart[f]:fstart[f + 1]] for f in range(nf)]
    face_edges = [fedge[fstart[f]:fstart[f + 1]] for f in range(nf)]
    cells, nbrs, signs = [], [], []
    for k in range(nc):
        fs = cface[cstart[cslot[k]]:cstart[cslot[k] + 1]]
        own = fa[fs] == k
        cells.append(fs)
        nbrs.append(np.where(own, fb[fs], fa[fs]))
        signs.append(np.where(own, 1, -1))
    return {"faces": faces, "fa": fa, "fb": fb, "cells": cells, "neighbours": nbrs, "signs": signs,
            "vertices": vx, "edges": ev, "face_edges": face_edges, "areas": fA, "centroids": fx,
            "volumes": vol, "cell_centroids": cen, "merged": merged, "tol": used_tol,
            "face_start": fstart, "face_vertices": fvert, "cell_start": cell_start, "cell_faces": cell_faces}
