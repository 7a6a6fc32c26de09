"""The Voronoi dual written as VTU (src/io/vorview.c: ``SVPHVoronoiViewVTU``, ``-svph_voronoi_vtu``),
read back with meshio and with a small independent decoder of the inline base64 arrays.

Checked: one cell per particle, cell type (line in 1D, polygon in 2D), "vol" equal to the solver's
own volumes (CSV particles view, ``Solver.cell_geometry()``), the cell measure recomputed from the
written points and connectivity (interval length, shoelace area) equal to "vol", the particle fields,
``particle_id`` a permutation of 0..N-1, the exact byte counts of the binary arrays, and the ParaView
collection (.pvd) listing the files of the series with increasing times.
"""
import base64
import pathlib
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

import svph

ROOT = pathlib.Path(__file__).resolve().parents[2]
N1 = 50
N2 = 400
HAVE_POINTS = "points" in svph.registered("problem")
needs_2d = pytest.mark.skipif(not HAVE_POINTS, reason="the 2D points scene (problems/points.c) is not in this build")
POINTS = ["-svph_problem_type", "points", "-svph_points_distribution", "random", "-svph_problem_n", N2]
POINTS_OPTS = {"svph_problem_type": "points", "svph_points_distribution": "random", "svph_problem_n": N2}


# ------------------------------------------------------------------ readers
def read_vtu(path):
    """The file as flat arrays in file order: points, cells (list of index arrays; a polyhedron, 3D, the
    list of its faces' index arrays), type name of each cell, cell data (concatenated over meshio's
    blocks, which are consecutive runs of the file)."""
    m = meshio.read(path)
    cells, kinds = [], []
    for block in m.cells:
        poly = block.type.startswith("polyhedron")
        for c in block.data:
            cells.append([np.asarray(f) for f in c] if poly else np.asarray(c))
            kinds.append(block.type)
    data = {k: np.concatenate(v) for k, v in m.cell_data.items()}
    return m.points, cells, kinds, data, m.field_data


def read_pvd(path):
    root = ET.parse(path).getroot()
    assert root.get("type") == "Collection"
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def check_binary_arrays(path):
    """Decode every inline binary DataArray ourselves: base64 of a UInt64 byte count followed by
    exactly that many bytes; returns {name: raw bytes}."""
    root = ET.parse(path).getroot()
    assert root.get("type") == "UnstructuredGrid"
    assert root.get("byte_order") == "LittleEndian"
    assert root.get("header_type") == "UInt64"
    sizes = {"Float64": 8, "Int64": 8, "Int32": 4, "UInt8": 1}
    out = {}
    for da in root.iter("DataArray"):
        if da.get("Name") == "TimeValue":
            assert da.get("format") == "ascii"
            continue
        assert da.get("format") == "binary", da.attrib
        raw = base64.b64decode("".join(da.text.split()), validate=True)
        nbytes = int(np.frombuffer(raw[:8], "<u8")[0])
        assert nbytes == len(raw) - 8, (da.get("Name"), nbytes, len(raw))
        assert nbytes % (sizes[da.get("type")] * int(da.get("NumberOfComponents", 1))) == 0
        out[da.get("Name")] = raw[8:]
    return out


