"""Unit tests of the interpolation kernels of the registry (``SVPHKernelCreate/Evaluate``).

Every registered kernel is tested automatically (the parametrisation reads ``svph.registered``),
in 1, 2 and 3 dimensions: normalisation, derivative, compact support, continuity and, for the
built-ins, the documented central value ``W(0) = sigma * profile(0)``, the profile itself and its
second moment against exact rational integrals of the profiles of method.md 2.3 written out here.
"""
import math
from fractions import Fraction as F

import numpy as np
import pytest

import svph

KERNELS = svph.registered("kernel")
DIMS = [1, 2, 3]

# The documented central values W(0) = sigma_dim * profile(0) (src/kernel/kernel.c).
W0_DOCUMENTED = {
    "cubic": [2.0 / 3.0, 10.0 / (7.0 * math.pi), 1.0 / math.pi],  # profile(0) = 1
    "quintic": [66.0 / 120.0, 66.0 * 7.0 / (478.0 * math.pi), 66.0 / (120.0 * math.pi)],  # 3^5 - 6 2^5 + 15 = 66
    # support 2 (the cubic's scale convention): Wendland's sigma for support 1 divided by 2^dim
    "wendlandc4": [0.75, 9.0 / (4.0 * math.pi), 495.0 / (256.0 * math.pi)],  # profile(0) = 1
}


@pytest.fixture(scope="module", params=KERNELS)
def kernel(request):
    with svph.kernel(request.param) as k:
        yield k


def _pieces(k):
    """Unit-width pieces [j, j+1) covering the support [0, kappa)."""
    n = int(math.ceil(k.kappa - 1e-12))
    return [(float(j), min(float(j + 1), k.kappa)) for j in range(n)]

def _radial_moment(kernel, dim, power):
    """The integral of |x|^power W(|x|) over R^dim, by Gauss-Legendre of degree 20 on every polynomial piece
    of the C kernel (exact for the piecewise polynomials up to that degree)."""
    t, w = np.polynomial.legendre.leggauss(20)
    measure = {1: lambda q: 2.0 * np.ones_like(q), 2: lambda q: 2.0 * math.pi * q, 3: lambda q: 4.0 * math.pi * q**2}[dim]
    total = 0.0
    for a, b in _pieces(kernel):
        q = 0.5 * (b - a) * t + 0.5 * (a + b)
        W, _ = kernel.evaluate(dim, q)
        total += 0.5 * (b - a) * np.sum(w * measure(q) * q**power * W)
    return total


def test_registry_is_not_empty():
    assert {"cubic", "quintic", "wendlandc4"} <= set(KERNELS)


@pytest.mark.parametrize("dim", DIMS)
def test_normalisation(kernel, dim):
    """The integral of W over R^dim is 1 (Gauss-Legendre of degree 20 on every unit piece)."""
    total = _radial_moment(kernel, dim, 0)
    assert total == pytest.approx(1.0, abs=1e-10), f"{kernel.name} {dim}D: integral of W = {total!r}"


@pytest.mark.parametrize("dim", DIMS)
def test_derivative_matches_finite_differences(kernel, dim):
    """dW/dq agrees with a centred difference of W away from the piece boundaries.

    The tolerance is 1e-6 relative to |dW|, floored at 1e-6 of the largest |dW| of the kernel
    (dW vanishes at q = 0 and at the edge of the support).
    """
    step = 1e-5
    qs = np.concatenate([np.linspace(a + 0.02, b - 0.02, 41) for a, b in _pieces(kernel)])
    W, dW = kernel.evaluate(dim, qs)
    Wp, _ = kernel.evaluate(dim, qs + step)
    Wm, _ = kernel.evaluate(dim, qs - step)
    fd = (Wp - Wm) / (2.0 * step)
    scale = np.max(np.abs(dW))
    assert scale > 0.0
    err = np.abs(dW - fd) / np.maximum(np.abs(dW), scale)
    worst = int(np.argmax(err))
    assert err[worst] < 1e-6, f"{kernel.name} {dim}D: q = {qs[worst]}: dW = {dW[worst]!r}, centred difference {fd[worst]!r}"


@pytest.mark.parametrize("dim", DIMS)
def test_compact_support(kernel, dim):
    """W = dW = 0 for q >= kappa, and W > 0 just inside (q = kappa - 1e-6)."""
    kappa = kernel.kappa
    for q in [kappa, math.nextafter(kappa, math.inf), kappa + 1e-12, kappa + 0.5, 2.0 * kappa, 1e3]:
        W, dW = kernel.evaluate(dim, q)
        assert W == 0.0 and dW == 0.0, f"{kernel.name} {dim}D: W({q!r}) = {W!r}, dW = {dW!r} outside the support"
    W, dW = kernel.evaluate(dim, kappa - 1e-6)
    assert W > 0.0, f"{kernel.name} {dim}D: W(kappa - 1e-6) = {W!r} (dW = {dW!r}) should be > 0"


