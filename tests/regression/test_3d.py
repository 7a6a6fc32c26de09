"""SVPH and SPH in 3D (issue 12): the 3D tessellation in the solver (src/tess/tess3d.c) and the same hydro
code paths as 1D/2D.

* Sod in the thin periodic slab (options/sod-3d.opts at 40 x 3 x 3): the extruded 1D lattice, so every
  column is one 1D particle and the x profile must be the 1D run's at -svph_problem_n 40
  -svph_riemann_equal_mass false (dimensional consistency). Measured (SVPH): the column means differ
  from the 1D particles by 6.2e-3 (rho), 9.5e-3 (P), 2.6e-2 (v_x) on average over the columns (the two
  runs take different steps: 36 vs 59); L1 of rho, v, P vs exact 0.92x, 0.93x, 0.96x the 1D ones; the
  columns stay flat (std of rho 5e-7 of the jump, |v_y|, |v_z| 3e-7). SPH's L1 is 2x its 1D one (its
  isotropic h on the lattice the rarefaction stretches in x: a strict xfail, as in 2D).
* Conservation of mass, momentum and energy to round-off (SVPH and SPH).
* A uniform state at rest on random points (masses rho V) stays at rest to 1e-13.
* The cells of random, lattice and jittered points tile the box (walls, periodic, open) to 1e-12, are
  closed (sum_f S_f = 0 per cell, from the face list and from the DMPlex cones and geometry Vec).
* Constants interpolated exactly; linear fields exactly with the RK correction (open box).
* 1, 2 and 4 ranks agree to 1e-10 on a small 3D Sod (SVPH and SPH) and on a small spherical Noh (void
  generators on the open outer sphere).
* Spherical Sedov in the octant (options/sedov-sph-3d.opts) and spherical Noh (options/noh-sph-3d.opts):
  the measured shock radii, plateaus and symmetry as regression bounds (docs/3d.md)."""
import ctypes

import numpy as np
import pytest

import svph
from svph import runner
from svph.runner import max_rel_diff

NX, NY = 40, 3
METHODS = ["svph", "sph"]
GROUPS3 = (("x", "y", "z"), ("vx", "vy", "vz"), ("rho",), ("P",), ("eps",))
SPH_REASON = ("3D SPH's isotropic h = n_h (m/rho)^{1/3} on the lattice the rarefaction stretches in x only: "
              "L1(rho, v, P) is 2.0x the 1D run's at NX 40 (the 2D slab's 1.5x, tests/regression/test_sod_2d.py)")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    cache, d = {}, tmp_path_factory.mktemp("sod3d")

    def _run(tag, opts, *args, np_=1):
        if tag not in cache:
            cache[tag] = runner.run(*args, options_file=opts, np=np_, cwd=d, tag=tag, csv=True, timeout=600)
        return cache[tag]

    return _run


def run3d(runs, method, *extra, np_=1):
    return runs(f"3d-{method}-{np_}-{'-'.join(map(str, extra))}", "sod-3d.opts", "-svph_method_type", method,
                "-svph_riemann_nx", NX, "-svph_riemann_ny", NY, *extra, np_=np_)


def run1d(runs, method):
    return runs(f"1d-{method}", "sod-1d.opts", "-svph_method_type", method, "-svph_riemann_equal_mass", "false",
                "-svph_problem_n", NX)


def columns(res, key):
    """Per lattice column (ids grow with x, NY^2 per column) the mean and the std of a field."""
    p = res.particles()
    col = p["id"] // (NY * NY)
    v = p[key]
    return np.array([v[col == c].mean() for c in range(NX)]), np.array([v[col == c].std() for c in range(NX)])


