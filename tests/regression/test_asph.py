"""ASPH (-svph_method_type asph: the SPH equations of method.md 8.1 with the tensor ideal H of 8.3)
in 2D: conservation on the points scene, the planar Sod tube of options/sod-2d.opts and the
cylindrical Noh quick runs, and the at-rest lattice instability of the tensor H at low n_h.

Measured (this file's settings):
* Sod 2D at 100 columns on the extruded 1D lattice (the "spacing" layout of test_sod_2d.py):
  L1(rho, v, P) = 1.07e-2, 2.44e-2, 1.43e-2 for ASPH, 1.53e-2, 2.92e-2, 1.81e-2 for 2D SPH and
  1.00e-2, 1.91e-2, 1.02e-2 for 1D SPH: ASPH takes rho to within 7 % of 1D (SPH: 53 %), v and P
  part of the way (1.27x, 1.40x of 1D).
* Sod 2D at 400 columns (the file's equal-mass layout): ASPH L1(rho) 5.4e-2, SPH 1.05e-2, SVPH 2.8e-3:
  the bias is not fixed there; the quintic n_h = 1 lattice is unstable under the tensor H (below).
* A uniform lattice at rest (quintic, n_h 1, periodic): |v| grows from round-off to 0.5 in 400 steps
  (t = 8) with ASPH, stays 1e-13 with SPH's ideal H and with -svph_hminratio 1 (isotropic), and
  grows slowly (1e-9 at t = 17) with the cubic B-spline at n_h 2."""
import numpy as np
import pytest

from svph import runner


def run(tmp, tag, *args, csv=False):
    r = runner.run(*args, cwd=tmp, tag=tag, csv=csv, timeout=900)
    return (r.report, np.loadtxt(r.csv, delimiter=",", skiprows=1)) if csv else r.report


@pytest.fixture(scope="module")
def tmp(tmp_path_factory):
    return tmp_path_factory.mktemp("asph")


@pytest.mark.parametrize("bc,dist,jitter", [("periodic", "random", 0.25), ("wall", "jittered", 0.1), ("wall", "jittered", 0.25)])
def test_conservation_2d(tmp, bc, dist, jitter):
    """The checks of test_2d_basics.py with ASPH: 40 steps on random points in a periodic box and on a
    jittered lattice between walls; mass exact, momentum and energy <= 1e-12. At jitter 0.25 ASPH drives a
    particle past y = 0 (0.0002 by step 40: the image's approach shrinks h normal to the wall); the walls
    mirror it back after the step (wall impulse booked), so the run completes and still conserves."""
    r = run(tmp, f"cons-{bc}-{jitter}", "-svph_problem_type", "points", "-svph_problem_n", 400, "-svph_points_distribution", dist,
            "-svph_points_bc", bc, "-svph_method_type", "asph", "-ts_max_steps", 40, "-ts_max_time", 10,
            *(("-svph_points_jitter", jitter) if dist == "jittered" else ()))
    c = r["conservation"]
    assert r["steps"] == 40 and r["method"] == "asph"
    assert c["energy_exact"] is True
    assert c["mass_rel"] == 0 and c["momentum_abs"] <= 1e-12 and c["energy_rel"] <= 1e-12, c
    if bc == "wall" and jitter == 0.25:
        assert r["wall_reflections"] > 0, r["wall_reflections"]


SOD100 = ("-options_file", runner.ROOT / "options" / "sod-2d.opts", "-svph_riemann_nx", 100, "-svph_riemann_ny", 4,
          "-svph_riemann_equal_mass", "false")


@pytest.fixture(scope="module")
def sod100(tmp):
    return {m: run(tmp, f"sod100-{m}", *SOD100, "-svph_method_type", m, csv=True) for m in ("asph", "sph")}


def test_sod_2d_spacing_runs(sod100):
    """ASPH runs the extruded Sod tube to t = 0.2, conserving, and keeps every column one state: the
    y symmetry holds to round-off (measured |v_y| 2.4e-11; with the geometric-mean time step of 8.1 it
    was 0.4)."""
    r, d = sod100["asph"]
    assert abs(r["t_final"] - 0.2) < 1e-14 and r["method"] == "asph"
    c = r["conservation"]
    assert c["mass_rel"] == 0 and c["momentum_abs"] <= 1e-12 and c["energy_rel"] <= 1e-12, c
    assert np.abs(d[:, 4]).max() < 1e-8


