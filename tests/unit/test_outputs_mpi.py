"""The outputs on N ranks (issue 9): the Voronoi VTU series and the HDF5 particle snapshot of a run on 2
and 3 ranks against the same run on one rank.

VTU (src/io/vorview.c): on N ranks every rank writes its local cells as PREFIX_NNNNNN_pRRRR.vtu and rank
0 the PUnstructuredGrid PREFIX_NNNNNN.pvtu listing them; PREFIX.pvd lists the .pvtu files. Checked: the
.pvtu lists exactly the N pieces, which exist, and declares the arrays the pieces (and the one-rank file)
hold; meshio reads every piece; the union of the pieces has every particle id once; the cell data by id
are the one-rank ones to 1e-10 relative (measured <= 3.1e-15); each polygon's area (interval length in 1D)
is its "vol"; the .pvd lists the .pvtu files in time order, at the one-rank times. On one rank no .pvtu
and no piece is written (the files are the one-rank ones byte for byte: checked against the build before
the N-rank writer, see docs/parallel.md). A rank that cannot open its piece stops every rank with the
file's name. Solver.write_vtu under mpiexec writes the same pieces.

HDF5 (src/io/particlesview.c): the rows of every rank gathered to rank 0 in id order, so the 2- and
3-rank files hold the one-rank datasets (names, shapes, types, attributes; values to 1e-10 relative,
measured <= 3.8e-14, the largest on vy of Sod 2D, each field relative to its own scale)."""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from svph import runner
from test_voronoi_vtu import HAVE_POINTS, cell_measure, check_binary_arrays, read_pvd, read_vtu

h5py = pytest.importorskip("h5py")

PREFIX = "v"
SCENES = {  # short runs: a few steps, series files at 0, every 2 steps, the final state
    "sod1d": (1, "sod-1d.opts", "-svph_problem_n", 60, "-ts_max_steps", 3),
    "sod2d": (2, "sod-2d.opts", "-ts_max_steps", 3),  # periodic in y: images of other ranks' particles
    "noh-paved": (2, "noh-cyl-2d-paved.opts", "-svph_noh_nr", 12, "-ts_max_steps", 5),  # void generators
}
needs_2d = pytest.mark.skipif(not HAVE_POINTS, reason="the 2D scenes are not in this build")
SCENE_PARAMS = [pytest.param(s, marks=needs_2d) if SCENES[s][0] == 2 else s for s in SCENES]
CELL_GROUPS = (("x",), ("v",), ("rho",), ("P",), ("eps",), ("m",), ("h",), ("vol",))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """runs(scene, np) -> (result, run directory): the series every 2 steps and the final HDF5 snapshot."""
    cache = {}

    def _run(scene, np_):
        if (scene, np_) not in cache:
            d = tmp_path_factory.mktemp(f"{scene}-np{np_}")
            _, opts, *args = SCENES[scene]
            r = runner.run(*args, "-svph_voronoi_vtu", PREFIX, "-svph_voronoi_vtu_interval", 2,
                           "-svph_particles_view", f"hdf5:{d / 'final.h5'}", options_file=opts, np=np_, cwd=d, timeout=300)
            cache[scene, np_] = (r, d)
        return cache[scene, np_]

    return _run


# ------------------------------------------------------------------ readers
def array_decls(elem):
    """{name: (type, components)} of the DataArray / PDataArray children of an element."""
    return {a.get("Name"): (a.get("type"), int(a.get("NumberOfComponents", 1))) for a in elem if a.get("Name")}


def read_pvtu(path):
    """The .pvtu's piece file names, its PPoints and PCellData declarations."""
    root = ET.parse(path).getroot()
    assert root.get("type") == "PUnstructuredGrid" and root.get("byte_order") == "LittleEndian"
    grid = root.find("PUnstructuredGrid")
    assert grid is not None and grid.get("GhostLevel") == "0"
    pieces = [p.get("Source") for p in grid.findall("Piece")]
    return pieces, array_decls(grid.find("PPoints")), array_decls(grid.find("PCellData"))


def vtu_decls(path):
    """The Points and CellData declarations of a .vtu file (what the .pvtu must declare)."""
    piece = ET.parse(path).getroot().find("UnstructuredGrid/Piece")
    return array_decls(piece.find("Points")), array_decls(piece.find("CellData"))


