"""The tensor SVPH viscosity (method.md 6.3, -svph_visc_type tensor) and the void generators that close
open surfaces in 2D (method.md 3.2, -svph_voids).

Tensor viscosity: it has no SPH pair form (SPH refuses it by name); a uniform flow feels none of it
(bitwise the inviscid run); it stops the planar Noh shock with the right jump in 1D, and the f_s
slice blend changes the answer; 2D runs conserve mass, momentum and energy to round-off.
Voids: the quarter-disk Noh gas falls away from the fixed arc; with voids its cells close about half
a spacing beyond the outermost particles (total cell area close to the gas's disk sector), without
them the outer cells stretch to the arc (area pi/4). Closed domains make no voids."""
import math

import numpy as np
import pytest

import svph


def test_tensor_refused_by_sph(run_svph):
    r = run_svph("sod-1d.opts", "-svph_method_type", "sph", "-svph_visc_type", "tensor", check=False)
    assert r.returncode != 0
    assert "-svph_visc_type tensor has no SPH pair form" in r.stderr + r.stdout


def test_tensor_fslice_range(run_svph):
    r = run_svph("noh-planar-1d.opts", "-svph_visc_type", "tensor", "-svph_visc_fslice", 1.5, check=False)
    assert r.returncode != 0 and "-svph_visc_fslice 1.5 must be in [0, 1]" in r.stderr + r.stdout


def test_tensor_uniform_flow_is_inviscid():
    """A uniform state (masses rho0 V_i) translating through a periodic box: every v_j - v_f and v_a - v_b
    is zero up to the round-off of the at-rest accelerations (1e-15), so Q_f is too and the run matches
    the inviscid one to 1e-13 (a spurious Q from the gradient, the slice or the regulariser would show).
    With Spheral's time step (8 steps to t = 0.028): the uniform translation on random points amplifies
    round-off in both runs (docs/timestep.md: |v - v0| 1e-15 at t = 0.028, 9e-11 at 0.1, 0.16 at 0.3 with
    Spheral's step; faster with the default volume step, 2e-11 at the 8th step), which would swamp the
    comparison."""
    base = {"svph_problem_type": "points", "svph_problem_n": 400, "svph_points_distribution": "random",
            "svph_points_bc": "periodic", "svph_points_v0": "3,1", "svph_mass_from_volume": 1, "ts_max_steps": 8,
            "svph_dt_length": "spheral"}
    out = {}
    for visc in ("none", "tensor"):
        with svph.Solver(dict(base, svph_visc_type=visc)) as s:
            s.solve()
            out[visc] = (s.field("x"), s.field("v"), s.field("eps"))
    for a, b in zip(out["none"], out["tensor"]):
        assert np.abs(a - b).max() <= 1e-13
    assert np.abs(out["tensor"][1] - np.array([3.0, 1.0])).max() <= 1e-11


@pytest.mark.parametrize("fslice", [0.0, 0.5])
def test_tensor_noh_planar_1d(run_svph, fslice):
    """1D Noh (plateau 4, shock at t/3) with the tensor viscosity: in 1D Q_f = rho_f (C_l c_f h_f |G| +
    C_q h_f^2 G^2) for compressive G, so it must stop the shock like the scalar forms do."""
    r = run_svph("noh-planar-1d.opts", "-svph_visc_type", "tensor", "-svph_visc_fslice", fslice).report
    d, c = r["diagnostics"], r["conservation"]
    assert abs(d["plateau_mean"] - 4.0) <= 0.05 * 4.0, d
    assert abs(d["shock_position"] - 0.2) <= 2 * (1.0 / 100), d
    assert r["errors"]["rho"]["L1"] < 0.2
    assert c["energy_rel"] <= 1e-12


def test_tensor_fslice_matters(run_svph):
    """The slice blend f_s of the tensor viscosity (method.md 6.3) on planar Noh with Spheral's time step
    (-svph_dt_length spheral): measured L1(rho) 0.0524 (f_s 0), 0.0579 (0.5, the default), 0.228 (1: the
    gradient taken entirely along the line of centres over-damps the approach; plateau 4.37 vs 3.995, an
    overshoot of 9 %). With the default step (docs/timestep.md) f_s 1 over-damps less: 0.0525 / 0.0579 /
    0.0716, plateau 4.016."""
    r = {f: run_svph("noh-planar-1d.opts", "-svph_visc_type", "tensor", "-svph_visc_fslice", f, "-svph_dt_length", "spheral").report
         for f in (0.0, 0.5, 1.0)}
    e = {f: x["errors"]["rho"]["L1"] for f, x in r.items()}
    assert e[0.5] < 1.3 * 0.0579 and e[0.0] < 1.3 * 0.0524, e
    assert e[1.0] > 3.0 * e[0.0] and e[1.0] > 3.0 * e[0.5], e
    assert r[1.0]["diagnostics"]["plateau_mean"] > 4.2 > r[0.5]["diagnostics"]["plateau_mean"], r[1.0]["diagnostics"]


@pytest.mark.parametrize("bc,dist", [("periodic", "random"), ("wall", "jittered")])
def test_tensor_conservation_2d(run_svph, bc, dist):
    r = run_svph(None, "-svph_problem_type", "points", "-svph_problem_n", 400, "-svph_points_distribution", dist,
                 "-svph_points_bc", bc, "-svph_visc_type", "tensor", "-ts_max_steps", 40, "-ts_max_time", 10).report
    c = r["conservation"]
    assert r["steps"] == 40
    assert c["mass_rel"] <= 1e-12 and c["momentum_abs"] <= 1e-12 and c["energy_rel"] <= 1e-12, c


def _noh_quick(run_svph, *extra):
    return run_svph("noh-cyl-2d-paved.opts", "-svph_noh_nr", 20, "-svph_nperh", 1.25, "-ts_max_time", 0.3, *extra)


def test_voids_close_the_free_surface(run_svph, tmp_path):
    """nr 20 (dr 0.05), t = 0.3: the outermost particles have fallen from r = 0.975 to about 0.68. With voids
    the cells end about half a spacing beyond them: total area within 10 % of (pi/4)(r_out + dr/2)^2;
    without voids the cells reach the arc (area pi/4 up to the 64-gon's deficit)."""
    csv = tmp_path / "p.csv"
    on = _noh_quick(run_svph, "-svph_voids", 1, "-svph_particles_view", f"ascii:{csv}:ascii_csv").report
    off = _noh_quick(run_svph, "-svph_voids", 0).report
    d = np.loadtxt(csv, delimiter=",", skiprows=1)
    rout = np.hypot(d[:, 1], d[:, 2]).max()
    area = math.pi / 4 * (rout + 0.025) ** 2
    assert on["tessellation"]["n_voids"] > 0 and off["tessellation"]["n_voids"] == 0
    assert abs(on["tessellation"]["volume"] - area) <= 0.1 * area, (on["tessellation"], rout)
    assert abs(off["tessellation"]["volume"] - math.pi / 4) <= 2e-3
    for r in (on, off):
        assert r["conservation"]["energy_rel"] <= 1e-12


def test_no_voids_in_closed_domains(run_svph):
    for bc in ("periodic", "wall"):
        r = run_svph(None, "-svph_problem_type", "points", "-svph_problem_n", 400, "-svph_points_distribution", "jittered",
                     "-svph_points_bc", bc, "-svph_voids", 1, "-ts_max_steps", 5).report
        assert r["tessellation"]["n_voids"] == 0
