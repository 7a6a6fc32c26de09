"""Registered types and options that no other test runs (issue 14): each run here is compared with the
default run of the same scene and the test asserts the direction and a minimum size of the change, or an
exact property, so an option that were ignored or broken would fail it. Bounds sit near the values
measured when the tests were written (quoted in each docstring; lower bounds ~measured/1.3, upper
~1.3 x measured). All runs are small (Sod 200, planar Noh 100, cylindrical Noh nr 20, triple point
refine 0.5 to t = 0.6, Sod 2D 100 x 4) and cached per module."""
import math
import re

import numpy as np
import pytest

SOD = "sod-1d.opts"
NOH = "noh-planar-1d.opts"
NOH_PAVED = "noh-cyl-2d-paved.opts"
NOH_LATTICE = "noh-cyl-2d-lattice.opts"
SOD2D = "sod-2d.opts"
SEDOV = "sedov-cyl-2d.opts"
TRIPLE = "triple-point-2d.opts"
N200 = ("-svph_problem_n", 200)
NR20 = ("-svph_noh_nr", 20)
VISC_COEFFS = ("-svph_visc_cl", "-svph_visc_cq", "-svph_visc_eps2")  # not read without a viscosity
U_STAR = 0.927452620048  # Sod (Toro test 1) star velocity


def sod(runs, *args, **kw):
    return runs(*N200, *args, options_file=SOD, **kw)


def outer(p, k=20):
    """The k particles of largest radius: their mean radial velocity."""
    r = np.hypot(p["x"], p["y"])
    o = np.argsort(r)[-k:]
    return np.mean((p["x"] * p["vx"] + p["y"] * p["vy"])[o] / r[o])


def monitor_steps(stdout):
    """(step, dt, time) of every -ts_monitor line; step k's size is time[k + 1] - time[k]."""
    return [(int(a), float(b), float(c)) for a, b, c in re.findall(r"^\s*(\d+) TS dt (\S+) time (\S+)", stdout, re.M)]


# ------------------------------------------------------------------ open faces (method.md 11.1)
def test_open_face_cold_noh_planar(module_runs):
    """On the cold planar Noh the gas at the open end has P = 0 exactly, so the spheral rule (interpolated
    P_f) and the free rule (P_f = P_ext = 0) give the same run, bit for bit, with no boundary work."""
    free, sph = (module_runs(*a, options_file=NOH).report for a in ((), ("-svph_open_face", "spheral")))
    assert sph["errors"] == free["errors"] and sph["diagnostics"] == free["diagnostics"]
    assert abs(free["conservation"]["boundary_work"]) < 1e-15


@pytest.mark.parametrize("args", [("-svph_open_face", "spheral"), ("-svph_open_pressure", 0.1)], ids=["spheral", "p_ext"])
def test_open_face_warm_noh_planar(module_runs, args):
    """Planar Noh with P0 = 0.1 (-svph_noh_p0). Free rule at P_ext = 0: the open end expands (measured:
    last particle v -0.163, rho 0.089; W_b = 0; the expanding gas hits h_max 0.1: 963 bound
    activations, counted per state update: 1447 with Spheral's time step, which takes twice the steps). The spheral rule, or free with -svph_open_pressure 0.1 = P0, hold the end: it stays
    uniform (v -1, rho 1, P 0.1), and the external pressure does the work P0 v0 t = 0.06 on the gas,
    booked in the report (measured 0.06000000012 / 0.05999999997), energy conserved to round-off."""
    warm = ("-svph_noh_p0", 0.1)
    free = module_runs(*warm, options_file=NOH, csv=True)
    held = module_runs(*warm, *args, options_file=NOH, csv=True)
    pf, ph = free.particles(), held.particles()
    assert pf["vx"][-1] > -0.25 and pf["rho"][-1] < 0.12, (pf["vx"][-1], pf["rho"][-1])
    assert abs(free.report["conservation"]["boundary_work"]) < 1e-15
    assert free.report["h_bound_activations"] > 740
    np.testing.assert_allclose(ph["vx"][-5:], -1.0, atol=1.3e-5)  # measured 1.0e-5 (free: 0.84)
    np.testing.assert_allclose(ph["rho"][-5:], 1.0, atol=4e-5)  # 2.9e-5 (free: 0.91)
    np.testing.assert_allclose(ph["P"][-5:], 0.1, atol=5e-6)  # 3.6e-6
    c = held.report["conservation"]
    assert c["boundary_work"] == pytest.approx(0.1 * 1.0 * 0.6, rel=1e-8)
    assert c["energy_rel"] <= 1e-13 and c["energy_exact"] is True
    assert held.report["h_bound_activations"] == 0
    assert held.report["problem_params"]["p0"] == 0.1