def test_same_method_settings_as_1d():
    """sod-3d.opts differs from sod-1d.opts only in the problem's layout, not in the method."""
    one, three = (svph.parse_options_file(str(runner.ROOT / "options" / f)) for f in ("sod-1d.opts", "sod-3d.opts"))
    layout = ("svph_riemann_dim", "svph_riemann_nx", "svph_riemann_ny", "svph_riemann_ly", "svph_riemann_equal_mass", "svph_problem_n")
    strip = lambda o: {k: v for k, v in o.items() if k not in layout}
    assert strip(one) == strip(three)
    assert three["svph_riemann_dim"] == "3" and three["svph_riemann_equal_mass"] == "false"


@pytest.mark.parametrize("method", METHODS)
def test_runs_and_tiles_the_slab(runs, method):
    """To t = 0.2 on 40 x 3 x 3 particles; the cells tile the slab [0,1] x [0, 3 dx]^2 (the tessellation
    box reaches a period beyond the periodic sides) with no open face; masses rho dx^3."""
    r = run3d(runs, method).report
    pp = r["problem_params"]
    assert r["dim"] == 3 and pp["dim"] == 3 and r["n_particles"] == NX * NY * NY
    assert abs(r["t_final"] - 0.2) < 1e-14 and r["steps"] > 10
    assert abs(pp["ly"] - NY / NX) < 1e-15
    if method == "svph":
        assert abs(r["tessellation"]["volume"] - pp["ly"] ** 2) <= 1e-12 * pp["ly"] ** 2
        assert r["tessellation"]["n_open_faces"] == 0 and r["tessellation"]["n_cells"] == NX * NY * NY
    m = run3d(runs, method).particles()["m"]
    assert sorted(set(np.round(m / m.min(), 12))) == [1.0, 8.0]


def test_svph_profile_matches_1d(runs):
    """Dimensional consistency: the column means of the 3D SVPH run against the 1D particles of the same
    lattice, mean |difference| over the columns <= 1.3x measured (rho 6.2e-3, P 9.5e-3, v_x 2.6e-2), and
    L1 of rho, v, P vs the exact solution within 20 % of the 1D run's (0.92x, 0.93x, 0.96x)."""
    three, one = run3d(runs, "svph"), run1d(runs, "svph")
    p1 = one.particles()
    p1 = p1[np.argsort(p1["id"])]
    for k3, k1, bound in (("rho", "rho", 8e-3), ("P", "P", 1.25e-2), ("vx", "vx", 3.4e-2), ("x", "x", 2e-3)):
        mean3, _ = columns(three, k3)
        d = np.abs(mean3 - p1[k1]).mean()
        assert d <= bound, (k3, d, bound)
    for f in ("rho", "v", "P"):
        e3, e1 = three.report["errors"][f]["L1"], one.report["errors"][f]["L1"]
        assert abs(e3 / e1 - 1.0) <= 0.2, (f, e3, e1, e3 / e1)


@pytest.mark.xfail(strict=True, reason=SPH_REASON)
def test_sph_l1_matches_1d(runs):
    three, one = run3d(runs, "sph").report["errors"], run1d(runs, "sph").report["errors"]
    for f in ("rho", "v", "P"):
        assert abs(three[f]["L1"] / one[f]["L1"] - 1.0) <= 0.2, (f, three[f]["L1"], one[f]["L1"])


@pytest.mark.parametrize("method", METHODS)
def test_flat_in_y_and_z(runs, method):
    """Every column carries one state: the std of rho over a column <= 1e-5 of the jump (measured SVPH
    6e-7, SPH 4e-16), |v_y|, |v_z| <= 1e-5 (SVPH 3e-7, SPH 1.5e-14). (Two rows per axis, 2 x 2, is
    unstable in 2D and 3D alike: the zig-zag mode of a period of two particles grows from round-off.)"""
    res = run3d(runs, method)
    _, srho = columns(res, "rho")
    assert srho.max() <= 1e-5 * (1.0 - 0.125), srho.max()
    p = res.particles()
    assert max(np.abs(p["vy"]).max(), np.abs(p["vz"]).max()) <= 1e-5


