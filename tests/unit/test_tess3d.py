"""The 3D Voronoi tessellator (src/tess/voronoi3d.cxx) on arbitrary point sets, through
``svph.voronoi3d``: volumes tile the clip polyhedron, every cell is a closed polyhedron (sum of its
area vectors zero, every edge traversed once each way), the divergence theorem per cell, face
antisymmetry and planarity, the Voronoi property, the degeneracy rule (cubic lattices give exact
cubes, co-spherical sets), clipping by boxes and other convex polyhedra, determinism under any input
order (bit for bit), fuzzing, and the errors for duplicate points and points outside the domain."""
import numpy as np
import pytest
from scipy.spatial import ConvexHull, HalfspaceIntersection, cKDTree

import svph
from svph.tessellation import box_planes

UNIT = box_planes()


def polytope(planes):
    """Vertices and volume of the polyhedron n . x <= c (planes normalised, interior point: the
    Chebyshev-ish centre found by scipy)."""
    p = np.asarray(planes, float)
    n = p[:, :3] / np.linalg.norm(p[:, :3], axis=1)[:, None]
    c = p[:, 3] / np.linalg.norm(p[:, :3], axis=1)
    # an interior point: the mean of a few vertices of the box-clipped region is good enough for the
    # convex sets used here (all contain their centroid's neighbourhood)
    lo, hi = -1e3 * np.ones(3), 1e3 * np.ones(3)
    box = box_planes(lo, hi)
    allp = np.vstack([np.c_[n, c], box])
    from scipy.optimize import linprog
    # maximise the radius r of a ball inside: n . x + r <= c
    res = linprog(np.r_[0, 0, 0, -1.0], A_ub=np.c_[allp[:, :3], np.ones(len(allp))], b_ub=allp[:, 3],
                  bounds=[(None, None)] * 3 + [(0, None)])
    inner = res.x[:3]
    hs = HalfspaceIntersection(np.c_[n, -c], inner)
    verts = hs.intersections
    return verts, ConvexHull(verts).volume, n, c


def random_in(planes, k, seed, margin=1e-9):
    rng = np.random.default_rng(seed)
    verts, _, n, c = polytope(planes)
    lo, hi = verts.min(0), verts.max(0)
    out = np.empty((0, 3))
    while len(out) < k:
        p = lo + (hi - lo) * rng.random((4 * k + 8, 3))
        out = np.vstack([out, p[(c[None] - p @ n.T > margin).all(1)]])
    return out[:k]


def lattice(k, jitter=0.0, seed=0):
    g = (np.indices((k, k, k)).reshape(3, -1).T + 0.5) / k
    if jitter:
        g += jitter / k * np.random.default_rng(seed).uniform(-1, 1, g.shape)
    return g


def loop_area(p):
    """area vector and area centroid of a planar polygon (fan about the vertex mean)"""
    q = p.mean(0)
    a, b = p - q, np.roll(p, -1, axis=0) - q
    t = 0.5 * np.cross(a, b)
    S = t.sum(0)
    w = t @ S
    return S, q + (w[:, None] * (a + b)).sum(0) / (3 * w.sum())