def test_open_face_cylindrical_arc(module_runs):
    """Cylindrical Noh nr 20 (voids close the free surface). The pre-shock gas is heated a little, so the
    spheral rule pushes on the open faces where the free one does not: boundary work 0.00523 (free
    ~1e-20), the outermost 20 particles keep falling at -0.995 (free: -0.942, the free surface
    expands), the gas occupies less area (0.1194 vs 0.1263). -svph_open_pressure 0.05 (free rule)
    compresses further: work 0.0346, area 0.0825."""
    free = module_runs(*NR20, options_file=NOH_PAVED, csv=True)
    sph = module_runs(*NR20, "-svph_open_face", "spheral", options_file=NOH_PAVED, csv=True)
    pext = module_runs(*NR20, "-svph_open_pressure", 0.05, options_file=NOH_PAVED, csv=True)
    wf, ws, wp = (r.report["conservation"]["boundary_work"] for r in (free, sph, pext))
    assert abs(wf) < 1e-15
    assert 0.0040 < ws < 0.0068, ws
    assert 0.027 < wp < 0.045, wp
    vf, vs = outer(free.particles()), outer(sph.particles())
    assert vf > -0.96 and vs < -0.98 and vf - vs > 0.04, (vf, vs)
    af, as_, ap = (r.report["tessellation"]["volume"] for r in (free, sph, pext))
    assert ap < as_ < af and af - as_ > 0.005, (af, as_, ap)
    for r in (free, sph, pext):
        assert r.report["conservation"]["energy_rel"] <= 1e-13


# ------------------------------------------------------------------ viscosity
@pytest.mark.parametrize("method,tv_min,over_min", [("sph", 10.4, 0.82), ("asph", 6.6, 0.25)])
def test_no_viscosity_rings(module_runs, method, tv_min, over_min):
    """-svph_visc_type none on Sod (200): no SVPHViscosity event, and the shock rings. Total variation of
    v (exact 2 u* = 1.85): talk viscosity 2.14 (sph) / 2.16 (asph), none 13.5 / 8.57; largest v above
    u* = 0.927: 0.012 / 0.013 with viscosity, 1.07 / 0.33 without."""
    visc = sod(module_runs, "-svph_method_type", method, csv=True)
    none = sod(module_runs, "-svph_method_type", method, "-svph_visc_type", "none", csv=True, allow_unused=VISC_COEFFS)
    assert none.report["viscosity"] == "none" and visc.report["viscosity"] == "talk"
    assert none.report["event_counts"]["SVPHViscosity"] == 0 < visc.report["event_counts"]["SVPHViscosity"]
    tv = {k: np.abs(np.diff(r.particles()["vx"])).sum() for k, r in (("visc", visc), ("none", none))}
    over = {k: r.particles()["vx"].max() - U_STAR for k, r in (("visc", visc), ("none", none))}
    assert tv["visc"] < 2.8 and over["visc"] < 0.02, (tv, over)
    assert tv["none"] > tv_min and over["none"] > over_min, (tv, over)
    assert none.report["conservation"]["energy_rel"] <= 1e-13  # inviscid, still compatible


@pytest.mark.parametrize("method", ["sph", "asph"])
def test_tensor_viscosity_refused(run_svph, method):
    r = run_svph(SOD, "-svph_method_type", method, "-svph_visc_type", "tensor", check=False)
    assert r.returncode != 0 and r.report is None
    assert "-svph_visc_type tensor has no SPH pair form" in r.stderr + r.stdout


def _tensor_lattice(runs, *extra):
    """The lattice Noh at nr 20 with the tensor viscosity, at n_h 1.25: the tests below were measured there. The
    file now runs n_h 1.0, where both effects keep their sign but shrink (Balsara: plateau 12.79 -> 13.04, shock
    0.2173 -> 0.2147, spread 0.0055 -> 0.0065; the clip: plateau 12.792 -> 12.797)."""
    return runs(*NR20, "-svph_nperh", 1.25, "-svph_visc_type", "tensor", *extra, options_file=NOH_LATTICE).report["diagnostics"]


