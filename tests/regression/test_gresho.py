"""The Gresho-Chan vortex (issue 13, options/gresho-2d.opts): the initial state is the exact state (errors 0
at t = 0, the kinetic energy of the lattice within 1 % of the profile's), conservation to round-off, and
the shear flow where a Voronoi method should beat SPH: SVPH keeps v_phi closer to the profile.

Measured (nx 20, t = 0.3): svph L1(v_phi) 0.0291, L1(v_r) 0.0199, 44 steps; sph 0.0948, 0.0498, 43 steps.
At nx 30, t = 1: svph 0.0468 (199 steps), sph 0.147 (193 steps), asph 0.429 (the lattice instability of
ASPH, docs/asph.md: its kinetic energy grows). At nx 20, t = 1: svph 0.0617 with the file's face-sum density
and centroidal relaxation (0.0812 with sod-2d.opts' m/V and none), sph 0.2265."""
import pytest

from svph import runner

OPTS = ("gresho-2d.opts", "-svph_gresho_nx", 20)


def test_initial_state_is_exact(tmp_path):
    r = runner.run(*OPTS[1:], "-ts_max_time", 0, options_file=OPTS[0], cwd=tmp_path)
    for f in ("rho", "v", "eps"):
        assert r.report["errors"][f]["Linf"] == 0.0, r.report["errors"]
    assert r.report["errors"]["P"]["Linf"] <= 1e-15 * 5
    d = r.report["diagnostics"]
    assert d["L1_vphi"] <= 1e-15 and d["L1_vr"] <= 1e-15
    assert d["energy_kinetic"] == pytest.approx(d["energy_kinetic_exact"], rel=0.01)  # the lattice samples the profile
    assert d["energy_kinetic_exact"] == pytest.approx(0.0837758041, rel=1e-9)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("gresho")
    return {m: runner.run(*OPTS[1:], "-ts_max_time", 0.3, "-svph_method_type", m, options_file=OPTS[0], cwd=d, tag=m)
            for m in ("svph", "sph")}


@pytest.mark.parametrize("method,vphi_max,vr_max", [("svph", 0.038, 0.026), ("sph", 0.12, 0.065)])  # 1.3x the measured
def test_vortex_errors(runs, method, vphi_max, vr_max):
    r = runs[method]
    d, c = r.report["diagnostics"], r.report["conservation"]
    assert d["L1_vphi"] <= vphi_max and d["L1_vr"] <= vr_max, d
    assert c["mass_rel"] <= 1e-13 and c["momentum_abs"] <= 1e-14 and c["energy_rel"] <= 1e-13, c


def test_svph_beats_sph_on_the_shear_flow(runs):
    assert runs["svph"].report["diagnostics"]["L1_vphi"] < 0.5 * runs["sph"].report["diagnostics"]["L1_vphi"]


def test_three_times_below_sph_at_equal_n(tmp_path):
    """Issue 13's target at t = 1 (nx 20): SVPH's L1(v_phi) at least 3x below SPH's (measured 0.0617 against
    0.2265), and the file's two SVPH-only settings (the face-sum density, f_c 0.2) are what give it: with
    sod-2d.opts' m/V density and no relaxation SVPH measures 0.0812 (2.8x)."""
    def l1(tag, *extra):
        return runner.run(*OPTS[1:], *extra, options_file=OPTS[0], cwd=tmp_path, tag=tag).report["diagnostics"]["L1_vphi"]
    svph, sph = l1("svph"), l1("sph", "-svph_method_type", "sph")
    plain = l1("plain", "-svph_density_update", "voronoicell", "-svph_fcentroidal", "0")
    assert svph * 3.0 < sph, (svph, sph)
    assert svph < 0.85 * plain, (svph, plain)