@pytest.mark.parametrize("method", METHODS)
def test_conservation(runs, method):
    """Mass and energy drift <= 1e-12 relative, momentum (wall impulse booked) <= 1e-12 (measured SVPH
    1e-14 / 1e-18, SPH 8e-15 / 2e-19); the walls' y, z impulse and sum m v_y, m v_z are round-off."""
    res = run3d(runs, method)
    c = res.report["conservation"]
    assert c["energy_exact"] is True
    assert c["mass_rel"] <= 1e-12 and c["energy_rel"] <= 1e-12 and c["momentum_abs"] <= 1e-12, c
    assert c["boundary_impulse"][0] > 1e-4 and max(abs(c["boundary_impulse"][1]), abs(c["boundary_impulse"][2])) <= 1e-15
    p = res.particles()
    assert abs(np.sum(p["m"] * p["vy"])) <= 1e-15 and abs(np.sum(p["m"] * p["vz"])) <= 1e-15


@pytest.mark.mpi
@pytest.mark.parametrize("nranks", [2, 4])
@pytest.mark.parametrize("method", METHODS)
def test_ranks_agree(runs, method, nranks):
    """1 and 2 or 4 ranks (oversubscribed) on the 3D Sod to t = 0.05: the final particles agree to 1e-10
    relative (measured on 4 ranks: SVPH 6e-13, SPH 1.5e-15), the same steps, and the conservation of one rank."""
    one = run3d(runs, method, "-ts_max_time", 0.05)
    two = run3d(runs, method, "-ts_max_time", 0.05, np_=nranks)
    assert two.report["n_ranks"] == nranks and two.report["steps"] == one.report["steps"]
    diff = max_rel_diff(one, two, groups=GROUPS3)
    assert diff <= 1e-10, diff
    c = two.report["conservation"]
    assert c["mass_rel"] <= 1e-13 and c["momentum_abs"] <= 1e-14 and c["energy_rel"] <= 1e-13, c
    if method == "svph":
        assert two.report["tessellation"]["volume"] == pytest.approx(one.report["tessellation"]["volume"], rel=1e-12)


# ------------------------------------------------------------------ the points scene in 3D
def points3d(**kw):
    opts = {"svph_problem_type": "points", "svph_points_dim": 3, "svph_problem_n": 300,
            "svph_points_distribution": "random"}
    opts.update({(k if k.startswith("ts_") else f"svph_{k}"): v for k, v in kw.items()})
    return svph.Solver(opts)


@pytest.mark.parametrize("rk", [True, False], ids=["rk", "no-rk"])
@pytest.mark.parametrize("bc", ["periodic", "wall"])
def test_uniform_state_stays_at_rest(rk, bc):
    """Masses rho0 V_i on 300 random points: rho = m/V = rho0 in every cell, the cells are closed and
    the face pressure reproduces constants, so after 5 steps |v| and the displacements are <= 1e-13."""
    with points3d(points_bc=bc, mass_from_volume=1, linear_consistent=int(rk), ts_max_steps=5, ts_max_time=10) as s:
        x0 = s.field("x")
        s.solve()
        r = s.report()
        assert r["steps"] == 5 and r["dim"] == 3
        assert np.abs(s.field("v")).max() <= 1e-13, np.abs(s.field("v")).max()
        assert np.abs(s.field("x") - x0).max() <= 1e-13
        assert r["errors"]["rho"]["Linf"] <= 1e-13 and r["errors"]["P"]["Linf"] <= 1e-12


def test_equal_masses_do_move():
    """Control: equal masses on random points are not a uniform m/V, so the scene above can fail."""
    with points3d(points_bc="periodic", ts_max_steps=3) as s:
        s.solve()
        assert np.abs(s.field("v")).max() > 1e-3


