"""The planar Sod tube in 2D (options/sod-2d.opts, method.md 9.2): walls in x, periodic in y, scored
against the exact 1D solution along x. At test resolution (100 columns) in two layouts:

* "mass": the scene's own, equal masses on two square-celled lattices (73 x 6 | 27 x 2);
* "spacing": -svph_riemann_equal_mass false, the 1D equally spaced lattice extruded (50 x 4 | 50 x 4),
  the like-for-like comparison with the 1D run of the same lattice: L1(rho) within 20 %, and every
  column carries one state (no y dependence).

Both run to t = 0.2 for SVPH and SPH and conserve mass, momentum and energy to round-off."""
import numpy as np
import pytest

import svph
from svph import runner

NX = 100
METHODS = ["svph", "sph"]
LAYOUTS = {  # -svph_riemann_ny, the lattices (nx_l, ny_l, nx_r, ny_r), the 1D scene's matching option
    "mass": (6, (73, 6, 27, 2), "true"),
    "spacing": (4, (50, 4, 50, 4), "false"),
}
SPH_REASON = ("2D SPH's isotropic h = n_h sqrt(m/rho) on the lattice the rarefaction stretches in x only: "
              "h/dx = 0.65 at the plateau, the M6 gradient moment sum V (x_i - x_j) dW/dx = 0.83, the star "
              "state is off (P 0.34 vs 0.303) and L1(rho) is 1.5x the 1D one at NX 100, 3x at 200")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Each scene is run once per module: runs(tag, opts, *args, csv=) -> (report, csv path or None)."""
    cache, d = {}, tmp_path_factory.mktemp("sod2d")

    def _run(tag, opts, *args, csv=False):
        if tag not in cache:
            r = runner.run(*args, options_file=opts, cwd=d, tag=tag, csv=csv, timeout=600)
            cache[tag] = (r.report, r.csv)
        return cache[tag]

    return _run


# measured L1 of (rho, v, P) at NX 100, per (method, layout)
L1_MEASURED = {
    ("svph", "mass"): (1.089e-2, 3.164e-2, 1.147e-2), ("svph", "spacing"): (1.218e-2, 2.729e-2, 1.407e-2),
    ("sph", "mass"): (1.461e-2, 2.983e-2, 1.422e-2), ("sph", "spacing"): (1.530e-2, 2.925e-2, 1.815e-2),
}


def run2d(runs, method, layout):
    ny, _, em = LAYOUTS[layout]
    return runs(f"2d-{method}-{layout}", "sod-2d.opts", "-svph_method_type", method, "-svph_riemann_equal_mass", em,
                "-svph_riemann_nx", NX, "-svph_riemann_ny", ny, csv=True)


def run1d(runs, method, layout):
    """The 1D scene with NX particles, the same layout rule and the same method options."""
    return runs(f"1d-{method}-{layout}", "sod-1d.opts", "-svph_method_type", method,
                "-svph_riemann_equal_mass", LAYOUTS[layout][2], "-svph_problem_n", NX)


def particles(rep, csv):
    """The final particles sorted by id (id,x,y,vx,vy,rho,P,eps,m,vol,h) and each one's lattice
    column: ids grow with x, ny_l per column on the left, ny_r on the right."""
    d = np.loadtxt(csv, delimiter=",", skiprows=1)
    d = d[np.argsort(d[:, 0])]
    pp, gid = rep["problem_params"], d[:, 0].astype(int)
    nl = pp["nx_l"] * pp["ny_l"]
    col = np.where(gid < nl, gid // pp["ny_l"], pp["nx_l"] + (gid - nl) // pp["ny_r"])
    return d, col


def test_same_method_settings_as_1d():
    """sod-2d.opts differs from sod-1d.opts only in the problem's layout, not in the method."""
    one, two = (svph.parse_options_file(str(runner.ROOT / "options" / f)) for f in ("sod-1d.opts", "sod-2d.opts"))
    layout = ("svph_riemann_dim", "svph_riemann_nx", "svph_riemann_ny", "svph_riemann_ly", "svph_riemann_equal_mass", "svph_problem_n")
    strip = lambda o: {k: v for k, v in o.items() if k not in layout}
    assert strip(one) == strip(two)
    assert two["svph_riemann_dim"] == "2"


