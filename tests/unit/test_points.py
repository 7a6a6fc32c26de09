"""Unit tests of the ``points`` problem (problems/points.c): a uniform ideal gas on a chosen point set.

* 1D lattice at rest (walls, periodic, open sides at P_ext = P0) and in uniform translation
  (periodic): the run stays on the exact uniform state to round-off; open sides at P_ext = 0 do not
  (the control that shows the round-off checks can fail);
* equal masses m = rho0 |domain| / N (the talk's 1/400 for 400 points in the unit square);
* every distribution (lattice, jittered, random, quantised) in a box, a convex polygon and a disk:
  the requested count, distinct points, all strictly inside the domain, and the cells tiling it;
* the quantised set lies on the 2^16 x 2^16 grid (2^32 in 1D) and repeated grid points are redrawn;
* the disk's polygon area and its relative error (K/2 sin(2 pi/K) - pi)/pi in the report;
* every bad input is a PETSc error naming the option.
"""
import math

import numpy as np
import pytest

import svph

BASE = {"svph_problem_type": "points"}
EXE_BASE = ("-svph_problem_type", "points")
POLYGON = [0.0, 0.0, 2.0, 0.0, 1.5, 1.0, 0.2, 1.2]  # convex, counter-clockwise, bounding box [0,2]x[0,1.2]


def points(**opts):
    """Set up a points scene; return positions (n, dim), masses, volumes and the dimension."""
    with svph.Solver(dict(BASE, **opts)) as s:
        dim = s.dim
        x = s.field("x").reshape(-1, dim)
        return x, s.field("m"), s.field("vol"), dim


def polygon_of(domain, sides=64, radius=1.0, center=(0.0, 0.0)):
    """The domain's boundary as a counter-clockwise vertex array, as the problem builds it."""
    if domain == "polygon":
        return np.array(POLYGON).reshape(-1, 2)
    if domain == "disk":
        a = 2 * np.pi * np.arange(sides) / sides
        return np.column_stack([center[0] + radius * np.cos(a), center[1] + radius * np.sin(a)])
    return np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


def distance_inside(x, poly):
    """Signed distance of each point to the boundary of the convex CCW polygon (> 0 inside)."""
    a, b = poly, np.roll(poly, -1, axis=0)
    e = b - a
    cross = e[None, :, 0] * (x[:, None, 1] - a[None, :, 1]) - e[None, :, 1] * (x[:, None, 0] - a[None, :, 0])
    return (cross / np.linalg.norm(e, axis=1)[None, :]).min(axis=1)


def polygon_area(poly):
    return 0.5 * abs(np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1]))


def lattice_centres(lo, hi, nx, ny):
    dx = (np.asarray(hi) - np.asarray(lo)) / [nx, ny]
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="xy")  # x fastest, as the problem
    return np.column_stack([lo[0] + (i.ravel() + 0.5) * dx[0], lo[1] + (j.ravel() + 0.5) * dx[1]]), dx


# --------------------------------------------------------------------------- 1D: the uniform state
ROUNDOFF = 1e-13


def max_error(rep):
    return max(rep["errors"][k][n] for k in ("rho", "v", "P", "eps") for n in ("L1", "Linf"))


@pytest.mark.parametrize("bc,extra", [("wall", ()), ("periodic", ()), ("open", ("-svph_open_pressure", 1.0))],
                         ids=["wall", "periodic", "open-Pext=P0"])
def test_1d_lattice_at_rest_stays_uniform(run_svph, bc, extra):
    rep = run_svph(None, *EXE_BASE, "-svph_points_dim", 1, "-svph_problem_n", 50,
                   "-svph_points_distribution", "lattice", "-svph_points_bc", bc, *extra,
                   "-ts_max_time", 0.05).report
    assert rep["dim"] == 1 and rep["n_particles"] == 50 and rep["steps"] >= 3
    assert abs(rep["t_final"] - 0.05) < 1e-14
    assert max_error(rep) <= ROUNDOFF, rep["errors"]
    pp = rep["problem_params"]
    assert pp["bc"] == [bc] and pp["n"] == 50 and pp["distribution"] == "lattice"
    assert pp["eps0"] == pytest.approx(1.0 / (0.4 * 1.0), rel=1e-15)  # P0 / ((gamma - 1) rho0), gamma 1.4


