"""The talk's 2D interpolation comparison as tests: SPH vs SVPH vs SVPH with the linear
reproducing-kernel (RK) correction on random points (method.md 4.5, 10.1; Owen, Multimat 2013,
"Interpolation tests"; Spheral's ``testSVPHInterpolation-2d.py``).

Scenes (the ``points`` problem, open sides: cells clipped at the unit square, no ghosts, n_h 2,
cubic B-spline, rho 1, equal masses m = 1/N):

* ``talk400``: the talk's 20 x 20 set, 400 unique random points on the 2^16 x 2^16 grid
  (``quantised``; PETSc's rand48 stream, so not Spheral's exact points);
* ``random1600``: 1600 uniform random points;
* ``jittered1600``: the 40 x 40 cell-centred lattice, each point displaced by 0.3 of the spacing
  times U(-1, 1) per axis.

Estimates at each particle, for f = A + Bx + Cy + Dxy + Ex^2 + Fy^2 with (A..F) =
(1, 0.5, 2, 1.5, 0.25, 1) ("constant" A, "linear" A + Bx + Cy, "quadratic" the full form):

* SPH: sum_j (m_j/rho_j) f_j [W(x_ij, h_i) + W(x_ij, h_j)]/2, self included, in numpy
  (``interp_talk.sph_estimate``, tests/bench/interp_talk.py: the figure script, so the README table
  and these tests share one estimator);
* SVPH and SVPH+RK: ``Solver.interpolate(f, rk=False/True)`` (src/hydro/interpolate.c), checked
  here against an independent dense numpy transcription of method.md 4.5.

**Smoothing scales.** All three estimates use the solver's h (field ``"h"``): the scalar mesh H of
2D SVPH, h_i = n_h sqrt(V_i) (method.md 2.5), checked in :func:`test_talk_point_set`. The talk's
script iterated the neighbour-based ASPH ideal H (method.md 8.3) instead. For SVPH the difference
is one of degree. For SPH it is not: its weights m_j/rho_j = 1/N ignore the local point density, so
where random points cluster (small cells, so small h_i) the gather kernel W(x_ij, h_i) counts the
clustered neighbours at weight 1/N with the large amplitude W(0)/h_i^2, and the sum exceeds 1
several times (the self term (1/N) W(0)/h_i^2 alone reaches 0.9 on the talk's set, 4.6 on 1600).
With the mesh h, SPH's error is therefore O(1), and its *largest* error on random points is an
over-estimate at a cluster of small cells, possibly far from the boundary
(:func:`test_sph_largest_overestimate_at_small_cell`),
while the boundary (kernel truncation) shows up as the largest *under*-estimate
(:func:`test_sph_constant_boundary`). Only on the jittered lattice, where the cells are nearly
uniform, is the largest |error| a boundary error, as in the talk.
"""
import pathlib
import sys

import numpy as np
import pytest

import svph

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "bench"))
import interp_talk as it  # noqa: E402

A, B, C, D, E, F = it.COEF
SCENES = {
    "talk400": it.scene_options(400, "quantised"),
    "random1600": it.scene_options(1600, "random"),
    "jittered1600": it.scene_options(1600, "jittered", svph_points_jitter=0.3),
}


class Scene:
    """A set-up solver with its particle fields, the boundary distances and the estimates (cached)."""

    def __init__(self, name, solver):
        self.name, self.solver = name, solver
        self.x, self.h, self.m, self.rho, self.vol = (solver.field(k) for k in ("x", "h", "m", "rho", "vol"))
        self.n = len(self.h)
        self.dist = it.boundary_distance(self.x)
        self.near = self.dist < it.CUBIC_KAPPA * self.h  # the particle's own support reaches the boundary
        self._est = {}

    def est(self, field):
        if field not in self._est:
            self._est[field] = it.estimates(self.solver, field)
        return self._est[field]

    def err(self, field, method):
        e = self.est(field)
        return e["fhat"][method] - e["f"]


@pytest.fixture(scope="module", params=list(SCENES))
def scene(request):
    with svph.Solver(SCENES[request.param]) as solver:
        yield Scene(request.param, solver)


@pytest.fixture(scope="module")
def talk():
    with svph.Solver(SCENES["talk400"]) as solver:
        yield Scene("talk400", solver)