@pytest.mark.parametrize("dist", ["random", "lattice", "jittered"])
@pytest.mark.parametrize("bc", ["wall", "periodic", "open"])
def test_cells_tile_the_box(dist, bc, plex_as_petsc_builds_it):
    """The unit box: volumes sum to 1 to 1e-12; every cell is closed, sum_f S_f = 0 to 1e-13, from the
    face list (walls and open sides) and from the DMPlex (cells -> polygons -> edges -> vertices: each
    cell's cone with its orientations, the face geometry Vec); open faces only on an open box, tagged by
    the side (plane 2 d + 0/1); a lattice gives exact cubes."""
    n = 343 if dist != "random" else 300
    with points3d(points_bc=bc, points_distribution=dist, problem_n=n, ts_max_steps=0) as s:
        s.solve()
        vol, cen = s.cell_geometry()
        assert vol.size == n and np.all(vol > 0)
        assert abs(vol.sum() - 1.0) <= 1e-12
        if dist == "lattice":
            np.testing.assert_allclose(vol, 1.0 / n, rtol=1e-12)
        f = s.faces()
        assert ((f["b"] < 0).sum() > 0) == (bc == "open")
        assert set(np.unique(f["tag"][f["b"] < 0])) == (set(range(6)) if bc == "open" else set())
        if bc != "periodic":  # (a periodic face is listed once, against an image of the other cell)
            S = np.zeros((n, 3))
            np.add.at(S, f["a"], f["area"])
            loc = (f["b"] >= 0) & (f["b"] < n)
            np.add.at(S, f["b"][loc], -f["area"][loc])
            assert np.abs(S).max() <= 1e-13, np.abs(S).max()
        plex = s.tessellation
        try:
            assert plex.getDimension() == 3 and plex.getDepth() == 3
            cs, ce = plex.getHeightStratum(0)
            fs, fe = plex.getHeightStratum(1)
            assert ce - cs == n and fe - fs >= len(f["a"])
            _, fg = s.geometry()
            a = fg.getArray(readonly=True).reshape(-1, 6)
            worst = 0.0
            for c in range(cs, ce):
                Sc = np.zeros(3)
                for q, o in zip(plex.getCone(c), plex.getConeOrientation(c)):
                    assert fs <= q < fe
                    Sc += (1.0 if o >= 0 else -1.0) * a[q - fs, :3]
                worst = max(worst, np.abs(Sc).max())
            assert worst <= 1e-13, worst
            es, ee = plex.getHeightStratum(2)
            assert all(plex.getConeSize(e) == 2 for e in range(es, ee))
            plex_as_petsc_builds_it(plex)  # supports and depth strata as PETSc's Symmetrize / Stratify give them
            assert svph.lib.DMPlexCheckSymmetry(ctypes.c_void_p(plex.handle)) == 0
        finally:
            plex.destroy()


