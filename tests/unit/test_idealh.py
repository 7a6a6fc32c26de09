"""Smoothing scales of method.md 8.3 (neighbour-based ideal H, SPH and ASPH) and 2.5 (the SVPH mesh
ideal H, scalar and tensor), on lattices of the points scene at t = 0 (the Solver's set-up runs the
startup iteration: up to 50 iterations, tolerance 1e-4).

Measured (cubic B-spline, n_h 2, 20 x 20 periodic lattices): uniform lattice h/(n_h dx) = 1 - 1.0e-5
for the SPH and the ASPH ideal H; on the lattice stretched 2:1 in x the ASPH fixed point has the
principal ratio 1.830 (the second-moment shape of 8.3 is not exact: 2.63 for 3:1), along x, with the
geometric mean n_h sqrt(dx dy) to 1e-4; the tensor mesh H is exactly the scalar one on square cells
and has ratio 2 on 2:1 cells."""
import numpy as np
import pytest

import svph

NH = 2.0


def lattice(method, hi=(1.0, 1.0), n=(20, 20), bc="periodic", **extra):
    """H (n, 2, 2), h and x of the lattice scene after set-up."""
    o = {"svph_problem_type": "points", "svph_points_distribution": "lattice", "svph_points_bc": bc,
         "svph_points_nx": n[0], "svph_points_ny": n[1], "svph_points_hi": "%r,%r" % hi, "svph_nperh": NH,
         "svph_kernel_type": "cubic", "ts_max_steps": 0, "svph_method_type": method}
    o.update(extra)
    with svph.Solver(o) as s:
        return s.field("H").reshape(-1, 2, 2), s.field("h"), s.field("x")


def principal(H):
    """Eigenvalues (ascending) and eigenvectors of H^{-1} per particle."""
    return np.linalg.eigh(np.linalg.inv(H))


IDEAL = {"sph": {"svph_sph_hupdate": "idealh"}, "asph": {}}


@pytest.mark.parametrize("method", IDEAL)
def test_uniform_lattice(method):
    """h = n_h dx on the periodic square lattice (measured 1 - 1.0e-5: the table's interpolation),
    isotropic to round-off."""
    H, h, _ = lattice(method, **IDEAL[method])
    lam, _ = principal(H)
    dx = 1.0 / 20
    assert np.abs(lam / (NH * dx) - 1).max() < 1e-4, lam
    assert np.abs(lam[:, 1] / lam[:, 0] - 1).max() < 1e-9
    assert np.abs(h - lam[:, 1]).max() <= 1e-15  # the scalar h is the largest principal scale


@pytest.mark.parametrize("method", IDEAL)
def test_open_edge_grows(method):
    """Control that the ideal H is not the density one (which is n_h dx everywhere): at an open edge
    (no images) the zeroth moment misses neighbours and h grows (measured: corner 1.57 n_h dx for SPH);
    in the interior it is n_h dx. ASPH elongates the corner's shape (measured ratio 1.2)."""
    H, h, x = lattice(method, bc="open", **IDEAL[method])
    lam, _ = principal(H)
    dx = 1.0 / 20
    interior = np.all((x > 0.3) & (x < 0.7), axis=1)
    corner = np.all((x < dx) | (x > 1 - dx), axis=1)
    assert np.abs(lam[interior] / (NH * dx) - 1).max() < 1e-3
    assert np.sqrt(lam[corner, 0] * lam[corner, 1]).min() > 1.3 * NH * dx
    if method == "asph":
        assert (lam[corner, 1] / lam[corner, 0]).min() > 1.1


def test_uniform_density_h_unchanged():
    """The default SPH H update is still h = n_h (m/rho)^{1/nu}: exactly n_h dx on the lattice."""
    H, h, _ = lattice("sph")
    assert np.abs(h / (NH / 20) - 1).max() < 1e-14
    assert np.abs(H[:, 0, 1]).max() == 0.0


@pytest.mark.parametrize("stretch,ratio", [((2.0, 1.0), 0), ((1.0, 2.0), 1)], ids=["x", "y"])
def test_asph_stretched_lattice(stretch, ratio):
    """On a lattice stretched 2:1 (dx = 2 dy, or the transpose) the ASPH H is elongated along the
    stretched axis with the principal ratio 1.830 (measured; the ideal is 2: the bound is 1.3x the
    measured distance from 2, so an improvement passes and an isotropic H fails), and the geometric mean
    of the principal scales is n_h sqrt(dx dy) (measured 0.99985). SPH's ideal H stays isotropic."""
    H, h, _ = lattice("asph", hi=stretch)
    lam, R = principal(H)
    r = lam[:, 1] / lam[:, 0]
    assert np.all(np.abs(r - 2.0) < 1.3 * (2.0 - 1.830)), (r.min(), r.max())
    assert np.abs(np.abs(R[:, ratio, 1]) - 1).max() < 1e-12  # the long axis is the stretched one
    geo = np.sqrt(lam[:, 0] * lam[:, 1]) / (NH * np.sqrt(0.1 * 0.05))
    assert np.abs(geo - 1).max() < 1e-3
    Hs, _, _ = lattice("sph", hi=stretch, svph_sph_hupdate="idealh")
    lam_s, _ = principal(Hs)
    assert np.abs(lam_s[:, 1] / lam_s[:, 0] - 1).max() < 1e-9


