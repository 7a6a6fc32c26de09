"""Every density update of every method on the Sod tube (method.md 5.3 for SVPH, 8.1-8.2 for SPH):
the run completes, conserves mass, momentum (wall impulse booked) and energy to round-off, and its
L1(rho) stays below ~1.3x the value measured when the bound was set; the integrated densities also
in 2D. The SPH continuity density once stopped at t = 0.023 (rho < 0 beside the diaphragm) because
it started from the problem's density step instead of the kernel sum that its rate differentiates.
"""
import numpy as np
import pytest

SOD1D = "sod-1d.opts"
SOD2D = "sod-2d.opts"
QUICK2D = ("-svph_riemann_nx", 100, "-svph_riemann_ny", 4, "-svph_riemann_equal_mass", "false")

# (method, density option, density) -> (upper bound on L1(rho), measured at the commit that set it)
CASES_1D = {
    ("svph", "-svph_density_update", "facesum"): (7.0e-3, 5.43e-3),
    ("svph", "-svph_density_update", "voronoicell"): (5.0e-3, 3.88e-3),
    ("svph", "-svph_density_update", "integrate"): (7.2e-3, 5.51e-3),
    ("sph", "-svph_sph_density", "sphsum"): (4.2e-3, 3.19e-3),
    ("sph", "-svph_sph_density", "voronoisum"): (4.9e-3, 3.73e-3),
    ("sph", "-svph_sph_density", "voronoicell"): (5.3e-3, 4.06e-3),
    ("sph", "-svph_sph_density", "integrate"): (6.5e-3, 5.01e-3),
}
CASES_2D = {  # sod-2d at 100 x 4 columns/rows, unequal masses (a lattice on each side)
    ("svph", "-svph_density_update", "voronoicell"): (1.6e-2, 1.218e-2),
    ("svph", "-svph_density_update", "integrate"): (1.6e-2, 1.218e-2),
    ("sph", "-svph_sph_density", "sphsum"): (2.0e-2, 1.530e-2),
    ("sph", "-svph_sph_density", "integrate"): (2.35e-2, 1.808e-2),
}


def _l1(rep):
    return rep["errors"]["rho"]["L1"]


def _check_conservation(rep):
    c = rep["conservation"]
    assert c["mass_rel"] <= 1e-14, c
    assert c["momentum_abs"] <= 1e-12, c
    assert c["energy_rel"] <= 1e-12 and c["energy_exact"] is True, c


def _run(module_runs, opts, method, key, value, *extra):
    return module_runs("-svph_method_type", method, key, value, *extra, options_file=opts)


@pytest.mark.parametrize("case", list(CASES_1D), ids=lambda c: f"{c[0]}-{c[2]}")
def test_sod_1d(module_runs, case):
    bound, _ = CASES_1D[case]
    rep = _run(module_runs, SOD1D, *case).report
    assert rep["n_particles"] == 400 and abs(rep["t_final"] - 0.2) < 1e-14
    assert rep["method"] == case[0]
    _check_conservation(rep)
    assert _l1(rep) <= bound, (_l1(rep), bound)


@pytest.mark.parametrize("case", list(CASES_2D), ids=lambda c: f"{c[0]}-{c[2]}")
def test_sod_2d_quick(module_runs, case):
    bound, _ = CASES_2D[case]
    rep = _run(module_runs, SOD2D, *case, *QUICK2D).report
    assert rep["dim"] == 2 and abs(rep["t_final"] - 0.2) < 1e-14
    _check_conservation(rep)
    assert _l1(rep) <= bound, (_l1(rep), bound)


@pytest.mark.parametrize("extra,bound_ratio", [((), 1.57), (("-svph_problem_n", 100), 1.25),
                                                (("-svph_kernel_type", "cubic", "-svph_nperh", 2.01), 1.25)],
                         ids=["n400", "n100", "cubic"])
def test_sph_integrate_near_sphsum(module_runs, extra, bound_ratio):
    """The scenes of the old failure (default, N 100, cubic n_h 2.01): the continuity density runs to
    t = 0.2 and its L1(rho) is of the order of the kernel sum's (measured ratios 1.57, 1.25, 1.25;
    bound 1.3x those)."""
    e_int = module_runs("-svph_method_type", "sph", "-svph_sph_density", "integrate", *extra, options_file=SOD1D).report
    e_sum = module_runs("-svph_method_type", "sph", "-svph_sph_density", "sphsum", *extra, options_file=SOD1D).report
    _check_conservation(e_int)
    assert _l1(e_int) <= 1.3 * bound_ratio * _l1(e_sum), (_l1(e_int), _l1(e_sum))


def test_sph_integrate_full_2d(module_runs):
    """The full sod-2d scene (400 columns, equal masses) with the continuity density: measured
    L1(rho) 1.147e-2 against the kernel sum's 1.046e-2."""
    rep = module_runs("-svph_method_type", "sph", "-svph_sph_density", "integrate", options_file=SOD2D).report
    _check_conservation(rep)
    assert _l1(rep) <= 1.5e-2, _l1(rep)


def _quintic_1d(q):
    f = lambda a: np.where(a > 0.0, a, 0.0) ** 5  # noqa: E731
    return (f(3.0 - q) - 6.0 * f(2.0 - q) + 15.0 * f(1.0 - q)) / 120.0


def test_sph_integrate_starts_from_kernel_sum(run_svph):
    """At set-up the integrated density is the kernel sum rho_i = sum_j m_j W(|x_i - x_j|/h_i)/h_i with
    h_i = n_h m_i/rho_i (a fixed point; wall images included), not the problem's step: the first
    particle right of the diaphragm starts at 0.229, not 0.125. Checked on a run of one tiny step."""
    r = run_svph(SOD1D, "-svph_method_type", "sph", "-svph_sph_density", "integrate", "-ts_max_time", 1e-12, csv=True)
    p = r.particles()
    x, m, rho, h = p["x"], p["m"], p["rho"], p["h"]
    assert np.allclose(h, m / rho, rtol=1e-12, atol=0.0)  # n_h = 1
    xs = np.concatenate([-x, x, 2.0 - x])  # reflecting walls at 0 and 1
    ms = np.concatenate([m, m, m])
    s = np.array([np.sum(ms * _quintic_1d(np.abs(x[i] - xs) / h[i])) / h[i] for i in range(len(x))])
    assert np.max(np.abs(s - rho) / rho) < 1e-9
    i = int(np.argmax(x > 0.5))
    assert 0.2 < rho[i] < 0.26, rho[i]  # measured 0.229; the problem's density there is 0.125


def test_density_choice_refused_by_the_other_method(run_svph):
    """A density of the other family is an error that names the option."""
    r = run_svph(SOD1D, "-svph_method_type", "sph", "-svph_sph_density", "facesum", check=False)
    assert r.returncode != 0 and "-svph_sph_density facesum" in r.stderr
    r = run_svph(SOD1D, "-svph_density_update", "sphsum", check=False)
    assert r.returncode != 0 and "-svph_density_update sphsum" in r.stderr


@pytest.mark.xfail(strict=True, reason="known limit: ASPH (tensor ideal H) with the continuity density stops "
                   "in 2D (rho < 0 near the contact at t ~ 0.045 at 100 x 4, t ~ 0.05 on the full scene); "
                   "not yet diagnosed (it stopped before the start-up sum too, at t ~ 0.007)")
def test_asph_integrate_2d(module_runs):
    module_runs("-svph_method_type", "asph", "-svph_sph_density", "integrate", *QUICK2D, options_file=SOD2D)
