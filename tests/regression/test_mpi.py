"""N ranks give the answer of one rank (issue 9): the final particles of every scene, matched by id, agree
with the one-rank run to <= 1e-10 relative (measured <= 5e-12), and mass, momentum and energy are
conserved as on one rank. The runs go through mpiexec (oversubscribed on this 2-core machine): 2 and 3
ranks in the quick set, 4 ranks in the slow one.

Measured (max relative difference of x, v, rho, P, eps over the particles, 2 / 3 ranks): sod-1d svph
3.6e-13 / 3.6e-13, sph 1.7e-12 / 1.9e-12, asph 5.3e-13 / 4.3e-13; planar Noh 3.6e-14; Sod 2D (periodic in
y: images whose source is on another rank) 2.2e-12 / 2.6e-12; cylindrical Noh paved (void generators)
7e-15; the lattice with the tensor viscosity 2e-15; Sedov 2.1e-12; the triple point 4e-15. The random
partition (every rank holds particles from everywhere, so every halo path is taken) 1.5e-13."""
import re

import numpy as np
import pytest

from svph import runner
from svph.runner import max_rel_diff

SCENES = {
    "sod1d-svph": ("sod-1d.opts",),
    "sod1d-sph": ("sod-1d.opts", "-svph_method_type", "sph"),
    "sod1d-asph": ("sod-1d.opts", "-svph_method_type", "asph"),
    "noh1d": ("noh-planar-1d.opts",),
    "sod2d": ("sod-2d.opts", "-ts_max_time", 0.05),
    "sod2d-sph": ("sod-2d.opts", "-ts_max_time", 0.05, "-svph_method_type", "sph"),
    "noh-paved": ("noh-cyl-2d-paved.opts", "-svph_noh_nr", 20),
    "noh-lattice-tensor": ("noh-cyl-2d-lattice.opts", "-svph_noh_nr", 20, "-svph_visc_type", "tensor"),
    "noh-paved-asph": ("noh-cyl-2d-paved.opts", "-svph_noh_nr", 20, "-svph_method_type", "asph"),
    "sedov": ("sedov-cyl-2d.opts", "-svph_sedov_nx", 20),
    "triple": ("triple-point-2d.opts", "-svph_triplepoint_refine", 0.5, "-ts_max_time", 1),
    # the other methods on the same scenes (the tensor viscosity is SVPH's: the lattice runs mg for them)
    "noh1d-sph": ("noh-planar-1d.opts", "-svph_method_type", "sph"),
    "noh1d-asph": ("noh-planar-1d.opts", "-svph_method_type", "asph"),
    "noh-paved-sph": ("noh-cyl-2d-paved.opts", "-svph_noh_nr", 20, "-svph_method_type", "sph"),
    "noh-lattice-sph": ("noh-cyl-2d-lattice.opts", "-svph_noh_nr", 20, "-svph_method_type", "sph"),
    "noh-lattice-asph": ("noh-cyl-2d-lattice.opts", "-svph_noh_nr", 20, "-svph_method_type", "asph"),
    "sedov-sph": ("sedov-cyl-2d.opts", "-svph_sedov_nx", 20, "-svph_method_type", "sph"),
    "sedov-asph": ("sedov-cyl-2d.opts", "-svph_sedov_nx", 20, "-svph_method_type", "asph"),
    "triple-sph": ("triple-point-2d.opts", "-svph_triplepoint_refine", 0.5, "-ts_max_time", 1, "-svph_method_type", "sph"),
    "triple-asph": ("triple-point-2d.opts", "-svph_triplepoint_refine", 0.5, "-ts_max_time", 1, "-svph_method_type", "asph"),
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    cache, d = {}, tmp_path_factory.mktemp("mpi")

    def _run(scene, np_, *extra):
        key = (scene, np_) + tuple(map(str, extra))
        if key not in cache:
            opts, *args = SCENES[scene]
            tag = "-".join(map(str, key))
            cache[key] = runner.run(*args, *extra, options_file=opts, np=np_, cwd=d, tag=tag, csv=True, timeout=900)
        return cache[key]

    return _run


def check_parallel(runs, scene, np_, *extra):
    one, many = runs(scene, 1), runs(scene, np_, *extra)
    assert many.report["n_ranks"] == np_ and one.report["n_ranks"] == 1
    assert many.report["n_particles"] == one.report["n_particles"] and many.report["steps"] == one.report["steps"]
    diff = max_rel_diff(one, many)
    assert diff <= 1e-10, diff
    c = many.report["conservation"]
    assert c["mass_rel"] <= 1e-13 and c["momentum_abs"] <= 1e-14 and c["energy_rel"] <= 1e-13, c
    # the report's sums are the one-rank ones (up to the order of the sums)
    for f in ("rho", "v", "P", "eps"):
        if one.report["errors"][f] is not None:  # null without an exact solution (the triple point)
            assert many.report["errors"][f]["L1"] == pytest.approx(one.report["errors"][f]["L1"], rel=1e-9)
    assert many.report["conservation"]["boundary_work"] == pytest.approx(one.report["conservation"]["boundary_work"], rel=1e-9, abs=1e-15)
    if "tessellation" in one.report:  # (n_faces may differ by faces of zero length at co-circular points)
        for k in ("n_cells", "n_open_faces", "n_voids"):
            assert many.report["tessellation"][k] == one.report["tessellation"][k], k
        assert many.report["tessellation"]["volume"] == pytest.approx(one.report["tessellation"]["volume"], rel=1e-12)
    return diff


@pytest.mark.mpi
@pytest.mark.parametrize("np_", [2, 3])
@pytest.mark.parametrize("scene", list(SCENES))
def test_same_answer_on_n_ranks(runs, scene, np_):
    check_parallel(runs, scene, np_)


@pytest.mark.mpi
@pytest.mark.parametrize("scene", ["noh-paved", "sod2d", "sod1d-sph"])
def test_random_partition(runs, scene):
    """Particles scattered over the ranks by a scramble of their ids: every particle has neighbours on
    other ranks, so the halo carries most of the interactions; the answer is the same."""
    check_parallel(runs, scene, 3, "-svph_partition", "random")


@pytest.mark.mpi
@pytest.mark.slow
@pytest.mark.parametrize("scene", list(SCENES))
def test_four_ranks(runs, scene):
    check_parallel(runs, scene, 4)


@pytest.mark.mpi
def test_error_on_one_rank_ends_all(tmp_path):
    """A particle leaving the domain through an open side is an error on the rank that owns it: every
    rank stops (no hang) and the message names the particle and its position."""
    r = runner.run("-svph_problem_type", "points", "-svph_problem_n", 400, "-svph_points_bc", "open", "-ts_max_steps", 20,
                   np=2, cwd=tmp_path, check=False, timeout=120)
    assert r.returncode != 0 and r.report is None
    assert "lies outside the domain" in r.stderr and "Particle 331 at (" in r.stderr, r


@pytest.mark.mpi
def test_csv_in_id_order(runs):
    """-svph_particles_view writes one file with every particle in id order on any number of ranks:
    the 3-rank file is the 1-rank file up to the last digits."""
    one, many = runs("sod1d-svph", 1), runs("sod1d-svph", 3)
    ids = np.loadtxt(many.csv, delimiter=",", skiprows=1, usecols=0)
    assert np.array_equal(ids, np.arange(400))
    assert one.csv.read_text().splitlines()[0] == many.csv.read_text().splitlines()[0]


@pytest.mark.mpi
@pytest.mark.parametrize("scene,direction", [("noh-lattice-tensor", "inward"), ("sedov", "outward")])
def test_heavy_migration(runs, scene, direction):
    """Cylindrical Noh on 4 ranks (every particle falls inward across the cuts of the curve) and Sedov
    (outward): particles migrate every few steps, no id is lost or duplicated (max_rel_diff matches the
    ids), the answer is the one-rank answer, and the counts stay within -svph_rebalance_threshold."""
    diff = check_parallel(runs, scene, 4)
    par = runs(scene, 4).report["parallel"]
    assert par["n_ranks"] == 4 and par["partition"] == "morton"
    assert par["migrations"] >= 10 and par["migrated_particles"] >= 50, par  # measured: Noh 130 / 1186, Sedov 51 / 307
    assert par["imbalance_max"] <= par["rebalance_threshold"] == 0.1, par
    assert par["particles_per_rank"]["max"] <= 1.1 * par["particles_per_rank"]["mean"], par
    assert diff <= 1e-10


@pytest.mark.mpi
def test_rebalance_threshold(runs):
    """A tight threshold repartitions more often and a huge one never, with the same answer: where a particle
    lives changes only the order of sums, and a rank without particles takes part in every collective."""
    tight, never = runs("noh-lattice-tensor", 2, "-svph_rebalance_threshold", 0.01), runs("noh-lattice-tensor", 2, "-svph_rebalance_threshold", 1e9, "-svph_migrate_fraction", 0)
    default = runs("noh-lattice-tensor", 2)
    assert tight.report["parallel"]["rebalances"] > default.report["parallel"]["rebalances"] > 0, (tight.report["parallel"], default.report["parallel"])
    assert never.report["parallel"]["rebalances"] == 0
    # without repartitions (and every mover moved at once) the inflow empties a rank: still the answer
    assert never.report["parallel"]["particles_per_rank"]["min"] == 0 and never.report["parallel"]["imbalance"] == 1.0
    assert tight.report["parallel"]["imbalance_max"] <= 0.01 + 2.0 / 158  # one particle of a ~158-particle rank
    one = runs("noh-lattice-tensor", 1)
    assert max_rel_diff(one, tight) <= 1e-10 and max_rel_diff(one, never) <= 1e-10


@pytest.mark.mpi
def test_random_partition_does_not_migrate(runs):
    par = runs("noh-paved", 2, "-svph_partition", "random").report["parallel"]
    assert par["partition"] == "random" and par["migrations"] == 0 and par["rebalances"] == 0


@pytest.mark.mpi
def test_halo_is_a_layer(tmp_path):
    """The halo of a 2-rank Morton split of the 7857-particle Noh lattice is a layer along the cut: 13 % of
    the local particles (measured 521 per rank of 3929, bound 1.3 x). With the rank's bounding box as the
    published region (a Morton range ending inside a quadrant spans the domain) it was 2758 and 211 %."""
    r = runner.run("-svph_noh_nr", 100, "-ts_max_steps", 2, options_file="noh-cyl-2d-lattice.opts", np=2, cwd=tmp_path, timeout=300)
    par = r.report["parallel"]
    assert par["halo_fraction"] <= 0.17, par
    assert par["halo_per_rank"]["min"] > 0


@pytest.mark.mpi
def test_bad_rebalance_threshold(tmp_path):
    r = runner.run("-svph_rebalance_threshold", -0.5, options_file="sod-1d.opts", np=2, cwd=tmp_path, check=False, timeout=120)
    assert r.returncode != 0 and "-svph_rebalance_threshold -0.5 must be >= 0" in r.stderr, r.stderr[-2000:]


@pytest.mark.mpi
def test_asph_sod2d_amplifies_roundoff(runs, tmp_path):
    """ASPH on the Sod 2D lattice is the known lattice instability (docs/known-limits.md): round-off grows
    by many orders in 81 steps, so N ranks cannot agree with one rank to 1e-10 there, and neither does one
    rank with itself. Measured at t = 0.05 (main at d8c4ed3): a jitter of 1e-15 spacings on one rank moves
    the particles by 1.3e-4 (relative; 6.9e-3 for 1e-14), 2 ranks by 9e-6 (the order of the sums); SVPH and
    SPH on the same scene move by 3e-12 and 6e-11. (Before the one-rank ghost layer followed the need,
    41fe343, the images and hence the sums differed: 1.2e-2 and 1.5e-2.) Asserted: the amplification is
    there (the bound 1e-6 is 1e9 times the jitter and 1.7e4 times SPH's 6e-11; measured 130 times above
    it), and 2 ranks differ by no more than it (x 4), with conservation as on one rank."""
    opts = ("sod-2d.opts", "-ts_max_time", 0.05, "-svph_method_type", "asph")
    one = runner.run(*opts[1:], options_file=opts[0], cwd=tmp_path, tag="one", csv=True, timeout=600)
    jit = runner.run(*opts[1:], "-svph_jitter", 1e-15, options_file=opts[0], cwd=tmp_path, tag="jit", csv=True, timeout=600)
    two = runner.run(*opts[1:], options_file=opts[0], np=2, cwd=tmp_path, tag="two", csv=True, timeout=600)
    sens, diff = max_rel_diff(one, jit), max_rel_diff(one, two)
    assert sens > 1e-6, sens
    assert diff <= 4 * sens, (diff, sens)
    c = two.report["conservation"]
    assert c["mass_rel"] <= 1e-13 and c["momentum_abs"] <= 1e-14 and c["energy_rel"] <= 1e-13, c


@pytest.mark.mpi
def test_lazy_migration(runs):
    """-svph_migrate_fraction: movers wait until they are that fraction of the particles (default 0.005);
    0 moves them at every step. Fewer migrations, the same answer (a particle off its range is right)."""
    eager, lazy = runs("noh-paved", 2, "-svph_migrate_fraction", 0), runs("noh-paved", 2, "-svph_migrate_fraction", 0.05)
    assert eager.report["parallel"]["migrations"] > lazy.report["parallel"]["migrations"] > 0, (eager.report["parallel"], lazy.report["parallel"])
    one = runs("noh-paved", 1)
    assert max_rel_diff(one, eager) <= 1e-10 and max_rel_diff(one, lazy) <= 1e-10


@pytest.mark.mpi
def test_halo_skin(runs):
    """SPH's ghost list on N ranks is built with (1 + skin) times the ghost reach and kept while no particle
    moved skin/2 of it (a Verlet skin): the default keeps it for most state updates, a skin of 0 rebuilds it
    at every update, a thin one more often than the default; all three give the one-rank answer (a list
    kept too long would miss pairs). Measured (Noh lattice nr 20, 2 ranks, sph, 178 state updates):
    default 0.25 builds 53 (most after a migration, which drops the list), 0.02 builds 109."""
    one = runs("noh-lattice-sph", 1)
    default, off, thin = (runs("noh-lattice-sph", 2, *extra) for extra in ((), ("-svph_halo_skin", 0), ("-svph_halo_skin", 0.02)))
    d, o, t = (r.report["parallel"] for r in (default, off, thin))
    assert d["halo_skin"] == 0.25 and d["ghost_reuses"] > d["ghost_builds"] > 0, d
    assert o["ghost_reuses"] == 0 and o["ghost_builds"] == d["ghost_builds"] + d["ghost_reuses"], o
    assert d["ghost_builds"] < t["ghost_builds"] < o["ghost_builds"], (d, t, o)
    for r in (default, off, thin):
        assert max_rel_diff(one, r) <= 1e-10
    # a tessellating method rebuilds at every update (its reach follows the cells)
    sv = runs("noh-lattice-tensor", 2).report["parallel"]
    assert sv["ghost_reuses"] == 0 and sv["ghost_builds"] > 0, sv


@pytest.mark.mpi
def test_repartition_rides_on_a_migration(runs):
    """A migration that is due anyway repartitions with it once the counts after it would be off by a
    quarter of the threshold (its fixed cost is paid once). Measured: the 316-particle lattice on 4 ranks
    migrates at 52 steps and repartitions with each (imbalance_max 0), on 2 ranks at 50 and 33
    (0.019); the 40k lattice (nr 226, sph, 20 steps) on 2 ranks kept imbalance_max at 0.022 against
    0.045 without it."""
    par = runs("noh-lattice-sph", 4).report["parallel"]
    assert par["rebalances"] > 0 and par["imbalance_max"] <= 0.025, par


def test_bad_halo_skin(tmp_path):
    r = runner.run("-svph_halo_skin", -1, options_file="sod-1d.opts", cwd=tmp_path, check=False, timeout=120)
    assert r.returncode != 0 and re.search(r"-svph_halo_skin -1\.? must be in \[0, 4\]", r.stderr), r.stderr[-2000:]