def _object_id(obj):
    """PETSc's id of an object (PetscObjectGetId(): a new object, a new id, whatever its address)."""
    i = ctypes.c_int64()
    assert svph.lib.PetscObjectGetId(ctypes.c_void_p(obj.handle), ctypes.byref(i)) == 0
    return i.value


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("moving", [False, True], ids=["at-rest", "moving"])
def test_plex_reused_only_while_the_topology_holds(dim, moving, plex_as_petsc_builds_it):
    """SVPHTessPlexFromStrata() keeps the plex (the same object, its vertices moved) when the new
    tessellation's cones and orientations equal the last one's, and builds a new one otherwise: a
    uniform state at rest on random points (masses rho V, periodic) moves by round-off and keeps its
    Delaunay graph; with equal masses the points move (0.06-0.1 in two steps) and the graph changes.
    Either way the plex after the steps is the current tessellation's: its vertices are the cell
    vertices, and its supports and depth strata are PETSc's for its cones."""
    opts = {"svph_problem_type": "points", "svph_points_dim": dim, "svph_problem_n": 300,
            "svph_points_distribution": "random", "svph_points_bc": "periodic",
            "svph_mass_from_volume": 0 if moving else 1, "ts_max_steps": 100, "ts_max_time": 10}
    with svph.Solver(opts) as s:
        s.solve(steps=1)
        plex = s.tessellation
        try:
            id0, cones0 = _object_id(plex), [list(plex.getCone(p)) for p in range(*plex.getChart())]
        finally:
            plex.destroy()
        s.solve(steps=2)
        assert s.steps == 3
        vmax = np.abs(s.field("v")).max()
        assert (vmax > 1e-2) if moving else (vmax < 1e-13), vmax
        vx, _ = s.cell_polyhedra() if dim == 3 else s.cell_polygons()
        plex = s.tessellation
        try:
            cones = [list(plex.getCone(p)) for p in range(*plex.getChart())]
            assert (_object_id(plex) == id0) == (not moving) and (cones == cones0) == (not moving)
            assert np.array_equal(plex.getCoordinatesLocal().getArray(readonly=True).reshape(-1, dim), vx)
            plex_as_petsc_builds_it(plex)
            assert svph.lib.DMPlexCheckSymmetry(ctypes.c_void_p(plex.handle)) == 0
        finally:
            plex.destroy()


def test_plex_on_demand_follows_the_steps():
    """3D builds the DMPlex on demand (SVPHTessGetPlex()): steps that never read it leave it stale, and
    SVPHGetTessellation() after them gives the current tessellation's plex: moved vertices, n closed
    cells, and each cell's volume from its plex polygons, 1/3 sum_f o S_f . (x_f - x_i) (x_i the
    generator), equal to the face list's volume to 1e-13 relative."""
    n = 300
    with points3d(points_bc="wall", problem_n=n, ts_max_steps=3, ts_max_time=10) as s:
        plex = s.tessellation
        try:
            x0 = plex.getCoordinatesLocal().getArray(readonly=True).copy()
        finally:
            plex.destroy()
        s.solve()
        assert s.report()["steps"] == 3
        x = s.field("x")
        vol, _ = s.cell_geometry()
        plex = s.tessellation
        try:
            xv = plex.getCoordinatesLocal().getArray(readonly=True)
            assert xv.shape != x0.shape or np.abs(xv - x0).max() > 1e-6  # the plex is not the set-up one
            cs, ce = plex.getHeightStratum(0)
            fs, fe = plex.getHeightStratum(1)
            assert ce - cs == n
            _, fg = s.geometry()
            a = fg.getArray(readonly=True).reshape(-1, 6)
            worst_S = worst_V = 0.0
            for c in range(cs, ce):
                Sc, Vc = np.zeros(3), 0.0
                for q, o in zip(plex.getCone(c), plex.getConeOrientation(c)):
                    sg = 1.0 if o >= 0 else -1.0
                    Sc += sg * a[q - fs, :3]
                    Vc += sg * a[q - fs, :3] @ (a[q - fs, 3:] - x[c]) / 3.0
                worst_S = max(worst_S, np.abs(Sc).max())
                worst_V = max(worst_V, abs(Vc - vol[c]) / vol[c])
            assert worst_S <= 1e-13, worst_S
            assert worst_V <= 1e-13, worst_V
        finally:
            plex.destroy()


@pytest.mark.parametrize("rk", [False, True])
def test_constants_interpolated_exactly(rk):
    """f = 1 on random points in a closed box: the interpolant is 1 to 1e-13, its gradient 0 to 1e-12."""
    with points3d(points_bc="wall", nperh=1.5) as s:
        x = s.field("x")
        fhat, grad = s.interpolate(np.ones(len(x)), rk=rk)
        assert grad.shape == (len(x), 3)
        np.testing.assert_allclose(fhat, 1.0, rtol=0, atol=1e-13)
        np.testing.assert_allclose(grad, 0.0, rtol=0, atol=1e-12)


