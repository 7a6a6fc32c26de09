"""3D clipping by a convex polyhedron and by a ball (issue 12): ``SVPHDomainSetPolyhedron``
(src/interface/polyhedron.c, src/interface/domain.c) and ``-svph_points_domain polyhedron|ball``
(problems/points.c).

* The domain alone: the exact volume of a tetrahedron (1/6), the octahedron |x|+|y|+|z| <= 1 (4/3), a unit
  cube cut through its centre (1/2) and off it (15/16), with normals of any length; the faces close
  (sum S_s = 0), each along its plane's normal; the vertex counts; the point-inside test names the plane.
* Every bad plane set is a PETSc error naming the plane: unbounded, empty, repeated, redundant, touching
  in an edge only, a zero normal, too few planes, a 2D domain.
* The solver on those polyhedra (random, lattice, jittered points): the cell volumes sum to the exact
  volume to 1e-12, every cell is closed (sum of its face area vectors, the clip faces included, <= 1e-13),
  open faces lie only on the polyhedron's planes, and per plane they add up to the polyhedron's face
  (area vector to 1e-12): the cells tile the polyhedron face by face.
* The ball (tangent planes at the vertices of the icosahedron subdivided L times): the reported
  relative volume error against 4/3 pi R^3 is the polyhedron's, positive, falls about 4x per level
  (measured 3.25e-1, 7.80e-2, 1.92e-2, 4.79e-3 for L = 0..3), and the cells sum to that volume.
* Bad options (plane count, a polyhedron in 2D, refine out of range, walls on a polyhedron) are named
  errors; a particle that leaves the polyhedron is a domain error naming the plane.
* 1 and 2 ranks give the same total volume; a short SVPH run of gas at rest in the ball stays finite
  and at rest with P_ext = P0 (open sides) and with void generators.
"""
import math

import numpy as np
import pytest

import svph

EXE = ("-svph_problem_type", "points", "-svph_points_dim", 3)

TETRA = [[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0], [1, 1, 1, 1]]
OCTA = [[sx, sy, sz, 1] for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)]
CUBE = [[-1, 0, 0, 0], [1, 0, 0, 1], [0, -1, 0, 0], [0, 1, 0, 1], [0, 0, -1, 0], [0, 0, 1, 1]]
CUT_CENTRE = CUBE + [[2, 2, 2, 3]]          # x + y + z <= 1.5 (normal of length 2 sqrt 3): half the cube
CUT_OFF = CUBE + [[0.5, 1, 0, 1.25]]        # x + 2 y <= 2.5: 1 - 1/16
SHAPES = {"tetrahedron": (TETRA, 1 / 6, 4), "octahedron": (OCTA, 4 / 3, 6),
          "cube-cut-centre": (CUT_CENTRE, 0.5, 10), "cube-cut-off": (CUT_OFF, 15 / 16, 10)}


def area_vector(f):
    q = f.mean(axis=0)
    return 0.5 * np.cross(f - q, np.roll(f, -1, axis=0) - q).sum(axis=0)


def planes_opt(planes):
    return ",".join(repr(float(v)) for p in planes for v in p)


def ball_volume(r=1.0):
    return 4.0 / 3.0 * math.pi * r ** 3


# --------------------------------------------------------------------------- the domain alone
@pytest.mark.parametrize("name", SHAPES)
def test_domain_volume_faces_vertices(name):
    planes, vol, nvert = SHAPES[name]
    d = svph.Domain(3, polyhedron=planes)
    try:
        assert abs(d.volume - vol) <= 1e-14 * vol, d.volume - vol
        assert d.polyhedron_nvert == nvert
        pl = d.polyhedron
        raw = np.array(planes, dtype=float)
        np.testing.assert_allclose(pl, raw / np.linalg.norm(raw[:, :3], axis=1)[:, None], rtol=1e-15, atol=1e-16)
        np.testing.assert_array_equal(d.clip_planes, pl)  # the clip planes are the polyhedron's, nothing else
        n, c = d.half_spaces
        np.testing.assert_array_equal(n, pl[:, :3]) and np.testing.assert_array_equal(c, pl[:, 3])
        S = np.array([area_vector(f) for f in d.polyhedron_faces])
        assert np.abs(S.sum(axis=0)).max() <= 1e-14
        for s, f in enumerate(d.polyhedron_faces):
            assert f.shape[0] >= 3
            assert np.abs(f @ pl[s, :3] - pl[s, 3]).max() <= 1e-14       # on its plane
            assert np.all(f @ pl[:, :3].T <= pl[:, 3] + 1e-14)            # inside the others
            assert np.linalg.norm(np.cross(S[s], pl[s, :3])) <= 1e-14 and S[s] @ pl[s, :3] > 0
        lo = np.array([f.min(axis=0) for f in d.polyhedron_faces]).min(axis=0)
        hi = np.array([f.max(axis=0) for f in d.polyhedron_faces]).max(axis=0)
        assert d.tolerance == pytest.approx(64 * np.finfo(float).eps * np.linalg.norm(hi - lo), rel=1e-12)
    finally:
        d.destroy()


