"""The 3D outputs (issue 12): the Voronoi dual as VTU polyhedra (src/io/vorview.c, ``-svph_voronoi_vtu``,
``Solver.write_vtu``) and the cells as polyhedra in Python (``SVPHGetCellPolyhedra``,
``Solver.cell_polyhedra()``), on 1 and 2 ranks.

A polyhedron is checked from the file alone: its volume by the divergence theorem over its faces (fan
triangles from the cell's first vertex: V = 1/6 sum (p_0 - o) . ((p_k - o) x (p_{k+1} - o))) equals the
cell data "vol" to 1e-12 relative and the volumes add up to the domain (the unit box with walls, the
periodic Sod slab [0,1] x [0, L_y]^2) to 1e-12; every cell is closed (the sum of its outward area
vectors 1/2 sum_k p_k x p_{k+1} is 0 to 1e-13); its generator lies inside every face plane (the loops
run counter-clockwise seen from outside); the face stream (decoded here from the base64 as well as by
meshio) names exactly the cell's connectivity vertices; the fields are the particle CSV's. The cells of
``Solver.cell_polyhedra()`` are the file's, vertex for vertex, and their outward area vectors are the
face list's (``Solver.faces()``, +S for the owner a, -S for a local b)."""
import json
import os
import subprocess
import sys

import meshio
import numpy as np
import pytest

import svph
from svph import runner
from test_outputs_mpi import max_rel_diff, read_pvtu, vtu_decls
from test_voronoi_vtu import check_binary_arrays, check_series, read_csv, read_vtu

N3 = 300
POINTS3 = ["-svph_problem_type", "points", "-svph_points_dim", 3, "-svph_points_distribution", "random",
           "-svph_problem_n", N3]
SOD3 = ["-svph_riemann_nx", 10, "-svph_riemann_ny", 3]  # 90 particles, the slab [0,1] x [0, 0.3]^2
NOH3 = ["-svph_noh_nr", 8]  # 272 particles in the ball octant, void generators
BOX = ((0.0, 1.0),) * 3  # lower, upper wall per axis
CELL_GROUPS = (("x",), ("v",), ("rho",), ("P",), ("eps",), ("m",), ("h",), ("vol",))


# ------------------------------------------------------------------ polyhedra from points and face loops
def poly_geometry(points, faces):
    """(volume, sum of the outward area vectors, area vectors of the faces) of one polyhedron, everything
    relative to its first vertex."""
    o = points[faces[0][0]]
    vol, areas = 0.0, []
    for f in faces:
        p = points[np.asarray(f)] - o
        areas.append(0.5 * np.cross(p, np.roll(p, -1, axis=0)).sum(axis=0))
        vol += np.einsum("i,ji->", p[0], np.cross(p[1:-1], p[2:])) / 6.0
    areas = np.array(areas)
    return vol, areas.sum(axis=0), areas


def check_polyhedra(points, cells, x, vol, closure=1e-13):
    """Every cell: volume from its faces = vol (1e-12 relative), closed, its generator x inside every
    face plane (faces of area below 1e-12 V^(2/3), which a lattice's co-spherical generators give, have no
    direction to check); returns the volumes from the faces."""
    out = np.empty(len(cells))
    for c, faces in enumerate(cells):
        assert len(faces) >= 4
        v, s, areas = poly_geometry(points, faces)
        assert np.abs(s).max() <= closure, (c, s)
        for f, a in zip(faces, areas):  # outward: the generator on the inner side of the face
            if np.linalg.norm(a) > 1e-12 * vol[c] ** (2 / 3):
                assert np.dot(a, x[c] - points[f[0]]) < 0.0, (c, f)
        out[c] = v
    np.testing.assert_allclose(out, vol, rtol=1e-12, atol=0)
    return out


def same_cycle(a, b):
    """True if loop b is loop a, started anywhere."""
    a, b = list(a), list(b)
    return len(a) == len(b) and b[0] in a and a[a.index(b[0]):] + a[:a.index(b[0])] == b