@pytest.mark.parametrize("dim", DIMS)
def test_positive_and_decreasing_inside(kernel, dim):
    """W > 0 and dW <= 0 on a grid of the support well inside the edge, dW(0) = 0."""
    qs = np.linspace(0.0, kernel.kappa * 0.98, 200)
    W, dW = kernel.evaluate(dim, qs)
    assert np.all(W > 0.0)
    assert np.all(dW <= 1e-14)
    assert kernel.evaluate(dim, 0.0)[1] == pytest.approx(0.0, abs=1e-14)


@pytest.mark.parametrize("dim", DIMS)
def test_continuity_at_piece_boundaries(kernel, dim):
    """W and dW are continuous across the interior piece boundaries q = 1, 2, ..."""
    eps = 1e-9
    for a, _ in _pieces(kernel)[1:]:
        Wl, dWl = kernel.evaluate(dim, a - eps)
        Wr, dWr = kernel.evaluate(dim, a + eps)
        assert Wl == pytest.approx(Wr, abs=1e-7), f"{kernel.name} {dim}D: W jumps at q = {a}"
        assert dWl == pytest.approx(dWr, abs=1e-7), f"{kernel.name} {dim}D: dW jumps at q = {a}"


@pytest.mark.parametrize("dim", DIMS)
def test_central_value(kernel, dim):
    """W(0) is the documented sigma_dim * profile(0) of the built-in kernels."""
    if kernel.name not in W0_DOCUMENTED:
        pytest.skip(f"no documented W(0) for kernel {kernel.name}")
    W, dW = kernel.evaluate(dim, 0.0)
    assert W == pytest.approx(W0_DOCUMENTED[kernel.name][dim - 1], rel=1e-14)
    assert abs(dW) <= 1e-15 * abs(W)  # dW(0) = 0 up to round-off of the factored evaluation


def test_kappa_of_builtins():
    expected = {"cubic": 2.0, "quintic": 3.0, "wendlandc4": 2.0}
    for name, kappa in expected.items():
        with svph.kernel(name) as k:
            assert k.kappa == kappa


def test_unknown_kernel_raises():
    with pytest.raises(svph.Error) as info:
        svph.kernel("no-such-kernel")
    assert info.value.code != 0
    assert "no-such-kernel" in str(info.value)


@pytest.mark.parametrize("args", [(0, 0.5), (4, 0.5), (1, -0.1)])
def test_bad_arguments_raise(args):
    with svph.kernel("cubic") as k:
        with pytest.raises(svph.Error):
            k.evaluate(*args)