def cells_by_id(paths, dim):
    """Cell data of the files together, rows sorted by id, with each cell's measure from its points."""
    data, meas = {}, []
    for f in paths:
        points, cells, _, d, _ = read_vtu(f)
        for k, v in d.items():
            data.setdefault(k, []).append(v)
        meas.append(cell_measure(points, cells, dim))
    data = {k: np.concatenate(v) for k, v in data.items()}
    data["measure"] = np.concatenate(meas)
    order = np.argsort(data["id"], kind="stable")
    return {k: v[order] for k, v in data.items()}


def max_rel_diff(a, b, groups):
    """Largest difference of b from a over the groups of fields, relative to each field's scale in a."""
    worst = 0.0
    for g in groups:
        scale = max(np.abs(a[k]).max() for k in g)
        worst = max(worst, max(np.abs(a[k] - b[k]).max() for k in g) / max(scale, 1e-300))
    return worst


def series(d, ext):
    """The .pvd's entries, which must be the PREFIX_NNNNNN.ext files in increasing time; [(t, step)]."""
    entries = read_pvd(d / f"{PREFIX}.pvd")
    times = [t for t, _ in entries]
    assert times[0] == 0.0 and all(b > a for a, b in zip(times, times[1:])), times
    out = []
    for t, f in entries:
        assert f.startswith(f"{PREFIX}_") and f.endswith(f".{ext}"), f
        out.append((t, int(f[len(PREFIX) + 1:-len(ext) - 1])))
    assert [f for _, f in entries] == [f"{PREFIX}_{s:06d}.{ext}" for _, s in out]
    return out


# ------------------------------------------------------------------ VTU
@pytest.mark.mpi
@pytest.mark.parametrize("np_", [2, 3])
@pytest.mark.parametrize("scene", SCENE_PARAMS)
def test_vtu_pieces(runs, scene, np_):
    dim = SCENES[scene][0]
    (one, d1), (many, dn) = runs(scene, 1), runs(scene, np_)
    assert one.report["n_ranks"] == 1 and many.report["n_ranks"] == np_
    n = one.report["n_particles"]
    # one rank: the .vtu files only; N ranks: the .pvd lists the .pvtu files, at the one-rank times
    assert not list(d1.glob("*.pvtu")) and not list(d1.glob("*_p[0-9][0-9][0-9][0-9].vtu"))
    s1, sn = series(d1, "vtu"), series(dn, "pvtu")
    assert [s for _, s in sn] == [s for _, s in s1] and len(sn) >= 3
    np.testing.assert_allclose([t for t, _ in sn], [t for t, _ in s1], rtol=1e-12, atol=0)
    assert not list(dn.glob(f"{PREFIX}_[0-9][0-9][0-9][0-9][0-9][0-9].vtu"))  # no one-rank file on N ranks
    worst = 0.0
    for t, step in sn:
        stem = f"{PREFIX}_{step:06d}"
        pieces, ppoints, pcells = read_pvtu(dn / f"{stem}.pvtu")
        assert pieces == [f"{stem}_p{r:04d}.vtu" for r in range(np_)]
        assert sorted(p.name for p in dn.glob(f"{stem}_p*.vtu")) == pieces  # exactly these, all there
        # the .pvtu declares the arrays of every piece, which are those of the one-rank file
        assert (ppoints, pcells) == vtu_decls(d1 / f"{stem}.vtu")
        nloc = []
        for p in pieces:
            check_binary_arrays(dn / p)
            assert vtu_decls(dn / p) == (ppoints, pcells)
            m = meshio.read(dn / p)
            assert {b.type for b in m.cells} == {"line" if dim == 1 else "polygon"}
            assert float(m.field_data["TimeValue"][0]) == t
            nloc.append(sum(len(b.data) for b in m.cells))
        assert min(nloc) > 0 and sum(nloc) == n  # every rank has cells
        a, b = cells_by_id([d1 / f"{stem}.vtu"], dim), cells_by_id([dn / p for p in pieces], dim)
        assert np.array_equal(b["id"], np.arange(n)), "a particle missing or in two pieces"
        assert np.array_equal(a["mat"], b["mat"])
        np.testing.assert_allclose(b["measure"], b["vol"], rtol=1e-12, atol=0)  # the polygons are the cells
        assert np.all(b["v"][:, dim:] == 0.0) and np.all(b["x"][:, dim:] == 0.0)
        worst = max(worst, max_rel_diff(a, b, CELL_GROUPS))
    assert worst <= 1e-10, worst