# --------------------------------------------------------------------------- the set-up
def test_talk_point_set(talk):
    """The talk's set: 400 distinct points on the 2^16 grid of the unit square, m = 1/400, rho 1,
    cells tiling the square, and the scalar mesh h = n_h sqrt(V) that all three estimates use."""
    s = talk
    assert s.solver.dim == 2 and s.n == 400
    assert len(np.unique(s.x, axis=0)) == 400
    assert np.all((s.x > 0) & (s.x < 1))
    k = s.x * 2.0 ** 16 - 0.5
    np.testing.assert_allclose(k, np.round(k), rtol=0, atol=1e-8)
    np.testing.assert_array_equal(s.m, 1.0 / 400)
    np.testing.assert_array_equal(s.rho, 1.0)
    assert abs(s.vol.sum() - 1.0) < 1e-12
    vol, _ = s.solver.cell_geometry()
    np.testing.assert_array_equal(vol, s.vol)
    np.testing.assert_allclose(s.h, 2.0 * np.sqrt(s.vol), rtol=1e-14)
    assert s.h.max() / s.h.min() > 3, "random points: the mesh h varies strongly"
    # the polygons the figure draws are the cells whose volumes enter SVPH
    verts, cells = s.solver.cell_polygons()
    assert len(cells) == 400
    for i, c in enumerate(cells):
        p = verts[c]
        area = 0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
        assert abs(area - s.vol[i]) < 1e-12, i


def test_kernel_profile_matches_c():
    """The numpy cubic profile of the SPH estimator is the C kernel's (value and slope)."""
    q = np.linspace(0.0, 2.5, 251)
    with svph.kernel("cubic") as k:
        assert k.kappa == it.CUBIC_KAPPA
        W, dW = k.evaluate(2, q)
    w, dw = it.cubic_profile(q)
    np.testing.assert_allclose(w, W, rtol=0, atol=1e-15)
    np.testing.assert_allclose(dw, dW, rtol=0, atol=1e-15)
    assert np.all(w[q >= 2.0] == 0.0)


def test_kernel_normalised(talk):
    """W(r, h) = w(r/h)/h^2 integrates to 1 over the plane for the scene's smallest, median and
    largest h (midpoint rule on a Cartesian grid of spacing h/40)."""
    for h in (talk.h.min(), np.median(talk.h), talk.h.max()):
        d = h / 40
        g = (np.arange(-160, 160) + 0.5) * d
        X, Y = np.meshgrid(g, g)
        total = it.cubic_profile(np.hypot(X, Y) / h)[0].sum() / h ** 2 * d * d
        assert abs(total - 1.0) < 1e-5, (h, total)


def test_sph_estimator_matches_direct_sum(talk):
    """The bucketed SPH estimator equals the dense O(N^2) gather-scatter sum."""
    s = talk
    f, _ = it.field_values("quadratic", s.x)
    r = np.linalg.norm(s.x[:, None, :] - s.x[None, :, :], axis=-1)
    Wi = it.cubic_profile(r / s.h[:, None])[0] / s.h[:, None] ** 2
    Wj = it.cubic_profile(r / s.h[None, :])[0] / s.h[None, :] ** 2
    dense = (0.5 * (Wi + Wj) * (s.m / s.rho * f)[None, :]).sum(axis=1)
    np.testing.assert_allclose(it.sph_estimate(s.x, s.h, s.m, s.rho, f), dense, rtol=1e-13, atol=0)


def test_sph_ideal_h_on_lattice():
    """The figure script's ``--sph-ideal-h`` diagnostic (method.md 8.3): on the 20 x 20 lattice the
    iterated ideal h is n_h times the spacing in the interior, from any start, and larger at the
    boundary (fewer neighbours)."""
    with svph.Solver(it.scene_options(400, "lattice")) as solver:
        x = solver.field("x")
        interior = it.boundary_distance(x) > it.CUBIC_KAPPA * 0.1
        for h0 in (solver.field("h"), np.full(400, 0.05)):
            h, iterations = it.sph_ideal_h(x, h0, 2.0)
            assert iterations < 100
            np.testing.assert_allclose(h[interior], 2.0 / 20, rtol=1e-5)
            assert h[~interior].max() > 1.5 * 0.1


