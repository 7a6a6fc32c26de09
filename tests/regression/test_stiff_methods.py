"""The method changes of docs/stiff.md, each against the method as it was on the scene it was made
for: the contact limiter (-svph_contact_limiter, LeBlanc), the 1D gap rule (-svph_void_gap_ratio,
the vacuum opening) and the closure of a cell facing a void (-svph_void_closure), no viscosity on separating faces (-svph_visc_opening, the point-spike Sedov in
2D), the empty-stencil fallback (the equal-mass LeBlanc), the adiabatic energy split (an option),
the third Riemann state (Woodward-Colella), the stencil reach (-svph_stencil_reach, an option: Toro 1). Measured
values next to the bounds."""
import numpy as np
import pytest

from svph.runner import max_rel_diff


NO_POSITIVITY = ("-svph_energy_split_cap", 0, "-ts_svph_positive_predictor", "false")  # docs/stiff.md 3.10 off


def _l1(r):
    return r.report["errors"]["rho"]["L1"]


def test_gap_rule_on_the_vacuum_opening(run_svph):
    """Measured: 2 interior voids at t = 0.1; L1(rho) 4.63e-2 without the rule, 6.88e-3 with it (1.17e-2 with
    the mirror closure)."""
    on = run_svph("vacuum-1d.opts")
    off = run_svph("vacuum-1d.opts", "-svph_void_gap_ratio", 0)
    assert on.report["tessellation"]["n_voids"] == 2, on.report["tessellation"]
    assert off.report["tessellation"]["n_voids"] == 0
    assert on.report["conservation"]["energy_rel"] <= 1e-12
    assert _l1(on) < 1.25 * 6.881e-3 and _l1(off) > 3.0 * _l1(on), (_l1(on), _l1(off))


def test_void_closure_on_the_vacuum_opening(run_svph):
    """-svph_void_closure extrapolate (default): the cell of the particle facing the vacuum continues the growth of
    its last two spacings; measured L1(rho) 6.88e-3, below SPH's 9.54e-3 on the same particles (the target of
    issue 11), and 1.167e-2 with the mirror closure (the rule before); energy to round-off."""
    ext = run_svph("vacuum-1d.opts")
    mir = run_svph("vacuum-1d.opts", "-svph_void_closure", "mirror")
    sph = run_svph("vacuum-1d.opts", "-svph_method_type", "sph")
    assert ext.report["conservation"]["energy_rel"] <= 1e-12 and ext.report["conservation"]["mass_rel"] <= 1e-14
    assert _l1(ext) < 1.05 * 6.881e-3 and _l1(ext) < _l1(sph), (_l1(ext), _l1(sph))
    assert _l1(mir) > 1.5 * _l1(ext), (_l1(mir), _l1(ext))


@pytest.mark.parametrize("closure", ["extrapolate", "mirror"])
def test_void_closure_geometry(run_svph, closure):
    """The two cells facing the vacuum at t = 0.1 (the widest gap between sorted neighbours): half the inner
    spacing d1 inside, and outside half the spacing of the void generator, d1 q / 2 with q = d1/d2 limited to
    [1, 3] (the gap ratio), or d1 / 2 with the mirror closure; the last two spacings grow outward here (q > 1)."""
    p = run_svph("vacuum-1d.opts", "-svph_void_closure", closure, csv=True).particles()
    o = np.argsort(p["x"])
    x, vol = p["x"][o], p["vol"][o]
    g = int(np.argmax(np.diff(x)))  # the particles g (left of the vacuum) and g + 1 (right of it)
    for k, s in ((g, -1), (g + 1, 1)):
        d1, d2 = abs(x[k] - x[k + s]), abs(x[k + s] - x[k + 2 * s])
        q = min(max(d1 / d2, 1.0), 3.0) if closure == "extrapolate" else 1.0
        assert d1 / d2 > 1.2  # the spacings grow towards the vacuum: the extrapolated cell is the longer one
        assert vol[k] == pytest.approx(0.5 * d1 + 0.5 * q * d1, rel=1e-12), (k, vol[k], d1, d2)


@pytest.mark.mpi
def test_void_closure_on_two_ranks(run_svph):
    """On 2 ranks the vacuum opens between the ranks' particles and no image crosses it: each rank's particle
    facing it is an open end, which closes as the void does when it expands: the one-rank answer bitwise (measured
    0). The report's n_voids counts the interior voids a rank sees: 2 on one rank, 0 here."""
    one = run_svph("vacuum-1d.opts", csv=True)
    two = run_svph("vacuum-1d.opts", csv=True, np=2)
    assert one.report["steps"] == two.report["steps"] and max_rel_diff(one, two) <= 1e-10