def test_tensor_balsara(module_runs):
    """Balsara's factor phi <= 1 only removes viscosity. Cylindrical Noh, lattice nr 20, tensor viscosity:
    plateau 11.16 -> 11.50 (exact 16), shock radius 0.2359 -> 0.2316 (exact 0.2), and the lattice's
    shear, now undamped, costs the tensor form its symmetry: sector spread 0.00046 -> 0.0169."""
    d0, d1 = _tensor_lattice(module_runs), _tensor_lattice(module_runs, "-svph_visc_balsara", 1)
    assert d1["plateau_mean"] - d0["plateau_mean"] > 0.25, (d0["plateau_mean"], d1["plateau_mean"])
    assert d0["shock_radius"] - d1["shock_radius"] > 0.003
    assert d0["shock_radius_sector_spread"] < 0.0006 and d1["shock_radius_sector_spread"] > 0.013


def test_tensor_clip(module_runs):
    """-svph_visc_clip 0 (the talk-era M = h sym(G), Q = 0 unless tr < 0) drops the viscosity of the
    compressive eigen-direction where the other expands: on the lattice Noh (nr 20) the plateau rises
    (11.1608 -> 11.1728) and L1(rho) falls (2.3266 -> 2.3149); the same on the paved seeding (11.250 ->
    11.263). (With the void generators taken in particle order, before they were taken in id order, the
    sector spread also went 0.00046 -> 0.0060; in id order it is 0.00045 for both: that was one sector's
    outlier, not the clip.) In 1D there is one eigenvalue and the two forms are the same run (checked
    bitwise)."""
    d0, d1 = _tensor_lattice(module_runs), _tensor_lattice(module_runs, "-svph_visc_clip", 0)
    assert d1["plateau_mean"] > d0["plateau_mean"] + 0.005, (d0["plateau_mean"], d1["plateau_mean"])
    a, b = (module_runs("-svph_visc_type", "tensor", *x, options_file=NOH).report for x in ((), ("-svph_visc_clip", 0)))
    assert a["errors"] == b["errors"]


# ------------------------------------------------------------------ integrators
RATES_PER_STEP = {"euler": 1, "ssp": 5, "rk": 4}  # PETSc defaults: euler, SSP RK(5,2), RK 3bs (FSAL: 4 per step)


@pytest.mark.parametrize("method,ts,l1_max,erel", [
    ("svph", "euler", 8.1e-3, (1.35e-4, 2.3e-4)), ("svph", "ssp", 9.6e-3, (6.5e-4, 1.1e-3)),
    ("sph", "euler", None, (0.9, None)), ("sph", "ssp", 6.7e-3, (1.5e-6, 2.5e-6)), ("sph", "rk", 6.6e-3, (3.3e-6, 5.6e-6))])
def test_petsc_ts_types(module_runs, method, ts, l1_max, erel):
    """-ts_type euler / ssp / rk drive the same rates (one, five, four evaluations per step), conserve
    energy only to truncation error (energy_exact false). Sod 200, measured L1(rho) / energy drift:
    svph euler 6.26e-3 / 3.6e-4 with Spheral's step, 1.76e-4 drift with the default -svph_dt_length volume
    (docs/timestep.md), ssp 7.42e-3 / 8.5e-4; sph ssp 5.17e-3 / 1.9e-6, rk 5.10e-3 / 4.3e-6;
    sph euler blows up the energy (1.22, L1 0.113): forward Euler is unstable for SPH's step."""
    r = sod(module_runs, "-svph_method_type", method, "-ts_type", ts).report
    assert r["ts_type"] == ts and r["conservation"]["energy_exact"] is False
    assert r["event_counts"]["SVPHForce"] == RATES_PER_STEP[ts] * r["steps"] + 1
    assert r["event_counts"]["SVPHEnergy"] == 0  # no compatible update outside TS svph
    lo, hi = erel
    assert r["conservation"]["energy_rel"] > lo and (hi is None or r["conservation"]["energy_rel"] < hi)
    if l1_max is not None:
        assert r["errors"]["rho"]["L1"] < l1_max


