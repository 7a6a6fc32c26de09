"""The domain object (src/interface/domain.c) through ``svph.Domain``: box, boundary kinds,
tessellation box, the 2D polygon with its half-spaces, the one point-inside test
(``SVPHDomainLocate``) and its tolerance, the polygon checks, and the solver's own domain as the
problems set it."""
import numpy as np
import pytest

import svph


def test_defaults():
    with svph.Domain(dim=2) as d:
        lo, hi = d.box
        assert lo.tolist() == [0.0, 0.0] and hi.tolist() == [1.0, 1.0]
        assert [a.tolist() for a in d.tessellation_box] == [[0.0, 0.0], [1.0, 1.0]]
        assert d.boundaries == [("wall", "wall"), ("wall", "wall")]
        assert d.polygon.shape == (0, 2)
        # without a polygon the tessellation box is the clip polygon, counter-clockwise from lo
        assert d.clip_polygon.tolist() == [[0, 0], [1, 0], [1, 1], [0, 1]]
        assert d.tolerance == 64 * np.finfo(float).eps * np.sqrt(2.0)


def test_half_spaces_of_a_polygon_given_clockwise():
    tri = np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]])  # clockwise: stored counter-clockwise
    with svph.Domain(dim=2, polygon=tri) as d:
        p = d.polygon
        assert p.tolist() == tri[::-1].tolist()
        n, c = d.half_spaces
        assert np.allclose(np.hypot(n[:, 0], n[:, 1]), 1.0, rtol=0, atol=1e-15)
        for s in range(3):  # both ends of side s lie on n . x = c; the opposite vertex inside
            a, b, o = p[s], p[(s + 1) % 3], p[(s + 2) % 3]
            assert abs(n[s] @ a - c[s]) <= 1e-15 and abs(n[s] @ b - c[s]) <= 1e-15
            assert n[s] @ o < c[s]


def test_locate_polygon():
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    with svph.Domain(dim=2, polygon=tri) as d:
        assert d.locate([0.25, 0.25]) == (True, -1, 0.0)
        inside, side, dist = d.locate([0.5, -0.1])
        assert not inside and side == 0 and dist == pytest.approx(0.1, rel=1e-14)
        inside, side, dist = d.locate([1.0, 1.0])
        assert not inside and side == 1 and dist == pytest.approx(np.sqrt(0.5), rel=1e-14)
        # within the tolerance beyond a side still counts as inside; NaN does not
        assert d.locate([0.5, -0.5 * d.tolerance])[0]
        assert not d.locate([0.5, -2 * d.tolerance])[0]
        assert not d.locate([np.nan, 0.5])[0]
        # the polygon is both regions
        assert d.locate([0.5, -0.1], "tessellation")[:2] == (False, 0)


def _side_by_side(poly, x, tol):
    """SVPHDomainLocate's polygon test written out: the first side s with (e x (x - a))/|e| < -tol."""
    for s in range(len(poly)):
        a, b = poly[s], poly[(s + 1) % len(poly)]
        e0, e1 = b[0] - a[0], b[1] - a[1]
        cr = e0 * (x[1] - a[1]) - e1 * (x[0] - a[0])
        if cr >= 0.0 and tol >= 0.0:
            continue
        d = cr / np.sqrt(e0 * e0 + e1 * e1)
        if not d >= -tol:
            return False, s, -d
    return True, -1, 0.0


@pytest.mark.parametrize("nside", [3, 66])
def test_locate_matches_the_side_by_side_test(nside):
    """Locate answers points deep inside from the clip grid (a Lipschitz lower bound of the distance to
    the boundary) and tests the others side by side: every answer must be the side-by-side one, for
    points anywhere, a few tolerances either side of a side, and near the vertices."""
    rng = np.random.default_rng(13)
    if nside == 3:
        poly = np.array([[0.1, 0.2], [3.0, 0.25], [0.3, 0.9]])  # thin and long: most points are near a side
    else:  # the cylindrical Noh quarter disk: the axes and a 64-gon arc
        t = np.linspace(0.0, 0.5 * np.pi, nside - 1)
        poly = np.vstack([[0.0, 0.0], np.c_[np.cos(t), np.sin(t)]])
    with svph.Domain(dim=2, polygon=poly) as d:
        p, tol = d.polygon, d.tolerance
        lo, hi = p.min(axis=0), p.max(axis=0)
        pts = [lo - 0.1 * (hi - lo) + rng.random(2) * 1.2 * (hi - lo) for _ in range(3000)]
        for s in range(len(p)):
            a, b = p[s], p[(s + 1) % len(p)]
            nrm = np.array([b[1] - a[1], a[0] - b[0]]) / np.hypot(*(b - a))  # outward
            for f in rng.random(8):
                for k in (-3.0, -1.01, -0.99, -0.5, 0.0, 0.5, 0.99, 1.01, 3.0, 1e6):
                    pts.append(a + f * (b - a) + k * tol * nrm)
            pts.append(a.copy())
        for x in pts:
            for t in (tol, 0.0):
                want = _side_by_side(p, x, t)
                got = d.locate(x, tol=t)
                assert got[:2] == want[:2] and got[2] == pytest.approx(want[2], rel=1e-15, abs=0), (x.tolist(), t, got, want)


