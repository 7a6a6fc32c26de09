"""The cylindrical Noh implosion in 2D (options/noh-cyl-2d-{paved,lattice}.opts, method.md 9.4): the
quarter disk r <= 1, walls on the axes, the outer arc open (free faces) and closed by void generators
(method.md 3.2), v = -r_hat, gamma 5/3; exact shock radius t/3, post-shock density 16, pre-shock 1 + t/r
(4 just ahead of the shock at t = 0.6).

The quick tests run the scenes at nr = 20 (dr = 0.05, ~310 particles) to t = 0.6; the full 50 x 50
runs (about 1950 particles, 10 s to ~1 min each; test_full_paved_tensor holds the README's tensor
numbers) are marked slow. Bounds are set from measured values
with the margins stated next to them."""
import math

import pytest

from svph import runner

NR_QUICK = 20
QUICK = ()
SEEDINGS = ["paved", "lattice"]
METHODS = ["svph", "sph"]
T_END = 0.6
RS_EXACT = T_END / 3.0
RHO_PRE = 1.0 + T_END / RS_EXACT  # 4: the converged pre-shock density just ahead of the shock
TENSOR = ("-svph_visc_type", "tensor")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """runs(method, seeding, nr, *extra) -> the JSON report; each scene is run once per module."""
    cache, d = {}, tmp_path_factory.mktemp("nohcyl")

    def _run(method, seeding, nr, *extra, check=True):
        key = (method, seeding, str(nr)) + tuple(map(str, extra))
        if key not in cache or not check:
            tag = "-".join(key).replace("/", "_")
            r = runner.run("-svph_method_type", method, "-svph_noh_nr", nr, *extra, options_file=f"noh-cyl-2d-{seeding}.opts",
                           cwd=d, tag=tag, timeout=3000, check=check)
            if not check:
                return r
            cache[key] = r.report
        return cache[key]

    return _run


def _check_conservation(rep):
    c = rep["conservation"]
    assert c["mass_rel"] < 1e-13, c
    assert c["momentum_abs"] < 1e-12, c          # wall impulse booked
    assert c["energy_rel"] < 1e-11, c            # open-face (and wall) work booked
    assert c["energy_exact"] is True, c
    assert abs(c["boundary_work"]) < 1e-12, c    # P_ext = 0, no Q on free faces: no work through the arc


# ---------------------------------------------------------------- the set-up (no time steps)
@pytest.mark.parametrize("seeding,n50", [("paved", 1940), ("lattice", 1965)])
def test_initial_state(runs, seeding, n50):
    """50 x 50 at t = 0: the particle count, masses rho0 x area (paved: exactly the quarter disk), cells
    clipped to the 64-sided quarter-disk polygon with open faces on the arc (without voids: they tile
    the polygon; with them the lattice's cut corners by the arc are left to voids, paved has none)."""
    rep = runs("svph", seeding, 50, "-ts_max_steps", 0, "-svph_voids", 0)
    vrep = runs("svph", seeding, 50, "-ts_max_steps", 0)
    pp, tess = rep["problem_params"], rep["tessellation"]
    assert rep["dim"] == 2 and rep["n_particles"] == n50 == pp["n"]
    assert pp["geometry"] == "cylindrical" and pp["seeding"] == seeding and pp["nr"] == 50 and pp["arc_sides"] == 64
    assert pp["R"] == 1 and pp["rho0"] == 1 and pp["v0"] == 1 and abs(pp["gamma"] - 5 / 3) < 1e-15
    K = 64
    poly_area = 0.5 * K * math.sin(0.5 * math.pi / K)  # the fan of K triangles from the origin
    assert abs(tess["volume"] - poly_area) < 1e-12
    assert tess["n_open_faces"] >= 50
    vt = vrep["tessellation"]
    if seeding == "paved":  # the outer ring at r = 0.99: a void one spacing out lies beyond the arc
        assert vt["n_voids"] == 0 and vt["volume"] == tess["volume"]
    else:
        assert vt["n_voids"] > 0 and poly_area - 0.01 < vt["volume"] < poly_area
    mass = rep["conservation"]["mass"]
    if seeding == "paved":
        assert abs(mass - math.pi / 4) < 1e-12
    else:
        assert abs(mass - n50 / 50**2) < 1e-12
    # the energy is all kinetic, 1/2 M v0^2
    assert abs(rep["conservation"]["energy0"] - 0.5 * mass) < 1e-12