@pytest.mark.xfail(strict=True, reason="the wall impulse is booked only by the compatible update of TS svph: with "
                   "-svph_compatible_energy 0 or a PETSc TS type momentum_abs reports the unbooked wall impulse "
                   "(P_l - P_r) t = 0.18 (measured 0.17999799) instead of a drift (1e-16 with the update)")
@pytest.mark.parametrize("args", [("-svph_compatible_energy", 0), ("-ts_type", "rk")], ids=["noncompatible", "rk"])
def test_momentum_booked_without_compatible_update(module_runs, args):
    r = sod(module_runs, *args).report
    assert r["conservation"]["momentum_abs"] <= 1e-12, r["conservation"]


@pytest.mark.parametrize("method", ["svph", "sph"])
def test_svph_predictor(module_runs, method):
    """-ts_svph_predictor: cheap reuses the previous mid-step rates (one evaluation per step), midpoint
    evaluates fresh rates at t^n (two). The default is the method's: midpoint for sph, and for svph cheap
    with -svph_dt_length spheral (Spheral's pairing) and midpoint with the other lengths, the default volume
    among them (docs/timestep.md: the cheap predictor breaks planar Noh at Courant 0.35); bitwise the
    explicit choice. Sod 200, 172 steps: svph cheap 174 / midpoint 345 force evaluations; sph L1(rho)
    cheap 7.65e-3 vs midpoint 5.96e-3 (the cheap predictor is worse for SPH)."""
    default = sod(module_runs, "-svph_method_type", method).report
    cheap, mid = (sod(module_runs, "-svph_method_type", method, "-ts_svph_predictor", p).report for p in ("cheap", "midpoint"))
    per_step = {k: r["event_counts"]["SVPHForce"] / r["steps"] for k, r in (("cheap", cheap), ("mid", mid))}
    assert 0.99 < per_step["cheap"] < 1.05 and 1.95 < per_step["mid"] < 2.05, per_step
    assert default["errors"] == mid["errors"] and default["event_counts"]["SVPHForce"] == mid["event_counts"]["SVPHForce"]
    if method == "svph":  # Spheral's length scale takes the cheap predictor by default
        sdef, scheap = (sod(module_runs, "-svph_dt_length", "spheral", *p).report for p in ((), ("-ts_svph_predictor", "cheap")))
        assert sdef["errors"] == scheap["errors"] and sdef["event_counts"]["SVPHForce"] == scheap["steps"] + 2
    assert cheap["errors"]["rho"]["L1"] != mid["errors"]["rho"]["L1"]
    if method == "sph":
        assert cheap["errors"]["rho"]["L1"] > 1.15 * mid["errors"]["rho"]["L1"]
    for r in (cheap, mid):
        assert r["conservation"]["energy_rel"] <= 1e-13 and r["conservation"]["energy_exact"] is True


@pytest.mark.parametrize("method,drift", [("svph", (6.5e-4, 1.1e-3)), ("sph", (1.2e-5, 2.1e-5))])
def test_compatible_energy_off(module_runs, method, drift):
    """-svph_compatible_energy 0: u from its own rate, energy_exact false and a drift of truncation size
    (measured svph 8.5e-4, sph 1.6e-5); with 1 (the default) energy_exact true and drift ~2e-15."""
    off = sod(module_runs, "-svph_method_type", method, "-svph_compatible_energy", 0).report
    on = sod(module_runs, "-svph_method_type", method, "-svph_compatible_energy", 1).report
    assert off["conservation"]["energy_exact"] is False and on["conservation"]["energy_exact"] is True
    assert drift[0] < off["conservation"]["energy_rel"] < drift[1]
    assert on["conservation"]["energy_rel"] < 1e-14
    assert off["event_counts"]["SVPHEnergy"] == 0 < on["event_counts"]["SVPHEnergy"]


# ------------------------------------------------------------------ SVPH tensor mesh H in a run (Sod 2D)
SOD2D_QUICK = ("-svph_riemann_nx", 100, "-svph_riemann_ny", 4, "-svph_riemann_equal_mass", "false")


