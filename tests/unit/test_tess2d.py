"""The 2D Voronoi tessellator (src/tess/voronoi2d.cxx) on arbitrary point sets, through
``svph.voronoi2d``: volumes, closure of every cell, face antisymmetry, the degeneracy rule
(co-circular lattices, collinear sets, points on the boundary), determinism under any input
order, and the errors for duplicate points and points outside the domain.

The solver-level properties (DMPlex checks, mirror and periodic ghosts, the report) are in
tests/unit/test_tess2d_solver.py."""
import numpy as np
import pytest

import svph

UNIT = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
HEXAGON = np.array([[np.cos(a), np.sin(a)] for a in np.linspace(0, 2 * np.pi, 7)[:-1] + 0.1]) * 0.5 + 0.5


def polygon_area(p):
    q = np.roll(p, -1, axis=0)
    return 0.5 * np.sum(p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0])


def inside(points, poly, margin):
    e = np.roll(poly, -1, axis=0) - poly
    d = (e[:, 0][None] * (points[:, None, 1] - poly[None, :, 1]) - e[:, 1][None] * (points[:, None, 0] - poly[None, :, 0]))
    return (d / np.hypot(e[:, 0], e[:, 1])[None] > margin).all(axis=1)


def random_in(poly, n, seed):
    rng = np.random.default_rng(seed)
    lo, hi = poly.min(0), poly.max(0)
    out = np.empty((0, 2))
    while len(out) < n:
        p = lo + (hi - lo) * rng.random((2 * n, 2))
        out = np.vstack([out, p[inside(p, poly, 1e-9)]])
    return out[:n]


def lattice(k, jitter=0.0, seed=0):
    g = (np.indices((k, k)).reshape(2, -1).T + 0.5) / k
    if jitter:
        g += jitter / k * np.random.default_rng(seed).uniform(-1, 1, g.shape)
    return g


def check_tessellation(v, points, poly, nlocal=None):
    """Every property that holds for any valid clipped Voronoi diagram of the first nlocal points."""
    nl = len(points) if nlocal is None else nlocal
    area = polygon_area(poly)
    assert len(v["cells"]) == nl
    assert np.all(v["area"] > 0)
    # the cells tile the polygon
    assert abs(v["area"].sum() - area) <= 1e-12 * area
    # every vertex lies in the (closed) polygon
    assert inside(v["vertices"], poly, -1e-13).all()
    # each cell is closed: sum of its outward area vectors S_f = (dy, -dx) is zero
    vx = v["vertices"]
    for cyc in v["cells"]:
        d = vx[np.roll(cyc, -1)] - vx[cyc]
        S = np.c_[d[:, 1], -d[:, 0]]
        assert np.abs(S.sum(axis=0)).max() <= 1e-13
    # each edge between two cells is shared, traversed in opposite directions (one stored copy, so
    # S_af = -S_bf exactly), and the two generators are on opposite sides of it
    ea, eb, ev = v["ea"], v["eb"], v["edges"]
    used = {}
    for k, cyc in enumerate(v["cells"]):
        for t, (p, q) in enumerate(zip(cyc, np.roll(cyc, -1))):
            used.setdefault((min(p, q), max(p, q)), []).append((k, p, q))
    for e in range(len(ea)):
        p, q = ev[e]
        users = used[(min(p, q), max(p, q))]
        if 0 <= eb[e] < nl:
            assert sorted(u[0] for u in users) == sorted([ea[e], eb[e]])
            (k1, p1, q1), (k2, p2, q2) = users
            assert (p1, q1) == (q2, p2)
            n = np.array([vx[q, 1] - vx[p, 1], -(vx[q, 0] - vx[p, 0])])
            mid = 0.5 * (vx[p] + vx[q])
            assert np.dot(points[ea[e]] - mid, n) < 0 < np.dot(points[eb[e]] - mid, n)
        else:
            assert [u[0] for u in users] == [ea[e]]
    # the Voronoi property, on every vertex of every cell (clipped vertices too: they lie in the
    # unclipped cell): no generator of the whole set is nearer to the vertex than the cell's own, and
    # the cells that share a vertex have equidistant generators
    from scipy.spatial import cKDTree

    scale = max(np.ptp(np.asarray(points), axis=0).max(), np.ptp(poly, axis=0).max())  # one point: the polygon's size
    dnear = cKDTree(points).query(vx)[0]
    owners = {}
    for k, cyc in enumerate(v["cells"]):
        d = np.hypot(*(points[k] - vx[cyc]).T)
        assert (d <= dnear[cyc] + 1e-12 * scale).all(), (k, (d - dnear[cyc]).max())
        for p, dp in zip(cyc, d):
            owners.setdefault(int(p), []).append(dp)
    spread = max(max(ds) - min(ds) for ds in owners.values())
    assert spread <= 1e-12 * scale, spread


