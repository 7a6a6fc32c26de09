"""The stiff/extreme battery (options/toro*-1d, vacuum-1d, leblanc*-1d, noh-planar-1000-1d,
sedov-planar-point-1d, sedov-cyl-point-2d, blast-2d; docs/stiff.md; the Woodward-Colella blasts, which
have no exact solution, are in test_stiff_methods.py): every run reaches its final time with finite,
positive density and energy, conserves mass and energy to round-off, and stays within 1.25x of its
measured L1(rho) (the measured values are next to the bounds). The quick subset runs in CI; the long
runs (LeBlanc with SPH: 12k steps; Noh at 1000; the 2D scenes) are slow."""
import pathlib

import numpy as np
import pytest

OPTIONS = pathlib.Path(__file__).resolve().parents[2] / "options"


def _final_time(scene, report):
    for line in (OPTIONS / f"{scene}.opts").read_text().splitlines():
        if line.startswith("-ts_max_time"):
            return float(line.split()[1])
    return report["problem_params"]["t_final_default"]  # Sedov: the time of the exact r_s 0.8

# scene: (svph L1(rho), sph L1(rho)) measured with the defaults of docs/stiff.md (400 particles per unit length; the
# void closure of docs/stiff.md 3.7 moved the vacuum tube, the 123, Toro 5 and LeBlanc)
MEASURED = {
    "toro1-1d": (3.902e-3, 3.102e-3),
    "toro2-1d": (4.350e-3, 5.837e-3),
    "toro3-1d": (1.021e-2, 2.994e-2),
    "toro4-1d": (1.020e-2, 3.010e-2),
    "toro5-1d": (8.384e-2, 7.963e-2),
    "vacuum-1d": (6.881e-3, 9.539e-3),
    "leblanc-1d": (3.371e-3, 3.298e-3),  # with the energy split cap and the positive predictor (docs/stiff.md 3.10; 5.045e-3, 3.438e-3 before)
    "leblanc-em-1d": (5.263e-3, 4.132e-3),
    "sedov-planar-point-1d": (2.578e-2, 2.036e-1),
    "noh-planar-1000-1d": (5.695e-3, 7.225e-2),
    "sedov-cyl-point-2d": (1.892e-1, 1.950e-1),  # the file's -svph_visc_opening 0 (docs/stiff.md 3.3; svph 1.966e-1 with 0.1); 1.894e-1 / 1.897e-1 / 1.892e-1 as the 2D tessellator's order and the wall images changed (round-off, amplified by its domain retries)
    "blast-2d": (1.575e-1, 2.011e-1),  # the same (svph 1.852e-1 with 0.1)
}
SLOW = {("leblanc-1d", "sph"), ("noh-planar-1000-1d", "svph"), ("noh-planar-1000-1d", "sph"),
        ("sedov-cyl-point-2d", "svph"), ("sedov-cyl-point-2d", "sph"), ("blast-2d", "svph"), ("blast-2d", "sph")}


def _cases():
    for scene in MEASURED:
        for k, method in enumerate(("svph", "sph")):
            marks = [pytest.mark.slow] if (scene, method) in SLOW else []
            yield pytest.param(scene, method, MEASURED[scene][k], marks=marks, id=f"{scene}-{method}")


@pytest.mark.parametrize("scene,method,l1", list(_cases()))
def test_battery(run_svph, scene, method, l1):
    r = run_svph(f"{scene}.opts", "-svph_method_type", method, csv=True, timeout=900)
    rep, p = r.report, r.particles()
    assert rep["t_final"] == pytest.approx(_final_time(scene, rep), rel=1e-9)
    assert np.all(np.isfinite(p["rho"])) and np.all(p["rho"] > 0) and np.all(p["eps"] >= 0)
    c = rep["conservation"]
    assert c["mass_rel"] <= 1e-14 and c["energy_rel"] <= 1e-12, c
    assert rep["errors"]["rho"]["L1"] < 1.25 * l1, rep["errors"]["rho"]["L1"]