def test_svph_hupdate_tensor_sod2d(module_runs):
    """-svph_svph_hupdate tensor on the extruded Sod 2D (100 x 4): the rarefaction stretches the cells in
    x and the tensor H follows (largest h 0.0258 vs scalar 0.0161); L1(rho) 1.61e-2 vs 1.22e-2;
    mass, momentum and energy still to round-off."""
    sc = module_runs(*SOD2D_QUICK, options_file=SOD2D, csv=True)
    te = module_runs(*SOD2D_QUICK, "-svph_svph_hupdate", "tensor", options_file=SOD2D, csv=True)
    hs, ht = sc.particles()["h"].max(), te.particles()["h"].max()
    assert ht > 1.4 * hs, (hs, ht)
    assert te.report["errors"]["rho"]["L1"] != sc.report["errors"]["rho"]["L1"]
    assert te.report["errors"]["rho"]["L1"] < 2.1e-2
    c = te.report["conservation"]
    assert c["mass_rel"] == 0 and c["momentum_abs"] < 1e-14 and c["energy_rel"] < 1e-13


@pytest.mark.xfail(strict=True, reason="the tensor mesh H breaks the y symmetry of the planar Sod 2D (100 x 4 extruded): "
                   "max |v_y| 1.6e-13 at step 20, 3.5e-3 at step 30 (particles 202/203 at the contact x = 0.54), "
                   "0.073 at t = 0.2, column std of rho 0.148; scalar H: 8.5e-7 and 4e-7")
def test_svph_hupdate_tensor_keeps_planar_symmetry(module_runs):
    te = module_runs(*SOD2D_QUICK, "-svph_svph_hupdate", "tensor", options_file=SOD2D, csv=True).particles()
    assert np.abs(te["vy"]).max() < 1e-5


# ------------------------------------------------------------------ face-stencil cache (docs/performance-2d.md)
def test_stencil_cache_sedov(module_runs):
    """-svph_stencil_cache (on by default) on Sedov 2D (50 x 50, 20 steps, no voids): the first rates of
    every step run on the state of the previous step's density sum, and copy its stencils instead of
    searching. Against -svph_stencil_cache false the particles are bit-identical; the searches drop by a
    third (measured 4994 -> 3464 SVPHNeighbors events); the heap holds the stencils (measured +845
    bytes per particle)."""
    steps = ("-ts_max_steps", 20)
    off = module_runs(*steps, "-svph_stencil_cache", "false", options_file=SEDOV, csv=True)
    on = module_runs(*steps, options_file=SEDOV, csv=True)
    po, pn = off.particles(), on.particles()
    for k in ("id", "x", "y", "vx", "vy", "rho", "P", "eps"):
        assert np.array_equal(po[k], pn[k]), k
    assert on.report["errors"] == off.report["errors"] and on.report["diagnostics"] == off.report["diagnostics"]
    no, nn = (r.report["event_counts"]["SVPHNeighbors"] for r in (off, on))
    assert nn < 0.75 * no, (no, nn)
    mo, mn = (r.report["memory"]["bytes_per_particle"] for r in (off, on))
    assert mn > mo + 500, (mo, mn)


# ------------------------------------------------------------------ Sedov planar
def test_sedov_planar(module_runs):
    """-svph_sedov_geometry planar: the half line [0, 1] with E/2, 50 particles, to the default time of
    the exact r_s 0.8. Measured: svph shock radius 0.80323 (rel. error 0.004), sph 0.8383 (0.048);
    energy to 4e-15, the report's energy total equal to the exact E/2 + thermal P0 term."""
    for method, rel in (("svph", 0.0053), ("sph", 0.063)):
        r = module_runs("-svph_sedov_geometry", "planar", "-svph_method_type", method, options_file=SEDOV).report
        pp, d, c = r["problem_params"], r["diagnostics"], r["conservation"]
        assert r["dim"] == 1 and pp["geometry"] == "planar" and pp["E_sector"] == 0.5 and r["n_particles"] == 50
        assert d["shock_radius_exact"] == 0.8 and r["t_final"] == pytest.approx(pp["t_final_default"], rel=1e-9)
        assert abs(d["shock_radius"] / d["shock_radius_exact"] - 1) < rel, d
        assert d["energy_total"] == pytest.approx(d["energy_total_exact"], rel=1e-12)
        assert c["mass_rel"] == 0 and c["momentum_abs"] < 1e-14 and c["energy_rel"] < 1e-13