def test_asph_hminratio():
    """-svph_hminratio bounds the principal ratio: 0.8 clips the 1.83 of the 2:1 lattice to 1/0.8
    (measured 1.2496 when the startup iteration stops at its tolerance: the blend approaches the
    clipped shape geometrically)."""
    H, _, _ = lattice("asph", hi=(2.0, 1.0), svph_hminratio=0.8)
    lam, _ = principal(H)
    r = lam[:, 1] / lam[:, 0]
    assert r.max() <= 1.25 * (1 + 1e-12) and r.min() > 1.249, (r.min(), r.max())


def test_asph_is_sph_in_1d():
    """In 1D the ASPH update is the SPH one, bit for bit (method.md 8.3)."""
    out = {}
    for m, ex in (("asph", {}), ("sph", {"svph_sph_hupdate": "idealh"})):
        o = {"svph_problem_type": "points", "svph_points_dim": 1, "svph_points_distribution": "jittered",
             "svph_points_jitter": 0.2, "svph_points_bc": "wall", "svph_problem_n": 50, "svph_nperh": NH,
             "ts_max_steps": 0, "svph_method_type": m, **ex}
        with svph.Solver(o) as s:
            out[m] = s.field("h")
    assert np.array_equal(out["asph"], out["sph"])
    assert out["sph"].std() > 1e-3 * out["sph"].mean()  # the jitter makes h vary, so this compares something


@pytest.mark.parametrize("hi,ratio", [((1.0, 1.0), 1.0), ((2.0, 1.0), 2.0)], ids=["square", "2to1"])
def test_svph_tensor_mesh_h(hi, ratio):
    """The tensor mesh H (method.md 2.5: H^{-1} = 2 n_h Psi^{1/2} of the cell's vertices about its
    centroid) is the scalar n_h V^{1/2} on square cells and has ratio 2, along x, on 2:1 cells."""
    Ht, ht, _ = lattice("svph", hi=hi, svph_svph_hupdate="tensor")
    Hs, hs, _ = lattice("svph", hi=hi)
    lam, R = principal(Ht)
    assert np.abs(lam[:, 1] / lam[:, 0] - ratio).max() < 1e-12
    if ratio > 1:
        assert np.abs(np.abs(R[:, 0, 1]) - 1).max() < 1e-12
    assert np.abs(ht - lam[:, 1]).max() < 1e-15
    dx, dy = hi[0] / 20, hi[1] / 20
    assert np.abs(lam[:, 0] / (NH * dy) - 1).max() < 1e-12 and np.abs(lam[:, 1] / (NH * dx) - 1).max() < 1e-12
    if ratio == 1.0:
        assert np.abs(Ht - Hs).max() < 1e-12 * np.abs(Hs).max()


@pytest.mark.parametrize("opt,val,msg", [
    ("svph_sph_hupdate", "foo", "-svph_sph_hupdate"),
    ("svph_svph_hupdate", "foo", "-svph_svph_hupdate"),
    ("svph_hminratio", "1.5", "-svph_hminratio 1.5"),
    ("svph_idealh_max_it", "0", "-svph_idealh_max_it 0"),
    ("svph_idealh_tol", "-1", "-svph_idealh_tol -1"),
])
def test_bad_options(run_svph, opt, val, msg):
    """Bad values are PETSc errors naming the option and the value."""
    method = "svph" if opt == "svph_svph_hupdate" else ("sph" if opt == "svph_sph_hupdate" else "asph")
    r = run_svph(None, "-svph_problem_type", "points", "-ts_max_steps", 0, "-svph_method_type", method,
                 "-" + opt, val, check=False)
    assert r.returncode != 0
    assert msg in r.stderr + r.stdout, r.stderr[-2000:]


@pytest.mark.parametrize("hi,ratio", [((1.0, 1.0, 1.0), 1.0), ((1.0, 1.0, 2.0), 2.0)], ids=["cube", "1to1to2"])
def test_svph_tensor_mesh_h_3d(hi, ratio):
    """The tensor mesh H in 3D: Psi over the polyhedron's vertices, each once (a box cell's eight
    corners give Psi = diag(s_d^2 / 4), H^{-1} = n_h diag(s_d)): the scalar n_h V^{1/3} on cubic cells,
    ratio 2 along z on 1:1:2 cells (6^3 periodic lattice, cell sides 1/6 and hi_z / 6)."""
    n = 6
    o = {"svph_problem_type": "points", "svph_points_dim": 3, "svph_points_distribution": "lattice",
         "svph_points_bc": "periodic", "svph_points_nx": n, "svph_points_ny": n, "svph_points_nz": n,
         "svph_points_hi": "%r,%r,%r" % hi,
         "svph_nperh": NH, "svph_kernel_type": "cubic", "ts_max_steps": 0, "svph_method_type": "svph"}
    out = {}
    for hu in ("tensor", "scalar"):
        with svph.Solver({**o, "svph_svph_hupdate": hu}) as s:
            out[hu] = s.field("H").reshape(-1, 3, 3), s.field("h")
    (Ht, ht), (Hs, hs) = out["tensor"], out["scalar"]
    assert Ht.shape == (n ** 3, 3, 3)
    lam, R = principal(Ht)
    d = np.array(hi) / n
    assert np.abs(lam[:, 2] / lam[:, 0] - ratio).max() < 1e-12
    assert np.abs(lam[:, 0] / (NH * d.min()) - 1).max() < 1e-12 and np.abs(lam[:, 2] / (NH * d.max()) - 1).max() < 1e-12
    assert np.abs(ht - lam[:, 2]).max() < 1e-15  # p->h is the largest principal scale
    if ratio > 1:
        assert np.abs(np.abs(R[:, 2, 2]) - 1).max() < 1e-12  # the long axis is z
    else:
        assert np.abs(Ht - Hs).max() < 1e-12 * np.abs(Hs).max()