def check_shared_faces(points, cells, box=None):
    """A face of two cells of the file (the same vertex numbers) is in both, once each way round; a face
    in one cell only lies on a side of box (lower, upper corner) when box is given (walls: nothing else
    is unpaired). Returns (number of shared faces, number of unpaired ones)."""
    seen = {}
    for c, faces in enumerate(cells):
        for f in faces:
            seen.setdefault(frozenset(np.asarray(f).tolist()), []).append((c, np.asarray(f).tolist()))
    shared = once = 0
    for key, uses in seen.items():
        assert len(uses) <= 2, uses
        if len(uses) == 2:
            (c0, f0), (c1, f1) = uses
            assert c0 != c1 and len(key) == len(f0) and same_cycle(f0, f1[::-1]), uses
            shared += 1
        else:
            once += 1
            if box is not None:
                q = points[uses[0][1]]
                on = [np.all(np.abs(q[:, d] - b) <= 1e-15) for d in range(3) for b in box[d]]
                assert any(on), (uses, q)
    return shared, once


def decode_cells(path):
    """Our own decoding of the Cells arrays: per cell (file order) its connectivity and its faces."""
    raw = check_binary_arrays(path)
    i64 = lambda k: np.frombuffer(raw[k], "<i8")
    conn, offs, faces, foffs = i64("connectivity"), i64("offsets"), i64("faces"), i64("faceoffsets")
    types = np.frombuffer(raw["types"], np.uint8)
    assert len(offs) == len(foffs) == len(types) and np.all(types == 42)
    assert foffs[-1] == len(faces) and offs[-1] == len(conn)
    out, start, fstart = [], 0, 0
    for end, fend in zip(offs, foffs):
        q, cell = fstart + 1, []
        for _ in range(faces[fstart]):
            cell.append(faces[q + 1:q + 1 + faces[q]])
            q += 1 + faces[q]
        assert q == fend  # the cell's face stream ends where faceoffsets says
        out.append((conn[start:end], cell))
        start, fstart = end, fend
    return out


def check_snapshot3d(path, n, csv=None, volume=None, box=None):
    """A 3D file: n polyhedra, read by meshio and by decode_cells() alike, shared faces paired
    (check_shared_faces(), box: the walls); returns (points, cells, data, field data)."""
    points, cells, kinds, data, field = read_vtu(path)
    assert len(cells) == n and all(k.startswith("polyhedron") for k in kinds)
    dec = decode_cells(path)
    assert len(dec) == n
    nconn = []
    for (conn, faces), mc in zip(dec, cells):
        assert len(set(conn.tolist())) == len(conn)  # each vertex once
        assert set(np.concatenate(faces).tolist()) == set(conn.tolist())  # the faces use exactly these
        assert [f.tolist() for f in faces] == [np.asarray(f).tolist() for f in mc]  # meshio reads the same
        nconn.append(len(conn))
    assert nconn == sorted(nconn)  # grouped by vertex count: meshio's blocks line up with the cell data
    assert [int(k[len("polyhedron"):]) for k in kinds] == nconn
    assert points.shape[1] == 3
    for name in ("vol", "rho", "P", "eps", "m", "h", "v", "x", "id", "mat"):
        assert name in data and len(data[name]) == n, name
    assert data["x"].shape == (n, 3) and data["v"].shape == (n, 3)
    assert sorted(data["id"].tolist()) == sorted(set(data["id"].tolist()))
    faces_only = [f for _, f in dec]
    vfile = check_polyhedra(points, faces_only, data["x"], data["vol"])
    shared, _ = check_shared_faces(points, faces_only, box)
    assert n == 1 or shared > 0  # the cells share their vertices (else no face would pair)
    if volume is not None:
        assert abs(vfile.sum() - volume) <= 1e-12 * volume, (vfile.sum(), volume)
    if csv is not None:
        order = np.argsort(csv["id"])
        by_id = {k: csv[k][order] for k in csv.dtype.names}
        pid = data["id"]
        assert sorted(pid.tolist()) == list(range(len(csv)))
        for name in ("vol", "rho", "P", "eps", "m", "h"):
            np.testing.assert_allclose(data[name], by_id[name][pid], rtol=1e-14, atol=0)
        for d, ax in enumerate("xyz"):
            np.testing.assert_allclose(data["v"][:, d], by_id["v" + ax][pid], rtol=1e-14, atol=1e-300)
            np.testing.assert_allclose(data["x"][:, d], by_id[ax][pid], rtol=1e-14, atol=1e-300)
    return points, faces_only, data, field