def check_tessellation(v, points, planes=UNIT, nlocal=None):
    """Every property of a valid clipped Voronoi diagram of the first nlocal points (vectorised)."""
    points = np.asarray(points, float)
    nl = len(points) if nlocal is None else nlocal
    verts, volume, n, c = polytope(planes)
    scale = np.ptp(np.vstack([verts, points]), axis=0).max()
    vx, fa, fb, fs, fv = v["vertices"], v["fa"], v["fb"], v["face_start"], v["face_vertices"]
    nf, nv = len(fa), len(vx)
    assert len(v["cells"]) == nl
    assert np.all(v["volumes"] > 0)
    # the cells tile the polyhedron
    assert abs(v["volumes"].sum() - volume) <= 1e-12 * volume, v["volumes"].sum() - volume
    # every vertex lies in the (closed) polyhedron
    assert (c[None] - vx @ n.T >= -1e-13 * scale).all()
    # faces: loops of >= 3 distinct vertices; their stored area vectors and centroids those of the loops
    cnt = np.diff(fs)
    assert (cnt >= 3).all()
    fid = np.repeat(np.arange(nf), cnt)
    nxt = np.arange(len(fv)) + 1
    nxt[fs[1:] - 1] = fs[:-1]
    assert len(np.unique(fid.astype(np.int64) * nv + fv)) == len(fv)
    q = np.add.reduceat(vx[fv], fs[:-1]) / cnt[:, None]
    a, b = vx[fv] - q[fid], vx[fv[nxt]] - q[fid]
    t = 0.5 * np.cross(a, b)
    S = np.add.reduceat(t, fs[:-1])
    w = np.einsum("ij,ij->i", t, S[fid])
    xf = q + np.add.reduceat(w[:, None] * (a + b), fs[:-1]) / (3 * np.add.reduceat(w, fs[:-1]))[:, None]
    np.testing.assert_allclose(v["areas"], S, rtol=0, atol=1e-14 * scale**2)
    np.testing.assert_allclose(v["centroids"], xf, rtol=0, atol=1e-12 * scale)
    # each face planar: on the bisector of its generators (pointing from a to b) or on its clip plane
    gen = fb[fid] >= 0
    d = points[np.maximum(fb, 0)] - points[fa]
    m = 0.5 * (points[np.maximum(fb, 0)] + points[fa])
    # (the distance to the bisector of a pair |d| apart is the Voronoi property's equidistance error
    # times r / |d|: bounded to 1e-12 for pairs not nearer than 1e-3 of the scale, relatively beyond)
    dn = np.linalg.norm(d[fid], axis=1)
    off = np.einsum("ij,ij->i", vx[fv] - m[fid], d[fid])
    assert (np.abs(off[gen]) <= 1e-12 * scale * np.maximum(dn[gen], 1e-3 * scale)).all()
    assert (np.einsum("ij,ij->i", S, d)[fb >= 0] > 0).all()
    sf = np.maximum(-1 - fb, 0)
    assert np.abs(c[sf[fid]] - np.einsum("ij,ij->i", vx[fv], n[sf[fid]]))[~gen].max(initial=0) <= 1e-13 * scale
    assert (np.einsum("ij,ij->i", S, n[sf])[fb < 0] > 0).all()
    # cells: the signs say which side; each face in exactly its cells' lists
    cf = v["cell_faces"]
    kc = np.repeat(np.arange(nl), np.diff(v["cell_start"]))
    sign = np.concatenate(v["signs"]) if nl else np.empty(0, int)
    assert np.array_equal(np.concatenate(v["cells"]), cf)
    assert np.all(np.where(sign > 0, fa[cf], fb[cf]) == kc)
    both = (fb >= 0) & (fb < nl)
    assert np.array_equal(np.bincount(cf, minlength=nf), np.where(both, 2, 1))
    # closure: sum of outward area vectors zero; the divergence theorem sum_f S_f . x_f = 3 V
    Sc = np.zeros((nl, 3))
    np.add.at(Sc, kc, sign[:, None] * S[cf])
    assert np.abs(Sc).max() <= 1e-13 * scale**2, np.abs(Sc).max()
    div = np.bincount(kc, sign * np.einsum("ij,ij->i", v["areas"][cf], v["centroids"][cf]), minlength=nl) / 3.0
    assert np.abs(div - v["volumes"]).max() <= 1e-13 * scale**3, np.abs(div - v["volumes"]).max()
    # volume and centroid from the loops (tetrahedra generator - vertex mean - edge)
    rep = cnt[cf]
    inc = np.repeat(np.arange(len(cf)), rep)
    e = np.arange(rep.sum()) - np.repeat(np.cumsum(rep) - rep, rep) + np.repeat(fs[cf], rep)
    k, f = kc[inc], cf[inc]
    xc, Q, A, B = points[k], q[f], vx[fv[e]], vx[fv[nxt[e]]]
    tv = sign[inc] * np.einsum("ij,ij->i", Q - xc, np.cross(A - xc, B - xc)) / 6.0
    vol = np.bincount(k, tv, minlength=nl)
    assert np.abs(vol - v["volumes"]).max() <= 1e-13 * scale**3
    mom = np.stack([np.bincount(k, tv * (xc + Q + A + B)[:, d] / 4.0, minlength=nl) for d in range(3)], axis=1)
    np.testing.assert_allclose(v["cell_centroids"], mom / vol[:, None], rtol=0, atol=1e-10 * scale)
    # closed surfaces: every outward directed edge of a cell once, and its reverse too
    u, ww = np.where(sign[inc] > 0, fv[e], fv[nxt[e]]), np.where(sign[inc] > 0, fv[nxt[e]], fv[e])
    keys = (k.astype(np.int64) * nv + u) * nv + ww
    assert len(np.unique(keys)) == len(keys)
    assert np.isin((k.astype(np.int64) * nv + ww) * nv + u, keys).all()
    # the Voronoi property: no generator nearer to a vertex than the cells' own, and the cells sharing
    # a vertex have equidistant generators
    kv = np.unique(k.astype(np.int64) * nv + fv[e])
    kk, vv = kv // nv, kv % nv
    dk = np.linalg.norm(points[kk] - vx[vv], axis=1)
    dnear = cKDTree(points).query(vx)[0]
    assert (dk <= dnear[vv] + 1e-12 * scale).all(), (dk - dnear[vv]).max()
    hi, lo = np.full(nv, -np.inf), np.full(nv, np.inf)
    np.maximum.at(hi, vv, dk)
    np.minimum.at(lo, vv, dk)
    assert (hi - lo).max() <= 1e-12 * scale, (hi - lo).max()