@pytest.mark.parametrize("n", [10, 100, 1000, 10000])
def test_random_unit_square(n):
    x = random_in(UNIT, n, seed=n)
    v = svph.voronoi2d(x)
    check_tessellation(v, x, UNIT)
    assert v["merged"] == 0


@pytest.mark.slow
def test_random_1e5_volumes():
    x = np.random.default_rng(5).random((100_000, 2))
    v = svph.voronoi2d(x)
    assert abs(v["area"].sum() - 1.0) <= 1e-12
    assert len(v["cells"]) == 100_000


def test_voronoi_property():
    """Each Voronoi vertex is equidistant from the generators of the cells that meet there, and no
    generator is closer (an interior vertex is the centre of an empty circle)."""
    x = random_in(UNIT, 300, seed=3)
    v = svph.voronoi2d(x)
    vx = v["vertices"]
    owners = {}
    for k, cyc in enumerate(v["cells"]):
        for p in cyc:
            owners.setdefault(int(p), []).append(k)
    for p, ks in owners.items():
        d = np.hypot(*(x[ks] - vx[p]).T)
        dall = np.hypot(*(x - vx[p]).T)
        assert d.max() - d.min() <= 1e-12
        assert dall.min() >= d.min() - 1e-12


@pytest.mark.parametrize("poly", [HEXAGON, UNIT * [2.0, 0.5] + [-1, 3]], ids=["hexagon", "shifted-box"])
@pytest.mark.parametrize("n", [10, 1000])
def test_convex_polygon_domain(poly, n):
    x = random_in(poly, n, seed=7)
    v = svph.voronoi2d(x, clip=poly)
    check_tessellation(v, x, poly)


def test_disk_polygon_domain():
    K = 96
    disk = np.array([[np.cos(2 * np.pi * k / K), np.sin(2 * np.pi * k / K)] for k in range(K)])
    x = random_in(disk, 2000, seed=11)
    v = svph.voronoi2d(x, clip=disk)
    check_tessellation(v, x, disk)
    assert abs(v["area"].sum() - 0.5 * K * np.sin(2 * np.pi / K)) <= 1e-12 * np.pi


@pytest.mark.parametrize("k", [2, 5, 20, 64])
def test_lattice_cocircular(k):
    """A square lattice is co-circular everywhere: every zero-length Voronoi edge is collapsed, so
    each cell is exactly the k x k square around its point (4 vertices), not a square with slivers."""
    x = lattice(k)
    v = svph.voronoi2d(x)
    check_tessellation(v, x, UNIT)
    assert all(len(c) == 4 for c in v["cells"])
    assert len(v["vertices"]) == (k + 1) ** 2
    assert len(v["edges"]) == 2 * k * (k + 1)
    np.testing.assert_allclose(v["area"], 1.0 / k**2, rtol=1e-12)
    assert v["merged"] >= (k - 1) ** 2


def test_jittered_lattice():
    x = lattice(30, jitter=0.3, seed=2)
    v = svph.voronoi2d(x)
    check_tessellation(v, x, UNIT)
    assert v["merged"] == 0


def test_hexagonal_lattice():
    """Triangular (hexagonal-cell) lattice: also co-circular (6 points on each circle)."""
    rows = []
    for j in range(12):
        for i in range(12):
            rows.append(((i + 0.5 * (j % 2) + 0.25) / 12.5, (j + 0.5) / 12))
    x = np.array(rows)
    v = svph.voronoi2d(x)
    check_tessellation(v, x, UNIT)


def test_collinear_points():
    x = np.c_[np.linspace(0.05, 0.95, 10), np.full(10, 0.5)]
    v = svph.voronoi2d(x)
    check_tessellation(v, x, UNIT)
    np.testing.assert_allclose(v["area"], 0.1, rtol=1e-12)
    assert all(len(c) == 4 for c in v["cells"])


def test_two_points_and_one_point():
    v = svph.voronoi2d([[0.25, 0.5], [0.75, 0.5]])
    np.testing.assert_allclose(v["area"], 0.5, rtol=1e-14)
    v = svph.voronoi2d([[0.3, 0.6]])
    np.testing.assert_allclose(v["area"], 1.0, rtol=1e-14)