@pytest.mark.mpi
def test_vtu_open_error_names_the_piece(tmp_path):
    """A rank that cannot open its piece (a directory in the way of rank 1's file) stops every rank, no
    hang, with one error naming that file and rank."""
    (tmp_path / f"{PREFIX}_000000_p0001.vtu").mkdir()
    _, opts, *args = SCENES["sod1d"]
    r = runner.run(*args, "-svph_voronoi_vtu", PREFIX, options_file=opts, np=2, cwd=tmp_path, check=False, timeout=120)
    assert r.returncode != 0 and r.report is None
    assert f"Cannot open file {PREFIX}_000000_p0001.vtu for writing on rank 1" in r.stderr, r


@pytest.mark.mpi
@needs_2d
def test_python_write_vtu_on_two_ranks(tmp_path):
    """Solver.write_vtu under mpiexec: the pieces and the .pvtu of the same naming rule, every particle once,
    and an unwritable file raises svph.Error on every rank."""
    script = tmp_path / "w.py"
    script.write_text(
        "import sys, svph\n"
        "with svph.Solver({'svph_problem_type': 'points', 'svph_points_distribution': 'random',\n"
        "                  'svph_problem_n': 200, 'svph_points_bc': 'wall'}) as s:\n"
        "    s.write_vtu(sys.argv[1])\n"
        "    try:\n"
        "        s.write_vtu('no_such_dir/x.vtu')\n"
        "    except svph.Error as e:\n"
        "        print('raised:', e, flush=True)\n")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               PYTHONPATH=os.pathsep.join([str(runner.ROOT / "python"), os.environ.get("PYTHONPATH", "")]))
    p = subprocess.run(["mpiexec", "-n", "2", "--oversubscribe", sys.executable, str(script), "pts.vtu"],
                       cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-3000:]
    assert p.stdout.count("raised:") == 2 and "no_such_dir/x_p0000.vtu" in p.stdout, p.stdout
    pieces, _, _ = read_pvtu(tmp_path / "pts.pvtu")
    assert pieces == ["pts_p0000.vtu", "pts_p0001.vtu"]
    b = cells_by_id([tmp_path / f for f in pieces], 2)
    assert np.array_equal(b["id"], np.arange(200))
    np.testing.assert_allclose(b["measure"], b["vol"], rtol=1e-12, atol=0)
    np.testing.assert_allclose(b["vol"].sum(), 1.0, rtol=1e-12)  # walls: the cells tile the unit square


# ------------------------------------------------------------------ HDF5
@pytest.mark.mpi
@pytest.mark.parametrize("np_", [2, 3])
@pytest.mark.parametrize("scene", SCENE_PARAMS)
def test_hdf5_in_id_order(runs, scene, np_):
    (_, d1), (_, dn) = runs(scene, 1), runs(scene, np_)
    with h5py.File(d1 / "final.h5", "r") as f1, h5py.File(dn / "final.h5", "r") as fn:
        g1, gn = f1["particles"], fn["particles"]
        assert sorted(gn.keys()) == sorted(g1.keys()) and "id" in g1
        assert dict(gn.attrs).keys() == dict(g1.attrs).keys()
        assert gn.attrs["time"] == pytest.approx(g1.attrs["time"], rel=1e-12)
        n = g1["id"].shape[0]
        assert np.array_equal(gn["id"][()], np.arange(n))  # every particle once, ascending
        worst = 0.0
        for k in g1:
            a, b = g1[k][()], gn[k][()]
            assert a.shape == b.shape == (n,) and a.dtype == b.dtype, k
            worst = max(worst, np.abs(a - b).max() / max(np.abs(a).max(), 1e-300))
        assert worst <= 1e-10, worst
        # the rows are the particles of the final VTU pieces, by id
        final = max(int(p.name[len(PREFIX) + 1:-5]) for p in dn.glob(f"{PREFIX}_*.pvtu"))
        pieces, _, _ = read_pvtu(dn / f"{PREFIX}_{final:06d}.pvtu")
        c = cells_by_id([dn / p for p in pieces], SCENES[scene][0])
        for k in ("rho", "P", "vol"):
            np.testing.assert_allclose(gn[k][()], c[k], rtol=1e-14, atol=0)