@pytest.mark.parametrize("layout", LAYOUTS)
@pytest.mark.parametrize("method", METHODS)
def test_runs_to_final_time(runs, method, layout):
    """2D to t = 0.2 on the lattices of the layout, Ly = ny left x-spacings; no particle on the
    diaphragm; equal masses to the rounding of the right rows (or rho dx dy); the cells tile the strip
    (the tessellation box reaches a period beyond y = 0 and Ly, so periodic cells are not clipped);
    the contact diagnostics are those of the particles' x."""
    r, csv = run2d(runs, method, layout)
    pp, (ny, lat, _) = r["problem_params"], LAYOUTS[layout]
    assert r["dim"] == 2 and r["method"] == method and pp["dim"] == 2
    assert (pp["nx_l"], pp["ny_l"], pp["nx_r"], pp["ny_r"]) == lat
    assert r["n_particles"] == lat[0] * lat[1] + lat[2] * lat[3]
    assert abs(r["t_final"] - 0.2) < 1e-14 and r["steps"] > 10
    assert abs(pp["ly"] - ny * 0.5 / lat[0]) < 1e-15
    assert abs(r["tessellation"]["volume"] - pp["ly"]) <= 1e-12 * pp["ly"]
    assert r["tessellation"]["n_open_faces"] == 0
    for f, measured in zip(("rho", "v", "P"), L1_MEASURED[(method, layout)]):
        assert r["errors"][f]["L1"] < 1.3 * measured, (f, r["errors"][f], measured)
    d, _ = particles(r, csv)
    near = np.abs(d[:, 1] - r["diagnostics"]["x_contact"]) < 0.05  # the diagnostics read x, not y
    assert abs(r["diagnostics"]["x_contact"] - (0.5 + 0.2 * pp["vstar"])) < 1e-9
    assert abs(r["diagnostics"]["contact_pressure_dev_max"] - np.abs(d[near, 6] - pp["pstar"]).max()) < 1e-9
    m = d[:, 8]
    if layout == "mass":
        assert m.max() / m.min() - 1.0 < 0.02
    else:
        assert sorted(set(np.round(m / m.min(), 12))) == [1.0, 8.0]


@pytest.mark.parametrize("method", ["svph", pytest.param("sph", marks=pytest.mark.xfail(strict=True, reason=SPH_REASON))])
def test_l1_matches_1d(runs, method):
    """On the extruded 1D lattice, L1 of rho, v and P of the 2D run are within 20 % of the 1D run's
    (SVPH: 0.94x, 1.01x, 0.94x)."""
    two = run2d(runs, method, "spacing")[0]["errors"]
    one = run1d(runs, method, "spacing")[0]["errors"]
    for f in ("rho", "v", "P"):
        e2, e1 = two[f]["L1"], one[f]["L1"]
        assert abs(e2 / e1 - 1.0) <= 0.2, (f, e2, e1, e2 / e1)


def test_equal_mass_l1_not_worse_than_1d(runs):
    """The scene's layout: SVPH's L1(rho) is at most 1.2x the 1D equal-mass run at the same nx
    (measured 0.77x: the 2D right lattice has 27 columns where the 1D one has 11)."""
    e2 = run2d(runs, "svph", "mass")[0]["errors"]["rho"]["L1"]
    e1 = run1d(runs, "svph", "mass")[0]["errors"]["rho"]["L1"]
    assert e2 <= 1.2 * e1, (e2, e1, e2 / e1)