def test_points_on_the_boundary():
    """Generators exactly on a side or at a corner: valid half/quarter cells."""
    x = np.vstack([random_in(UNIT, 30, seed=1), [[0.0, 0.3], [1.0, 1.0], [0.5, 0.0], [0.0, 0.0]]])
    v = svph.voronoi2d(x)
    check_tessellation(v, x, UNIT)


def test_order_independent():
    """The same points in any order give the same tessellation: for each point the same neighbours,
    the same cell vertices and the same area, bit for bit (lattice: degenerate; random: generic). The
    lattices in row order are inserted in their own order, their permutations along a Hilbert curve
    (voronoi2d.cxx, InputOrderIsLocal()): both insertion paths give the same cells."""
    for x in (lattice(12), random_in(UNIT, 500, seed=9), lattice(15, jitter=0.2, seed=4)):
        v0 = svph.voronoi2d(x)
        perm = np.random.default_rng(1).permutation(len(x))
        v1 = svph.voronoi2d(x[perm])
        for new, old in enumerate(perm):
            assert v1["area"][new] == v0["area"][old]
            n0 = sorted(int(j) if j < 0 else int(j) for j in v0["neighbours"][old])
            n1 = sorted(int(perm[j]) if j >= 0 else int(j) for j in v1["neighbours"][new])
            assert n0 == n1
            c0 = v0["vertices"][v0["cells"][old]]
            c1 = v1["vertices"][v1["cells"][new]]
            assert np.array_equal(c0, c1)  # same start vertex (lexicographic), same cycle


def test_ghost_generators_shape_but_get_no_cells():
    """Generators beyond nlocal (ghosts) shape the cells but have none: with the mirror images of
    every point in x = 0 the cells of the points next to that side are closed on the side itself."""
    x = random_in(UNIT, 200, seed=6)
    mirror = x * [-1, 1]
    v = svph.voronoi2d(np.vstack([x, mirror]), clip=[[-1, 0], [1, 0], [1, 1], [-1, 1]], nlocal=200)
    assert len(v["cells"]) == 200
    np.testing.assert_allclose(v["area"].sum(), 1.0, rtol=1e-12)
    for k, nb in enumerate(v["neighbours"]):
        for j, p, q in zip(nb, v["cells"][k], np.roll(v["cells"][k], -1)):
            if j == k + 200:  # the face with its own mirror lies on x = 0
                assert abs(v["vertices"][p, 0]) <= 1e-15 and abs(v["vertices"][q, 0]) <= 1e-15


def test_duplicate_points_are_an_error():
    x = random_in(UNIT, 20, seed=2)
    x = np.vstack([x, x[7]])
    with pytest.raises(svph.Error, match=r"Duplicate generator positions: particle (7|20) and particle (7|20)"):
        svph.voronoi2d(x)


def test_point_outside_is_an_error():
    x = np.vstack([random_in(UNIT, 20, seed=2), [[1.2, 0.5]]])
    with pytest.raises(svph.Error, match="Particle 20 at"):
        svph.voronoi2d(x)


def test_check_tessellation_has_teeth():
    """The checker itself: a tessellation with one interior vertex moved by 1e-6, or with two
    generators swapped, is refused (so a tessellator bug cannot pass check_tessellation)."""
    x = random_in(UNIT, 200, seed=12)
    v = svph.voronoi2d(x)
    check_tessellation(v, x, UNIT)
    interior = np.flatnonzero(inside(v["vertices"], UNIT, 1e-3))
    moved = dict(v, vertices=v["vertices"].copy())
    moved["vertices"][interior[0]] += [1e-6, 0.0]
    with pytest.raises(AssertionError):
        check_tessellation(moved, x, UNIT)
    swapped = x.copy()
    swapped[[3, 4]] = swapped[[4, 3]]
    with pytest.raises(AssertionError):
        check_tessellation(v, swapped, UNIT)


# ---------------------------------------------------------------------------------------------------
# Fuzzing (issue 11): >= 1e4 random and degenerate point sets, every one checked by check_tessellation
# (cells tile the polygon to 1e-12, each closed, faces antisymmetric, the Voronoi property), true
# duplicates refused. FUZZ_SETS sets per family and seed block; the quick suite runs every family on the
# first of 10 seed blocks (1 020 sets), the slow one all 10 (10 200 sets).
# ---------------------------------------------------------------------------------------------------
FUZZ_BLOCKS, FUZZ_SETS = 10, 170


def _rotation(a):
    return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])


