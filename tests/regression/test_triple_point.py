"""The triple point (options/triple-point-2d.opts, method.md 9.5): three ideal-gas materials at rest in
[0, 7] x [0, 3] with walls, each with its own gamma (1.5, 1.5, 1.4).

Quick tests (-svph_triplepoint_refine 0.5: 1300 particles, to t = 0.6): both methods run, the mass of
every material is conserved exactly, momentum and total energy to 1e-12, every particle's pressure is
its own material's (gamma_k - 1) rho u, the initial pressures are the tabulated ones, the light gas's
shock runs ahead of the heavy gas's, and bad input is a clear error. Slow tests: the full resolution
(5200 particles) to t = 7 for svph and sph, energy drift <= 1e-12."""
import numpy as np
import pytest

from svph import runner

OPTS = "triple-point-2d.opts"
METHODS = ["svph", "sph"]
GAMMA = [1.5, 1.5, 1.4]                  # method.md 9.5, without [S13]'s all-1.5 defect
P0 = [1.0, 0.1, 0.1]
RHO0 = [1.0, 0.125, 1.0]
QUICK = ("-svph_triplepoint_refine", 0.5, "-ts_max_time", 0.6)


def run(d, tag, *args, csv=False, timeout=600):
    r = runner.run(*args, options_file=OPTS, cwd=d, tag=tag, csv=csv, timeout=timeout)
    return r.report, r.csv


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    cache, d = {}, tmp_path_factory.mktemp("triple")

    def _run(tag, *args, csv=False, timeout=600):
        if tag not in cache:
            cache[tag] = run(d, tag, *args, csv=csv, timeout=timeout)
        return cache[tag]

    return _run


def quick(runs, method):
    return runs(f"quick-{method}", "-svph_method_type", method, *QUICK, "-svph_triplepoint_snapshot_time", 0, csv=True)


def materials(rep, csv):
    """The particles (id,x,y,vx,vy,rho,P,eps,m,vol,h) sorted by id and each one's material: the ids run
    region by region from problem_params.regions[k].id_start."""
    d = np.loadtxt(csv, delimiter=",", skiprows=1)
    d = d[np.argsort(d[:, 0])]
    starts = [r["id_start"] for r in rep["problem_params"]["regions"]]
    return d, np.searchsorted(starts, d[:, 0].astype(int), side="right") - 1


def assert_conserved(rep, raw=True):
    """Mass per material exactly, energy (wall work booked) and momentum (wall impulse booked) to 1e-12; raw: the
    energy itself too (the walls are at rest)."""
    c, dg = rep["conservation"], rep["diagnostics"]
    assert c["energy_exact"] is True
    assert c["mass_rel"] == 0
    assert dg["mass_per_material_rel_change"] == [0, 0, 0]
    assert dg["mass_per_material"] == [r["mass0"] for r in rep["problem_params"]["regions"]]
    assert c["energy_rel"] <= 1e-12, c
    assert abs(dg["energy_drift_rel"]) <= 1e-12, dg
    assert dg["momentum_drift_rel"] <= 1e-12, dg
    if raw:
        assert abs(dg["energy_change_rel"]) <= 1e-12, dg


def test_params_and_lattices(runs):
    """The full-resolution scene: method.md's three lattices (5200 particles), per-material gamma."""
    rep, _ = runs("setup", "-ts_max_steps", 0)
    pp = rep["problem_params"]
    assert pp["n"] == rep["n_particles"] == 20 * 60 + 40 * 10 + 120 * 30
    assert [(r["nx"], r["ny"]) for r in pp["regions"]] == [(20, 60), (40, 10), (120, 30)]
    assert [r["rho"] for r in pp["regions"]] == RHO0 and [r["p"] for r in pp["regions"]] == P0
    assert pp["n_materials"] == 3 and pp["gamma_per_material"] == GAMMA and "gamma" not in pp
    m = [r["mass0"] / (r["nx"] * r["ny"]) for r in pp["regions"]]  # particle masses: nearly equal
    assert m == pytest.approx([0.0025, 0.0028125, 0.0025], rel=1e-12)
    assert rep["diagnostics"]["interface_overlap"] == pytest.approx(-(0.05 + 0.15) / 2, rel=1e-12)