def canonical_cells(v, points, perm=None):
    """Per original point id: its volume, centroid and, per face (keyed by the neighbour's original id
    or the clip plane), the outward loop's coordinates from its lexicographically smallest vertex
    and the outward area vector and face centroid: everything that must not depend on the order."""
    out = {}
    ids = np.arange(len(points)) if perm is None else perm
    for k, (fs, sg, nb) in enumerate(zip(v["cells"], v["signs"], v["neighbours"])):
        faces = {}
        for f, s, j in zip(fs, sg, nb):
            loop = v["faces"][f] if s > 0 else v["faces"][f][::-1]
            p = v["vertices"][loop]
            s0 = min(range(len(p)), key=lambda i: tuple(p[i]))
            key = int(ids[j]) if j >= 0 else int(j)
            faces[key] = (np.roll(p, -s0, axis=0).tobytes(), (s * v["areas"][f]).tobytes(), v["centroids"][f].tobytes())
        out[int(ids[k])] = (v["volumes"][k].tobytes(), v["cell_centroids"][k].tobytes(), faces)
    return out


@pytest.mark.parametrize("n", [1, 2, 10, 100, 1000])
def test_random_unit_cube(n):
    x = random_in(UNIT, n, seed=n)
    v = svph.voronoi3d(x)
    check_tessellation(v, x)
    assert v["merged"] == 0


def test_random_1e4_volumes():
    x = np.random.default_rng(5).random((10_000, 3))
    v = svph.voronoi3d(x)
    assert abs(v["volumes"].sum() - 1.0) <= 1e-12
    S = np.zeros((len(x), 3))
    for k, (fs, sg) in enumerate(zip(v["cells"], v["signs"])):
        S[k] = (v["areas"][fs] * sg[:, None]).sum(0)
    assert np.abs(S).max() <= 1e-13


@pytest.mark.slow
def test_random_1e5_volumes():
    x = np.random.default_rng(6).random((100_000, 3))
    v = svph.voronoi3d(x)
    assert abs(v["volumes"].sum() - 1.0) <= 1e-12
    assert len(v["cells"]) == 100_000


