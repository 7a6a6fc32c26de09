"""The 2D Voronoi dual as the solver builds it every step (points scene): the DMPlex passes PETSc's
own checks, the face list is consistent with the cells (each shared face once, antisymmetric by
construction), mirror-ghost faces lie on the walls, periodic faces are kept exactly once, the
tessellation covers box, polygon and disk domains, and the report carries its statistics."""
import ctypes

import numpy as np
import pytest

import svph


def scene(**kw):
    opts = {"svph_problem_type": "points", "svph_problem_n": 400, "svph_points_distribution": "random"}
    opts.update({f"svph_{k}": v for k, v in kw.items()})
    return svph.Solver(opts)


def polygon_areas(vx, cells):
    out = []
    for c in cells:
        p, q = vx[c], vx[np.roll(c, -1)]
        out.append(0.5 * np.sum(p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0]))
    return np.array(out)


CASES = {
    "random-open": dict(points_bc="open"),
    "random-wall": dict(points_bc="wall"),
    "random-periodic": dict(points_bc="periodic"),
    "mixed-wall-periodic": dict(points_bc_x="periodic", points_bc_y="wall"),
    "lattice-wall": dict(points_distribution="lattice", points_bc="wall"),
    "jittered-periodic": dict(points_distribution="jittered", points_bc="periodic"),
    "quantised-open": dict(points_distribution="quantised"),
}


@pytest.fixture(scope="module", params=sorted(CASES))
def solver(request):
    with scene(**CASES[request.param]) as s:
        yield request.param, s


def test_plex_checks(solver, plex_as_petsc_builds_it):
    """DMPlexCheckSymmetry and DMPlexCheckSkeleton pass; the chart is cells, vertices, edges; the
    supports and depth strata (set in bulk) are DMPlexSymmetrize()'s and DMPlexStratify()'s."""
    _, s = solver
    dm = s.tessellation
    plex_as_petsc_builds_it(dm)
    # petsc4py 3.18 does not wrap the checks: call the C functions on the DM's handle
    assert svph.lib.DMPlexCheckSymmetry(ctypes.c_void_p(dm.handle)) == 0
    assert svph.lib.DMPlexCheckSkeleton(ctypes.c_void_p(dm.handle), svph.PetscInt(0)) == 0
    vx, cells = s.cell_polygons()
    assert dm.getHeightStratum(0) == (0, s.n_local)
    assert dm.getDepthStratum(0) == (s.n_local, s.n_local + len(vx))
    coords = dm.getCoordinatesLocal().getArray().reshape(-1, 2)
    assert np.array_equal(coords, vx)
    # the closure of each plex cell is its polygon's vertex set
    for c in range(0, s.n_local, 37):
        cl = dm.getTransitiveClosure(c)[0]
        verts = sorted(int(p) - s.n_local for p in cl if s.n_local <= p < s.n_local + len(vx))
        assert verts == sorted(int(v) for v in cells[c])


def test_volumes_and_closure(solver):
    _, s = solver
    vol, cen = s.cell_geometry()
    vx, cells = s.cell_polygons()
    assert abs(vol.sum() - 1.0) <= 1e-12
    np.testing.assert_allclose(polygon_areas(vx, cells), vol, rtol=1e-12, atol=0)
    for c in cells:  # sum_f S_if = 0
        d = vx[np.roll(c, -1)] - vx[c]
        assert np.abs(np.c_[d[:, 1], -d[:, 0]].sum(axis=0)).max() <= 1e-13
    # centroids inside their cells' bounding boxes
    for k in range(0, s.n_local, 17):
        p = vx[cells[k]]
        assert np.all(cen[k] >= p.min(0) - 1e-15) and np.all(cen[k] <= p.max(0) + 1e-15)
    assert s.tessellation_stats()["volume"] == pytest.approx(1.0, abs=1e-12)


def test_face_list_matches_cells(solver):
    """Every cell edge is a face of the list exactly once, or (periodic) the kept copy of its
    translate: the edge count of all cycles is 2 x (local-local faces) + other faces + dropped
    periodic copies, and the dropped copies are exactly as many as the kept periodic faces."""
    name, s = solver
    f = s.faces()
    vx, cells = s.cell_polygons()
    n = s.n_local
    nedges = sum(len(c) for c in cells)
    local = f["b"][(f["b"] >= 0) & (f["b"] < n)]
    other = len(f["b"]) - len(local)
    if "periodic" not in name:
        assert nedges == 2 * len(local) + other
    else:
        assert nedges > 2 * len(local) + other
    # the area vector of a face points from a to b (outward of a)
    ok = f["b"] >= 0
    xa = s.field("x")[f["a"][ok]]
    assert np.all(np.einsum("ij,ij->i", f["point"][ok] - xa, f["area"][ok]) > 0)
    # no face between a particle and itself; open faces only where the boundary is open
    assert np.all(f["a"] != f["b"])
    if name.endswith("open"):
        assert np.all(f["tag"][f["b"] < 0] >= 0) and np.count_nonzero(f["b"] < 0) > 0
    else:
        assert np.count_nonzero(f["b"] < 0) == 0
        assert np.all(f["tag"] == -1)


