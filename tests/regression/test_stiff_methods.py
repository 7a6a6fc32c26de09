"""The method changes of docs/stiff.md, each against the method as it was on the scene it was made
for: the contact limiter (-svph_contact_limiter, LeBlanc), the 1D gap rule (-svph_void_gap_ratio,
the vacuum opening), no viscosity on separating faces (-svph_visc_opening, the point-spike Sedov in
2D), the empty-stencil fallback (the equal-mass LeBlanc), the adiabatic energy split (an option),
the third Riemann state (Woodward-Colella). Measured values next to the bounds."""
import pytest


def _l1(r):
    return r.report["errors"]["rho"]["L1"]


def test_gap_rule_on_the_vacuum_opening(run_svph):
    """Measured: 2 interior voids at t = 0.1; L1(rho) 4.63e-2 without the rule, 1.17e-2 with it."""
    on = run_svph("vacuum-1d.opts")
    off = run_svph("vacuum-1d.opts", "-svph_void_gap_ratio", 0)
    assert on.report["tessellation"]["n_voids"] == 2, on.report["tessellation"]
    assert off.report["tessellation"]["n_voids"] == 0
    assert on.report["conservation"]["energy_rel"] <= 1e-12
    assert _l1(on) < 1.25 * 1.167e-2 and _l1(off) > 3.0 * _l1(on), (_l1(on), _l1(off))


def test_gap_rule_leaves_contacts_alone(run_svph):
    """An equal-mass contact (spacing ratio 4 in the talk's Sod) is no gap: bitwise the same answer."""
    a = run_svph("sod-talk-1d.opts", csv=True).particles()
    b = run_svph("sod-talk-1d.opts", "-svph_void_gap_ratio", 0, csv=True).particles()
    assert (a["rho"] == b["rho"]).all() and (a["x"] == b["x"]).all()


def test_gap_ratio_checked(run_svph):
    r = run_svph("sod-1d.opts", "-svph_void_gap_ratio", 0.5, check=False)
    assert r.returncode != 0 and "-svph_void_gap_ratio" in r.stderr


def test_empty_stencil_fallback_counted(run_svph):
    """leblanc-em-1d: one light particle (V = 6) whose h is bounded by -svph_hmax 1: 3 faces (measured)
    had no support and used their two particles; the run used to stop with 'empty kernel stencil'."""
    r = run_svph("leblanc-em-1d.opts")
    assert r.report["empty_face_stencils"] > 0 and r.report["conservation"]["energy_rel"] <= 1e-12


def test_point_spike_sedov_2d(run_svph):
    """sedov-cyl-point-2d at 20 x 20: with the viscosity switched off on separating faces the run
    finishes (measured 189 steps, L1(rho) 0.359, no domain retry); without (the method as it was plus the
    contact limiter) a cold particle near the evacuated centre goes negative and the stall guard stops it."""
    r = run_svph("sedov-cyl-point-2d.opts", "-svph_sedov_nx", 20, timeout=300)
    assert r.report["domain_retries"] == 0 and r.report["conservation"]["energy_rel"] <= 1e-12
    assert _l1(r) < 1.25 * 0.359, _l1(r)
    r = run_svph("sedov-cyl-point-2d.opts", "-svph_sedov_nx", 20, "-svph_visc_opening", -1, check=False, timeout=300)
    assert r.returncode != 0 and "SVPH stall guard" in r.error_message, r.error_message


def test_adiabatic_split_leblanc(run_svph):
    """-svph_energy_split adiabatic on LeBlanc with Spheral's time step (-svph_dt_length spheral, the step of
    docs/stiff.md): 3587 steps, L1(rho) 2.93e-3 (measured), below SPH's 3.44e-3. With the default step
    (volume, midpoint predictor; docs/timestep.md) the split gains nothing: 5.12e-3, as the owen split's 5.13e-3."""
    r = run_svph("leblanc-1d.opts", "-svph_energy_split", "adiabatic", "-svph_dt_length", "spheral", timeout=300)
    assert r.report["conservation"]["energy_rel"] <= 1e-12
    assert _l1(r) < 3.44e-3, _l1(r)


@pytest.mark.parametrize("method,peak,xpeak", [("svph", 6.93, 0.7667), ("sph", 6.73, 0.7741)])
def test_woodward_colella(run_svph, method, peak, xpeak):
    """The interacting blasts (no exact solution): the density peak of 400 particles (measured, next to
    the bounds) against our converged run (SVPH, 3200 particles: 6.71 at x = 0.7650)."""
    r = run_svph("wc-blast-1d.opts", "-svph_method_type", method, timeout=300)
    d = r.report["diagnostics"]
    assert r.report["errors"]["rho"] is None
    assert r.report["conservation"]["energy_rel"] <= 1e-12
    assert abs(d["density_peak"] - peak) < 0.1 * peak and abs(d["density_peak_x"] - 0.765) < 0.015, d


def test_third_state_checked(run_svph):
    r = run_svph("wc-blast-1d.opts", "-svph_riemann_x1", 0.05, check=False)
    assert r.returncode != 0 and "-svph_riemann_x1" in r.stderr