def test_locate_box_regions():
    """domain: the box at its wall sides only; tessellation: the tessellation box, every side."""
    with svph.Domain(dim=2, box=([0, 0], [1, 1]), tessellation_box=([-1, 0], [2, 1]),
                     boundary=["periodic", ("wall", "open")]) as d:
        assert d.boundaries == [("periodic", "periodic"), ("wall", "open")]
        assert d.locate([1.5, 0.5]) == (True, -1, 0.0)  # periodic x: not confined
        assert d.locate([0.5, 1.5])[0]  # open hi y
        inside, side, dist = d.locate([0.5, -0.25])
        assert not inside and side == 2 and dist == 0.25  # 2 axis + lo
        assert d.locate([1.5, 0.5], "tessellation")[0]
        assert d.locate([2.5, 0.5], "tessellation")[:2] == (False, 1)  # clip side 1: x = 2
        assert d.locate([0.5, 1.5], "tessellation")[:2] == (False, 2)


def test_locate_1d():
    with svph.Domain(dim=1, box=([0.0], [1.0]), tessellation_box=([0.0], [2.0]), boundary=[("wall", "open")]) as d:
        assert d.tolerance == 0.0 and d.clip_polygon.shape == (0, 2)
        assert d.locate([1.5]) == (True, -1, 0.0)
        assert d.locate([-1e-300])[:2] == (False, 0)
        assert d.locate([2.0], "tessellation")[0] and not d.locate([2.0 + 1e-15], "tessellation")[0]


@pytest.mark.parametrize("poly, match", [
    ([[0, 0], [1, 0]], "at least 3 vertices"),
    ([[0, 0], [1, 0], [2, 0]], "zero"),
    ([[0, 0], [1, 0], [1, 1], [0.9, 0.1]], "not strictly convex"),
    ([[0, 0], [1, 0], [1, 0.5], [1, 1], [0, 1]], "not strictly convex at vertex 2"),
])
def test_bad_polygons(poly, match):
    with pytest.raises(svph.Error, match=match):
        svph.Domain(dim=2, polygon=poly)


def test_polygon_needs_2d():
    with pytest.raises(svph.Error, match="needs a 2D domain"):
        svph.Domain(dim=1, polygon=[[0, 0], [1, 0], [0, 1]])


def test_voronoi2d_takes_a_domain():
    hexagon = np.array([[np.cos(a), np.sin(a)] for a in np.linspace(0, 2 * np.pi, 7)[:-1]]) * 0.4 + 0.5
    x = np.random.default_rng(3).random((40, 2)) * 0.4 + 0.3
    with svph.Domain(dim=2, polygon=hexagon) as d:
        v = svph.voronoi2d(x, clip=d)
    w = svph.voronoi2d(x, clip=hexagon)
    assert np.array_equal(v["vertices"], w["vertices"])
    assert v["area"].sum() == pytest.approx(1.5 * np.sqrt(3) * 0.16, rel=1e-12)
    with pytest.raises(svph.Error, match=r"Particle 40 at \(0.5, 0.0\) lies outside the clip polygon, 0.15359 beyond side 4"):
        svph.voronoi2d(np.vstack([x, [[0.5, 0.0]]]), clip=hexagon)


def test_solver_domain_noh_cylindrical():
    """The problem sets the domain in its setup op: the quarter disk as a polygon, walls on the axes."""
    with svph.Solver({"svph_problem_type": "noh", "svph_noh_geometry": "cylindrical", "svph_noh_nr": 5,
                      "svph_noh_arc_sides": 8, "ts_max_steps": 0}) as s:
        d = s.domain()
        assert d.dim == 2 and d.boundaries == [("wall", "open"), ("wall", "open")]
        assert d.polygon.shape == (10, 2) and d.polygon[0].tolist() == [0.0, 0.0]
        x = s.field("x")
        assert all(d.locate(p)[0] and d.locate(p, "tessellation")[0] for p in x)
        assert not d.locate([0.8, 0.8])[0]  # beyond the arc


def test_view_lines(run_svph):
    """SVPHView prints the domain through SVPHDomainView: the axis lines, and the polygon's."""
    r = run_svph(None, "-svph_problem_type", "noh", "-svph_noh_geometry", "cylindrical", "-svph_noh_nr", 5,
                 "-svph_noh_arc_sides", 4, "-svph_noh_radius", 2, "-ts_max_steps", 0, "-svph_view")
    assert "Domain axis 0: [0., 2.], boundaries wall / open; tessellation box [0., 2.]" in r.stdout, r.stdout
    assert "Domain polygon: 6 vertices, counter-clockwise, in [0., 2.] x [0., 2.]: (0., 0.) (2., 0.)" in r.stdout, r.stdout