# ------------------------------------------------------------------ one rank
@pytest.mark.parametrize("method", ["svph", "sph"])
def test_points_box_series(run_svph, tmp_path, method):
    """Random points in the unit box with walls, 2 steps: the series, 300 polyhedra tiling the box, the
    fields of the particle CSV; SPH (no tessellation of its own) gets one for the file, its run unchanged."""
    base = [*POINTS3, "-svph_points_bc", "wall", "-svph_method_type", method, "-ts_max_steps", 2, "-ts_max_time", 10]
    r = run_svph(None, *base, "-svph_voronoi_vtu", "pts", "-svph_particles_view", "ascii:final.csv:ascii_csv")
    rep = r.report
    assert rep["dim"] == 3 and rep["n_particles"] == N3 and rep["steps"] == 2
    check_series(tmp_path, "pts", [0, 2], rep["t_final"])
    csv = read_csv(tmp_path / "final.csv")
    check_snapshot3d(tmp_path / "pts_000002.vtu", N3, csv=csv, volume=1.0, box=BOX)
    check_snapshot3d(tmp_path / "pts_000000.vtu", N3, volume=1.0, box=BOX)
    if method == "sph":  # the writer's tessellations leave the SPH run unchanged, bit for bit (the CSV's vol
        # is the final scoring tessellation's, with or without the file, as in 2D)
        plain_rep = run_svph(None, *base, "-svph_particles_view", "ascii:plain.csv:ascii_csv").report
        assert plain_rep["errors"] == rep["errors"] and plain_rep["conservation"] == rep["conservation"]
        plain = read_csv(tmp_path / "plain.csv")
        for k in plain.dtype.names:
            np.testing.assert_array_equal(plain[k], csv[k])


def test_sod_slab_periodic(run_svph, tmp_path):
    """The periodic slab [0,1] x [0,L_y]^2: the polyhedra add up to the slab's volume L_y^2; at step 0 the
    lattice gives cubes of side 0.1 (6 squares), which end exactly at the periodic sides."""
    r = run_svph("sod-3d.opts", *SOD3, "-ts_max_steps", 2, "-svph_voronoi_vtu", "sod",
                 "-svph_particles_view", "ascii:final.csv:ascii_csv")
    ly = r.report["problem_params"]["ly"]
    assert abs(ly - 0.3) < 1e-15
    check_snapshot3d(tmp_path / "sod_000002.vtu", 90, csv=read_csv(tmp_path / "final.csv"), volume=ly * ly)
    points, cells, data, _ = check_snapshot3d(tmp_path / "sod_000000.vtu", 90, volume=ly * ly)
    assert all(len(f) == 6 and all(len(q) == 4 for q in f) for f in cells)
    np.testing.assert_allclose(data["vol"], 1e-3, rtol=1e-12, atol=0)
    for f, x in zip(cells, data["x"]):
        q = points[np.concatenate(f)]
        np.testing.assert_allclose(q.min(axis=0), x - 0.05, rtol=0, atol=1e-15)
        np.testing.assert_allclose(q.max(axis=0), x + 0.05, rtol=0, atol=1e-15)
    assert points[:, 1:].min() >= -1e-15 and points[:, 1:].max() <= ly + 1e-15