def test_sod_2d_spacing_rho_matches_1d(tmp, sod100):
    """At 100 columns on the extruded 1D lattice ASPH's L1(rho) is within 20 % of the 1D SPH run's
    (measured 1.07x; 2D SPH 1.53x, the xfail of test_sod_2d.py), and L1 of rho, v and P are below
    0.9x 2D SPH's (measured 0.70, 0.83, 0.79)."""
    one = run(tmp, "sod1d-sph", "-options_file", runner.ROOT / "options" / "sod-1d.opts", "-svph_method_type", "sph",
              "-svph_riemann_equal_mass", "false", "-svph_problem_n", 100)
    a, s = sod100["asph"][0]["errors"], sod100["sph"][0]["errors"]
    assert a["rho"]["L1"] < 1.2 * one["errors"]["rho"]["L1"], (a["rho"], one["errors"]["rho"])
    for f in ("rho", "v", "P"):
        assert a[f]["L1"] < 0.9 * s[f]["L1"], (f, a[f], s[f])


# ~10 s: in the quick set on purpose, so that a fix of the bias shows as an XPASS (a failure) in `make test`
@pytest.mark.xfail(strict=True, reason="the tensor H destabilises the quintic n_h = 1 lattice (test_at_rest_lattice): "
                   "L1(rho) 5.4e-2 at 400 columns vs 1.05e-2 for SPH and 3.20e-3 for 1D SPH")
def test_sod_2d_400_bias_fixed(tmp):
    """The file's scene at 400 columns: ASPH's L1(rho) within 20 % of the 1D SPH run's 3.20e-3."""
    r = run(tmp, "sod400-asph", "-options_file", runner.ROOT / "options" / "sod-2d.opts", "-svph_method_type", "asph")
    assert r["errors"]["rho"]["L1"] < 1.2 * 3.20e-3


LATTICE = ("-svph_problem_type", "points", "-svph_points_distribution", "lattice", "-svph_points_bc", "periodic",
           "-svph_points_nx", 20, "-svph_points_ny", 20, "-svph_visc_type", "talk", "-ts_max_steps", 400, "-ts_max_time", 100)


@pytest.mark.parametrize("case", [
    pytest.param("asph-quintic", marks=pytest.mark.xfail(strict=True, reason="ASPH's shape feedback: |v| 0.54 after 400 steps")),
    "asph-isotropic", "sph-idealh", "asph-cubic"])
def test_at_rest_lattice(tmp, case):
    """A uniform lattice at rest stays at rest (|v| < 1e-7 after 400 steps). Quintic n_h 1 (the Sod
    scene's kernel): ASPH fails (measured 0.54), while the isotropic limits pass, SPH's ideal H
    (1.4e-13) and ASPH with -svph_hminratio 1 (1.4e-13); the cubic B-spline at n_h 2 grows slowly
    (1.0e-9)."""
    extra = {"asph-quintic": ("asph", "quintic", 1.0), "asph-isotropic": ("asph", "quintic", 1.0, "-svph_hminratio", 1),
             "sph-idealh": ("sph", "quintic", 1.0, "-svph_sph_hupdate", "idealh"), "asph-cubic": ("asph", "cubic", 2.0)}[case]
    r, d = run(tmp, f"rest-{case}", *LATTICE, "-svph_method_type", extra[0], "-svph_kernel_type", extra[1],
               "-svph_nperh", extra[2], *extra[3:], csv=True)
    assert r["steps"] == 400
    assert np.abs(d[:, 3:5]).max() < 1e-7


@pytest.mark.parametrize("seeding", ["paved", "lattice"])
def test_noh_cyl_quick(tmp, seeding):
    """The cylindrical Noh quick run (nr 20, n_h 1.25, t = 0.6; the 2013 comparison's ASPH, 8.4): the
    bounds of test_noh_cyl_2d.py's quick test. Measured: shock radius 0.245 paved, 0.239 lattice
    (SPH 0.233, 0.229; exact 0.2, dr 0.05), plateau 11.2, 11.9 (SPH 13.0, 13.1)."""
    r = run(tmp, f"noh-{seeding}", "-options_file", runner.ROOT / "options" / f"noh-cyl-2d-{seeding}.opts",
            "-svph_method_type", "asph", "-svph_noh_nr", 20, "-svph_nperh", 1.25)
    c, g = r["conservation"], r["diagnostics"]
    assert abs(r["t_final"] - 0.6) < 1e-12
    assert c["mass_rel"] < 1e-13 and c["momentum_abs"] < 1e-12 and c["energy_rel"] < 1e-11 and c["energy_exact"] is True, c
    assert abs(c["boundary_work"]) < 1e-12, c
    l1, plateau, rs = {"paved": (2.730, 11.22, 0.2454), "lattice": (2.436, 11.88, 0.2395)}[seeding]  # measured
    assert abs(g["shock_radius"] - 0.2) < 1.3 * (rs - 0.2), g
    assert 0.9 * plateau < g["plateau_mean"] < 17.6, g
    assert all(x > 0 for x in g["shock_radius_sectors"]), g
    assert r["errors"]["rho"]["L1"] < 1.3 * l1, r["errors"]["rho"]