@pytest.mark.parametrize("k", [1, 2, 3, 6, 10])
def test_lattice_exact_cubes(k):
    """A cubic lattice is co-spherical everywhere (8 points on each sphere): the degeneracy rule
    collapses every zero-length edge and zero-area face, so each cell is exactly the cube of side 1/k
    around its point: 6 square faces, (k + 1)^3 vertices, 3 k^2 (k + 1) faces in all."""
    x = lattice(k)
    v = svph.voronoi3d(x)
    check_tessellation(v, x)
    assert all(len(c) == 6 for c in v["cells"])
    assert all(len(f) == 4 for f in v["faces"])
    assert len(v["vertices"]) == (k + 1) ** 3
    assert len(v["faces"]) == 3 * k * k * (k + 1)
    assert len(v["edges"]) == 3 * k * (k + 1) ** 2
    np.testing.assert_allclose(v["volumes"], 1.0 / k**3, rtol=1e-12)
    if k >= 2:
        assert v["merged"] >= (k - 1) ** 3


def test_lattice_box_not_cube():
    """A k x l x m lattice in a box of another shape: exact boxes."""
    lo, hi = np.array([-1.0, 0.5, 2.0]), np.array([1.0, 1.0, 5.0])
    k = np.array([4, 3, 5])
    g = lo + (np.indices(k).reshape(3, -1).T + 0.5) / k * (hi - lo)
    v = svph.voronoi3d(g, planes=(lo, hi))
    check_tessellation(v, g, box_planes(lo, hi))
    assert all(len(c) == 6 for c in v["cells"])
    np.testing.assert_allclose(v["volumes"], np.prod((hi - lo) / k), rtol=1e-12)


def test_jittered_lattice():
    x = lattice(8, jitter=0.3, seed=2)
    v = svph.voronoi3d(x)
    check_tessellation(v, x)
    assert v["merged"] == 0


def test_bcc_and_fcc_lattices():
    """Body- and face-centred cubic lattices: co-spherical too (truncated octahedra, rhombic
    dodecahedra) -- valid tessellations whose interior cells all have the same volume."""
    k = 4
    cube = (np.indices((k, k, k)).reshape(3, -1).T + 0.25) / k
    bcc = np.vstack([cube, cube + 0.5 / k])
    fcc = np.vstack([cube, cube + [0.5 / k, 0.5 / k, 0], cube + [0.5 / k, 0, 0.5 / k], cube + [0, 0.5 / k, 0.5 / k]])
    for x, per in ((bcc, 2), (fcc, 4)):
        v = svph.voronoi3d(x)
        check_tessellation(v, x)
        interior = np.all((x > 1.5 / k) & (x < 1 - 1.5 / k), axis=1)
        np.testing.assert_allclose(v["volumes"][interior], 1.0 / (per * k**3), rtol=1e-12)


def sphere_points(m, seed, radius=0.3, centre=0.5):
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(m, 3))
    return centre + radius * d / np.linalg.norm(d, axis=1)[:, None]


@pytest.mark.parametrize("case", ["octahedron", "cube", "icosahedron", "random-sphere"])
@pytest.mark.parametrize("with_centre", [True, False])
def test_cospherical(case, with_centre):
    """Points on one sphere (with or without its centre): every tetrahedron of the hull of the sphere
    points has the same circumcentre (without the centre they all meet in one vertex)."""
    if case == "octahedron":
        s = np.vstack([np.eye(3), -np.eye(3)])
    elif case == "cube":
        s = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)]) / np.sqrt(3)
    elif case == "icosahedron":
        t = (1 + 5**0.5) / 2
        s = np.array([[0, a, b * t] for a in (-1, 1) for b in (-1, 1)] + [[a, b * t, 0] for a in (-1, 1) for b in (-1, 1)]
                     + [[b * t, 0, a] for a in (-1, 1) for b in (-1, 1)]) / np.sqrt(1 + t * t)
    else:
        s = (sphere_points(60, 3) - 0.5) / 0.3
    x = 0.5 + 0.3 * s
    if with_centre:
        x = np.vstack([x, [[0.5, 0.5, 0.5]]])
    v = svph.voronoi3d(x)
    check_tessellation(v, x)
    if not with_centre:  # all the cells meet at the sphere's centre, one vertex
        d = np.linalg.norm(v["vertices"] - 0.5, axis=1)
        assert np.sum(d < 1e-12) == 1