def test_noh_voids(run_svph, tmp_path):
    """The ball octant with void generators: the particles' cells only (the voids' cells are not written),
    whose volumes add up to the report's tessellation volume."""
    r = run_svph("noh-sph-3d.opts", *NOH3, "-ts_max_steps", 2, "-svph_voronoi_vtu", "noh",
                 "-svph_particles_view", "ascii:final.csv:ascii_csv")
    tess = r.report["tessellation"]
    assert tess["n_voids"] > 0
    check_snapshot3d(tmp_path / "noh_000002.vtu", 272, csv=read_csv(tmp_path / "final.csv"), volume=tess["volume"])


# ------------------------------------------------------------------ Python: Solver.cell_polyhedra()
@pytest.mark.parametrize("bc", ["wall", "periodic", "open"])
def test_python_polyhedra(tmp_path, bc):
    """cell_polyhedra(): closed outward polyhedra whose volumes are cell_geometry()'s and tile the unit
    box (clipped to it with walls or open sides, across the periodic sides unclipped); their faces are the
    plex polygons of the cell's cone (tessellation), in cone order, with the area vectors of geometry()
    times the cone orientation's sign; with walls or open sides those of the face list too, the faces
    between two local cells in both cells, once each way; write_vtu() writes the same cells, vertex for
    vertex."""
    opts = {"svph_problem_type": "points", "svph_points_dim": 3, "svph_problem_n": N3,
            "svph_points_distribution": "random", "svph_points_bc": bc}
    with svph.Solver(opts) as s:
        vx, cells = s.cell_polyhedra()
        vol, cen = s.cell_geometry()
        x, ids = s.field("x"), s.field("id")
        f = s.faces()
        s.write_vtu(tmp_path / "p.vtu")
        check_plex_polyhedra(s, vx, cells)
        with pytest.raises(svph.Error, match="Cell polygons exist in 2D"):
            s.cell_polygons()
    assert vx.shape[1] == 3 and len(cells) == N3
    vpoly = check_polyhedra(vx, cells, x, vol)
    assert abs(vpoly.sum() - 1.0) <= 1e-12
    inside = vx.min() >= -1e-15 and vx.max() <= 1.0 + 1e-15
    assert inside == (bc != "periodic")
    shared, _ = check_shared_faces(vx, cells, None if bc == "periodic" else BOX)
    if bc != "periodic":
        assert shared == np.count_nonzero((f["b"] >= 0) & (f["b"] < N3))
    for c, faces in enumerate(cells):  # the centroid of the polyhedron, from its faces
        o = vx[faces[0][0]]
        g = np.zeros(3)
        for q in faces:
            p = vx[q] - o
            for k in range(1, len(q) - 1):
                g += np.dot(p[0], np.cross(p[k], p[k + 1])) / 6.0 * (p[0] + p[k] + p[k + 1]) / 4.0
        np.testing.assert_allclose(o + g / vpoly[c], cen[c], rtol=0, atol=1e-12)
    if bc != "periodic":  # (a periodic face is listed once, against an image of the other cell)
        for c, faces in enumerate(cells):
            mine = np.array([poly_geometry(vx, [q])[1] for q in faces])
            listed = np.concatenate([f["area"][f["a"] == c], -f["area"][f["b"] == c]])
            assert len(mine) == len(listed)
            d = np.abs(mine[:, None, :] - listed[None, :, :]).max(axis=2)
            assert sorted(d.argmin(axis=1).tolist()) == list(range(len(listed)))  # one to one
            assert d.min(axis=1).max() <= 1e-15, d.min(axis=1).max()
    points, fcells, data, _ = check_snapshot3d(tmp_path / "p.vtu", N3, volume=1.0, box=None if bc == "periodic" else BOX)
    np.testing.assert_array_equal(points, vx)  # the same vertex list
    at = {int(i): k for k, i in enumerate(ids)}
    for faces, pid in zip(fcells, data["id"]):
        assert [q.tolist() for q in faces] == [q.tolist() for q in cells[at[int(pid)]]]


