"""Every registered kernel in hydro runs: Sod and Noh in 1D and 2D (issue 14).

The kernels come from ``svph.registered("kernel")``, so a new kernel runs here without an edit.

The n_h of each kernel: every scene was tuned for its own kernel and n_h, so it fixes a support
radius kappa n_h (in particle spacings). Each kernel runs at that same support, with
n_h = n_h(scene) kappa(scene) / kappa(kernel):

    scene                              scene kernel, n_h  support   cubic   quintic   wendlandc4
    sod-1d.opts, sod-2d.opts           quintic 1.0        3.0       1.5     1.0       1.5
    noh-planar-1d, noh-cyl-2d-lattice  cubic 1.25         2.5       1.25    0.8333    1.25

The lattice file itself runs the cubic at n_h 1.0 (support 2; docs/noh-cylindrical.md), but this test keeps
its support at 2.5: the quintic at support 2 has h = 2/3 spacing, so the void generators' gap threshold
|H r| > 2 is 1.33 spacings and fires inside the lattice (20 rings: plateau 36.6, L1(rho) 9.4).

This works because every length the methods build from H (the viscosities' eta = H r, the void
generators' gap threshold |H r| > 2, the h bounds) is written for the cubic B-spline's convention,
h about half the support. The Wendland C4 kernel used to have support 1 (Spheral's convention, where
the SVPH factory divides C_l by 2 and C_q by 4 to make up for it). At the Noh scenes' support that
meant n_h 2.5, twice the cubic's viscous length: the runs went unstable (planar Noh plateau 2.74,
shock 0.282; cylindrical 5.1, 0.340). The cubic fails the same way with C_l = 2, C_q = 4
(test_bounds_catch_a_doubled_viscous_length). It now has support 2 (src/kernel/kernel.c).

The bounds come from runs on the development machine. L1(rho) is at most 1.3x the measured
value. Plateau and shock lie in bands that allow a better result but exclude the broken
behaviour. A kernel with no measured row gets the loosest bound of the measured ones.
"""
import pytest

import svph
from svph import runner

KERNELS = svph.registered("kernel")

# scene: options file, quick-resolution arguments[, the support radius in spacings if not the file's]
SCENES = {
    "sod1d": ("sod-1d.opts", ()),
    "noh1d": ("noh-planar-1d.opts", ()),
    "sod2d": ("sod-2d.opts", ("-svph_riemann_nx", 100, "-svph_riemann_ny", 4, "-svph_riemann_equal_mass", "false")),
    "noh2d": ("noh-cyl-2d-lattice.opts", ("-svph_noh_nr", 20), 2.5),
}

# Measured at the support-matched n_h (L1 of rho; Noh: plateau_mean, shock position or radius).
MEASURED = {
    "sod1d": {"cubic": {"L1": 4.580e-3}, "quintic": {"L1": 3.877e-3}, "wendlandc4": {"L1": 4.428e-3}},
    "sod2d": {"cubic": {"L1": 1.309e-2}, "quintic": {"L1": 1.218e-2}, "wendlandc4": {"L1": 1.217e-2}},
    "noh1d": {"cubic": {"L1": 0.0588, "plateau": 3.995, "shock": 0.1980},
              "quintic": {"L1": 0.0503, "plateau": 3.998, "shock": 0.1968},
              "wendlandc4": {"L1": 0.0573, "plateau": 3.994, "shock": 0.1983}},
    "noh2d": {"cubic": {"L1": 1.876, "plateau": 12.04, "shock": 0.2227},
              "quintic": {"L1": 1.404, "plateau": 14.94, "shock": 0.2065},
              "wendlandc4": {"L1": 2.191, "plateau": 11.85, "shock": 0.2308}},
}
NOH = {"noh1d": {"plateau": 4.0, "shock": 0.2, "std": 0.01}, "noh2d": {"plateau": 16.0, "shock": 0.2, "std": 0.25}}


def _scene_support(scene):
    if len(SCENES[scene]) > 2:
        return SCENES[scene][2]
    opts = svph.parse_options_file(runner.ROOT / "options" / SCENES[scene][0])
    with svph.kernel(opts["svph_kernel_type"]) as k:
        return float(opts["svph_nperh"]) * k.kappa