def test_1d_open_free_surface_moves(run_svph):
    """Control: open sides at P_ext = 0 are a free surface, so the same run leaves the uniform state.
    (Short: the end particles soon leave the clip interval [0, 1], see the problem's notes.)"""
    rep = run_svph(None, *EXE_BASE, "-svph_points_dim", 1, "-svph_problem_n", 50,
                   "-svph_points_distribution", "lattice", "-ts_max_time", 0.01, timeout=60).report
    assert rep["errors"]["v"]["Linf"] > 1e-2


def test_1d_uniform_translation_periodic(run_svph):
    """v0 != 0 on a periodic line: the exact solution is the translated uniform state (rho0, v0, P0)."""
    rep = run_svph(None, *EXE_BASE, "-svph_points_dim", 1, "-svph_problem_n", 40,
                   "-svph_points_distribution", "lattice", "-svph_points_bc", "periodic",
                   "-svph_points_v0", 0.7, "-svph_points_rho0", 2.0, "-svph_points_p0", 0.5,
                   "-svph_eos_gamma", 5.0 / 3.0, "-svph_points_lo", -1.0, "-svph_points_hi", 2.0,
                   "-ts_max_time", 0.2).report
    assert rep["steps"] >= 3
    assert max_error(rep) <= 1e-12, rep["errors"]
    pp = rep["problem_params"]
    assert pp["v0"] == [0.7] and pp["rho0"] == 2.0 and pp["p0"] == 0.5
    assert pp["lo"] == [-1.0] and pp["hi"] == [2.0] and pp["domain_area"] == 3.0
    assert pp["eps0"] == pytest.approx(0.5 / ((2.0 / 3.0) * 2.0), rel=1e-14)
    assert rep["diagnostics"]["domain_area"] == 3.0
    assert rep["conservation"]["mass"] == pytest.approx(2.0 * 3.0, rel=1e-14)


# --------------------------------------------------------------------------- masses
def test_1d_lattice_positions_and_masses():
    x, m, vol, dim = points(svph_points_dim=1, svph_problem_n=30, svph_points_distribution="lattice",
                            svph_points_lo=-1.0, svph_points_hi=2.0, svph_points_rho0=2.0)
    assert dim == 1 and len(x) == 30
    np.testing.assert_allclose(x[:, 0], -1.0 + (np.arange(30) + 0.5) * 0.1, rtol=0, atol=1e-15)
    np.testing.assert_allclose(m, 2.0 * 3.0 / 30, rtol=1e-15)


def test_talk_masses_400_in_unit_square():
    """The talk's set: m = 1/400 for 400 points in [0,1]^2, whatever their positions."""
    x, m, vol, dim = points(svph_points_distribution="quantised")
    assert dim == 2 and len(x) == 400
    np.testing.assert_allclose(m, 1.0 / 400, rtol=1e-15)


def test_disk_masses_use_the_polygon_area():
    x, m, vol, _ = points(svph_points_domain="disk", svph_points_disk_sides=12, svph_points_rho0=3.0,
                          svph_problem_n=250)
    area = polygon_area(polygon_of("disk", sides=12))
    assert len(x) == 250
    np.testing.assert_allclose(m, 3.0 * area / 250, rtol=1e-14)
    assert vol.sum() == pytest.approx(area, rel=1e-12)


# --------------------------------------------------------------------------- 2D point sets
DOMAINS = {
    "box": {},
    "polygon": {"svph_points_domain": "polygon", "svph_points_polygon": POLYGON},
    "disk": {"svph_points_domain": "disk"},
}


def expected_lattice_count(domain, nx=20, ny=20):
    poly = polygon_of(domain)
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    c, _ = lattice_centres(lo, hi, nx, ny)
    return int(np.count_nonzero(distance_inside(c, poly) > 1e-12 * (hi - lo).max()))


