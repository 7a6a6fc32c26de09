"""The wall images a particle needs (SVPHWallReachActive(), src/interface/svphstate.c; docs/performance-2d.md).

On one rank the 2D tessellation takes no wall image into the triangulation, so a particle's mirror across
a wall is read only by the face stencils its own support reaches (kappa h_j of a face point, which lies in
the domain at least the particle's wall distance from the mirror) and as the wall partner of its own cell.
With -svph_wall_images_needed (the default) each particle is imaged only that far from a wall; false
images every particle within the ghost reach (kappa max h + 2 max cell, which the hot centre of a Sedov
blast stretches over most of the box). The images left out have zero weight in every stencil, so the
answers agree to round-off (the bins and the order of the sums differ), and every wall face keeps its
partner (no open face appears)."""
import pytest

SEDOV = ("sedov-cyl-2d.opts", ("-svph_sedov_nx", 20))
SOD2D = ("sod-2d.opts", ("-svph_riemann_nx", 100, "-svph_riemann_ny", 4, "-ts_max_time", 0.1))


@pytest.mark.parametrize("scene", [SEDOV, SOD2D], ids=["sedov", "sod2d"])
def test_needed_images_give_the_same_answer(module_runs, scene):
    opts, extra = scene
    need = module_runs(*extra, options_file=opts)
    every = module_runs(*extra, "-svph_wall_images_needed", "false", options_file=opts)
    assert need.report["parallel"]["wall_images"] == "needed" and every.report["parallel"]["wall_images"] == "reach"
    assert need.report["steps"] == every.report["steps"]
    for k in ("rho", "v", "P"):
        assert need.report["errors"][k]["L1"] == pytest.approx(every.report["errors"][k]["L1"], rel=1e-9), k
    assert need.report["tessellation"]["n_open_faces"] == 0 == every.report["tessellation"]["n_open_faces"]
    assert need.report["conservation"]["energy_rel"] <= 1e-13
    # no state update had to rebuild its ghosts for a particle that fell short (one build per update)
    assert need.report["parallel"]["ghost_builds"] == every.report["parallel"]["ghost_builds"]


def test_the_hot_centre_no_longer_images_the_box(module_runs):
    """Sedov 20 x 20 at its final time: the ghost reach follows the hot centre's h (kappa h ~ 0.5), so the
    reach rule images every particle across two or more walls (measured 2978 images for 400 particles);
    the needed ones are the wall rows' (4 x 20 x 2.5 and the corners: measured 223)."""
    opts, extra = SEDOV
    need = module_runs(*extra, options_file=opts)
    every = module_runs(*extra, "-svph_wall_images_needed", "false", options_file=opts)
    n_need, n_every = need.report["parallel"]["n_images"], every.report["parallel"]["n_images"]
    assert n_need < 0.15 * n_every, (n_need, n_every)
    assert n_need >= 4 * 20  # at least the four wall rows


def test_void_generators_and_sph_keep_the_reach(run_svph):
    """The rule applies to the tessellating method without void generators: the paved Noh (voids) and SPH
    image every particle within the reach."""
    assert run_svph("noh-cyl-2d-paved.opts", "-svph_noh_nr", 8, "-ts_max_steps", 3).report["parallel"]["wall_images"] == "reach"
    assert run_svph("sedov-cyl-2d.opts", "-svph_sedov_nx", 10, "-ts_max_steps", 3, "-svph_method_type", "sph").report["parallel"]["wall_images"] == "reach"