def check_plex_polyhedra(s, vx, cells):
    """The polyhedra are the plex's: cells [0, n), vertices [n, n + len(vx)), cell c's faces the polygons
    of its cone in cone order, each loop's vertices those of the polygon's edges, its area vector the
    polygon's of geometry() (oriented from its first cell), negated where the cone orientation is -1."""
    plex = s.tessellation
    try:
        n = s.n_local
        assert plex.getDimension() == 3 and plex.getHeightStratum(0) == (0, n)
        vs, ve = plex.getDepthStratum(0)
        fs, fe = plex.getHeightStratum(1)
        assert (vs, ve) == (n, n + len(vx))
        _, fg = s.geometry()
        a = fg.getArray(readonly=True).reshape(-1, 6)
        assert len(a) == fe - fs
        worst = 0.0
        for c in range(n):
            cone, ornt = plex.getCone(c), plex.getConeOrientation(c)
            assert len(cone) == len(cells[c])
            for q, o, loop in zip(cone, ornt, cells[c]):
                assert fs <= q < fe and o in (0, -1)
                verts = set()
                for e in plex.getCone(q):
                    verts |= set((plex.getCone(e) - vs).tolist())
                assert verts == set(loop.tolist()) and len(verts) == len(loop)
                S = poly_geometry(vx, [loop])[1]
                worst = max(worst, np.abs(S - (1.0 if o == 0 else -1.0) * a[q - fs, :3]).max())
        assert worst <= 1e-15, worst
    finally:
        plex.destroy()


def test_python_polyhedra_2d_refused():
    with svph.Solver({"svph_problem_type": "points", "svph_problem_n": 50}) as s:
        with pytest.raises(svph.Error, match="Cell polyhedra exist in 3D"):
            s.cell_polyhedra()


# ------------------------------------------------------------------ N ranks
SCENES3 = {"sod": ("sod-3d.opts", *SOD3, "-ts_max_steps", 3), "noh": ("noh-sph-3d.opts", *NOH3, "-ts_max_steps", 3)}


@pytest.mark.mpi
@pytest.mark.parametrize("scene,np_", [("sod", 2), ("noh", 2), ("sod", 4)])
def test_vtu_pieces_3d(tmp_path, scene, np_):
    """1 and N ranks (oversubscribed): the .pvtu lists the N pieces, which declare the one-rank file's
    arrays; the pieces' polyhedra together are every particle's once, each checked as above, their
    volumes add up to the one-rank file's (the slab's L_y^2; at the last step the report's volume), the cell data by
    id the one-rank file's to 1e-10."""
    opts, *args = SCENES3[scene]
    d1, dn = tmp_path / "one", tmp_path / "many"
    d1.mkdir(), dn.mkdir()
    one = runner.run(*args, "-svph_voronoi_vtu", "v", options_file=opts, cwd=d1, timeout=300)
    many = runner.run(*args, "-svph_voronoi_vtu", "v", options_file=opts, np=np_, cwd=dn, timeout=300)
    n, steps = one.report["n_particles"], one.report["steps"]
    assert many.report["n_ranks"] == np_ and many.report["steps"] == steps
    final = one.report["tessellation"]["volume"]
    if scene == "sod":
        assert abs(final - 0.09) <= 1e-12 * 0.09
    for step in (0, steps):
        stem = f"v_{step:06d}"
        pieces, ppoints, pcells = read_pvtu(dn / f"{stem}.pvtu")
        assert pieces == [f"{stem}_p{r:04d}.vtu" for r in range(np_)]
        assert (ppoints, pcells) == vtu_decls(d1 / f"{stem}.vtu")
        _, _, a, _ = check_snapshot3d(d1 / f"{stem}.vtu", n, volume=final if step == steps else None)
        volume = a["vol"].sum()  # (Noh: the void generators move the free surface's cells between steps)
        parts, total = [], 0.0
        for p in pieces:
            assert vtu_decls(dn / p) == (ppoints, pcells)
            m = meshio.read(dn / p)
            nloc = sum(len(b.data) for b in m.cells)
            assert nloc > 0
            _, cells, d, _ = check_snapshot3d(dn / p, nloc)
            total += d["vol"].sum()
            parts.append(d)
        b = {k: np.concatenate([d[k] for d in parts]) for k in parts[0]}
        assert np.array_equal(np.sort(b["id"]), np.arange(n)), "a particle missing or in two pieces"
        assert abs(total - volume) <= 1e-12 * volume, (total, volume)
        oa, ob = np.argsort(a["id"]), np.argsort(b["id"])
        assert max_rel_diff({k: a[k][oa] for k in a}, {k: b[k][ob] for k in b}, CELL_GROUPS) <= 1e-10