@pytest.mark.parametrize("domain", sorted(DOMAINS))
@pytest.mark.parametrize("dist", ["lattice", "jittered", "random", "quantised"])
def test_2d_distribution_count_distinct_inside(domain, dist):
    opts = dict(DOMAINS[domain], svph_points_distribution=dist)
    if dist in ("random", "quantised"):
        opts["svph_problem_n"] = 300
    x, m, vol, dim = points(**opts)
    poly = polygon_of(domain)
    size = (poly.max(axis=0) - poly.min(axis=0)).max()
    expected = 300 if dist in ("random", "quantised") else expected_lattice_count(domain)
    assert dim == 2
    assert len(x) == expected
    assert len(np.unique(x, axis=0)) == len(x), "repeated positions"
    assert distance_inside(x, poly).min() > 1e-12 * size
    area = polygon_area(poly)
    np.testing.assert_allclose(m, area / len(x), rtol=1e-14)
    assert vol.sum() == pytest.approx(area, rel=1e-12), "the cells must tile the domain (clip polygon)"


def test_2d_lattice_from_problem_n_and_from_nx_ny():
    x, *_ = points(svph_points_distribution="lattice", svph_problem_n=144)
    c, _ = lattice_centres([0, 0], [1, 1], 12, 12)
    np.testing.assert_allclose(x, c, rtol=0, atol=1e-15)
    x, *_ = points(svph_points_distribution="lattice", svph_points_nx=8, svph_points_ny=5,
                   svph_points_lo=[-1.0, 2.0], svph_points_hi=[3.0, 2.5])
    c, _ = lattice_centres([-1.0, 2.0], [3.0, 2.5], 8, 5)
    np.testing.assert_allclose(x, c, rtol=0, atol=1e-15)


def test_2d_polygon_lattice_keeps_the_inside_points_in_order():
    x, *_ = points(svph_points_distribution="lattice", **DOMAINS["polygon"])
    poly = polygon_of("polygon")
    c, _ = lattice_centres(poly.min(axis=0), poly.max(axis=0), 20, 20)
    keep = distance_inside(c, poly) > 1e-12 * 2.0
    assert keep.sum() < 400
    np.testing.assert_allclose(x, c[keep], rtol=0, atol=1e-14)


@pytest.mark.parametrize("domain", ["box", "disk"])
def test_2d_jittered_within_its_lattice_cell(domain):
    jitter = 0.3
    x, *_ = points(svph_points_distribution="jittered", svph_points_jitter=jitter, **DOMAINS[domain])
    poly = polygon_of(domain)
    c, dx = lattice_centres(poly.min(axis=0), poly.max(axis=0), 20, 20)
    c = c[distance_inside(c, poly) > 1e-12 * (poly.max(axis=0) - poly.min(axis=0)).max()]
    assert x.shape == c.shape
    d = np.abs(x - c) / dx
    assert d.max() <= jitter + 1e-12
    assert d.max() > 0.8 * jitter and d.mean() > 0.3 * jitter  # displaced, roughly U(-1,1) * jitter


def test_2d_random_reproducible_and_seeded():
    a, *_ = points(svph_problem_n=500)
    b, *_ = points(svph_problem_n=500)
    c, *_ = points(svph_problem_n=500, svph_points_seed=7)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    for z in (a, c):  # uniform: a quarter of the points in each quadrant, within 4.5 sigma
        q = np.histogram2d(z[:, 0], z[:, 1], bins=2, range=[[0, 1], [0, 1]])[0].ravel() / len(z)
        assert np.abs(q - 0.25).max() < 4.5 * math.sqrt(0.25 * 0.75 / len(z))


@pytest.mark.parametrize("domain", ["box", "polygon"])
def test_2d_quantised_on_the_grid(domain):
    x, *_ = points(svph_points_distribution="quantised", svph_problem_n=1000, **DOMAINS[domain])
    poly = polygon_of(domain)
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    k = (x - lo) / (hi - lo) * 2**16 - 0.5
    np.testing.assert_allclose(k, np.round(k), rtol=0, atol=1e-6)
    assert k.min() >= 0 and k.max() <= 2**16 - 1


def test_1d_quantised_redraws_repeated_grid_points(run_svph):
    """2e5 draws from 2^32 sites repeat a few (about N^2/2^33): the set must still be N distinct
    grid points. -info reports how many were redrawn, so this run really exercises the redraw."""
    n = 200000
    r = run_svph(None, *EXE_BASE, "-svph_points_dim", 1, "-svph_points_distribution", "quantised",
                 "-svph_problem_n", n, "-ts_max_steps", 0, "-info")
    line = [s for s in r.stdout.splitlines() if "repeated grid points redrawn" in s]
    assert len(line) == 1, r.stdout[-2000:]
    assert int(line[0].split("quantised:")[1].split()[0]) > 0
    assert r.report["n_particles"] == n
    x, *_ = points(svph_points_dim=1, svph_points_distribution="quantised", svph_problem_n=n)
    assert len(x) == n and len(np.unique(x[:, 0])) == n
    k = x[:, 0] * 2.0**32 - 0.5
    np.testing.assert_allclose(k, np.round(k), rtol=0, atol=1e-3)