def cell_measure(points, cells, dim):
    """Interval length (1D) or shoelace area (2D, positive for counter-clockwise) of every cell."""
    if dim == 1:
        return np.array([points[c[1], 0] - points[c[0], 0] for c in cells])
    area = []
    for c in cells:
        x, y = points[c, 0], points[c, 1]
        area.append(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    return np.array(area)


def check_snapshot(path, dim, n, csv=None, domain_measure=1.0):
    """Everything a single file must satisfy; returns (points, cells, data)."""
    raw = check_binary_arrays(path)
    points, cells, kinds, data, field = read_vtu(path)
    assert len(cells) == n
    assert set(kinds) == {"line" if dim == 1 else "polygon"}
    assert np.frombuffer(raw["types"], np.uint8).tolist() == [3 if dim == 1 else 7] * n
    assert points.shape[1] == 3 and np.all(points[:, dim:] == 0.0)
    # the cell data carry the particle fields' own names (the CSV columns, Python's field())
    for name in ("vol", "rho", "P", "eps", "m", "h", "v", "x", "id", "mat"):
        assert name in data, name
        assert len(data[name]) == n, name
    assert data["v"].shape == (n, 3) and np.all(data["v"][:, dim:] == 0.0)
    assert data["id"].dtype == np.int64 and data["mat"].dtype == np.int64
    assert sorted(data["id"].tolist()) == list(range(n))
    vol = data["vol"]
    assert np.all(vol > 0)
    meas = cell_measure(points, cells, dim)
    np.testing.assert_allclose(meas, vol, rtol=1e-12, atol=0)
    if domain_measure is not None:  # walls: the cells tile the domain
        np.testing.assert_allclose(vol.sum(), domain_measure, rtol=1e-12)
    if dim == 2:  # the generator lies in its own (convex) cell
        for c, x in zip(cells, data["x"]):
            px, py = points[c, 0], points[c, 1]
            cross = (np.roll(px, -1) - px) * (x[1] - py) - (np.roll(py, -1) - py) * (x[0] - px)
            assert np.all(cross >= -1e-12)
    if csv is not None:  # the solver's own values, matched by particle id
        order = np.argsort(csv["id"])
        by_id = {k: csv[k][order] for k in csv.dtype.names}
        pid = data["id"]
        np.testing.assert_allclose(vol, by_id["vol"][pid], rtol=1e-14, atol=0)
        for name in ("rho", "P", "eps", "m", "h"):
            np.testing.assert_allclose(data[name], by_id[name][pid], rtol=1e-14, atol=0)
        for d, ax in enumerate("xy"[:dim]):
            np.testing.assert_allclose(data["v"][:, d], by_id["v" + ax][pid], rtol=1e-14, atol=1e-300)
            np.testing.assert_allclose(data["x"][:, d], by_id[ax][pid], rtol=1e-14, atol=1e-300)
    return points, cells, data, field


def check_series(tmp_path, prefix, steps, t_final):
    """The .pvd lists PREFIX_NNNNNN.vtu for exactly these steps, with increasing times matching the
    files' TimeValue, the first at t = 0 and the last at t_final."""
    entries = read_pvd(tmp_path / f"{prefix}.pvd")
    assert [f for _, f in entries] == [f"{prefix}_{s:06d}.vtu" for s in steps]
    times = [t for t, _ in entries]
    assert times[0] == 0.0 and all(b > a for a, b in zip(times, times[1:]))
    assert times[-1] == pytest.approx(t_final, rel=1e-9, abs=0)  # the JSON report prints %.10g
    for t, f in entries:
        assert (tmp_path / f).exists(), f
        _, _, _, _, field = read_vtu(tmp_path / f)
        assert float(field["TimeValue"][0]) == t
    return entries


# ------------------------------------------------------------------ 1D
SOD = ["-svph_problem_n", N1, "-ts_max_steps", 3]


def test_sod_series(run_svph, tmp_path):
    r = run_svph("sod-1d.opts", *SOD, "-svph_voronoi_vtu", "sod", "-svph_particles_view", "ascii:final.csv:ascii_csv")
    assert r.stdout.count("Voronoi") == 0  # nothing on stdout without -svph_view
    rep = r.report
    assert rep["steps"] == 3 and rep["n_particles"] == N1
    check_series(tmp_path, "sod", [0, 3], rep["t_final"])
    check_snapshot(tmp_path / "sod_000003.vtu", 1, N1, csv=read_csv(tmp_path / "final.csv"))


def test_sod_first_state_matches_setup(run_svph, tmp_path):
    """The step-0 file is the tessellation of the set-up: same volumes as Solver(...).cell_geometry()."""
    run_svph("sod-1d.opts", *SOD, "-svph_voronoi_vtu", "sod")
    opts = svph.parse_options_file(ROOT / "options" / "sod-1d.opts")
    opts.update(svph_problem_n=N1)
    _, _, data, _ = check_snapshot(tmp_path / "sod_000000.vtu", 1, N1)
    with svph.Solver(opts) as s:
        vol, cen = s.cell_geometry()
        x = s.field("x")
    k = {float(v): i for i, v in enumerate(x)}
    idx = np.array([k[float(p)] for p in data["x"][:, 0]])  # match cells to particles by position
    np.testing.assert_allclose(data["vol"], vol[idx], rtol=1e-14, atol=0)
    assert np.any(data["vol"] != data["vol"][0])  # Sod's two spacings: a real comparison


def test_interval(run_svph, tmp_path):
    rep = run_svph("sod-1d.opts", "-svph_problem_n", N1, "-ts_max_steps", 5, "-svph_voronoi_vtu", "iv", "-svph_voronoi_vtu_interval", 2).report
    check_series(tmp_path, "iv", [0, 2, 4, 5], rep["t_final"])
    rep = run_svph("sod-1d.opts", "-svph_problem_n", N1, "-ts_max_steps", 4, "-svph_voronoi_vtu", "iw", "-svph_voronoi_vtu_interval", 2).report
    check_series(tmp_path, "iw", [0, 2, 4], rep["t_final"])  # the final state is not written twice


def test_sph_keeps_its_volumes(run_svph, tmp_path):
    """SPH with the kernel-sum density does not tessellate: the writer does, without changing the run."""
    base = ["-svph_method_type", "sph", "-svph_problem_n", N1, "-ts_max_steps", 6]
    a = run_svph("sod-1d.opts", *base, "-svph_particles_view", "ascii:a.csv:ascii_csv").report
    b = run_svph("sod-1d.opts", *base, "-svph_voronoi_vtu", "sph", "-svph_voronoi_vtu_interval", 1,
                 "-svph_particles_view", "ascii:b.csv:ascii_csv").report
    assert a["errors"] == b["errors"] and a["conservation"] == b["conservation"]
    ca, cb = read_csv(tmp_path / "a.csv"), read_csv(tmp_path / "b.csv")
    for k in ca.dtype.names:
        np.testing.assert_array_equal(ca[k], cb[k])
    check_series(tmp_path, "sph", list(range(7)), b["t_final"])
    check_snapshot(tmp_path / "sph_000006.vtu", 1, N1)


def test_view_and_bad_options(run_svph, tmp_path):
    r = run_svph("sod-1d.opts", *SOD, "-svph_voronoi_vtu", "v", "-svph_view")
    assert "Voronoi VTU: v_NNNNNN.vtu and v.pvd" in r.stdout
    r = run_svph("sod-1d.opts", *SOD, "-svph_voronoi_vtu", "v", "-svph_voronoi_vtu_interval", -1, check=False)
    assert r.returncode != 0 and "-svph_voronoi_vtu_interval" in r.stderr
    r = run_svph("sod-1d.opts", *SOD, "-svph_voronoi_vtu", "no_such_dir/v", check=False)
    # refused before the run computes (tests/regression/test_bad_input.py)
    assert r.returncode != 0 and "-svph_voronoi_vtu no_such_dir/v: cannot write into the directory no_such_dir" in r.stderr


def test_python_write_vtu(tmp_path):
    with svph.Solver({"svph_problem_type": "noh", "svph_problem_n": N1, "svph_jitter": 0.3}) as s:
        f = tmp_path / "noh.vtu"
        assert s.write_vtu(f) is s
        vol, _ = s.cell_geometry()
        x = s.field("x")
        rho = s.field("rho")
        with pytest.raises(svph.Error, match="no_such_dir/x.vtu"):
            s.write_vtu(tmp_path / "no_such_dir" / "x.vtu")
    _, _, data, _ = check_snapshot(f, 1, N1, domain_measure=None)  # Noh's open end: the last cell is closed by a mirror generator
    k = {float(v): i for i, v in enumerate(x)}
    idx = np.array([k[float(p)] for p in data["x"][:, 0]])
    np.testing.assert_allclose(data["vol"], vol[idx], rtol=1e-14, atol=0)
    np.testing.assert_allclose(data["rho"], rho[idx], rtol=1e-14, atol=0)
    assert np.ptp(data["vol"]) > 0.1 * data["vol"].mean()  # jittered: unequal cells


# ------------------------------------------------------------------ 2D
@needs_2d
@pytest.mark.parametrize("bc", ["wall", "periodic"])
def test_points_series(run_svph, tmp_path, bc):
    # walls or periodic: with the scene's default open sides a particle leaves the clip polygon at step 2
    r = run_svph(None, *POINTS, "-svph_points_bc", bc, "-ts_max_steps", 2, "-svph_voronoi_vtu", "pts", "-svph_particles_view", "ascii:final.csv:ascii_csv")
    rep = r.report
    assert rep["dim"] == 2 and rep["n_particles"] == N2 and rep["steps"] == 2
    check_series(tmp_path, "pts", [0, 2], rep["t_final"])
    points, cells, data, _ = check_snapshot(tmp_path / "pts_000002.vtu", 2, N2, csv=read_csv(tmp_path / "final.csv"))
    nv = [len(c) for c in cells]
    assert min(nv) >= 3 and nv == sorted(nv)  # grouped by vertex count
    check_snapshot(tmp_path / "pts_000000.vtu", 2, N2)


@needs_2d
@pytest.mark.parametrize("bc", ["open", "periodic"])
def test_points_python_geometry(tmp_path, bc):
    """At set-up: volumes and centroids of the written polygons equal the solver's own."""
    with svph.Solver(dict(POINTS_OPTS, svph_points_bc=bc)) as s:
        f = tmp_path / "pts.vtu"
        s.write_vtu(f)
        vol, cen = s.cell_geometry()
        x = s.field("x")
    points, cells, data, _ = check_snapshot(f, 2, N2)
    k = {(float(a), float(b)): i for i, (a, b) in enumerate(x)}
    idx = np.array([k[(float(p[0]), float(p[1]))] for p in data["x"]])
    assert sorted(idx.tolist()) == list(range(N2))
    np.testing.assert_allclose(data["vol"], vol[idx], rtol=1e-14, atol=0)
    for c, i in zip(cells, idx):  # polygon centroid from the written vertices
        px, py = points[c, 0], points[c, 1]
        cr = px * np.roll(py, -1) - np.roll(px, -1) * py
        a = 0.5 * cr.sum()
        g = np.array([np.sum((px + np.roll(px, -1)) * cr), np.sum((py + np.roll(py, -1)) * cr)]) / (6 * a)
        np.testing.assert_allclose(g, cen[i], rtol=0, atol=1e-12)


# ------------------------------------------------------------------ the plotting script
@pytest.mark.parametrize("dim", [1, pytest.param(2, marks=needs_2d)])
def test_plot_script(run_svph, tmp_path, dim):
    import importlib.util
    spec = importlib.util.spec_from_file_location("plot_voronoi", ROOT / "tests" / "bench" / "plot_voronoi.py")
    plot = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(plot)
    scene = ("sod-1d.opts", *SOD) if dim == 1 else (None, *POINTS, "-svph_points_bc", "wall", "-ts_max_steps", 1)
    run_svph(*scene, "-svph_voronoi_vtu", "p", "-svph_particles_view", "ascii:p.csv:ascii_csv")
    final = str(sorted(tmp_path.glob("p_*.vtu"))[-1])
    for extra in ([], ["--field", "v", "--csv", str(tmp_path / "p.csv")]):
        png = tmp_path / f"p{len(extra)}.png"
        assert plot.main([final, "-o", str(png), *extra]) == 0
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(SystemExit, match="no cell field 'nope'"):
        plot.main([final, "-o", str(tmp_path / "x.png"), "--field", "nope"])