@pytest.mark.mpi
def test_python_polyhedra_two_ranks(tmp_path):
    """cell_polyhedra() and write_vtu() under mpiexec -n 2 (periodic random points): each rank's polyhedra
    closed, outward, their volumes its cell_geometry()'s, its shared faces paired; the two ranks' together
    the 300 particles and the unit box; the pieces written are the ranks' cells."""
    script = tmp_path / "p.py"
    script.write_text(
        "import json, sys, numpy as np, svph\n"
        f"sys.path.insert(0, {str(runner.ROOT / 'tests' / 'unit')!r})\n"
        "from mpi4py import MPI\n"
        "from test_outputs_3d import check_polyhedra, check_shared_faces\n"
        "with svph.Solver({'svph_problem_type': 'points', 'svph_points_dim': 3, 'svph_problem_n': 300,\n"
        "                  'svph_points_distribution': 'random', 'svph_points_bc': 'periodic'},\n"
        "                 comm=MPI.COMM_WORLD) as s:\n"
        "    vx, cells = s.cell_polyhedra()\n"
        "    vol, _ = s.cell_geometry()\n"
        "    v = check_polyhedra(vx, cells, s.field('x'), vol)\n"
        "    shared, _ = check_shared_faces(vx, cells)\n"
        "    row = (MPI.COMM_WORLD.rank, len(cells), float(v.sum()), shared, s.field('id').tolist())\n"
        "    s.write_vtu('pts.vtu')\n"
        "rows = MPI.COMM_WORLD.gather(row)\n"
        "if MPI.COMM_WORLD.rank == 0:\n"
        "    json.dump(rows, open('rows.json', 'w'))\n")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               SVPH_BUILD_DIR=str(runner.build_dir()),
               PYTHONPATH=os.pathsep.join([str(runner.ROOT / "python"), os.environ.get("PYTHONPATH", "")]))
    p = subprocess.run(["mpiexec", "-n", "2", "--oversubscribe", sys.executable, str(script)],
                       cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-3000:]
    rows = json.load(open(tmp_path / "rows.json"))
    assert [r[0] for r in rows] == [0, 1] and all(r[1] > 0 and r[3] > 0 for r in rows)
    assert sum(r[1] for r in rows) == 300 and sorted(sum((r[4] for r in rows), [])) == list(range(300))
    assert abs(sum(r[2] for r in rows) - 1.0) <= 1e-12
    pieces, _, _ = read_pvtu(tmp_path / "pts.pvtu")
    assert pieces == ["pts_p0000.vtu", "pts_p0001.vtu"]
    for piece, r in zip(pieces, rows):
        _, _, d, _ = check_snapshot3d(tmp_path / piece, r[1])
        assert sorted(d["id"].tolist()) == sorted(r[4])
        assert abs(d["vol"].sum() - r[2]) <= 1e-12
