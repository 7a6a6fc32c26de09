"""The Voronoi VTU output (-svph_voronoi_vtu PREFIX -svph_voronoi_vtu_interval K) of the 2D scenes, read
back with meshio and checked by value against the particle CSV of the same run (check_snapshot of
test_voronoi_vtu.py: volume, density, pressure, energy, mass, velocity, position per particle id) and
against the report: the cylindrical Noh with void generators (void cells not written, their faces
open), the triple point (cell data `material` against the id ranges of problem_params.regions),
Sedov and Sod 2D (cells tile the domain)."""
from collections import Counter

import numpy as np
import pytest

from svph import runner
from test_voronoi_vtu import check_series, check_snapshot, read_csv, read_vtu


def vtu_run(tmp_path, opts, prefix, interval, *args):
    r = runner.run(*args, "-svph_voronoi_vtu", prefix, "-svph_voronoi_vtu_interval", interval,
                   "-svph_particles_view", "ascii:final.csv:ascii_csv", options_file=opts, cwd=tmp_path, tag=prefix)
    rep = r.report
    steps = sorted({*range(0, rep["steps"], interval), rep["steps"]})
    check_series(tmp_path, prefix, steps, rep["t_final"])
    return rep, tmp_path / f"{prefix}_{rep['steps']:06d}.vtu", read_csv(tmp_path / "final.csv")


def edges(cells):
    e = Counter()
    for c in cells:
        for a, b in zip(c, np.roll(c, -1)):
            e[(min(a, b), max(a, b))] += 1
    return e


def test_noh_voids(tmp_path):
    """Cylindrical Noh nr 20 to t = 0.3 (30 voids): one cell per particle (the void cells are not written),
    the written cells end inside the arc, their area is the report's tessellation volume (0.3817, well
    below pi/4), and every edge of the dual is either shared by two written cells, on an axis wall, or
    open: 943 = 844 shared + 40 wall + 59 open, the report's n_faces and n_open_faces."""
    rep, final, csv = vtu_run(tmp_path, "noh-cyl-2d-paved.opts", "noh", 20, "-svph_noh_nr", 20, "-ts_max_time", 0.3)
    n, t = rep["n_particles"], rep["tessellation"]
    assert t["n_voids"] > 0
    points, cells, data, _ = check_snapshot(final, 2, n, csv=csv, domain_measure=None)
    np.testing.assert_allclose(data["vol"].sum(), t["volume"], rtol=1e-12)
    assert t["volume"] < 0.6 * np.pi / 4
    assert np.hypot(points[:, 0], points[:, 1]).max() < 0.8  # nothing reaches the arc r = 1
    e = edges(cells)
    single = [k for k, c in e.items() if c == 1]
    on_axis = [k for k in single if any(np.all(np.abs(points[list(k), d]) < 1e-12) for d in (0, 1))]
    assert max(e.values()) == 2 and len(e) == t["n_faces"]
    assert len(single) - len(on_axis) == t["n_open_faces"] and len(on_axis) > 0
    _, _, data0, _ = check_snapshot(tmp_path / "noh_000000.vtu", 2, n, domain_measure=None)
    assert data0["vol"].sum() == pytest.approx(32 * np.sin(np.pi / 128), rel=1e-12)  # t = 0: the 64-gon sector


def test_triplepoint_materials(tmp_path):
    """Triple point at refine 0.5, 10 steps: the cells tile [0, 7] x [0, 3], and each cell's `material` is
    the region its particle id belongs to (ids run region by region from problem_params.regions[k].id_start:
    300 / 100 / 900 cells of materials 0 / 1 / 2); the density by id is the CSV's."""
    rep, final, csv = vtu_run(tmp_path, "triple-point-2d.opts", "tp", 5, "-svph_triplepoint_refine", 0.5, "-ts_max_steps", 10)
    n = rep["n_particles"]
    _, _, data, _ = check_snapshot(final, 2, n, csv=csv, domain_measure=21.0)
    regions = rep["problem_params"]["regions"]
    starts = [r["id_start"] for r in regions]
    expect = np.searchsorted(starts, data["id"], side="right") - 1
    np.testing.assert_array_equal(data["mat"], expect)
    assert [int(np.sum(data["mat"] == k)) for k in range(3)] == [r["nx"] * r["ny"] for r in regions]
    for k, reg in enumerate(regions):  # mass per material summed over the written cells: exact
        assert data["m"][data["mat"] == k].sum() == pytest.approx(reg["mass0"], rel=1e-12)


def test_sedov_cells(tmp_path):
    """Sedov cylindrical 20 x 20, 12 steps: cells tile the quadrant [0, 1]^2, values by id equal the CSV's,
    the hottest cell (largest pressure) lies inside the tophat spike at the origin (measured r 0.106)."""
    rep, final, csv = vtu_run(tmp_path, "sedov-cyl-2d.opts", "sedov", 6, "-svph_sedov_nx", 20, "-ts_max_steps", 12)
    _, _, data, _ = check_snapshot(final, 2, rep["n_particles"], csv=csv, domain_measure=1.0)
    k = np.argmax(data["P"])
    assert np.hypot(*data["x"][k, :2]) < 2.5 * 0.05  # inside the tophat spike (radius 2.5 dx)


def test_sod2d_cells(tmp_path):
    """Sod 2D 100 x 4 (extruded), 10 steps: cells tile the strip (area = the report's volume), density by id
    equals the CSV's; the left state has the larger density."""
    rep, final, csv = vtu_run(tmp_path, "sod-2d.opts", "sod2d", 4, "-svph_riemann_nx", 100, "-svph_riemann_ny", 4,
                              "-svph_riemann_equal_mass", "false", "-ts_max_steps", 10)
    vol = rep["tessellation"]["volume"]
    _, _, data, _ = check_snapshot(final, 2, rep["n_particles"], csv=csv, domain_measure=vol)
    x, rho = data["x"][:, 0], data["rho"]
    assert rho[x < 0.3].min() > 0.99 and rho[x > 0.7].max() < 0.126
    _, _, _, _, f = read_vtu(final)
    assert float(f["TimeValue"][0]) == pytest.approx(rep["t_final"], rel=1e-9)
