"""The Kelvin-Helmholtz shear layer (issue 13, options/kh-2d.opts, McNally, Lyra & Passy 2012): the
lattice samples the layered profile (checked against the formula evaluated here), the seeded mode's
amplitude starts at the seed, the run conserves to round-off, bad parameters are refused, and (slow)
the mode grows as the billows roll up. docs/kh.md has the curves."""
import math

import numpy as np
import pytest

from svph import runner

OPTS = "kh-2d.opts"


def layer(q1, q2, delta, y):
    """McNally et al. (2012) eq. 1-2, written out here independently of problems/kh.c."""
    qm = 0.5 * (q1 - q2)
    return np.where(y < 0.25, q1 - qm * np.exp((y - 0.25) / delta),
           np.where(y < 0.5, q2 + qm * np.exp((0.25 - y) / delta),
           np.where(y < 0.75, q2 + qm * np.exp((y - 0.75) / delta), q1 - qm * np.exp((0.75 - y) / delta))))


def test_initial_state(tmp_path):
    nx = 32
    r = runner.run("-svph_kh_nx", nx, "-ts_max_time", 0, options_file=OPTS, cwd=tmp_path, csv=True)
    p = r.particles()
    assert len(p) == nx * nx and r.report["problem"] == "kh" and r.report["problem_params"]["nx"] == nx
    y, x = p["y"], p["x"]
    np.testing.assert_allclose(p["rho"], layer(1.0, 2.0, 0.025, y), rtol=1e-9)  # voronoicell m/V = rho on the lattice
    np.testing.assert_allclose(p["vx"], layer(0.5, -0.5, 0.025, y), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(p["vy"], 0.01 * np.sin(4 * np.pi * x), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(p["P"], 2.5, rtol=1e-9)
    d = r.report["diagnostics"]
    # the mode of the seed: 2 |S/D| = A for v_y = A sin(4 pi x) sampled at cell centres (sum sin^2 = N/2 per row)
    assert d["mode_amplitude"] == pytest.approx(0.01, rel=1e-9) and d["mode_amplitude_initial"] == 0.01
    assert d["sheet_growth_rate"] == pytest.approx(4 * np.pi * math.sqrt(2) / 3, rel=1e-9)  # printed to 10 digits
    f = (p["rho"] - 1.0)
    mixed = p["m"][(f > 0.1) & (f < 0.9)].sum() / p["m"].sum()
    assert d["mixed_mass_fraction"] == pytest.approx(mixed, rel=1e-9) and 0 < mixed < 0.5


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("kh")
    return {m: runner.run("-svph_kh_nx", 32, "-ts_max_time", 0.3, "-svph_method_type", m, options_file=OPTS, cwd=d, tag=m)
            for m in ("svph", "sph")}


@pytest.mark.parametrize("method", ["svph", "sph"])
def test_short_run_conserves(runs, method):
    r = runs[method]
    c = r.report["conservation"]
    assert c["mass_rel"] <= 1e-13 and c["momentum_abs"] <= 1e-14 and c["energy_rel"] <= 1e-13, c
    # the seed is still the dominant perturbation at t = 0.3 (measured: svph 0.0074, sph 0.0067 at 32^2)
    assert 0.004 < r.report["diagnostics"]["mode_amplitude"] < 0.02, r.report["diagnostics"]


@pytest.mark.parametrize("opt,val,text", [("-svph_kh_nx", 30, "multiple of 4"), ("-svph_kh_delta", 0.2, "-svph_kh_delta"),
                                          ("-svph_kh_rho2", -1, "-svph_kh_rho2"), ("-svph_kh_amplitude", "nan", "-svph_kh_amplitude"),
                                          ("-svph_kh_pressure", 0, "-svph_kh_pressure")])
def test_bad_parameters(tmp_path, opt, val, text):
    r = runner.run(opt, val, "-ts_max_time", 0, options_file=OPTS, cwd=tmp_path, check=False)
    assert r.returncode != 0 and text in r.error_message, r.error_message


@pytest.mark.slow
def test_the_mode_grows_and_svph_resolves_it(tmp_path):
    """64^2 to t = 1.5 (~2 min for svph here): the seeded mode grows as the billows roll up. Measured:
    svph 0.0688 (from 0.01; 810 steps), sph 0.0202 (peak 0.0237 at t = 1.2: SPH's spurious surface
    tension at the density jump damps the roll-up, docs/kh.md)."""
    r = {m: runner.run("-svph_method_type", m, options_file=OPTS, cwd=tmp_path, tag=m, timeout=1800).report
         for m in ("svph", "sph")}
    a = {m: r[m]["diagnostics"]["mode_amplitude"] for m in r}
    assert a["svph"] > 5 * 0.01 and a["svph"] > 2.5 * a["sph"], a
    for m in r:
        c = r[m]["conservation"]
        assert c["energy_rel"] <= 1e-12 and c["momentum_abs"] <= 1e-13, (m, c)