# ----------------------------------------------------------------------------------------------------
# The built-in profiles of method.md 2.3 as exact piecewise polynomials in q (Fractions), derived here
# from their textbook forms and independent of src/kernel/kernel.c: per dimension, a list of the
# pieces [lo, hi) with the polynomial's coefficients (ascending powers of q), and sigma as
# (rational r, power of pi k): sigma = r / pi^k.
def _pmul(a, b):
    out = [F(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def _ppow(a, n):
    out = [F(1)]
    for _ in range(n):
        out = _pmul(out, a)
    return out


def _padd(a, b, cb=F(1)):
    n = max(len(a), len(b))
    return [(a[i] if i < len(a) else F(0)) + cb * (b[i] if i < len(b) else F(0)) for i in range(n)]


def _bspline(pieces_of_terms):
    """Sum of c (a - q)^p, as pieces [j, j+1): the terms with a > j are active on piece j."""
    top = max(a for _, a, _ in pieces_of_terms)
    out = []
    for j in range(top):
        poly = [F(0)]
        for c, a, p in pieces_of_terms:
            if a > j:
                poly = _padd(poly, _ppow([F(a), F(-1)], p), F(c))
        out.append((j, j + 1, poly))
    return out


def _wendland(p, lin, quad, support):
    """(1 - s)^p (1 + lin s + quad s^2) with s = q / support, on the single piece [0, support)."""
    s = [F(0), F(1, support)]
    return [(0, support, _pmul(_ppow(_padd([F(1)], s, F(-1)), p), _padd(_padd([F(1)], s, F(lin)), _pmul(s, s), F(quad))))]


_CUBIC = [(0, 1, [F(1), F(0), F(-3, 2), F(3, 4)]), (1, 2, _pmul([F(1, 4)], _ppow([F(2), F(-1)], 3)))]
_QUINTIC = _bspline([(1, 3, 5), (-6, 2, 5), (15, 1, 5)])
SPEC = {
    "cubic": {"sigma": [(F(2, 3), 0), (F(10, 7), 1), (F(1), 1)], "profile": [_CUBIC] * 3},
    "quintic": {"sigma": [(F(1, 120), 0), (F(7, 478), 1), (F(1, 120), 1)], "profile": [_QUINTIC] * 3},
    # Dehnen & Aly (2012) table 1 (support 1: 3/2, 9/pi, 495/(32 pi)) stretched to support 2
    "wendlandc4": {"sigma": [(F(3, 4), 0), (F(9, 4), 1), (F(495, 256), 1)],
                   "profile": [_wendland(5, 5, 8, 2), _wendland(6, 6, F(35, 3), 2), _wendland(6, 6, F(35, 3), 2)]},
}
# The radial measure of R^dim: c q^(dim-1) dq with c = 2, 2 pi, 4 pi (rational part, power of pi).
_MEASURE = {1: (F(2), 0), 2: (F(2), 1), 3: (F(4), 1)}


def _exact_moment(name, dim, m):
    """The integral over R^dim of |x|^m sigma profile(|x|), exactly: (rational, power of pi)."""
    (r, k), (c, kc) = SPEC[name]["sigma"][dim - 1], _MEASURE[dim]
    total = F(0)
    for lo, hi, poly in SPEC[name]["profile"][dim - 1]:
        for i, a in enumerate(poly):  # the integral of a q^(i + m + dim - 1) over [lo, hi)
            e = i + m + dim
            total += a * (F(hi) ** e - F(lo) ** e) / e
    return r * c * total, kc - k


def _spec_profile(name, dim, q):
    for lo, hi, poly in SPEC[name]["profile"][dim - 1]:
        if lo <= q < hi:
            return float(sum(a * F(q) ** i for i, a in enumerate(poly)))
    return 0.0


def test_spec_covers_the_builtins():
    assert set(SPEC) <= set(KERNELS)


@pytest.mark.parametrize("name", sorted(SPEC))
@pytest.mark.parametrize("dim", DIMS)
def test_sigma_table_normalises_the_profiles_exactly(name, dim):
    """sigma of method.md 2.3 times the exact integral of the profile over R^dim is exactly 1 (pi cancels)."""
    value, pi_power = _exact_moment(name, dim, 0)
    assert (value, pi_power) == (F(1), 0), f"{name} {dim}D: sigma * integral = {value} pi^{pi_power}"


@pytest.mark.parametrize("name", sorted(SPEC))
@pytest.mark.parametrize("dim", DIMS)
def test_kernel_is_the_documented_profile(name, dim):
    """The C kernel's W(q) is sigma * profile(q) of method.md 2.3, across and beyond the support."""
    with svph.kernel(name) as k:
        (r, kpi) = SPEC[name]["sigma"][dim - 1]
        sigma = float(r) / math.pi**kpi
        qs = np.linspace(0.0, k.kappa * 1.1, 89)
        W, _ = k.evaluate(dim, qs)
        ref = np.array([sigma * _spec_profile(name, dim, q) for q in qs])
        assert np.allclose(W, ref, rtol=1e-13, atol=1e-15 * sigma), f"{name} {dim}D: max |W - ref| = {np.max(np.abs(W - ref))}"


# The per-axis second moment in 1D in units of h^2, known in closed form: the B-spline of order n
# with unit knots is the n-fold convolution of the unit box (variance 1/12 each): 4/12, 6/12; the
# Wendland C4 of support 1 has 3 * B-integrals = 1/15, times 2^2 at support 2.
SECOND_MOMENT_1D = {"cubic": 1.0 / 3.0, "quintic": 0.5, "wendlandc4": 4.0 / 15.0}


def test_second_moment_1d_closed_forms():
    for name, value in SECOND_MOMENT_1D.items():
        exact, pi_power = _exact_moment(name, 1, 2)
        assert pi_power == 0 and float(exact) == pytest.approx(value, rel=1e-15), (name, exact)


@pytest.mark.parametrize("dim", DIMS)
def test_second_moment(kernel, dim):
    """The integral of |x|^2 det(H) W over R^dim (in units of h^2) by Gauss-Legendre quadrature of the C
    kernel equals the exact moment of the documented profile (built-ins); positive and below kappa^2 for any."""
    total = _radial_moment(kernel, dim, 2)
    assert 0.0 < total < kernel.kappa**2
    if kernel.name in SPEC:
        exact, pi_power = _exact_moment(kernel.name, dim, 2)
        assert total == pytest.approx(float(exact) * math.pi**pi_power, rel=1e-12), f"{kernel.name} {dim}D"