def test_locate_names_the_plane():
    d = svph.Domain(3, box=([-1] * 3, [1] * 3), boundary="open", polyhedron=OCTA)
    try:
        assert d.locate([0.3, 0.3, 0.3]) == (True, -1, 0.0)
        inside, side, dist = d.locate([0.5, 0.5, 0.1])           # |x|+|y|+|z| = 1.1, beyond plane 0 (+,+,+)
        assert not inside and side == 0 and dist == pytest.approx(0.1 / math.sqrt(3), rel=1e-12)
        inside, side, _ = d.locate([-0.5, -0.5, -0.2])
        assert not inside and side == 7
        assert d.locate([0.5, 0.5, 1e-15], tol=1e-14)[0]         # within the band
        assert svph.Domain(3).volume == 1.0 and svph.Domain(3).clip_planes.shape == (6, 4)  # the box as before
    finally:
        d.destroy()


BAD = {
    "unbounded": (CUBE[:5], "do not bound a finite region"),
    "empty": ([[1, 0, 0, 0], [-1, 0, 0, -1]] + CUBE[2:], "no common point"),
    "repeated": (CUBE + [[0, 0, 3, 3]], "plane 6 (n = (0., 0., 1.), c = 1.) repeats plane 5"),
    "redundant": (CUBE + [[1, 1, 0, 3]], "plane 6 (n = (0.707107, 0.707107, 0.), c = 2.12132) is not a face"),
    "edge-only": (CUBE + [[1, 1, 0, 2]], "plane 6 (n = (0.707107, 0.707107, 0.), c = 1.41421) is not a face"),
    "flat": ([[1, 0, 0, 0], [-1, 0, 0, 0]] + CUBE[2:], "not a face"),
    "zero-normal": (CUBE[:3] + [[0, 0, 0, 1]] + CUBE[4:], "plane 3: normal (0., 0., 0.), offset 1. is not a plane"),
    "three-planes": (TETRA[:3], "at least 4 planes, got 3"),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_planes_are_named_errors(case):
    planes, msg = BAD[case]
    with pytest.raises(svph.Error, match=msg.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        svph.Domain(3, polyhedron=planes)


def test_polyhedron_needs_3d():
    with pytest.raises(svph.Error, match="needs a 3D domain, not 2D"):
        svph.Domain(2, polyhedron=OCTA)


# --------------------------------------------------------------------------- the solver's cells
def scene(planes=None, n=300, dist="random", **kw):
    opts = {"svph_problem_type": "points", "svph_points_dim": 3, "svph_problem_n": n,
            "svph_points_distribution": dist, "ts_max_steps": 0}
    if planes is not None:
        opts.update(svph_points_domain="polyhedron", svph_points_planes=planes_opt(planes))
    opts.update({(k if k.startswith("ts_") else f"svph_{k}"): v for k, v in kw.items()})
    return svph.Solver(opts)


def check_cells(s, vol_exact, planes):
    """Volumes sum to the exact volume; cells closed; open faces on the planes add up to each face."""
    s.solve()
    n = s.n_local
    vol, _ = s.cell_geometry()
    assert np.all(vol > 0)
    assert abs(vol.sum() - vol_exact) <= 1e-12 * vol_exact, vol.sum() - vol_exact
    f = s.faces()
    S = np.zeros((n, 3))
    np.add.at(S, f["a"], f["area"])
    loc = (f["b"] >= 0) & (f["b"] < n)
    np.add.at(S, f["b"][loc], -f["area"][loc])
    assert np.abs(S).max() <= 1e-13, np.abs(S).max()
    opn = f["b"] < 0
    assert np.all(f["b"] < n) and set(np.unique(f["tag"][opn])) == set(range(len(planes)))
    dom = s.domain()
    for k, face in enumerate(dom.polyhedron_faces):
        Sk = f["area"][opn & (f["tag"] == k)].sum(axis=0)
        Sp = area_vector(face)
        assert np.linalg.norm(Sk - Sp) <= 1e-12 * np.linalg.norm(Sp), (k, Sk, Sp)
        pts = f["point"][opn & (f["tag"] == k)]
        assert np.abs(pts @ dom.polyhedron[k, :3] - dom.polyhedron[k, 3]).max() <= 1e-13
    return vol


@pytest.mark.parametrize("dist", ["random", "lattice", "jittered"])
@pytest.mark.parametrize("name", SHAPES)
def test_cells_tile_the_polyhedron(name, dist):
    planes, vol, _ = SHAPES[name]
    with scene(planes, n=343 if dist != "random" else 300, dist=dist) as s:
        assert s.domain().volume == pytest.approx(vol, rel=1e-14)
        m = s.field("m")
        check_cells(s, vol, planes)
        assert m.sum() == pytest.approx(vol, rel=1e-13)  # m = rho0 |polyhedron| / N, rho0 = 1


@pytest.mark.parametrize("level", [0, 1, 2, 3])
def test_ball_volume_error_by_level(run_svph, level):
    r = run_svph(None, *EXE, "-svph_points_domain", "ball", "-svph_points_ball_refine", level,
                 "-svph_points_ball_radius", 0.5, "-svph_points_ball_center", "1,2,3",
                 "-svph_problem_n", 200, "-ts_max_steps", 0).report
    pp = r["problem_params"]
    nplane = 10 * 4 ** level + 2
    assert pp["domain"] == "ball" and pp["ball_refine"] == level and pp["polyhedron_nplane"] == nplane
    assert pp["polyhedron_nvert"] == 2 * nplane - 4  # simple vertices (3 faces each): V = 2F - 4
    v = pp["polyhedron_volume"]
    assert pp["volume_error_rel"] == pytest.approx((v - ball_volume(0.5)) / ball_volume(0.5), rel=1e-12)
    measured = {0: 3.250344e-01, 1: 7.799056e-02, 2: 1.923227e-02, 3: 4.790811e-03}
    assert pp["volume_error_rel"] == pytest.approx(measured[level], rel=1e-6)
    assert abs(r["tessellation"]["volume"] - v) <= 1e-12 * v
    assert pp["domain_area"] == v and r["diagnostics"]["domain_area"] == v
    lo, hi = np.array(pp["bbox_lo"]), np.array(pp["bbox_hi"])
    assert np.all(lo <= np.array([0.5, 1.5, 2.5]) + 1e-14) and np.all(hi >= np.array([1.5, 2.5, 3.5]) - 1e-14)  # it contains the ball


def test_ball_error_falls_4x_per_level():
    errs = []
    for level in range(4):
        with svph.Solver({"svph_problem_type": "points", "svph_points_dim": 3, "svph_points_domain": "ball",
                          "svph_points_ball_refine": level, "svph_problem_n": 50, "ts_max_steps": 0}) as s:
            errs.append(s.domain().volume / ball_volume() - 1)
    assert all(e > 0 for e in errs)
    ratios = [a / b for a, b in zip(errs, errs[1:])]
    assert all(3.5 < q < 4.5 for q in ratios), ratios


def test_ball_cells_closed():
    with svph.Solver({"svph_problem_type": "points", "svph_points_dim": 3, "svph_points_domain": "ball",
                      "svph_points_ball_refine": 2, "svph_problem_n": 300, "ts_max_steps": 0}) as s:
        check_cells(s, s.domain().volume, s.domain().polyhedron)


# --------------------------------------------------------------------------- errors
BAD_OPTS = {
    "count": (("-svph_points_domain", "polyhedron", "-svph_points_planes", "1,0,0,1,0,1,0"),
              "-svph_points_planes has 7 numbers: it needs 4 per plane"),
    "three": (("-svph_points_domain", "polyhedron", "-svph_points_planes", planes_opt(TETRA[:3])),
              "-svph_points_planes has 3 planes: a polyhedron needs at least 4"),
    "missing": (("-svph_points_domain", "polyhedron"), "needs -svph_points_planes"),
    "unbounded": (("-svph_points_domain", "polyhedron", "-svph_points_planes", planes_opt(CUBE[:5])),
                  "do not bound a finite region: the face on plane 0"),
    "redundant": (("-svph_points_domain", "polyhedron", "-svph_points_planes", planes_opt(CUBE + [[1, 1, 1, 5]])),
                  "plane 6 .* is not a face"),
    "refine": (("-svph_points_domain", "ball", "-svph_points_ball_refine", 9), "-svph_points_ball_refine 9 must be in \\[0, 4\\]"),
    "radius": (("-svph_points_domain", "ball", "-svph_points_ball_radius", -1), "-svph_points_ball_radius -1. must be > 0"),
    "center": (("-svph_points_domain", "ball", "-svph_points_ball_center", "1,2"), "-svph_points_ball_center needs 3 values"),
    "wall": (("-svph_points_domain", "ball", "-svph_points_bc", "wall"), "-svph_points_bc wall: a ball's sides are open"),
}


@pytest.mark.parametrize("case", BAD_OPTS)
def test_bad_options_named(run_svph, case):
    args, msg = BAD_OPTS[case]
    r = run_svph(None, *EXE, *args, "-svph_problem_n", 50, "-ts_max_steps", 0, check=False)
    assert r.returncode != 0
    assert __import__("re").search(msg, r.error_detail), r.error_detail


def test_polyhedron_in_2d_is_an_error():
    with pytest.raises(svph.Error, match="-svph_points_domain ball needs -svph_points_dim 3 \\(got 2\\)"):
        svph.Solver({"svph_problem_type": "points", "svph_points_dim": 2, "svph_points_domain": "ball"})


def test_particle_leaving_is_a_named_domain_error(run_svph):
    """Gas streaming at v0 = (5, 0, 0) out of the octahedron's open sides: the step fails with the
    particle and the plane named (the +x planes are 0..3)."""
    r = run_svph(None, *EXE, "-svph_points_domain", "polyhedron", "-svph_points_planes", planes_opt(OCTA),
                 "-svph_points_v0", "5,0,0", "-svph_problem_n", 100, "-ts_max_steps", 20, check=False)
    assert r.returncode != 0
    assert __import__("re").search(r"outside plane [0-3] of the clip polyhedron", r.stderr), r.error_detail


# --------------------------------------------------------------------------- ranks and a short run
@pytest.mark.mpi
def test_two_ranks_same_volume(run_svph):
    args = (*EXE, "-svph_points_domain", "polyhedron", "-svph_points_planes", planes_opt(CUT_OFF),
            "-svph_problem_n", 400, "-ts_max_steps", 1, "-svph_open_pressure", 1)
    one, two = run_svph(None, *args).report, run_svph(None, *args, np=2).report
    assert two["n_ranks"] == 2 and two["tessellation"]["n_open_faces"] == one["tessellation"]["n_open_faces"]
    for r in (one, two):
        assert abs(r["tessellation"]["volume"] - 15 / 16) <= 1e-12
    assert abs(one["tessellation"]["volume"] - two["tessellation"]["volume"]) <= 1e-13


@pytest.mark.parametrize("extra", [(), ("-svph_voids", "true")], ids=["open", "voids"])
def test_svph_at_rest_in_the_ball_stays_finite(run_svph, extra):
    """Uniform gas at rest on jittered points in the ball (refine 2), P_ext = P0 on the open sides:
    5 SVPH steps stay finite and near rest (equal masses on unequal cells do move a little)."""
    r = run_svph(None, *EXE, "-svph_points_domain", "ball", "-svph_points_distribution", "jittered",
                 "-svph_problem_n", 512, "-svph_open_pressure", 1, *extra, "-ts_max_steps", 5, "-ts_max_time", 10,
                 csv=True)
    rep = r.report
    assert rep["steps"] == 5
    p = r.particles()
    for k in ("x", "y", "z", "vx", "vy", "vz", "rho", "P"):
        assert np.all(np.isfinite(p[k]))
    assert np.abs(np.column_stack([p["vx"], p["vy"], p["vz"]])).max() < 0.5
    assert rep["errors"]["rho"]["Linf"] < 0.5