def test_problem_n_is_nr(runs):
    """-svph_problem_n gives nr for the cylindrical Noh; contradicting -svph_noh_nr is an error."""
    a = runs("svph", "paved", 20, "-ts_max_steps", 0)
    b = runs("svph", "paved", 20, "-ts_max_steps", 0, "-svph_problem_n", 20)
    assert a["n_particles"] == b["n_particles"] == 305
    p = runs("svph", "paved", 20, "-ts_max_steps", 0, "-svph_problem_n", 30, check=False)
    assert p.returncode != 0 and "contradicts -svph_noh_nr" in p.stderr


# ---------------------------------------------------------------- quick runs: nr = 20, t = 0.6
# measured at nr 20 (method, seeding): L1(rho), plateau mean, shock radius
# the lattice rows at its file's n_h 1.0 (68995c1; at 1.25: svph 1.752, 12.28, 0.2201; sph 1.964, 13.06, 0.2295)
QUICK_MEASURED = {
    ("svph", "paved"): (1.590, 12.01, 0.2181), ("svph", "lattice"): (1.161, 13.88, 0.2095),
    ("sph", "paved"): (2.198, 13.03, 0.2332), ("sph", "lattice"): (1.591, 14.19, 0.2188),
}


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("seeding", SEEDINGS)
def test_quick_run(runs, method, seeding):
    """The scene runs to t = 0.6; mass, momentum and energy conserved with the boundary work booked;
    L1(rho) within 1.3x and the shock-radius error within 1.3x of the measured ones, the plateau no
    more than 10 % below its measured value (and below 1.1 x 16)."""
    rep = runs(method, seeding, NR_QUICK, *QUICK)
    assert abs(rep["t_final"] - T_END) < 1e-12
    _check_conservation(rep)
    l1, plateau, rs = QUICK_MEASURED[(method, seeding)]
    g = rep["diagnostics"]
    assert g["shock_radius_exact"] == pytest.approx(RS_EXACT)
    assert abs(g["shock_radius"] - RS_EXACT) < 1.3 * abs(rs - RS_EXACT), g
    assert 0.9 * plateau < g["plateau_mean"] < 16.0 * 1.1, g
    assert all(r > 0 for r in g["shock_radius_sectors"]), g
    assert rep["errors"]["rho"]["L1"] < 1.3 * l1, rep["errors"]["rho"]


def test_quick_lattice_nperh(runs):
    """The lattice file's n_h 1.0 (a support of two spacings) against the 1.25 it had: SVPH's shock is sharper
    with it at nr 20 (L1(rho) 1.161 against 1.752, plateau 13.88 against 12.28, shock radius 0.2095 against
    0.2201; docs/studies.md has 25-100 rings). The paved file keeps 1.25, where 1.0 loses."""
    new, old = runs("svph", "lattice", NR_QUICK), runs("svph", "lattice", NR_QUICK, "-svph_nperh", 1.25)
    assert new["errors"]["rho"]["L1"] < 0.8 * old["errors"]["rho"]["L1"], (new["errors"]["rho"], old["errors"]["rho"])
    assert new["diagnostics"]["plateau_mean"] > old["diagnostics"]["plateau_mean"] + 1.0
    assert abs(new["diagnostics"]["shock_radius"] - RS_EXACT) < abs(old["diagnostics"]["shock_radius"] - RS_EXACT)


def test_quick_svph_beats_sph_paved(runs):
    """SVPH is more accurate than SPH on the paved seeding already at nr 20 (L1(rho) 1.59 vs 2.20,
    shock radius 0.218 vs 0.233)."""
    sv, sp = (runs(m, "paved", NR_QUICK, *QUICK) for m in ("svph", "sph"))
    assert sv["errors"]["rho"]["L1"] < 0.85 * sp["errors"]["rho"]["L1"]
    assert abs(sv["diagnostics"]["shock_radius"] - RS_EXACT) < abs(sp["diagnostics"]["shock_radius"] - RS_EXACT)