def test_linear_interpolated_exactly_with_rk():
    """f = 1 + 2x - y + z/2 in the open box (no mirror images): the RK interpolant reproduces f to 1e-12
    and its gradient to 1e-10; without RK the error is above 1e-3."""
    with points3d(points_bc="open", nperh=1.5) as s:
        x = s.field("x")
        f = 1.0 + 2.0 * x[:, 0] - x[:, 1] + 0.5 * x[:, 2]
        fhat, grad = s.interpolate(f, rk=True)
        assert np.abs(fhat - f).max() <= 1e-12 * np.abs(f).max()
        assert np.abs(grad - [2.0, -1.0, 0.5]).max() <= 1e-10
        assert np.abs(s.interpolate(f, rk=False)[0] - f).max() > 1e-3


@pytest.mark.parametrize("method", METHODS)
def test_conservation_random_periodic(run_svph, method):
    """Equal masses on random points in a periodic box (a strongly non-uniform start), 10 steps: mass,
    momentum and energy drift <= 1e-12."""
    r = run_svph(None, "-svph_problem_type", "points", "-svph_points_dim", 3, "-svph_problem_n", 200,
                 "-svph_points_bc", "periodic", "-svph_method_type", method, "-ts_max_steps", 10, "-ts_max_time", 10).report
    c = r["conservation"]
    assert r["steps"] == 10 and c["energy_exact"] is True
    assert c["mass_rel"] <= 1e-12 and c["momentum_abs"] <= 1e-12 and c["energy_rel"] <= 1e-12, c


@pytest.mark.parametrize("args,needle", [
    (["-svph_riemann_dim", "4"], "-svph_riemann_dim 4"),
    (["-svph_riemann_bc", "open"], "-svph_riemann_bc open"),
])
def test_bad_input(run_svph, args, needle):
    r = run_svph("sod-3d.opts", "-ts_max_steps", 0, "-svph_riemann_nx", 10, *args, check=False)
    assert r.returncode != 0 and r.returncode < 128, r
    assert "PETSC ERROR" in r.stderr and needle in r.stderr, r.stderr[:3000]


def test_points_quantised_refused(run_svph):
    r = run_svph(None, "-svph_problem_type", "points", "-svph_points_dim", 3, "-svph_points_distribution", "quantised",
                 "-ts_max_steps", 0, check=False)
    assert r.returncode != 0 and "quantised is 1D or 2D" in r.stderr, r.stderr[:3000]


@pytest.mark.parametrize("extra", [("-svph_method_type", "asph"), ("-svph_visc_type", "tensor")], ids=["asph", "tensor-visc"])
def test_other_paths_conserve(runs, extra):
    """ASPH and SVPH with the tensor viscosity (its dim == 3 branch) on the 3D Sod at 20 x 3 x 3, to
    t = 0.2: mass, momentum and energy to round-off (measured 9e-16 / 4.5e-16 energy)."""
    r = runs(f"3d-{'-'.join(extra)}", "sod-3d.opts", "-svph_riemann_nx", 20, *extra).report
    c = r["conservation"]
    assert abs(r["t_final"] - 0.2) < 1e-14 and r["dim"] == 3
    assert c["mass_rel"] <= 1e-12 and c["energy_rel"] <= 1e-12 and c["momentum_abs"] <= 1e-12, c


# ------------------------------------------------------------------ spherical Sedov in the octant
SEDOV3D_MEASURED = {  # nx: method -> (peak_radius, shock_radius (half height), sector spread)
    8: {"svph": (0.8221, 0.9946, None)},
    12: {"sph": (0.7903, 0.8828, 0.0430)},
    16: {"svph": (0.7821, 0.8652, 0.0690), "sph": (0.7821, 0.8696, 0.0405)},
}


def sedov3d(runs, method, nx):
    return runs(f"sedov3d-{method}-{nx}", "sedov-sph-3d.opts", "-svph_method_type", method, "-svph_sedov_nx", nx).report