def test_void_closure_checked(run_svph):
    r = run_svph("sod-1d.opts", "-svph_void_closure", "outward", check=False)
    assert r.returncode != 0 and "-svph_void_closure" in r.stderr + r.stdout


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
    finishes (the file's -svph_visc_opening 0: measured 104 steps, L1(rho) 0.343, no domain retry; 0.359 with
    the default 0.1); without (the method as it was plus the contact limiter, no energy split cap or positive
    predictor) a cold particle near the evacuated centre goes negative and the stall guard stops it."""
    r = run_svph("sedov-cyl-point-2d.opts", "-svph_sedov_nx", 20, timeout=300)
    assert r.report["domain_retries"] == 0 and r.report["conservation"]["energy_rel"] <= 1e-12
    assert _l1(r) < 1.25 * 0.343, _l1(r)
    r = run_svph("sedov-cyl-point-2d.opts", "-svph_sedov_nx", 20, "-svph_visc_opening", -1, *NO_POSITIVITY, check=False, timeout=300)
    assert r.returncode != 0 and "SVPH stall guard" in r.error_message, r.error_message


def test_visc_opening_shocks_against_shear(run_svph):
    """The opening threshold trades the 2D shock scenes against the shear flows (docs/stiff.md 3.3): the
    lattice Noh at 25 rings is better with no viscous stress on any separating face (the file's 0: L1(rho)
    0.836, measured at the file's n_h 1.0; 0.954 with 0.1; at n_h 1.25 1.219 and 1.352), the Gresho vortex at 20 x 20 with the code's default 0.1 (L1(v) 0.0722;
    0.1256 with 0; with the file's m/V density and no relaxation before 2026-12-25 0.0918 and 0.1347). Both run to their final time with energy to round-off."""
    noh = {e: run_svph("noh-cyl-2d-lattice.opts", "-svph_noh_nr", 25, "-svph_visc_opening", e) for e in (0, 0.1)}
    gre = {e: run_svph("gresho-2d.opts", "-svph_gresho_nx", 20, "-svph_visc_opening", e) for e in (0, 0.1)}
    for r in (*noh.values(), *gre.values()):
        assert r.report["conservation"]["energy_rel"] <= 1e-12
    assert _l1(noh[0]) < 0.95 * _l1(noh[0.1]), (_l1(noh[0]), _l1(noh[0.1]))
    lv = {e: r.report["errors"]["v"]["L1"] for e, r in gre.items()}
    assert lv[0.1] < 0.8 * lv[0], lv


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


def test_stencil_reach_on_toro1(run_svph):
    """-svph_stencil_reach 1 (an option, docs/stiff.md 3.9): no face-stencil member reaches farther than the
    larger support of the face's two particles, so the wide cells of the light side no longer carry its pressure
    into the dense gas. Measured on Toro 1: L1(rho) 3.895e-3 -> 3.668e-3 (SPH 3.102e-3: the gap narrows, it stays);
    off by default: the default run is the scatter stencil (method.md 4.1), 3.8951e-3 (3.9015e-3 with Spheral's
    time step, -svph_dt_length spheral)."""
    off = run_svph("toro1-1d.opts")
    on = run_svph("toro1-1d.opts", "-svph_stencil_reach", 1)
    for r in (off, on):
        assert r.report["conservation"]["energy_rel"] <= 1e-12 and r.report["conservation"]["mass_rel"] <= 1e-14
    assert _l1(off) == pytest.approx(3.8951e-3, rel=1e-4), _l1(off)
    assert _l1(on) < 0.96 * _l1(off) and _l1(on) < 1.02 * 3.668e-3, (_l1(on), _l1(off))


def test_stencil_reach_uniform_state(run_svph):
    """The shrunk kernels are still normalised (and RK-corrected): a uniform state at rest on jittered particles
    (masses rho V, h from 1.8e-3 to 3.2e-3, so neighbours wider than both particles of a face are shrunk) stays at
    rest to round-off (measured |v| 7.8e-16 after 20 steps, P exactly 1)."""
    args = ("-svph_riemann_p_r", 1, "-svph_riemann_rho_r", 1, "-svph_jitter", 0.3, "-svph_mass_from_volume", "true",
            "-ts_max_steps", 20, "-svph_stencil_reach", 1)
    p = run_svph("toro1-1d.opts", *args, csv=True).particles()
    assert p["h"].max() > 1.5 * p["h"].min()
    assert np.abs(p["vx"]).max() < 1e-13 and np.abs(p["P"] - 1.0).max() < 1e-13, (np.abs(p["vx"]).max(), np.abs(p["P"] - 1.0).max())


def test_stencil_reach_checked(run_svph):
    r = run_svph("sod-1d.opts", "-svph_stencil_reach", 0.5, check=False)
    assert r.returncode != 0 and "-svph_stencil_reach" in r.stderr




@pytest.mark.parametrize("n", [200, 600])
def test_positivity_leblanc(run_svph, n):
    """The energy split cap and the positive predictor (docs/stiff.md 3.10) on the published LeBlanc tube,
    equally spaced, at 200 and 600 particles. Without them the first light particle (u 1e-7 until the
    shock reaches it) goes negative within 25 steps (measured t = 0.19 and 0.064: "rejected 10 times ...
    u = -1e-06"). With them the run reaches t = 6 (measured L1(rho) 7.27e-3 and 2.75e-3; SPH on the same
    particles 5.37e-3 and 2.58e-3), energy to round-off, both counted in the report; at 600 the cap alone
    takes L1(rho) from 3.99e-3 (predictor only) to 2.75e-3."""
    r = run_svph("leblanc-1d.opts", "-svph_problem_n", n, timeout=300)
    rep = r.report
    assert rep["t_final"] == pytest.approx(6.0, rel=1e-12)
    assert rep["energy_split_capped"] > 0 and rep["predictor_energy_tail"] > 0 and rep["conservation"]["energy_rel"] <= 1e-13
    assert _l1(r) < {200: 7.27e-3, 600: 2.75e-3}[n] * 1.02, _l1(r)
    off = run_svph("leblanc-1d.opts", "-svph_problem_n", n, *NO_POSITIVITY, check=False, timeout=300)
    assert off.returncode != 0 and "rejected 10 times" in off.error_message and "has u = -" in off.error_message, off.error_message
    if n == 600:
        nocap = run_svph("leblanc-1d.opts", "-svph_problem_n", n, "-svph_energy_split_cap", 0, timeout=300)
        assert nocap.report["energy_split_capped"] == 0 and _l1(r) < 0.8 * _l1(nocap), (_l1(r), _l1(nocap))


def test_positive_predictor_leblanc_equal_mass(run_svph):
    """The equal-mass LeBlanc at 800 particles: without the positive predictor a dense particle next to the
    near-vacuum (rho 0.33) is predicted to u < 0 at any step and the run stops at t = 0.36 (measured); with it
    the run reaches t = 6 (measured L1(rho) 6.28e-3)."""
    r = run_svph("leblanc-em-1d.opts", "-svph_problem_n", 800, timeout=300)
    assert r.report["t_final"] == pytest.approx(6.0, rel=1e-12) and r.report["predictor_energy_tail"] > 0
    assert r.report["conservation"]["energy_rel"] <= 1e-13 and _l1(r) < 6.28e-3 * 1.02, _l1(r)
    off = run_svph("leblanc-em-1d.opts", "-svph_problem_n", 800, "-ts_svph_positive_predictor", "false", check=False, timeout=300)
    assert off.returncode != 0 and "rejected 10 times" in off.error_message, off.error_message


def test_positivity_idle_is_bitwise(run_svph):
    """Where neither acts (no side of a cooling pair would pay more than the cap, no predictor energy would
    lose half of u^n), the step is the one without them, bit for bit: the talk's Sod and the planar Noh."""
    for opts in ("sod-talk-1d.opts", "noh-planar-1d.opts"):
        a = run_svph(opts, csv=True)
        b = run_svph(opts, *NO_POSITIVITY, csv=True)
        for r in (a, b):
            assert r.report["energy_split_capped"] == 0 and r.report["predictor_energy_tail"] == 0
        pa, pb = a.particles(), b.particles()
        for k in ("x", "vx", "rho", "eps"):
            assert np.array_equal(pa[k], pb[k]), (opts, k)


def test_energy_split_cap_checked(run_svph):
    r = run_svph("sod-1d.opts", "-svph_energy_split_cap", 1.5, check=False)
    assert r.returncode != 0 and "-svph_energy_split_cap" in r.stderr