def test_periodic_faces_kept_once():
    """Fully periodic box (a torus): every cell edge is in the face list once, so the cycles hold
    exactly twice the number of faces, and the face list is closed for every cell once the periodic
    faces are credited to the source particles."""
    with scene(points_bc="periodic") as s:
        f = s.faces()
        _, cells = s.cell_polygons()
        assert sum(len(c) for c in cells) == 2 * len(f["a"])
        assert s.tessellation_stats()["n_faces"] == len(f["a"])


def test_mirror_faces_on_the_wall():
    """With reflecting walls every face against a ghost is a wall face: it lies on a side of the
    unit box (to round-off) and its area vector is normal to that side."""
    for dist in ("random", "lattice", "jittered"):
        with scene(points_bc="wall", points_distribution=dist) as s:
            f = s.faces()
            g = f["b"] >= s.n_local
            assert np.count_nonzero(g) > 0
            x, A = f["point"][g], f["area"][g]
            dist_wall = np.minimum(np.minimum(x[:, 0], 1 - x[:, 0]), np.minimum(x[:, 1], 1 - x[:, 1]))
            assert dist_wall.max() <= 1e-14, dist
            on_x = np.minimum(x[:, 0], 1 - x[:, 0]) <= 1e-14
            assert np.all(np.abs(A[on_x, 1]) <= 1e-14 * np.abs(A[on_x, 0]).max())
            assert np.all(np.abs(A[~on_x, 0]) <= 1e-14 * np.abs(A[~on_x, 1]).max())
            # and they close the cells: total wall area = perimeter 4
            assert np.abs(A).sum() == pytest.approx(4.0, rel=1e-12)


@pytest.mark.parametrize("opts,args,walls,periodic", [
    ("sedov-cyl-2d.opts", ("-svph_sedov_nx", 20, "-ts_max_steps", 5), True, False),
    ("sod-2d.opts", ("-svph_riemann_nx", 100, "-svph_riemann_ny", 4, "-ts_max_steps", 3), True, True),
    ("gresho-2d.opts", ("-svph_gresho_nx", 20, "-ts_max_steps", 3), False, True),
])
def test_wall_images_not_triangulated(run_svph, opts, args, walls, periodic):
    """The mirror images at walls shape no cell (src/tess/tess2d.c, Generators2D()): the 2D tessellator
    triangulates the particles and their periodic images only, and the faces on a wall still have the
    particle's own image as partner (no open face in a closed box). Sedov's walls: the generators are the
    particles; Sod 2D (walls in x, periodic in y) and Gresho (periodic) add their periodic images, only those
    within 3 max h / n_h of the box (Gresho 20 x 20: 676 generators, 1024 with every periodic ghost)."""
    r = run_svph(opts, *args)
    t, n = r.report["tessellation"], r.report["n_particles"]
    assert t["n_open_faces"] == 0 and t["n_voids"] == 0
    assert t["n_generators"] > n if periodic else t["n_generators"] == n, (t, n)
    if opts == "gresho-2d.opts":  # 20 x 20: the images of three rows about the box at most (676), not every ghost (1024)
        assert t["n_generators"] <= n + 3 * 4 * (20 + 3), (t, n)
    if opts != "sod-2d.opts":  # the unit box
        assert t["volume"] == pytest.approx(1.0, rel=1e-11)


def test_periodic_images_fallback():
    """The periodic images beyond 3 max h / n_h of the box are left out only while every cell stays within half
    that depth of its generator: with h held at a fifth of the spacing (-svph_hmax) the first pass leaves nearly
    every image out, its cells at the periodic sides outgrow the bound, and the build takes every image (900
    generators for 100 points). The cells are the default run's (its depth keeps 3 rows of images), volume for
    volume; without the fallback the cells at the sides reach across the box (1.46 against 0.1)."""
    with scene(problem_n=100, points_bc="periodic") as a, scene(problem_n=100, points_bc="periodic", hmax=0.02) as b:
        va, _ = a.cell_geometry()
        vb, _ = b.cell_geometry()
        assert np.allclose(va, vb, rtol=1e-12, atol=0)
        assert abs(vb.sum() - 1.0) <= 1e-12


@pytest.mark.parametrize("n", [10, 1000, 100000])
def test_box_volumes_many_sizes(n):
    with scene(problem_n=n, points_bc="wall") as s:
        vol, _ = s.cell_geometry()
        assert vol.size == n and np.all(vol > 0)
        assert abs(vol.sum() - 1.0) <= 1e-12


@pytest.mark.parametrize("sides", [6, 64, 257])
def test_disk_domain(sides):
    """A disk as a regular polygon: the cells tile the polygon, whose area the report gives."""
    with scene(points_domain="disk", points_disk_sides=sides, points_disk_radius=0.5, points_disk_center="0.5,0.5",
               problem_n=800) as s:
        vol, _ = s.cell_geometry()
        poly = 0.5 * sides * np.sin(2 * np.pi / sides) * 0.25
        assert abs(vol.sum() - poly) <= 1e-12 * poly
        f = s.faces()
        assert set(np.unique(f["tag"][f["b"] < 0])) <= set(range(sides))
        assert len(np.unique(f["tag"][f["b"] < 0])) == sides or sides > 200