def check_sedov3d(r, method, nx):
    """The exact shock radius 0.8 at t_final; the peak and half-height radii and the sector spread as
    measured (bounds: |peak - 0.8| within the measured error + 1 %, half height below 1.02x measured,
    spread below 1.3x measured); energy E/8 + u0 M to 1e-12 and the three walls' impulses equal (octant
    symmetry of the lattice)."""
    d, c = r["diagnostics"], r["conservation"]
    peak, half, spread = SEDOV3D_MEASURED[nx][method]
    assert r["dim"] == 3 and r["problem_params"]["geometry"] == "spherical" and r["n_particles"] == nx**3
    assert d["shock_radius_exact"] == pytest.approx(0.8, rel=1e-9)
    assert abs(d["peak_radius"] - 0.8) <= abs(peak - 0.8) + 0.01, d["peak_radius"]
    assert 0.8 < d["shock_radius"] <= 1.02 * half, d["shock_radius"]
    if spread is not None:
        assert 0.0 <= d["shock_radius_sector_spread"] <= 1.3 * spread, d["shock_radius_sector_spread"]
    assert d["energy_total"] == pytest.approx(d["energy_total_exact"], rel=1e-12)
    assert c["mass_rel"] <= 1e-13 and c["energy_rel"] <= 1e-12 and c["energy_exact"] is True, c
    bi = c["boundary_impulse"]
    assert bi[0] > 0 and max(abs(bi[1] - bi[0]), abs(bi[2] - bi[0])) <= 1e-12 * bi[0], bi


@pytest.mark.parametrize("method,nx", [("svph", 8), ("sph", 12)])
def test_sedov_3d_quick(runs, method, nx):
    """options/sedov-sph-3d.opts coarse: SVPH 8^3 (6 s), SPH 12^3 (3 s). Measured: peak radius 0.822 /
    0.790, half-height radius 0.995 / 0.883 (the front is smeared over two spacings)."""
    check_sedov3d(sedov3d(runs, method, nx), method, nx)


@pytest.mark.slow
@pytest.mark.parametrize("method", METHODS)
def test_sedov_3d_file(runs, method):
    """The scene as the file has it (16^3 = 4096 particles; SVPH 63 s, SPH 9 s): issue 12's target, the
    shock (the density peak, where the similarity solution has its jump) within 3 % of the exact 0.8:
    measured 0.782 (2.2 % inside) for both; the half-height radius of the front smeared over two spacings
    0.865 / 0.870, sector spread 0.069 / 0.041."""
    r = sedov3d(runs, method, 16)
    assert abs(r["diagnostics"]["peak_radius"] / 0.8 - 1.0) <= 0.03, r["diagnostics"]["peak_radius"]
    check_sedov3d(r, method, 16)


# ------------------------------------------------------------------ spherical Noh in the ball octant
def noh3d(runs, method, nr, *extra, np_=1):
    return runs(f"noh3d-{method}-{nr}-{np_}-{'-'.join(map(str, extra))}", "noh-sph-3d.opts", "-svph_method_type", method,
                "-svph_noh_nr", nr, *extra, np_=np_)


def test_noh_3d_voids_close_the_sphere(runs):
    """SVPH, the 8^3 lattice cut at r < 1 (272 particles) to t = 0.2: the void generators close the open
    outer sphere (43 voids; no cell reaches the tessellation box, so every open face lies on a void
    cell, tag 6), the cells' volume is the gas's (0.328, the octant of the ball the gas fills less the
    gaps), mass, momentum and energy to round-off, the three walls' impulses equal to 1e-4 relative
    (measured 6e-5: the lattice is symmetric under a permutation of the axes, the void thinning, in the
    order of the particle ids, is not)."""
    res = noh3d(runs, "svph", 8, "-ts_max_time", 0.2)
    r = res.report
    tess, c = r["tessellation"], r["conservation"]
    assert r["dim"] == 3 and r["problem_params"]["geometry"] == "spherical" and r["n_particles"] == 272
    assert tess["n_voids"] >= 30 and tess["n_open_faces"] > 0
    assert 0.30 < tess["volume"] < 0.36, tess["volume"]
    assert c["mass_rel"] <= 1e-13 and c["energy_rel"] <= 1e-12 and c["momentum_abs"] <= 1e-13, c
    bi = c["boundary_impulse"]
    assert max(abs(bi[1] - bi[0]), abs(bi[2] - bi[0])) <= 1e-4 * abs(bi[0]), bi