# --------------------------------------------------------------------------- the report
@pytest.mark.parametrize("sides", [3, 7, 64])
def test_disk_area_error_in_params(run_svph, sides):
    R = 2.5
    rep = run_svph(None, *EXE_BASE, "-svph_points_domain", "disk", "-svph_points_disk_sides", sides,
                   "-svph_points_disk_radius", R, "-svph_points_disk_center", "1,-1",
                   "-svph_problem_n", 200, "-ts_max_steps", 0).report
    pp = rep["problem_params"]
    exact_area = 0.5 * sides * R * R * math.sin(2 * math.pi / sides)
    assert pp["domain"] == "disk" and pp["disk_sides"] == sides and pp["disk_radius"] == R
    assert pp["disk_center"] == [1.0, -1.0]
    assert pp["polygon_area"] == pytest.approx(exact_area, rel=1e-13)
    assert pp["area_error_rel"] == pytest.approx((0.5 * sides * math.sin(2 * math.pi / sides) - math.pi) / math.pi, rel=1e-10)
    assert rep["diagnostics"]["domain_area"] == pytest.approx(exact_area, rel=1e-13)


def test_box_params_and_per_axis_boundaries(run_svph):
    r = run_svph(None, *EXE_BASE, "-svph_points_bc", "wall", "-svph_points_bc_x", "periodic",
                 "-svph_points_lo", "-1,2", "-svph_points_hi", "3,2.5", "-svph_points_v0", "0,0",
                 "-svph_problem_n", 200, "-ts_max_steps", 0, "-svph_view")
    pp = r.report["problem_params"]
    assert pp["domain"] == "box" and pp["lo"] == [-1.0, 2.0] and pp["hi"] == [3.0, 2.5]
    assert pp["bc"] == ["periodic", "wall"]
    assert pp["distribution"] == "random" and pp["seed"] == 14892042 and pp["n"] == 200
    assert pp["domain_area"] == pytest.approx(2.0, rel=1e-15) and pp["gamma"] == 1.4
    assert "Domain axis 0: [-1., 3.], boundaries periodic / periodic" in r.stdout
    assert "Domain axis 1: [2., 2.5], boundaries wall / wall" in r.stdout


def test_points_2d_options_file(run_svph):
    """options/points-2d.opts: the talk's 400-point quantised set; SVPH reproduces constants, and
    linear fields with the RK correction (method.md 10.1)."""
    rep = run_svph("points-2d.opts").report
    assert rep["problem"] == "points" and rep["dim"] == 2 and rep["n_particles"] == 400
    assert rep["problem_params"]["distribution"] == "quantised" and rep["problem_params"]["bc"] == ["open", "open"]
    opts = svph.parse_options_file(str(svph_root() / "options" / "points-2d.opts"))
    with svph.Solver(opts) as s:
        x = s.field("x").reshape(-1, 2)
        assert s.field("vol").sum() == pytest.approx(1.0, rel=1e-13)
        f, _ = s.interpolate(np.ones(len(x)))
        np.testing.assert_allclose(f, 1.0, rtol=0, atol=1e-13)
        lin = 1.0 + 0.5 * x[:, 0] + 2.0 * x[:, 1]
        f, _ = s.interpolate(lin, rk=True)
        np.testing.assert_allclose(f, lin, rtol=0, atol=1e-12)
        f, _ = s.interpolate(lin, rk=False)
        assert np.abs(f - lin).max() > 1e-3  # without RK a linear field is not reproduced on random points


def svph_root():
    import pathlib
    return pathlib.Path(__file__).resolve().parents[2]