# ------------------------------------------------------------------ h bounds
@pytest.mark.parametrize("method", ["svph", "sph"])
def test_h_bounds_counted(module_runs, method):
    """-svph_hmin 0.004 (above the left state's h 0.0028) and -svph_hmax 0.01 (below the right state's
    0.0227) bite: the final h is clamped to exactly the bound, the report counts the activations
    (svph 154250 / 21668, sph 74733 / 15220) and the answer changes; with the file's bounds
    (1e-10, 1) none. SPH steps on h: hmin 0.004 takes 122 steps instead of 180."""
    base = sod(module_runs, "-svph_method_type", method, csv=True)
    lo = sod(module_runs, "-svph_method_type", method, "-svph_hmin", 0.004, csv=True)
    hi = sod(module_runs, "-svph_method_type", method, "-svph_hmax", 0.01, csv=True)
    assert base.report["h_bound_activations"] == 0
    assert base.particles()["h"].min() < 0.004 and base.particles()["h"].max() > 0.01  # so both bounds bite
    assert lo.report["h_bound_activations"] > 1000 and hi.report["h_bound_activations"] > 1000
    assert lo.particles()["h"].min() == 0.004 and hi.particles()["h"].max() == 0.01
    for r in (lo, hi):
        assert r.report["errors"]["rho"]["L1"] != base.report["errors"]["rho"]["L1"]
    if method == "sph":
        assert lo.report["steps"] < 0.8 * base.report["steps"]


# ------------------------------------------------------------------ time-step controls
def test_dt_initial_and_growth(module_runs):
    """-ts_monitor on Sod 200: the first step is -svph_dt_initial (the file's 1e-4; 1e-6 given), then each
    step at most -svph_dt_growth times the previous (2: 1e-4, 2e-4, 4e-4; 1.05: ratio <= 1.05 and 201
    steps instead of 172; 1: every step 1e-4, 2000 steps). dt_initial 0 leaves the first step to the
    CFL vote (1.19e-3 with the default -svph_dt_length volume; 5.9e-4 with spheral)."""
    def steps(*a):
        r = sod(module_runs, "-ts_monitor", *a)
        rows = monitor_steps(r.stdout)
        assert [k for k, _, _ in rows] == list(range(r.report["steps"] + 1)) and rows[-1][2] == pytest.approx(0.2, rel=1e-5)
        return r.report, np.array([dt for k, dt, _ in rows if k >= 1])  # row k >= 1: the step just taken (%g: 6 digits)

    rep, dt = steps()
    assert dt[:3] == pytest.approx([1e-4, 2e-4, 4e-4], rel=1e-5)
    assert np.max(dt[1:-1] / dt[:-2]) <= 2.0 * (1 + 2e-5)
    _, dt6 = steps("-svph_dt_initial", 1e-6)
    assert dt6[:4] == pytest.approx([1e-6, 2e-6, 4e-6, 8e-6], rel=1e-5)
    _, dt0 = steps("-svph_dt_initial", 0)
    assert 8e-4 < dt0[0] < 1.6e-3
    r105, dt105 = steps("-svph_dt_growth", 1.05)
    assert np.max(dt105[1:-1] / dt105[:-2]) <= 1.05 * (1 + 2e-5) and r105["steps"] > rep["steps"] + 10
    r1, dt1 = steps("-svph_dt_growth", 1.0)
    assert r1["steps"] == 2000 and np.allclose(dt1, 1e-4, rtol=1e-5)


def test_dt_min_stops_with_clear_error(run_svph):
    r = run_svph(SOD, *N200, "-svph_dt_min", 1e-3, check=False)
    assert r.returncode != 0 and r.report is not None and r.report["steps"] == 0  # the state reached: the start
    assert "the time step collapsed to 0.0001 (< -svph_dt_min 0.001) at step 0" in r.stderr


def test_dt_min_spares_the_final_step(run_svph):
    """The last step, cut to land on the final time, may be shorter than -svph_dt_min: it is not a
    collapse (before the fix this run of 100 steps of 1e-4 and a last one of 1e-7 stopped with 'the
    time step collapsed to 1e-07 (< -svph_dt_min 1e-06) at step 100')."""
    r = run_svph(SOD, *N200, "-svph_dt_growth", 1.0, "-ts_max_time", 0.0100001, "-svph_dt_min", 1e-6).report
    assert r["steps"] == 101 and r["t_final"] == pytest.approx(0.0100001, rel=1e-12)