@pytest.mark.mpi
@pytest.mark.parametrize("nranks", [2, 4])
def test_noh_3d_ranks_agree(runs, nranks):
    """The scene above on 2 and 4 ranks: the voids of every rank gathered in key order, the same
    particles to 1e-10 (measured 7e-16 on 2 and 4 ranks), the same voids (43) and volume."""
    one = noh3d(runs, "svph", 8, "-ts_max_time", 0.2)
    two = noh3d(runs, "svph", 8, "-ts_max_time", 0.2, np_=nranks)
    assert two.report["n_ranks"] == nranks and two.report["steps"] == one.report["steps"]
    assert max_rel_diff(one, two, groups=GROUPS3) <= 1e-10
    assert two.report["tessellation"]["n_voids"] == one.report["tessellation"]["n_voids"]
    assert two.report["tessellation"]["volume"] == pytest.approx(one.report["tessellation"]["volume"], rel=1e-12)


# the file (C_l = C_q = 0.5) at t 0.6: shock radius, plateau mean, sector spread
NOH3D_MEASURED = {("sph", 20): (0.2213, 47.90, 0.0201), ("svph", 30): (0.1981, 63.20, 0.0026)}


def check_noh3d(r, method, nr):
    """The shock radius, plateau and sector spread within 3 % (radius), 10 % (plateau) and 1.5x (spread)
    of the measured ones; energy to 1e-12."""
    d, c = r["diagnostics"], r["conservation"]
    rs, plateau, spread = NOH3D_MEASURED[(method, nr)]
    assert d["shock_radius_exact"] == pytest.approx(0.2, rel=1e-9) and d["plateau_exact"] == pytest.approx(64.0)
    assert abs(d["shock_radius"] / rs - 1.0) <= 0.03, d["shock_radius"]
    assert abs(d["plateau_mean"] / plateau - 1.0) <= 0.10, d["plateau_mean"]
    assert 0.0 <= d["shock_radius_sector_spread"] <= 1.5 * spread, d["shock_radius_sector_spread"]
    assert c["mass_rel"] <= 1e-13 and c["energy_rel"] <= 1e-12, c


def test_noh_3d_file_sph(runs):
    """options/noh-sph-3d.opts with SPH at 20^3 (7 s): measured shock radius 0.221 (exact 0.2), plateau 47.9
    (exact 64), spread 0.020; a regression bound."""
    check_noh3d(noh3d(runs, "sph", 20).report, "sph", 20)


@pytest.mark.slow
def test_noh_3d_file_svph(runs):
    """options/noh-sph-3d.opts as it is (SVPH, 30^3, about 5 min): issue 12's targets, the shock radius within
    5 % of 0.2 and the plateau within 15 % of 64 (measured 0.198 and 63.2, spread 0.0026), and the regression
    bounds above."""
    r = runs("noh3d-file", "noh-sph-3d.opts").report
    assert r["problem_params"]["nr"] == 30 and r["method"] == "svph"
    assert abs(r["diagnostics"]["shock_radius"] / 0.2 - 1.0) <= 0.05, r["diagnostics"]
    assert abs(r["diagnostics"]["plateau_mean"] / 64.0 - 1.0) <= 0.15, r["diagnostics"]
    check_noh3d(r, "svph", 30)
