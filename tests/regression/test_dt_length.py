"""The SVPH time-step length scale (-svph_dt_length, docs/timestep.md; method.md 7.1).

On a gas at rest on a periodic lattice every rate vanishes, so the first step is the sound-speed
candidate alone: dt = cfl l / c with c = sqrt(gamma P / rho). The lattice is 20 x 10 on the unit box
(dx = 0.05, dy = 0.1, V = dx dy), so that each formula gives another l, computed here from the
lattice, not from the code: spheral sqrt(V)/2, volume sqrt(V), face 2 min(dx/2, dy/2) = dx, inradius
2 nu V / (2 dx + 2 dy), h min(n_h sqrt(V), n_h dx) (the scalar mesh H is h = n_h V^{1/nu}); signal is
face (the face signal 2 r_ab / (c_a + c_b) equals it at rest and the sound-speed candidate wins the
tie). In 1D (a 40-point lattice, dx = 1/40) every l but spheral (dx/2) and h (n_h dx) is dx. The report
names the length scale and counts the candidates that set the votes; the stall guard names it too."""
import math

import pytest

GAMMA, P0, RHO0, CFL, NH = 1.4, 1.0, 1.0, 0.5, 2.0
C0 = math.sqrt(GAMMA * P0 / RHO0)
DX, DY = 0.05, 0.1
V = DX * DY
EXPECT_2D = {
    "spheral": 0.5 * math.sqrt(V),
    "volume": math.sqrt(V),
    "face": DX,
    "inradius": 2 * 2 * V / (2 * DX + 2 * DY),
    "h": min(NH * math.sqrt(V), NH * DX),
    "signal": DX,
}
DX1 = 1.0 / 40
EXPECT_1D = {"spheral": 0.5 * DX1, "volume": DX1, "face": DX1, "inradius": DX1, "h": NH * DX1, "signal": DX1}
FORMULA = {"spheral": "V^{1/nu}/2", "volume": "V^{1/nu}", "face": "2 min_f d_f", "inradius": "2 nu V / sum_f |A_f|",
           "h": "min(h, n_h 2 min_f d_f)", "signal": "2 min_f d_f, and the face signal candidate"}


def lattice_first_step(run_svph, length, dim):
    geo = (("-svph_points_nx", 20, "-svph_points_ny", 10) if dim == 2 else
           ("-svph_points_dim", 1, "-svph_problem_n", 40))
    return run_svph(None, "-svph_problem_type", "points", "-svph_points_distribution", "lattice",
                    "-svph_points_bc", "periodic", *geo, "-svph_points_p0", P0, "-svph_points_rho0", RHO0,
                    "-svph_eos_gamma", GAMMA, "-svph_mass_from_volume", "-svph_nperh", NH, "-svph_cfl", CFL,
                    "-svph_dt_length", length, "-ts_max_steps", 1, "-ts_max_time", 10, timeout=60).report


@pytest.mark.parametrize("dim", [1, 2])
@pytest.mark.parametrize("length", list(EXPECT_2D))
def test_lattice_first_step(run_svph, length, dim):
    """Measured: each dt within 1e-10 of cfl l / c (the uniform state is exact to round-off)."""
    rep = lattice_first_step(run_svph, length, dim)
    l = (EXPECT_2D if dim == 2 else EXPECT_1D)[length]
    assert rep["t_final"] == pytest.approx(CFL * l / C0, rel=1e-9), (length, dim, rep["t_final"] * C0 / CFL, l)
    ts = rep["time_step"]
    assert ts["length"] == f"{length}: {FORMULA[length]}" and ts["cfl"] == CFL
    assert ts["limited_by"]["sound speed"] == 1 and sum(ts["limited_by"].values()) == 1, ts


def test_default_length_is_reported(run_svph):
    """The default scale is the one docs/timestep.md chose; every vote is counted once."""
    rep = run_svph("sod-1d.opts", "-svph_problem_n", 100).report
    ts = rep["time_step"]
    assert ts["length"].startswith("volume:"), ts
    assert sum(ts["limited_by"].values()) == rep["steps"], (ts, rep["steps"])


@pytest.mark.parametrize("method,name", [("sph", "h: the smoothing scale"), ("asph", "h: 1/lambda_max(H)")])
def test_sph_length_is_reported(run_svph, method, name):
    rep = run_svph("sod-2d.opts", "-svph_method_type", method, "-svph_riemann_nx", 100, "-svph_riemann_ny", 4,
                   "-svph_riemann_equal_mass", "false", "-ts_max_steps", 3, timeout=120).report
    assert rep["time_step"]["length"] == name


def test_unknown_length_is_refused(run_svph):
    r = run_svph("sod-1d.opts", "-svph_dt_length", "width", check=False, timeout=60)
    assert r.returncode != 0 and "-svph_dt_length" in r.stderr and "spheral" in r.stderr and "signal" in r.stderr, r.stderr


def test_stall_guard_names_the_length_and_the_signal(run_svph):
    """The planted step bound of test_stall_guard on Sod, with the signal form: the message names the
    length scale and prints the face signal candidate."""
    r = run_svph("sod-1d.opts", "-svph_dt_length", "signal", "-svph_stall_steps", 150, check=False, timeout=60)
    msg = r.error_message
    assert r.returncode != 0 and "the run crawls at step 128" in msg, msg
    assert "(svph signal: 2 min_f d_f, and the face signal candidate)" in msg, msg
    assert "face signal min_f 2 r_ab/v_sig = " in msg, msg