@pytest.mark.parametrize("method", METHODS)
def test_quick_paved_more_symmetric(runs, method):
    """The talk: paved seeding keeps radial symmetry better than the lattice (spread of the shock
    radius over 6 sectors of 15 degrees). Measured at nr 20: svph (mg) 0.0076 vs 0.0216, sph 0.0029
    vs 0.0071. (With the tensor viscosity nr 20 is too coarse for the ordering: 0.0027 vs 0.0005;
    at 50 x 50 it holds, test_full_orderings.)"""
    paved = runs(method, "paved", NR_QUICK, *QUICK)["diagnostics"]["shock_radius_sector_spread"]
    lattice = runs(method, "lattice", NR_QUICK, *QUICK)["diagnostics"]["shock_radius_sector_spread"]
    assert 0 <= paved < lattice, (paved, lattice)


@pytest.mark.parametrize("seeding", SEEDINGS)
def test_quick_tensor_more_symmetric(runs, seeding):
    """The talk: the tensor viscosity improves symmetry. Measured at nr 20: paved 0.0027 vs 0.0076 (mg),
    lattice 0.0005 vs 0.0216."""
    mg = runs("svph", seeding, NR_QUICK)["diagnostics"]["shock_radius_sector_spread"]
    tensor = runs("svph", seeding, NR_QUICK, *TENSOR)
    _check_conservation(tensor)
    assert 0 <= tensor["diagnostics"]["shock_radius_sector_spread"] < mg, (tensor["diagnostics"], mg)


@pytest.mark.slow
def test_full_paved_tensor(runs):
    """The issue's numbers: 50 x 50 paved, t = 0.6, tensor viscosity: the post-shock plateau (r in
    [0.25, 0.75] r_s) within 10 % of 16 and the shock radius within 3 % of 0.2. Measured: plateau 15.12
    (std/mean 0.026), r_s 0.2045, sector spread 0.0006, L1(rho) 0.60 on r in [0.05, 0.35]."""
    rep = runs("svph", "paved", 50, *TENSOR)
    _check_conservation(rep)
    g = rep["diagnostics"]
    assert abs(g["plateau_mean"] - 16.0) <= 0.1 * 16.0, g
    assert abs(g["shock_radius"] - RS_EXACT) <= 0.03 * RS_EXACT, g
    assert g["plateau_std_over_mean"] < 0.05, g
    assert rep["errors"]["rho"]["L1"] < 0.8, rep["errors"]


# ---------------------------------------------------------------- the full 50 x 50 runs to t = 0.6
VISCS = {"mg": (), "tensor": TENSOR}


@pytest.mark.slow
@pytest.mark.parametrize("method,visc", [("svph", "mg"), ("svph", "tensor"), ("sph", "mg")])
@pytest.mark.parametrize("seeding", SEEDINGS)
def test_full_run(runs, method, visc, seeding):
    """nr = 50 to t = 0.6: conservation, the shock within 3 % of t/3, the plateau within 10 % of 16 (SPH:
    15 %). Measured (svph): paved mg r_s 0.2012, plateau 15.57; paved tensor 0.2045, 15.12; lattice mg
    0.2051, 14.89; lattice tensor 0.2054, 15.01."""
    rep = runs(method, seeding, 50, *VISCS[visc])
    _check_conservation(rep)
    g = rep["diagnostics"]
    assert abs(g["shock_radius"] - RS_EXACT) < (0.03 if method == "svph" else 0.08) * RS_EXACT, g
    assert abs(g["plateau_mean"] - 16.0) <= (0.1 if method == "svph" else 0.15) * 16.0, g
    assert all(r > 0 for r in g["shock_radius_sectors"]), g


@pytest.mark.slow
def test_full_orderings(runs):
    """The talk's orderings at 50 x 50 (sector spread of the shock radius): paved more symmetric than
    the lattice, the tensor viscosity more symmetric than the scalar one. Measured: paved mg 0.0015,
    tensor 0.0006; lattice mg 0.0124, tensor 0.0020."""
    sp = {(s, v): runs("svph", s, 50, *VISCS[v])["diagnostics"]["shock_radius_sector_spread"] for s in SEEDINGS for v in VISCS}
    assert sp[("paved", "mg")] < sp[("lattice", "mg")], sp
    assert sp[("paved", "tensor")] < sp[("lattice", "tensor")], sp
    assert sp[("paved", "tensor")] < sp[("paved", "mg")], sp
    assert sp[("lattice", "tensor")] < sp[("lattice", "mg")], sp