# --------------------------------------------------------------------------- bad input
BAD = [
    (("-svph_points_rho0", 0), "-svph_points_rho0"),
    (("-svph_points_rho0", -1), "-svph_points_rho0"),
    (("-svph_points_p0", -0.5), "-svph_points_p0"),
    (("-svph_problem_n", 1), "-svph_problem_n"),
    (("-svph_points_distribution", "lattice", "-svph_points_nx", 1, "-svph_points_ny", 1), "-svph_points_nx"),
    (("-svph_points_distribution", "lattice", "-svph_points_nx", 0), "-svph_points_nx"),
    (("-svph_points_distribution", "lattice", "-svph_points_ny", -3), "-svph_points_ny"),
    (("-svph_points_distribution", "lattice", "-svph_problem_n", 500), "-svph_problem_n"),
    (("-svph_points_domain", "polygon", "-svph_points_polygon", "0,0,1,0,0,1",
      "-svph_points_distribution", "lattice", "-svph_points_nx", 2, "-svph_points_ny", 2), "-svph_points_distribution"),
    (("-svph_points_distribution", "jittered", "-svph_points_jitter", -0.1), "-svph_points_jitter"),
    (("-svph_points_distribution", "jittered", "-svph_points_jitter", 0.5), "-svph_points_jitter"),
    (("-svph_points_domain", "disk", "-svph_points_disk_sides", 2), "-svph_points_disk_sides"),
    (("-svph_points_domain", "disk", "-svph_points_disk_radius", 0), "-svph_points_disk_radius"),
    (("-svph_points_domain", "disk", "-svph_points_disk_radius", -2), "-svph_points_disk_radius"),
    (("-svph_points_lo", "1,0", "-svph_points_hi", "0,1"), "-svph_points_lo"),
    (("-svph_points_lo", "0,0", "-svph_points_hi", "1,0"), "-svph_points_hi"),
    (("-svph_points_dim", 1, "-svph_points_lo", "0,0"), "-svph_points_lo"),
    (("-svph_points_v0", 1), "-svph_points_v0"),
    (("-svph_points_domain", "polygon", "-svph_points_polygon", "0,0,1,0,1"), "-svph_points_polygon"),
    (("-svph_points_domain", "polygon", "-svph_points_polygon", "0,0,1,0"), "-svph_points_polygon"),
    (("-svph_points_domain", "polygon"), "-svph_points_polygon"),
    (("-svph_points_domain", "disk", "-svph_points_bc", "wall"), "-svph_points_bc"),
    (("-svph_points_domain", "disk", "-svph_points_bc_x", "periodic"), "-svph_points_bc_x"),
    (("-svph_points_domain", "polygon", "-svph_points_polygon", "0,0,1,0,0,1", "-svph_points_bc_y", "wall"), "-svph_points_bc_y"),
    (("-svph_points_dim", 4), "-svph_points_dim"),
    (("-svph_points_dim", 3, "-svph_points_domain", "disk"), "-svph_points_dim"),
    (("-svph_points_dim", 0), "-svph_points_dim"),
    (("-svph_points_dim", 1, "-svph_points_domain", "disk"), "-svph_points_dim"),
    (("-svph_points_dim", 1, "-svph_points_domain", "polygon", "-svph_points_polygon", "0,0,1,0,0,1"), "-svph_points_domain"),
]


def error_message(stderr):
    """The message of the PETSc error: the first line of the driver's two-line error (class: message)."""
    lines = [ln.split("PETSC ERROR:", 1)[1].strip() for ln in stderr.splitlines() if "PETSC ERROR:" in ln]
    return lines[0] if lines else ""


@pytest.mark.parametrize("args,option", BAD, ids=[" ".join(map(str, a)) for a, _ in BAD])
def test_bad_input_names_the_option(run_svph, args, option):
    r = run_svph(None, *EXE_BASE, *args, "-ts_max_steps", 0, check=False)
    assert r.returncode != 0
    assert option in error_message(r.stderr), r.stderr[-3000:]


def test_nonconvex_polygon_is_rejected(run_svph):
    r = run_svph(None, *EXE_BASE, "-svph_points_domain", "polygon", "-svph_points_polygon",
                 "0,0,1,0,1,1,0.9,0.2", "-ts_max_steps", 0, check=False)
    msg = error_message(r.stderr)
    assert r.returncode != 0 and "-svph_points_polygon" in msg and "convex" in msg, r.stderr[-3000:]
