"""2D hydrodynamics basics on the points scene: a uniform state at rest on random points stays at
rest (SVPH with and without the RK correction), and mass, momentum and total energy are conserved
to round-off in a periodic box and between walls, for SVPH and SPH, with the default integrator."""
import re

import numpy as np
import pytest

import svph

BASE = ("-svph_problem_type", "points", "-svph_problem_n", 400, "-svph_points_distribution", "random")
# the step history the error-path tests measured: Spheral's time step (l = V^{1/nu}/2, cheap predictor;
# docs/timestep.md); with the default step the violent start fails otherwise
SPHERAL = ("-svph_dt_length", "spheral")


@pytest.mark.parametrize("rk", [True, False], ids=["rk", "no-rk"])
@pytest.mark.parametrize("bc", ["periodic", "wall"])
def test_uniform_state_stays_at_rest(rk, bc):
    """Masses rho0 V_i (-svph_mass_from_volume): rho = m/V = rho0 and P = P0 in every cell; the face
    pressure interpolant reproduces constants and every cell is closed (sum_f S_f = 0), so the
    accelerations vanish to round-off and the particles do not move."""
    opts = {"svph_problem_type": "points", "svph_problem_n": 400, "svph_points_distribution": "random",
            "svph_points_bc": bc, "svph_mass_from_volume": 1, "svph_linear_consistent": int(rk),
            "ts_max_steps": 10}
    with svph.Solver(opts) as s:
        x0 = s.field("x")
        s.solve()
        r = s.report()
        v = s.field("v")
        assert np.abs(v).max() <= 1e-13, np.abs(v).max()
        assert np.abs(s.field("x") - x0).max() <= 1e-13
        assert r["errors"]["rho"]["Linf"] <= 1e-13 and r["errors"]["P"]["Linf"] <= 1e-12
        assert r["steps"] == 10


def test_equal_masses_do_move():
    """Control: with equal masses on random points the density m/V is not uniform, so the same
    scene is not at rest (the at-rest test above can fail)."""
    with svph.Solver({"svph_problem_type": "points", "svph_problem_n": 400, "svph_points_bc": "periodic",
                      "ts_max_steps": 5}) as s:
        s.solve()
        assert np.abs(s.field("v")).max() > 1e-3


@pytest.mark.parametrize("method", ["svph", "sph"])
@pytest.mark.parametrize("bc,dist", [("periodic", "random"), ("wall", "jittered")])
def test_conservation_2d(run_svph, method, bc, dist):
    """Equal masses on random points in a periodic box (a strongly non-uniform start) and on a
    jittered lattice between walls: 40 steps; mass, momentum (walls: with the wall impulse booked)
    and total energy drift <= 1e-12 with the compatible integrator. (SVPH between walls on the
    random start drives a generator through a wall: see test_wall_crossing_is_named.)"""
    r = run_svph(None, "-svph_problem_type", "points", "-svph_problem_n", 400, "-svph_points_distribution", dist,
                 "-svph_points_bc", bc, "-svph_method_type", method, "-ts_max_steps", 40, "-ts_max_time", 10).report
    c = r["conservation"]
    assert r["steps"] == 40
    assert c["energy_exact"] is True
    assert c["mass_rel"] <= 1e-12 and c["momentum_abs"] <= 1e-12 and c["energy_rel"] <= 1e-12, c


def test_periodic_wrap(run_svph, tmp_path):
    """A uniform flow through a periodic box: particles that cross a side come back in from the
    other, the tessellation stays valid and the state stays uniform."""
    csv = tmp_path / "p.csv"
    r = run_svph(None, *BASE, "-svph_points_bc", "periodic", "-svph_mass_from_volume", "-svph_points_v0", "3,1",
                 "-ts_max_time", 0.5, "-svph_particles_view", f"ascii:{csv}:ascii_csv").report
    d = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert np.all((d[:, 1] >= 0) & (d[:, 1] < 1) & (d[:, 2] >= 0) & (d[:, 2] < 1))
    assert abs(d[:, 9].sum() - 1.0) <= 1e-12
    np.testing.assert_allclose(d[:, 3], 3.0, rtol=0, atol=1e-11)
    np.testing.assert_allclose(d[:, 4], 1.0, rtol=0, atol=1e-11)
    assert r["errors"]["rho"]["Linf"] <= 1e-11


def test_wall_crossing_is_named(run_svph):
    """Known limitation (issue 4): on this violent start without centroidal relaxation an SVPH
    generator reaches a wall (the wall face pushes with the interpolated face pressure, which stays
    finite). The run must stop with a PETSc error naming the particle, never hang or write NaN.
    Measured: particle 331 crosses y = 0 at step 31 (t = 0.0824); TS svph halves dt down to
    -svph_dt_min and then stops with the last domain error. (When issue 11 makes this start survive,
    this test becomes a completion-and-conservation test of the same scene.) With the stall guard and
    the defaults of docs/stiff.md the run stops at step 27 (t = 0.08238): the retries cut dt to 2.6e-7,
    1.4e4 below the first step 3.5e-3; the message names the step's limiting particle (227) and the
    last domain error, particle 331 past y = 0. Without the guard (-svph_dt_stall_factor 0
    -svph_stall_steps 0) dt falls below -svph_dt_min at step 36 (step 31 before docs/stiff.md). All with
    Spheral's time step (-svph_dt_length spheral), the history these numbers were measured on."""
    r = run_svph(None, *BASE, *SPHERAL, "-svph_points_bc", "wall", "-ts_max_steps", 40, "-ts_max_time", 10, check=False)
    # the stopped run's report of the state it reached is written (issue 10: nothing computed is lost)
    assert r.returncode != 0 and r.report is not None and r.report["steps"] == 27, r
    assert "SVPH stall guard: the time step fell to" in r.stderr and "at step 27" in r.stderr, r
    assert "last domain error: rank 0: particle 331 has crossed a wall: coordinate 1 = -" in r.stderr, r
    r = run_svph(None, *BASE, *SPHERAL, "-svph_points_bc", "wall", "-ts_max_steps", 40, "-ts_max_time", 10,
                 "-svph_dt_stall_factor", 0, "-svph_stall_steps", 0, check=False)
    assert r.returncode != 0 and r.report is not None and 35 <= r.report["steps"] <= 38, r
    # (the step of the collapse follows the round-off of the cells: 36 before the circumcentre of a face
    # was computed from the vertex opposite its longest side, 37 after)
    assert "the time step collapsed" in r.stderr and re.search(r"at step 3[5-8],", r.stderr), r
    # by round-off beyond the wall (the digits follow the round-off of the cells)
    assert re.search(r"particle 331 has crossed a wall: coordinate 1 = -\d\.\d+e-1[3-5]", r.stderr), r