# --------------------------------------------------------------------------- SVPH vs method.md 4.5
def svph_reference(x, h, V, rk):
    """Dense numpy transcription of method.md 4.5 (scatter kernels W_j(x_i) = w(|x_i - x_j|/h_j)/h_j^2):
    returns (w, g, den) with f_hat = (w @ f)/den and grad = sum_j g_ij (f_j - f_i) / den."""
    n = len(x)
    d = x[:, None, :] - x[None, :, :]  # r_ij = x_i - x_j
    r = np.linalg.norm(d, axis=-1)
    w, dw = it.cubic_profile(r / h[None, :])
    W = w / h[None, :] ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
        gW = (dw / h[None, :] ** 3 / r)[..., None] * d
    off = ~np.eye(n, dtype=bool)
    gW[~off] = 0.0
    psi = V[None, :] * W * off  # V_j W_j(x_i), j != i
    gpsi = V[None, :, None] * gW
    self_ = V * it.cubic_profile(0.0)[0] / h ** 2  # V_i det(H_i) W(0)
    Bv, dB = np.zeros((n, 2)), np.zeros((n, 2, 2))
    if rk:
        I2 = np.eye(2)
        m1 = np.einsum("ij,ija->ia", psi, d)
        m2 = np.einsum("ij,ija,ijb->iab", psi, d, d)
        dm1 = np.einsum("ij,ac->iac", psi, I2) + np.einsum("ija,ijc->iac", d, gpsi) + self_[:, None, None] * I2
        dm2 = (np.einsum("ij,ac,ijb->iabc", psi, I2, d) + np.einsum("ij,bc,ija->iabc", psi, I2, d)
               + np.einsum("ijc,ija,ijb->iabc", gpsi, d, d))
        m2inv = np.linalg.inv(m2)
        Bv = -np.einsum("iab,ib->ia", m2inv, m1)
        dB = -np.einsum("iab,ibc->iac", m2inv, dm1 + np.einsum("ibec,ie->ibc", dm2, Bv))
    c1 = 1.0 + np.einsum("ia,ija->ij", Bv, d)
    wmat = psi * c1 + np.diag(self_)
    g = c1[..., None] * gpsi + (Bv[:, None, :] + np.einsum("ija,iac->ijc", d, dB)) * psi[..., None]
    return wmat, g, wmat.sum(axis=1)


@pytest.mark.parametrize("rk", [False, True], ids=["svph", "rk"])
def test_svph_matches_reference(talk, rk):
    """Solver.interpolate is method.md 4.5 (interpolant and gradient) to round-off, every field."""
    s = talk
    wmat, g, den = svph_reference(s.x, s.h, s.vol, rk)
    fields = {name: it.field_values(name, s.x)[0] for name in it.FIELDS}
    fields["cubic"] = fields["quadratic"] + s.x[:, 0] ** 3 - 2 * s.x[:, 1] ** 3
    for field, f in fields.items():
        fhat, grad = s.solver.interpolate(f, rk=rk)
        ref = wmat @ f / den
        gref = np.einsum("ijc,ij->ic", g, f[None, :] - f[:, None]) / den[:, None]
        np.testing.assert_allclose(fhat, ref, rtol=0, atol=1e-13 * np.abs(f).max(), err_msg=field)
        np.testing.assert_allclose(grad, gref, rtol=0, atol=1e-12 * max(1.0, np.abs(gref).max()), err_msg=field)


# --------------------------------------------------------------------------- the talk's claims
def test_constant(scene):
    """Constant field: SVPH and SVPH+RK exact to round-off, gradients ~0; SPH is not."""
    s = scene
    for method in ("SVPH", "SVPH+RK"):
        assert np.abs(s.err("constant", method)).max() <= 1e-13, method
        assert np.abs(s.est("constant")["ghat"][method]).max() <= 1e-11, method
    assert np.abs(s.err("constant", "SPH")).max() > 1e-2


def test_sph_constant_boundary(scene):
    """SPH's kernel truncation at the boundary: its largest under-estimate of a constant is within
    2 h (the particle's own support) of the boundary, and on average the boundary band is biased
    low against the interior. On the jittered lattice (nearly uniform cells) the largest |error|
    itself is there, as in the talk."""
    s = scene
    e = s.err("constant", "SPH")
    i = np.argmin(e)
    assert e[i] < -0.1 and s.near[i], (e[i], s.dist[i] / s.h[i])
    assert e[s.near].mean() < e[~s.near].mean() - 0.05
    if s.name == "jittered1600":
        j = np.argmax(np.abs(e))
        assert s.near[j], s.dist[j] / s.h[j]
        assert np.abs(e[s.near]).max() > 2 * np.abs(e[~s.near]).max()