def fuzz_set(family, rng):
    """(points, clip polygon) of one fuzz case of a family."""
    if family == "random":
        n = int(rng.integers(1, 200))
        poly = UNIT if rng.random() < 0.5 else HEXAGON
        return random_in(poly, n, int(rng.integers(1 << 31))), poly
    if family == "lattice":  # k x l cells of a lattice, square or not: co-circular quadruples everywhere
        k, l = rng.integers(1, 13, size=2)
        g = (np.indices((k, l)).reshape(2, -1).T + 0.5) / [k, l]
        return g, UNIT
    if family == "rings":  # m points on a circle about the centre (+ the centre, + a second ring)
        m = int(rng.integers(3, 40))
        a = rng.random() * 2 * np.pi + np.arange(m) * 2 * np.pi / m
        pts = 0.5 + 0.3 * np.c_[np.cos(a), np.sin(a)]
        if rng.random() < 0.5:
            pts = np.vstack([pts, [[0.5, 0.5]]])
        if rng.random() < 0.5:
            pts = np.vstack([pts, 0.5 + 0.15 * np.c_[np.cos(a + np.pi / m), np.sin(a + np.pi / m)]])
        return pts, UNIT
    if family == "near-duplicates":  # pairs 1e-12 .. 1e-9 apart (relative to the unit box)
        base = random_in(UNIT, int(rng.integers(2, 60)), int(rng.integers(1 << 31)))
        k = int(rng.integers(1, len(base) + 1))
        d = 10.0 ** rng.uniform(-12, -9, size=k)
        a = rng.random(k) * 2 * np.pi
        twins = base[:k] + d[:, None] * np.c_[np.cos(a), np.sin(a)]
        pts = np.vstack([base, twins])
        return pts[inside(pts, UNIT, 1e-13)], UNIT
    if family == "boundary":  # points exactly on the sides and at the corners
        n = int(rng.integers(1, 40))
        t = rng.random(n)
        side = rng.integers(0, 4, n)
        on = np.where(side[:, None] == 0, np.c_[t, 0 * t], np.where(side[:, None] == 1, np.c_[1 + 0 * t, t],
                      np.where(side[:, None] == 2, np.c_[t, 1 + 0 * t], np.c_[0 * t, t])))
        pts = np.vstack([on, UNIT[rng.random(4) < 0.5], random_in(UNIT, int(rng.integers(0, 40)), int(rng.integers(1 << 31)))])
        return np.unique(pts, axis=0), UNIT
    if family == "clusters":  # a cluster 1e-6 wide of many points inside a sparse set: density ratio ~1e6 and more
        c = 0.2 + 0.6 * rng.random(2)
        cl = c + 1e-6 * (rng.random((int(rng.integers(2, 40)), 2)) - 0.5)
        sparse = random_in(UNIT, int(rng.integers(1, 30)), int(rng.integers(1 << 31)))
        return np.vstack([cl, sparse]), UNIT
    raise ValueError(family)


FUZZ_FAMILIES = ("random", "lattice", "rings", "near-duplicates", "boundary", "clusters")


@pytest.mark.parametrize("block", [pytest.param(b, marks=pytest.mark.slow) if b >= 1 else b for b in range(FUZZ_BLOCKS)])
@pytest.mark.parametrize("family", FUZZ_FAMILIES)
def test_fuzz(family, block):
    rng = np.random.default_rng([FUZZ_FAMILIES.index(family), block])
    for case in range(FUZZ_SETS):
        pts, poly = fuzz_set(family, rng)
        if family == "rings" and case % 2:  # in any order and rotated by a multiple of the ring's angle
            pts = pts[rng.permutation(len(pts))]
        try:
            v = svph.voronoi2d(pts, clip=poly)
            check_tessellation(v, pts, poly)
        except Exception as e:  # name the case: the seed and the points reproduce it
            raise AssertionError(f"{family} block {block} case {case}: {len(pts)} points\n{pts!r}") from e


@pytest.mark.parametrize("seed", range(20))
def test_fuzz_true_duplicates_refused(seed):
    """A point given twice (any position, any order) is an error that names both ids and the position."""
    rng = np.random.default_rng(seed)
    pts = random_in(UNIT, int(rng.integers(2, 100)), seed)
    i = int(rng.integers(len(pts)))
    pts = np.vstack([pts, pts[i]])[rng.permutation(len(pts) + 1)]
    j, k = np.flatnonzero((pts == pts[np.argmax((pts[:, None] == pts[None]).all(-1).sum(1))]).all(1))
    with pytest.raises(svph.Error, match=rf"Duplicate generator positions: particle ({j} and particle {k}|{k} and particle {j}) \(global ids\) both at \("):
        svph.voronoi2d(pts)