@pytest.mark.parametrize("method", METHODS)
def test_flat_in_y(runs, method):
    """On the extruded lattice every column carries one state: the std of rho over a column is below
    1e-4 of the jump rho_l - rho_r (measured: SVPH 5e-7, grown from round-off at the contact; SPH
    3e-13), the columns stay straight and vy stays 0. A real asymmetry, e.g. SPH's at n_h 1.25 (5e-4,
    |vy| 1e-2), fails this."""
    r, csv = run2d(runs, method, "spacing")
    d, col = particles(r, csv)
    pp = r["problem_params"]
    jump = pp["rho_l"] - pp["rho_r"]
    x, vy, rho = d[:, 1], d[:, 4], d[:, 5]
    srho = max(rho[col == c].std() for c in range(NX))
    sx = max(x[col == c].std() for c in range(NX))
    assert srho <= 1e-4 * jump, srho / jump
    assert sx <= 1e-4 / NX, sx
    assert np.abs(vy).max() <= 1e-4, np.abs(vy).max()


@pytest.mark.parametrize("layout", LAYOUTS)
@pytest.mark.parametrize("method", METHODS)
def test_conservation(runs, method, layout):
    """Mass and total energy drift <= 1e-12 relative; momentum_abs, |P - P0 - I_b| over both
    components with the x walls' impulse I_b booked as in 1D, <= 1e-12; the y momentum sum m vy, 0 at
    t = 0, stays <= 1e-12, and the walls' y impulse is round-off (their faces are vertical up to the
    Voronoi vertices' rounding; the periodic sides book nothing)."""
    r, csv = run2d(runs, method, layout)
    c = r["conservation"]
    assert c["energy_exact"] is True
    assert c["mass_rel"] <= 1e-12 and c["energy_rel"] <= 1e-12 and c["momentum_abs"] <= 1e-12, c
    assert abs(c["boundary_impulse"][1]) <= 1e-12 and c["boundary_impulse"][0] > 1e-4
    d, _ = particles(r, csv)
    assert abs(np.sum(d[:, 8] * d[:, 4])) <= 1e-12


@pytest.fixture(scope="module")
def file_runs(runs):
    """The scene exactly as the file has it (400 columns, equal masses), both methods (SVPH ~15-40 s)."""
    return {m: runs(f"file-{m}", "sod-2d.opts", "-svph_method_type", m, csv=True) for m in METHODS}


@pytest.mark.slow
def test_file_400_columns(file_runs):
    """The README's Sod 2D numbers at 400 columns. Measured: L1(rho) svph 2.826e-3 (1D at 400: 3.88e-3),
    sph 1.046e-2; contact pressure blip svph 0.00730, sph 0.01028; the largest std of rho over a lattice
    column svph 3.0e-3 of the jump, sph 1.4e-2; energy drift 4e-14. Bounds 1.3x, and the orderings."""
    out = {}
    for m, (r, csv) in file_runs.items():
        d, col = particles(r, csv)
        pp = r["problem_params"]
        srho = max(d[col == c, 5].std() for c in range(pp["nx_l"] + pp["nx_r"])) / (pp["rho_l"] - pp["rho_r"])
        out[m] = (r["errors"]["rho"]["L1"], r["diagnostics"]["contact_pressure_dev_max"], srho)
        assert r["conservation"]["energy_rel"] <= 1e-13 and r["conservation"]["mass_rel"] <= 1e-13, r["conservation"]
    for m, measured in {"svph": (2.826e-3, 7.30e-3, 3.0e-3), "sph": (1.046e-2, 1.028e-2, 1.42e-2)}.items():
        assert all(x < 1.3 * y for x, y in zip(out[m], measured)), (m, out[m], measured)
    assert out["svph"][0] < 0.5 * out["sph"][0] and out["svph"][1] < 0.85 * out["sph"][1], out


@pytest.mark.parametrize("args,needle", [
    (["-svph_riemann_dim", "4"], "-svph_riemann_dim 4"),
    (["-svph_riemann_nx", "1"], "-svph_riemann_nx 1"),
    (["-svph_riemann_ny", "0"], "-svph_riemann_ny 0"),
    (["-svph_riemann_ly", "-1"], "-svph_riemann_ly"),
    (["-svph_problem_n", "400"], "-svph_problem_n 400 contradicts"),
])
def test_bad_input(run_svph, args, needle):
    r = run_svph("sod-2d.opts", "-ts_max_steps", 0, *args, check=False)
    assert r.returncode != 0 and r.returncode < 128, r
    assert "PETSC ERROR" in r.stderr and needle in r.stderr, r.stderr[:3000]