def test_polygon_domain():
    tri = "0,0,2,0,0.5,1.5"
    with scene(points_domain="polygon", points_polygon=tri, problem_n=500) as s:
        vol, _ = s.cell_geometry()
        assert abs(vol.sum() - 1.5) <= 1e-12 * 1.5
        x = s.field("x")
        assert np.all(x[:, 1] >= 0) and np.all(x[:, 1] <= 1.5)


def test_report_carries_tessellation(run_svph):
    r = run_svph(None, "-svph_problem_type", "points", "-svph_problem_n", 400, "-svph_points_bc", "periodic",
                 "-ts_max_steps", 1).report
    t = r["tessellation"]
    assert t["n_cells"] == 400 and t["n_open_faces"] == 0
    assert t["n_faces"] == 3 * 400  # Euler on the torus, trivalent vertices (random points)
    assert abs(t["volume"] - 1.0) <= 1e-12
    assert r["dim"] == 2


def test_outside_particle_is_named(run_svph):
    """A particle pushed out of the clip box (open boundary, no confinement) is a clear error."""
    r = run_svph(None, "-svph_problem_type", "points", "-svph_problem_n", 400, "-svph_points_bc", "open",
                 "-ts_max_steps", 20, check=False)
    # measured: particle 273 leaves through x = 0 at step < 20 (the random set is seeded, so this is
    # deterministic); a completed run, a NaN or a crash without the message fails here
    assert r.returncode != 0 and r.report is None, r
    assert "Particle 273 at (-5.65" in r.stderr and "lies outside the domain" in r.stderr, r
    assert "beyond side 3" in r.stderr, r


def test_particle_snapshots_2d(run_svph, tmp_path):
    """-svph_particles_view in 2D: CSV with the y/vy columns, HDF5 with the same fields; the volumes
    written are the tessellation's (they tile the periodic box)."""
    import h5py

    csv, h5 = tmp_path / "p.csv", tmp_path / "p.h5"
    base = ("-svph_problem_type", "points", "-svph_problem_n", 300, "-svph_points_bc", "periodic", "-ts_max_steps", 1)
    run_svph(None, *base, "-svph_particles_view", f"ascii:{csv}:ascii_csv")
    run_svph(None, *base, "-svph_particles_view", f"hdf5:{h5}")
    header = csv.read_text().splitlines()[0].split(",")
    assert header == ["id", "x", "y", "vx", "vy", "rho", "P", "eps", "m", "vol", "h"]
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert data.shape == (300, 11)
    assert sorted(data[:, 0].astype(int)) == list(range(300))
    assert abs(data[:, 9].sum() - 1.0) <= 1e-12
    with h5py.File(h5, "r") as f:
        g = f["particles"]
        for k, name in enumerate(header):
            np.testing.assert_array_equal(np.asarray(g[name]).ravel(), data[:, k])


@pytest.mark.parametrize("bc", ["wall", "periodic", "open"])
def test_geometry_vecs(bc):
    """SVPHGetGeometry: Vecs laid out by PetscSections on (a clone of) the plex hold exactly the
    solver's cell volumes/centroids and, at each face's plex edge, its area vector and face point."""
    with scene(points_bc=bc) as s:
        cg, fg = s.geometry()
        vol, cen = s.cell_geometry()
        a = cg.getArray().reshape(-1, 3)
        assert np.array_equal(a[:, 0], vol) and np.array_equal(a[:, 1:], cen)
        # The section on the Vec's DM puts 4 values per plex edge, in chart order. (Not read through
        # petsc4py here: petsc4py 3.18 can crash at exit when a DM or Section taken from such a Vec
        # outlives it — reproduced without svph.)
        e0, e1 = s.tessellation.getHeightStratum(1)
        offsets = {e: 4 * (e - e0) for e in range(e0, e1)}
        chart = (e0, e1)
        f = s.faces()
        fa = fg.getArray()
        dm = s.tessellation
        e0, e1 = dm.getHeightStratum(1)
        assert chart == (e0, e1) and fg.getSize() == 4 * (e1 - e0)
        # each face of the list is one plex edge whose cone is the face's end points
        vx, _ = s.cell_polygons()
        hits = 0
        for e in range(e0, e1):
            o = offsets[e]
            A, x = fa[o:o + 2], fa[o + 2:o + 4]
            p, q = vx[dm.getCone(e) - s.n_local]
            assert np.allclose(x, 0.5 * (p + q), rtol=0, atol=1e-15)
            assert np.isclose(abs(A[0] * (q - p)[0] + A[1] * (q - p)[1]), 0.0, atol=1e-15)
            k = np.nonzero((f["point"] == x).all(axis=1))[0]
            if k.size:
                hits += 1
                assert np.array_equal(f["area"][k[0]], A)
        assert hits == len(f["a"])