def test_points_on_the_boundary():
    """Generators exactly on the faces, on the edges and at the corners of the box."""
    rng = np.random.default_rng(1)
    face = rng.random((20, 3))
    face[np.arange(20), rng.integers(0, 3, 20)] = rng.integers(0, 2, 20)
    edge = rng.random((10, 3))
    for r in edge:
        a, b = rng.choice(3, 2, replace=False)
        r[a], r[b] = rng.integers(0, 2, 2)
    corners = np.array([[0, 0, 0], [1, 1, 1], [1, 0, 0], [0, 1, 1]], float)
    x = np.unique(np.vstack([face, edge, corners, random_in(UNIT, 30, seed=4)]), axis=0)
    v = svph.voronoi3d(x)
    check_tessellation(v, x)


def regular_polyhedron_planes(kind, r=1.0, centre=0.0):
    if kind == "tetrahedron":
        nrm = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float)
    elif kind == "octahedron":
        nrm = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)], float)
    else:  # an icosphere-like polyhedron: 162 planes tangent to the sphere of radius r
        t = (1 + 5**0.5) / 2
        nrm = np.array([[0, a, b * t] for a in (-1, 1) for b in (-1, 1)] + [[a, b * t, 0] for a in (-1, 1) for b in (-1, 1)]
                       + [[b * t, 0, a] for a in (-1, 1) for b in (-1, 1)], float)
        nrm /= np.linalg.norm(nrm, axis=1)[:, None]
        hull = ConvexHull(nrm)
        for _ in range(2):  # subdivide twice: 12 -> 42 -> 162 vertices
            mids = {}
            for tri in hull.simplices:
                for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
                    mids[(min(a, b), max(a, b))] = None
            new = np.array([nrm[a] + nrm[b] for a, b in mids])
            nrm = np.vstack([nrm, new / np.linalg.norm(new, axis=1)[:, None]])
            hull = ConvexHull(nrm)
    nrm = nrm / np.linalg.norm(nrm, axis=1)[:, None]
    return np.c_[nrm, r + nrm @ (np.ones(3) * centre)]


@pytest.mark.parametrize("kind", ["tetrahedron", "octahedron", "sphere-162"])
@pytest.mark.parametrize("n", [5, 500])
def test_convex_polyhedron_domain(kind, n):
    planes = regular_polyhedron_planes(kind, r=0.4, centre=0.5)
    x = random_in(planes, n, seed=7)
    v = svph.voronoi3d(x, planes=planes)
    check_tessellation(v, x, planes)


def test_shifted_box_domain():
    lo, hi = np.array([-3.0, 10.0, 0.25]), np.array([-1.0, 10.5, 4.0])
    planes = box_planes(lo, hi)
    x = random_in(planes, 300, seed=8)
    v = svph.voronoi3d(x, planes=(lo, hi))
    check_tessellation(v, x, planes)


def test_ghost_generators_shape_but_get_no_cells():
    """Generators beyond nlocal (ghosts) shape the cells but have none: with the mirror images in
    x = 0 of every point the cells next to that plane are closed on the plane itself."""
    x = random_in(UNIT, 200, seed=6)
    mirror = x * [-1, 1, 1]
    v = svph.voronoi3d(np.vstack([x, mirror]), planes=([-1, 0, 0], [1, 1, 1]), nlocal=200)
    assert len(v["cells"]) == 200
    np.testing.assert_allclose(v["volumes"].sum(), 1.0, rtol=1e-12)
    found = 0
    for k, nb in enumerate(v["neighbours"]):
        for j, f in zip(nb, v["cells"][k]):
            if j == k + 200:
                found += 1
                assert np.abs(v["vertices"][v["faces"][f], 0]).max() <= 1e-15
    assert found > 20


def test_order_independent():
    """The same points in any order give the same cells bit for bit: per point the same neighbours,
    face loops (from the smallest vertex), area vectors, face centroids, volume and centroid (a
    lattice: degenerate; random: generic; jittered; co-spherical; points on the boundary)."""
    sets = [lattice(5), random_in(UNIT, 400, seed=9), lattice(6, jitter=0.2, seed=4),
            np.vstack([sphere_points(40, 1), [[0.5, 0.5, 0.5]]]), sphere_points(30, 2),
            np.vstack([random_in(UNIT, 50, seed=3), [[0, 0, 0], [1, 0.5, 0.5], [0.5, 1, 1]]])]
    for x in sets:
        v0 = svph.voronoi3d(x)
        c0 = canonical_cells(v0, x)
        for seed in (1, 2):
            perm = np.random.default_rng(seed).permutation(len(x))
            v1 = svph.voronoi3d(x[perm])
            assert canonical_cells(v1, x[perm], perm) == c0