def test_dt_min_with_petsc_ts(run_svph):
    """-svph_dt_min holds for every TS type (the CFL step is checked before each step): with -ts_type rk
    every step (<= 5.9e-4) is below 1e-3, and the run stops at step 0 (before: it completed, 339 steps)."""
    r = run_svph(SOD, *N200, "-ts_type", "rk", "-svph_dt_min", 1e-3, check=False)
    assert r.returncode != 0 and r.report is not None and r.report["steps"] == 0
    assert "TS rk: the time step collapsed to" in r.stderr and "(< -svph_dt_min 0.001) at step 0" in r.stderr


# ------------------------------------------------------------------ Noh parameters
def test_noh_rho0_scales(module_runs):
    """rho0 2: problem_params say so, the exact plateau is 2 x 4, and the run is the rho0 = 1 run scaled:
    plateau 7.98933 = 2 x 3.99466, L1(rho) doubles, the shock does not move."""
    a = module_runs(options_file=NOH).report
    b = module_runs("-svph_noh_rho0", 2, options_file=NOH).report
    assert b["problem_params"]["rho0"] == 2 and b["diagnostics"]["plateau_exact"] == 8
    assert b["diagnostics"]["plateau_mean"] == pytest.approx(2 * a["diagnostics"]["plateau_mean"], rel=1e-9)
    assert b["errors"]["rho"]["L1"] == pytest.approx(2 * a["errors"]["rho"]["L1"], rel=1e-9)
    assert b["diagnostics"]["shock_position"] == pytest.approx(a["diagnostics"]["shock_position"], rel=1e-9)


def test_noh_v0(module_runs):
    """v0 2 to t = 0.3: the exact shock at (gamma - 1)/2 v0 t = 0.2 again; measured 0.19797 and plateau
    3.995 (the v0 = 1 run at t = 0.6: 0.19805, 3.9947); the energy is 4 x (2 x 0.5)."""
    r = module_runs("-svph_noh_v0", 2, "-ts_max_time", 0.3, options_file=NOH).report
    d = r["diagnostics"]
    assert r["problem_params"]["v0"] == 2 and d["shock_position_exact"] == pytest.approx(0.2, rel=1e-12)
    assert abs(d["shock_position"] - 0.2) < 0.01 and abs(d["plateau_mean"] - 4) < 0.05 * 4
    assert r["conservation"]["energy0"] == pytest.approx(2.0, rel=1e-12)


def test_noh_p0(module_runs):
    """p0 0.1 (warm gas, free end): problem_params p0, and the hot pre-shock gas carries the shock out
    faster: 0.263 vs 0.198 (exact cold 0.2), plateau 3.22 below the cold 4."""
    r = module_runs("-svph_noh_p0", 0.1, options_file=NOH, csv=True).report
    d = r["diagnostics"]
    assert r["problem_params"]["p0"] == 0.1
    assert 0.24 < d["shock_position"] < 0.29 and d["plateau_mean"] < 3.5


@pytest.mark.parametrize("args,area", [((), 32 * math.sin(math.pi / 128)), (("-svph_noh_radius", 0.5), 0.25 * 32 * math.sin(math.pi / 128)),
                                       (("-svph_noh_arc_sides", 8), 4 * math.sin(math.pi / 16))], ids=["default", "radius", "arc_sides"])
def test_noh_cylindrical_geometry(module_runs, args, area):
    """-svph_noh_radius R and -svph_noh_arc_sides K: the t = 0 cells tile the clip polygon, the origin and
    K + 1 points on the arc, of area (K/2) R^2 sin(pi/(2K)) (64: 0.785319, 8: 0.780361; R 0.5: a
    quarter); the open faces on the arc follow K (92 at 64 sides, 36 at 8); problem_params and the
    radial bin width R/nr say so."""
    r = module_runs(*NR20, *args, "-ts_max_steps", 0, options_file=NOH_PAVED).report
    pp, t = r["problem_params"], r["tessellation"]
    R = dict(zip(args[::2], args[1::2])).get("-svph_noh_radius", 1.0)
    K = dict(zip(args[::2], args[1::2])).get("-svph_noh_arc_sides", 64)
    assert pp["R"] == R and pp["arc_sides"] == K and pp["n"] == r["n_particles"] == 305
    assert t["volume"] == pytest.approx(area, rel=1e-12)
    assert r["diagnostics"]["bin_width"] == pytest.approx(R / 20, rel=1e-12)
    assert t["n_open_faces"] == {64: 92, 8: 36}[K]