def nperh(kernel, scene):
    """n_h of kernel at the support radius (in spacings) of the scene's own kernel and n_h."""
    with svph.kernel(kernel) as k:
        return _scene_support(scene) / k.kappa


def _measured(scene, kernel):
    rows = MEASURED[scene]
    if kernel in rows:
        return rows[kernel]
    # a kernel that was never measured: the loosest values of the measured ones
    out = {"L1": max(r["L1"] for r in rows.values())}
    if "plateau" in next(iter(rows.values())):
        out["plateau"] = min(r["plateau"] for r in rows.values())
        out["shock"] = max(rows.values(), key=lambda r: abs(r["shock"] - 0.2))["shock"]
    return out


def check(scene, m, rep):
    """The bounds of one run's report against the measured row m (AssertionError if outside)."""
    l1 = rep["errors"]["rho"]["L1"]
    assert l1 <= 1.3 * m["L1"], f"{scene}: L1(rho) {l1:.4g} > 1.3 x measured {m['L1']:.4g}"
    if scene in NOH:
        ex, d = NOH[scene], rep["diagnostics"]
        plateau, std = d["plateau_mean"], d["plateau_std_over_mean"]
        shock = d.get("shock_position", d.get("shock_radius"))
        # no lower than 1 % (1D) / 5 % (2D) below the measured plateau, no higher than 1 % / 5 % above the exact one
        tol = 0.01 if scene == "noh1d" else 0.05
        assert (1 - tol) * m["plateau"] <= plateau <= (1 + tol) * ex["plateau"], f"{scene}: plateau {plateau:.4g} (measured {m['plateau']}, exact {ex['plateau']})"
        assert std <= ex["std"], f"{scene}: plateau std/mean {std:.3g} > {ex['std']} (a ringing plateau)"
        off = abs(shock - ex["shock"])
        assert off <= 1.3 * abs(m["shock"] - ex["shock"]) + 0.005, f"{scene}: shock at {shock:.4f} (measured {m['shock']}, exact {ex['shock']})"


def _run(module_runs, kernel, scene, *extra):
    opts, args = SCENES[scene][:2]
    return module_runs(*args, "-svph_kernel_type", kernel, "-svph_nperh", nperh(kernel, scene), *extra, options_file=opts)


def test_support_matched_nperh():
    """The documented n_h table: the built-ins at the scenes' supports 3 (Sod) and 2.5 (Noh) spacings."""
    assert nperh("quintic", "sod1d") == pytest.approx(1.0) and nperh("cubic", "noh1d") == pytest.approx(1.25)
    assert nperh("cubic", "sod2d") == pytest.approx(1.5) and nperh("wendlandc4", "sod1d") == pytest.approx(1.5)
    assert nperh("quintic", "noh2d") == pytest.approx(2.5 / 3.0) and nperh("wendlandc4", "noh2d") == pytest.approx(1.25)


@pytest.mark.parametrize("scene", list(SCENES))
@pytest.mark.parametrize("kernel", KERNELS)
def test_kernel_scene(module_runs, kernel, scene):
    r = _run(module_runs, kernel, scene)
    rep = r.report
    assert rep["kernel"] == kernel and rep["dim"] == (2 if scene.endswith("2d") else 1)
    assert rep["conservation"]["energy_exact"] is True and rep["conservation"]["energy_rel"] <= 1e-12
    check(scene, _measured(scene, kernel), rep)


def test_bounds_catch_a_doubled_viscous_length(module_runs):
    """The bounds have teeth: the cubic with C_l and C_q doubled and quadrupled is the old Wendland C4 (support 1
    at the same support radius: twice the viscous length eta = H r); it gave plateau 2.40, shock 0.368."""
    r = _run(module_runs, "cubic", "noh1d", "-svph_visc_cl", 2, "-svph_visc_cq", 4)
    with pytest.raises(AssertionError):
        check("noh1d", _measured("noh1d", "cubic"), r.report)