@pytest.mark.parametrize("method", METHODS)
def test_initial_pressures(runs, method):
    """At t = 0 each region has its tabulated P with its own gamma (u = P / ((gamma_k - 1) rho))."""
    rep, csv = runs(f"t0-{method}", "-svph_method_type", method, "-svph_triplepoint_refine", 0.5, "-ts_max_steps", 0, csv=True)
    d, mat = materials(rep, csv)
    for k in range(3):
        s = d[mat == k]
        assert len(s) > 0
        assert s[:, 6] == pytest.approx(P0[k], rel=1e-14)
        assert s[:, 7] == pytest.approx(P0[k] / ((GAMMA[k] - 1) * RHO0[k]), rel=1e-14)


@pytest.mark.parametrize("method", METHODS)
def test_quick_conservation(runs, method):
    rep, _ = quick(runs, method)
    assert rep["t_final"] == pytest.approx(0.6, rel=1e-12) and rep["steps"] > 10
    assert_conserved(rep)
    sn = rep["diagnostics"]["snapshot"]  # t = 0: nothing has moved yet
    assert sn["t"] == 0 and sn["step"] == 0 and sn["energy_drift_rel"] == 0 and sn["shock_x_top"] is None


@pytest.mark.parametrize("method", METHODS)
def test_pressure_from_own_gamma(runs, method):
    """Every particle's P is (gamma_k - 1) rho u with its material's gamma; the wrong gamma does not fit."""
    rep, csv = quick(runs, method)
    d, mat = materials(rep, csv)
    for k in range(3):
        s = d[mat == k]
        assert s[:, 6] == pytest.approx((GAMMA[k] - 1) * s[:, 5] * s[:, 7], rel=1e-13)
    b = d[mat == 2]
    assert np.max(np.abs(b[:, 6] / (0.5 * b[:, 5] * b[:, 7]) - 1)) > 0.1  # gamma 1.5 in the bottom would not give its P


@pytest.mark.parametrize("method", METHODS)
def test_quick_shocks(runs, method):
    """The shock runs faster through the light top gas than through the heavy bottom gas, and the driver gas
    pushes into both: the start of the roll-up. The fronts far from the interface against the 1D two-gamma
    Riemann estimates (x = 1 + s t, top s = 1.787, bottom 0.796: 2.072 and 1.478 at t = 0.6); measured
    (k = 0.5): svph top 1.913 / bottom 1.499, sph 2.415 / 1.584 (SPH's wide kernels in the light gas put its
    front ahead); left_xmax svph 1.369, sph 1.587; rho_max svph 2.37, sph 2.73. Each front error within
    1.3x of the measured one."""
    dg = quick(runs, method)[0]["diagnostics"]
    top, bottom = 1.0 + 1.787 * 0.6, 1.0 + 0.796 * 0.6
    m_top, m_bottom = {"svph": (1.913, 1.499), "sph": (2.415, 1.584)}[method]
    assert abs(dg["shock_x_top"] - top) < 1.3 * abs(m_top - top), dg
    assert abs(dg["shock_x_bottom"] - bottom) < 1.3 * abs(m_bottom - bottom), dg
    assert dg["shock_x_bottom"] < dg["shock_x_top"] - 0.2, dg
    assert dg["shock_x_top_y"] >= 2.75 and dg["shock_x_bottom_y"] <= 0.25
    assert 1.1 < dg["left_xmax"] < dg["shock_x_top"]
    assert dg["rho_min"] > 0 and dg["rho_max"] > 1.5  # the compressed bottom gas


def test_quick_svph_fronts_closer(runs):
    """SVPH's two fronts are both closer to the 1D estimates than SPH's (top 0.16 vs 0.34, bottom 0.021 vs 0.106)."""
    sv, sp = (quick(runs, m)[0]["diagnostics"] for m in ("svph", "sph"))
    for key, est in (("shock_x_top", 1.0 + 1.787 * 0.6), ("shock_x_bottom", 1.0 + 0.796 * 0.6)):
        assert abs(sv[key] - est) < 0.7 * abs(sp[key] - est), (key, sv[key], sp[key])


@pytest.mark.parametrize("args,needle", [
    (["-svph_eos_gamma", "1.5,1.4"], "-svph_eos_gamma: 2 values for 3 materials"),
    (["-svph_eos_gamma", "1.5,1.5,1.4,1.4"], "-svph_eos_gamma: at least 4 values for 3 materials"),
    (["-svph_eos_gamma", "1.5,1.0,1.4"], "(material 1): the ideal-gas gamma must be a finite number > 1"),
    (["-svph_triplepoint_refine", "0"], "-svph_triplepoint_refine"),
    (["-svph_problem_n", "100"], "-svph_problem_n 100 contradicts the triple-point lattices"),
])
def test_bad_input(tmp_path, args, needle):
    p = runner.run("-ts_max_steps", 0, *args, options_file=OPTS, cwd=tmp_path, timeout=120, check=False)
    assert p.returncode != 0
    assert needle in p.stderr + p.stdout, (p.stderr + p.stdout)[-2000:]