def test_order_independent_with_ghosts():
    x = random_in(UNIT, 150, seed=10)
    g = np.vstack([x, x * [-1, 1, 1], x * [1, -1, 1]])
    planes = ([-1, -1, 0], [1, 1, 1])
    v0 = svph.voronoi3d(g, planes=planes, nlocal=150)
    perm = np.random.default_rng(3).permutation(150)
    gp = np.vstack([x[perm], x[perm] * [-1, 1, 1], x[perm] * [1, -1, 1]])
    full = np.r_[perm, 150 + perm, 300 + perm]
    v1 = svph.voronoi3d(gp, planes=planes, nlocal=150)
    assert canonical_cells(v1, gp, full) == canonical_cells(v0, g)


@pytest.mark.parametrize("case", ["random", "lattice", "jittered", "shell"])
def test_append_equals_full_compute(case):
    """The void pass inserts its points into the kept triangulation (SVPHVoronoi3DComputeAppend, the
    circumcentres of the tetrahedra the insertion left in place taken over): the cells of the locals
    are those of one compute over all the points, bit for bit. The appended points lie where void
    generators do, beyond the locals and among them (a lattice: degenerate)."""
    if case == "random":
        x = random_in(UNIT, 300, seed=21)
        extra = random_in(UNIT, 40, seed=22)
    elif case == "lattice":
        x = lattice(6)
        x = x[np.linalg.norm(x, axis=1) < 0.8]
        extra = lattice(6)[np.linalg.norm(lattice(6), axis=1) >= 0.8][::3]
    elif case == "jittered":
        x = lattice(6, jitter=0.2, seed=4)
        keep = x[:, 0] < 0.6
        x, extra = x[keep], x[~keep][::2]
    else:
        x = np.vstack([sphere_points(60, 3), [[0.5, 0.5, 0.5]]])
        extra = sphere_points(40, 4, radius=0.45)
    pts = np.vstack([x, extra])
    nl = len(x)
    full = svph.voronoi3d(pts, nlocal=nl)
    app = svph.voronoi3d(pts, nlocal=nl, append=nl)
    assert canonical_cells(app, pts) == canonical_cells(full, pts)
    assert app["merged"] == full["merged"]
    # without the kept circumcentres (a tessellator that is not appendable: every one computed again)
    app0 = svph.voronoi3d(pts, nlocal=nl, append=nl, appendable=False)
    assert canonical_cells(app0, pts) == canonical_cells(full, pts)
    # and a first pass with a few of the others too (the solver's first pass holds ghosts)
    app2 = svph.voronoi3d(pts, nlocal=nl, append=nl + len(extra) // 2)
    assert canonical_cells(app2, pts) == canonical_cells(full, pts)


def test_wall_images_beyond_the_own_change_no_cell():
    """The solver triangulates, of the wall images, only each local's own mirror across one wall
    (src/tess/tess3d.c, GeneratorsWithin()): a point of the domain is nearer a generator than that
    generator's mirror, so the other images (of other particles, across two walls) shape no cell.
    Against all seven images of every point (three walls of a corner): the same cells, the same
    neighbours among the locals, face by face to round-off (the wall vertices come from other
    tetrahedra), on random and lattice points."""
    for x in (random_in(UNIT, 200, seed=31), lattice(5), lattice(5, jitter=0.1, seed=2)):
        nl = len(x)
        signs = [np.array(s) for s in ((-1, 1, 1), (1, -1, 1), (1, 1, -1), (-1, -1, 1), (-1, 1, -1), (1, -1, -1), (-1, -1, -1))]
        allimg = np.vstack([x] + [x * s for s in signs])
        own = np.vstack([x] + [x * s for s in signs[:3]])  # the single mirrors (a local's own)
        va = svph.voronoi3d(allimg, nlocal=nl)  # clipped to the unit cube: walls x, y, z = 0
        vo = svph.voronoi3d(own, nlocal=nl)
        np.testing.assert_allclose(vo["volumes"], va["volumes"], rtol=0, atol=1e-15)
        np.testing.assert_allclose(vo["cell_centroids"], va["cell_centroids"], rtol=0, atol=1e-14)
        for k in range(nl):
            def faces(v, ximg):
                out = {}
                for f, sg, j in zip(v["cells"][k], v["signs"][k], v["neighbours"][k]):
                    key = tuple(np.round(ximg[j], 12)) if j >= 0 else int(j)
                    out[key] = sg * v["areas"][f]
                return out
            fa, fo = faces(va, allimg), faces(vo, own)
            big = {q for q, A in fa.items() if np.linalg.norm(A) > 1e-13}
            assert big == {q for q, A in fo.items() if np.linalg.norm(A) > 1e-13}
            for q in big:
                np.testing.assert_allclose(fo[q], fa[q], rtol=0, atol=1e-14)


def test_duplicate_points_are_an_error():
    x = random_in(UNIT, 20, seed=2)
    x = np.vstack([x, x[7]])
    with pytest.raises(svph.Error, match=r"Duplicate generator positions: particle (7|20) and particle (7|20) \(global ids\) both at \("):
        svph.voronoi3d(x)


def test_duplicate_ghost_is_named():
    x = random_in(UNIT, 20, seed=2)
    with pytest.raises(svph.Error, match=r"Duplicate generator positions: particle \d+ and particle \d+ \(global ids; one of them a boundary image\)"):
        svph.voronoi3d(np.vstack([x, x[3]]), nlocal=20)


def test_point_outside_is_an_error():
    x = np.vstack([random_in(UNIT, 20, seed=2), [[0.5, 1.2, 0.5]]])
    with pytest.raises(svph.Error, match=r"Particle 20 at \(0.5, 1.2, 0.5\) lies outside the domain, 0.2 beyond clip plane 3"):
        svph.voronoi3d(x)


def test_unbounded_planes_are_an_error():
    x = random_in(UNIT, 5, seed=2)
    with pytest.raises(svph.Error, match="do not bound a finite region"):
        svph.voronoi3d(x, planes=box_planes()[:5])
    with pytest.raises(svph.Error, match="bound no region"):
        svph.voronoi3d(x, planes=np.vstack([box_planes(), [[1, 0, 0, -1]]]))


def test_check_tessellation_has_teeth():
    """The checker itself refuses a tessellation with one interior vertex moved by 1e-7, with two
    generators swapped, or with one face's sign flipped in one cell."""
    x = random_in(UNIT, 100, seed=12)
    v = svph.voronoi3d(x)
    check_tessellation(v, x)
    vx = v["vertices"]
    interior = np.flatnonzero(np.all((vx > 0.1) & (vx < 0.9), axis=1))
    moved = dict(v, vertices=vx.copy())
    moved["vertices"][interior[0]] += [1e-7, 0, 0]
    with pytest.raises(AssertionError):
        check_tessellation(moved, x)
    swapped = x.copy()
    swapped[[3, 4]] = swapped[[4, 3]]
    with pytest.raises(AssertionError):
        check_tessellation(v, swapped)
    flipped = dict(v, signs=[s.copy() for s in v["signs"]])
    flipped["signs"][5][0] *= -1
    with pytest.raises(AssertionError):
        check_tessellation(flipped, x)


# ---------------------------------------------------------------------------------------------------
# Fuzzing: random and degenerate point sets, every one checked by check_tessellation. FUZZ_SETS sets per
# family and seed block; the quick suite runs every family on the first block, the slow one on all.
# ---------------------------------------------------------------------------------------------------
FUZZ_BLOCKS, FUZZ_SETS = 6, 40
OCTA = regular_polyhedron_planes("octahedron", r=0.45, centre=0.5)


def fuzz_set(family, rng):
    """(points, clip planes) of one fuzz case of a family."""
    if family == "random":
        planes = UNIT if rng.random() < 0.6 else OCTA
        return random_in(planes, int(rng.integers(1, 120)), int(rng.integers(1 << 31))), planes
    if family == "lattice":  # k x l x m cells: co-spherical octuples everywhere
        k = rng.integers(1, 6, size=3)
        return (np.indices(k).reshape(3, -1).T + 0.5) / k, UNIT
    if family == "spheres":  # m points on a sphere (+ the centre, + a second sphere)
        c = 0.35 + 0.3 * rng.random(3)
        pts = sphere_points(int(rng.integers(4, 40)), int(rng.integers(1 << 31)), radius=0.25, centre=c)
        if rng.random() < 0.5:
            pts = np.vstack([pts, [c]])
        if rng.random() < 0.5:
            pts = np.vstack([pts, sphere_points(int(rng.integers(4, 20)), int(rng.integers(1 << 31)), radius=0.1, centre=c)])
        return pts, UNIT
    if family == "near-duplicates":  # pairs 1e-12 .. 1e-9 apart
        base = random_in(UNIT, int(rng.integers(2, 40)), int(rng.integers(1 << 31)))
        k = int(rng.integers(1, len(base) + 1))
        d = 10.0 ** rng.uniform(-12, -9, size=k)
        u = rng.normal(size=(k, 3))
        twins = base[:k] + d[:, None] * u / np.linalg.norm(u, axis=1)[:, None]
        pts = np.vstack([base, twins])
        return pts[np.all((pts > 1e-13) & (pts < 1 - 1e-13), axis=1)], UNIT
    if family == "boundary":  # points exactly on faces, edges, corners
        m = int(rng.integers(1, 30))
        pts = rng.random((m, 3))
        for r in pts:
            r[rng.choice(3, int(rng.integers(1, 4)), replace=False)] = rng.integers(0, 2)
        pts = np.vstack([pts, random_in(UNIT, int(rng.integers(0, 30)), int(rng.integers(1 << 31)))])
        return np.unique(pts, axis=0), UNIT
    if family == "clusters":  # a cluster 1e-6 wide inside a sparse set
        c = 0.2 + 0.6 * rng.random(3)
        cl = c + 1e-6 * (rng.random((int(rng.integers(2, 30)), 3)) - 0.5)
        sparse = random_in(UNIT, int(rng.integers(1, 25)), int(rng.integers(1 << 31)))
        return np.vstack([cl, sparse]), UNIT
    raise ValueError(family)


FUZZ_FAMILIES = ("random", "lattice", "spheres", "near-duplicates", "boundary", "clusters")


@pytest.mark.parametrize("block", [pytest.param(b, marks=pytest.mark.slow) if b >= 1 else b for b in range(FUZZ_BLOCKS)])
@pytest.mark.parametrize("family", FUZZ_FAMILIES)
def test_fuzz(family, block):
    rng = np.random.default_rng([FUZZ_FAMILIES.index(family), block, 3])
    for case in range(FUZZ_SETS):
        pts, planes = fuzz_set(family, rng)
        if case % 2:
            pts = pts[rng.permutation(len(pts))]
        try:
            v = svph.voronoi3d(pts, planes=planes)
            check_tessellation(v, pts, planes)
        except Exception as e:  # name the case: the seed and the points reproduce it
            raise AssertionError(f"{family} block {block} case {case}: {len(pts)} points\n{pts!r}") from e


@pytest.mark.parametrize("seed", range(10))
def test_fuzz_true_duplicates_refused(seed):
    """A point given twice (any position, any order) is an error naming both ids."""
    rng = np.random.default_rng(seed)
    pts = random_in(UNIT, int(rng.integers(2, 60)), seed)
    i = int(rng.integers(len(pts)))
    pts = np.vstack([pts, pts[i]])[rng.permutation(len(pts) + 1)]
    j, k = np.flatnonzero((pts == pts[np.argmax((pts[:, None] == pts[None]).all(-1).sum(1))]).all(1))
    with pytest.raises(svph.Error, match=rf"Duplicate generator positions: particle ({j} and particle {k}|{k} and particle {j}) \(global ids\) both at \("):
        svph.voronoi3d(pts)