# ------------------------------------------------------------------ triple-point diagnostics parameters
TP_QUICK = ("-svph_triplepoint_refine", 0.5, "-ts_max_time", 0.6)


def _tp(runs, *extra):
    return runs(*TP_QUICK, *extra, options_file=TRIPLE).report


def test_triplepoint_shock_ratio(module_runs):
    """The fronts are the largest x with P > ratio x P0: a lower ratio finds them further out, a higher one
    further in (measured at t = 0.6, top / bottom: ratio 2: 1.913 / 1.499; 1.2: 2.387 / 1.572; 5: none /
    1.326); the flow itself is the same run."""
    d2, d12, d5 = (_tp(module_runs, *a) for a in ((), ("-svph_triplepoint_shock_ratio", 1.2),
                                                  ("-svph_triplepoint_shock_ratio", 5, "-svph_triplepoint_snapshot_time", 0.3)))
    assert d12["problem_params"]["shock_ratio"] == 1.2 and d5["problem_params"]["shock_ratio"] == 5
    g = [r["diagnostics"] for r in (d2, d12, d5)]
    assert g[1]["shock_x_top"] - g[0]["shock_x_top"] > 0.35 and g[1]["shock_x_bottom"] - g[0]["shock_x_bottom"] > 0.05
    assert g[2]["shock_x_top"] is None and g[0]["shock_x_bottom"] - g[2]["shock_x_bottom"] > 0.13
    for r in (d12, d5):
        assert r["conservation"] == d2["conservation"] and r["diagnostics"]["rho_max"] == d2["diagnostics"]["rho_max"]


def test_triplepoint_front_band(module_runs):
    """Band 1.5 instead of 0.25: the bottom front is measured over the whole bottom gas, so it reaches up to
    the interface (y 1.406 instead of 0.050) where the refracted wave is ahead: x 1.536 vs 1.499. Run with
    the viscosity on separating faces (-svph_visc_opening -1, as when measured): with the default 0.1 the
    top front is straighter and its leading point stays at the wall (y 2.851, x 1.9082 vs 1.9145), so the
    top-front part of this test would not see the band (docs/stiff.md)."""
    a = _tp(module_runs, "-svph_visc_opening", -1)
    b = _tp(module_runs, "-svph_visc_opening", -1, "-svph_triplepoint_front_band", 1.5, "-svph_triplepoint_snapshot_time", 5)
    assert b["problem_params"]["front_band"] == 1.5
    da, db = a["diagnostics"], b["diagnostics"]
    assert da["shock_x_bottom_y"] <= 0.25 and db["shock_x_bottom_y"] > 1.0
    assert da["shock_x_top_y"] >= 2.75 and db["shock_x_top_y"] < 2.75
    assert db["shock_x_bottom"] - da["shock_x_bottom"] > 0.025
    assert b["conservation"] == a["conservation"]


def test_triplepoint_snapshot(module_runs):
    """snapshot_time 0.3 (in the ratio-5 run: the diagnostics parameters do not touch the flow): the
    diagnostics at the first step end t >= 0.3 (step 16, t = 0.3369), equal to those of a run stopped
    after that many steps; without the option there is no snapshot, past the end it is null."""
    assert "snapshot" not in _tp(module_runs)["diagnostics"]
    assert _tp(module_runs, "-svph_triplepoint_front_band", 1.5, "-svph_triplepoint_snapshot_time", 5)["diagnostics"]["snapshot"] is None
    r5 = ("-svph_triplepoint_shock_ratio", 5)
    s = _tp(module_runs, *r5, "-svph_triplepoint_snapshot_time", 0.3)["diagnostics"]["snapshot"]
    assert 0.3 <= s["t"] < 0.34 and s["step"] == 16
    stop = module_runs(*TP_QUICK, *r5, "-ts_max_steps", s["step"], options_file=TRIPLE).report
    assert stop["steps"] == s["step"] and stop["t_final"] == pytest.approx(s["t"], rel=1e-9)
    d = stop["diagnostics"]
    for k in ("shock_x_top", "shock_x_bottom", "bottom_ymax", "top_ymin", "left_xmax", "rho_max", "rho_min", "energy", "momentum"):
        assert d[k] == s[k], k
    assert s["t"] < _tp(module_runs)["t_final"] and s["momentum"] != _tp(module_runs)["diagnostics"]["momentum"]