def test_view(tmp_path):
    """-svph_view names the problem's lattices and every material's gamma."""
    p = runner.run("-ts_max_steps", 0, "-svph_view", options_file=OPTS, cwd=tmp_path, timeout=120)
    for s in ("Triple point: [0, 7] x [0, 3], walls; 5200 particles",
              "material 1 (top): [1., 7.] x [1.5, 3.], rho 0.125, P 0.1, lattice 40 x 10, ids from 1200",
              "EOS: ideal gas, 3 materials, gamma = 1.5 (material 0), 1.5 (material 1), 1.4 (material 2)"):
        assert s in p.stdout, p.stdout[-3000:]


def test_one_gamma_for_all(runs):
    """-svph_eos_gamma with one value gives it to every material."""
    rep, _ = runs("onegamma", "-svph_eos_gamma", 1.4, "-svph_triplepoint_refine", 0.5, "-ts_max_steps", 0)
    assert rep["problem_params"]["gamma_per_material"] == [1.4, 1.4, 1.4]


def full(runs, method, *args):
    tag = "full-" + "-".join([method, *map(str, args)])
    return runs(tag, "-svph_method_type", method, "-svph_triplepoint_snapshot_time", 3.5, *args, timeout=7200)[0]


@pytest.mark.slow
@pytest.mark.parametrize("method", METHODS)
def test_full_to_t7(runs, method):
    """method.md's resolution to t = 7 without failure; energy drift <= 1e-12 (the issue's requirement)."""
    rep = full(runs, method)
    assert rep["t_final"] == pytest.approx(7.0, rel=1e-12)
    # SPH's mirror-image wall pairs book work (W_b 3.8e-5 of E 10.05 at t = 7): only SVPH keeps E itself
    assert_conserved(rep, raw=(method == "svph"))
    sn = rep["diagnostics"]["snapshot"]
    assert 3.5 <= sn["t"] < 3.6 and abs(sn["energy_drift_rel"]) <= 1e-12
    # t = 3.5: the top front has reached the right wall (1D two-gamma Riemann estimate: at t = 3.36); the bottom
    # front along the bottom wall is near the 1D estimate 1 + 0.7965 t = 3.79 (measured 3.89 svph, 3.99 sph)
    assert sn["shock_x_top"] > 6.5 and sn["shock_x_top_y"] >= 2.75
    assert abs(sn["shock_x_bottom"] - (1 + 0.7965 * sn["t"])) < 0.5 and sn["shock_x_bottom_y"] <= 0.25
    assert sn["interface_overlap"] > 0.3  # rolled up: heavy gas above light gas (t = 0: -0.1)


@pytest.mark.slow
def test_full_svph_rolls_up_further(runs):
    """The talk's "SPH has difficulty rolling up the vortex": SVPH's interface overlap (heavy gas carried
    above light gas) exceeds SPH's at t = 3.5 (measured 0.96 vs 0.69) and at t = 7 (2.15 vs 1.67)."""
    sv, sp = full(runs, "svph"), full(runs, "sph")
    assert sv["diagnostics"]["snapshot"]["interface_overlap"] > 1.2 * sp["diagnostics"]["snapshot"]["interface_overlap"]
    assert sv["diagnostics"]["interface_overlap"] > 1.15 * sp["diagnostics"]["interface_overlap"]


@pytest.mark.slow
def test_full_svph_without_relaxation_stops_named(tmp_path):
    """The README's relaxation experiment: without centroidal relaxation (f_c 0) SVPH stops at t = 5.184
    (measured, step 261; t = 4.631 with Spheral's time step, particle 1591 at the right wall) with particle 359
    pushed through the top wall; the stop is a clear error naming the particle and the wall, never a hang, and
    the report of the state reached is written (issue 10). (When a method change lets this run finish, the
    README and this test change together.)"""
    r = runner.run("-svph_fcentroidal", 0, options_file=OPTS, cwd=tmp_path, timeout=7200, check=False)
    assert r.returncode != 0 and r.report is not None and r.report["steps"] == 261, r
    assert "SVPH stall guard" in r.stderr and "particle 359 has crossed a wall: coordinate 1 = 3.0000" in r.stderr, r
    t = float(r.stderr.split("at t = ")[-1].split()[0])
    assert abs(t - 5.184) < 0.01, t