@pytest.mark.parametrize("name", ["talk400", "random1600"])
def test_sph_largest_overestimate_at_small_cell(name):
    """Random points with the mesh h: SPH's largest error is an over-estimate at a cell well below
    the mean volume 1/N, where points cluster: m/rho = 1/N ignores the clustering, and the small
    h_i = n_h sqrt(V_i) there makes the gather kernel count the clustered neighbours at weight
    1/N each with the large amplitude W(0)/h_i^2."""
    with svph.Solver(SCENES[name]) as solver:
        s = Scene(name, solver)
        e = s.err("constant", "SPH")
        j = np.argmax(np.abs(e))
        assert e[j] > 1.0 and s.vol[j] * s.n < 0.5, (e[j], s.vol[j] * s.n)
        assert s.h[j] < 0.5 * np.median(s.h)
        # the gather half (the particle's own small h) drives it: sum_k (m_k/rho_k) W(x_jk, h_j)
        # is larger than the estimate, the scatter half (the neighbours' h_k) smaller
        r = np.linalg.norm(s.x - s.x[j], axis=1)
        gather = np.sum(s.m / s.rho * it.cubic_profile(r / s.h[j])[0]) / s.h[j] ** 2
        scatter = np.sum(s.m / s.rho * it.cubic_profile(r / s.h)[0] / s.h ** 2)
        assert gather > 1.0 + e[j] > scatter > 1.0, (gather, 1 + e[j], scatter)


def test_linear(scene):
    """Linear field: SVPH+RK exact (relative 1e-12) with gradient (B, C); SVPH alone is not, its
    error largest within 2 h of the boundary."""
    s = scene
    est = s.est("linear")
    fmax = np.abs(est["f"]).max()
    assert np.abs(s.err("linear", "SVPH+RK")).max() / fmax <= 1e-12
    np.testing.assert_allclose(est["ghat"]["SVPH+RK"], np.broadcast_to([B, C], (s.n, 2)), rtol=0, atol=1e-10)
    e = np.abs(s.err("linear", "SVPH"))
    assert e.max() > 1e-6
    assert s.near[np.argmax(e)] and e[s.near].max() > 2 * e[~s.near].max()
    assert np.abs(est["ghat"]["SVPH"] - est["grad"]).max() > 1e-6


@pytest.mark.parametrize("field", ["linear", "quadratic"])
def test_ordering(scene, field):
    """The talk's claim: SPH > SVPH > SVPH+RK, in the max and the mean |error|; for the quadratic
    field also the SVPH+RK gradient beats the uncorrected one."""
    s = scene
    err = {m: np.abs(s.err(field, m)) for m in it.METHODS}
    assert err["SPH"].max() > err["SVPH"].max() > err["SVPH+RK"].max()
    assert err["SPH"].mean() > err["SVPH"].mean() > err["SVPH+RK"].mean()
    if field == "quadratic":
        est = s.est(field)
        assert 0 < np.abs(s.err(field, "SVPH+RK")).max()  # not exact: quadratic
        gerr = {m: np.linalg.norm(est["ghat"][m] - est["grad"], axis=1).max() for m in ("SVPH", "SVPH+RK")}
        assert gerr["SVPH"] > gerr["SVPH+RK"] > 0


# --------------------------------------------------------------------------- determinism, the script
@pytest.mark.parametrize("name", ["talk400", "random1600"])
def test_deterministic(name):
    """Two solvers with the same options: bit-identical particles, cells and estimates; another
    seed gives another set."""
    out = []
    for opts in (SCENES[name], SCENES[name], dict(SCENES[name], svph_points_seed=1)):
        with svph.Solver(opts) as solver:
            x, h, vol = solver.field("x"), solver.field("h"), solver.field("vol")
            f = it.field_values("quadratic", x)[0]
            res = [x, h, vol, it.sph_estimate(x, h, solver.field("m"), solver.field("rho"), f)]
            for rk in (False, True):
                res.extend(solver.interpolate(f, rk=rk))
            out.append(res)
    for a, b in zip(out[0], out[1]):
        assert a.tobytes() == b.tobytes()
    assert out[0][0].shape == out[2][0].shape and not np.array_equal(out[0][0], out[2][0])


def test_figure_script(talk, tmp_path):
    """The figure script's table (9 rows, Markdown) and one figure (a small PNG)."""
    rows = it.error_rows(talk.solver)
    table = it.markdown_table(rows, "caption")
    lines = table.splitlines()
    assert len(lines) == 4 + 9 and all(line.count("|") - line.count("\\|") == 6 for line in lines[2:])
    assert [(r["field"], r["method"]) for r in rows] == [(f, m) for f in it.FIELDS for m in it.METHODS]
    quad = {r["method"]: r for r in rows if r["field"] == "quadratic"}
    assert quad["SPH"]["max"] > quad["SVPH"]["max"] > quad["SVPH+RK"]["max"] > 0
    assert quad["SPH"]["grad_max"] is None and quad["SVPH+RK"]["grad_max"] > 0
    path = tmp_path / "interp-quadratic.png"
    it.plot_field(talk.solver, rows, "quadratic", path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size < 200_000
