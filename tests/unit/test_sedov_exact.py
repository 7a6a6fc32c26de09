"""The Sedov-Taylor similarity solution (src/exact/sedovexact.c) through its flat C entry point
SVPHSedovExactEvaluate: the energy constant alpha against published values, the strong-shock jump at
r_s, and checks by quadrature and finite differences that do not use the C code's own integrals:
the profile holds the blast energy E and all the swept-up mass, and it satisfies the continuity
equation and the adiabatic (entropy) equation inside the shock."""
import ctypes
import math

import numpy as np
import pytest

import svph

CASES = [(nu, g) for nu in (1, 2, 3) for g in (1.4, 5.0 / 3.0)]
SIGMA = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}  # full space

_f = svph.lib.SVPHSedovExactEvaluate
_pR = ctypes.POINTER(svph.PetscReal)
_f.argtypes = [svph.PetscInt, svph.PetscReal, svph.PetscReal, svph.PetscReal, svph.PetscReal, svph.PetscInt, _pR, _pR, _pR, _pR, _pR, _pR]
_f.restype = ctypes.c_int


def exact(nu, gamma, r, t=1.0, rho0=1.0, E=1.0):
    """(rho, v, P, u) at the radii r, and (alpha, r_s, kinetic fraction, thermal fraction)"""
    r = np.ascontiguousarray(np.atleast_1d(r), dtype=float)
    o = [np.zeros_like(r) for _ in range(4)]
    out = np.zeros(4)
    p = lambda a: a.ctypes.data_as(_pR)  # noqa: E731
    assert _f(nu, gamma, rho0, E, t, r.size, p(r), *map(p, o), p(out)) == 0
    return o, out


def test_alpha_published():
    """alpha (r_s = (E t^2/(alpha rho0))^(1/(nu+2)), E of the full space) for gamma 1.4: 0.851 (spherical)
    and 0.984 (cylindrical) (Sedov; Kamm & Timmes 2007 table); planar 1.077 = 2 x 0.5385, the
    tabulated value being for the energy of one half line. The brief's '1.075' is 2 x 0.5375; the
    independent quadrature below (test_energy_and_mass_integrals) confirms 1.0775."""
    assert exact(3, 1.4, [0.5])[1][0] == pytest.approx(0.851, abs=6e-4)
    assert exact(2, 1.4, [0.5])[1][0] == pytest.approx(0.984, abs=6e-4)
    assert exact(1, 1.4, [0.5])[1][0] == pytest.approx(2 * 0.5385, abs=1.2e-3)
    # gamma 5/3 (measured here, cross-checked by the quadrature test): planar 0.6029, cylindrical 0.5643, spherical 0.4936
    assert exact(2, 5 / 3, [0.5])[1][0] == pytest.approx(0.5643, abs=1e-4)


@pytest.mark.parametrize("nu,gamma", CASES)
def test_jump_and_ambient(nu, gamma):
    """Just inside r_s the strong-shock Rankine-Hugoniot state: rho0 (g+1)/(g-1), v = 2 D/(g+1),
    P = 2 rho0 D^2/(g+1), D = dr_s/dt = 2 r_s/((nu+2) t); outside: rho0 at rest, P = 0."""
    t, rho0, E = 0.7, 1.3, 2.0
    _, out = exact(nu, gamma, [0.1], t, rho0, E)
    alpha, rs = out[0], out[1]
    assert rs == pytest.approx((E * t * t / (alpha * rho0)) ** (1 / (nu + 2)), rel=1e-14)
    (rho, v, P, u), _ = exact(nu, gamma, [rs * (1 - 1e-13), rs * (1 + 1e-9)], t, rho0, E)
    D = 2 * rs / ((nu + 2) * t)
    assert rho[0] == pytest.approx(rho0 * (gamma + 1) / (gamma - 1), rel=1e-9)
    assert v[0] == pytest.approx(2 * D / (gamma + 1), rel=1e-9)
    assert P[0] == pytest.approx(2 * rho0 * D * D / (gamma + 1), rel=1e-9)
    assert u[0] == pytest.approx(P[0] / ((gamma - 1) * rho[0]), rel=1e-12)
    assert (rho[1], v[1], P[1], u[1]) == (rho0, 0.0, 0.0, 0.0)


@pytest.mark.parametrize("nu,gamma", CASES)
def test_energy_and_mass_integrals(nu, gamma):
    """Gauss-Legendre in r (r = r_s tau^4 to smooth the power laws at the centre), independent of
    the C code's quadrature in ln(V - V0): the profile holds E to 1e-6 (so alpha is right), all the
    swept-up mass rho0 |B(r_s)| to 1e-6 (the density profile is right), and the kinetic fraction."""
    E, rho0, t = 1.0, 1.0, 1.0
    x, w = np.polynomial.legendre.leggauss(64)
    edges = np.linspace(0, 1, 65)
    tau = np.concatenate([0.5 * (b - a) * x + 0.5 * (a + b) for a, b in zip(edges[:-1], edges[1:])])
    wt = np.concatenate([0.5 * (b - a) * w for a, b in zip(edges[:-1], edges[1:])])
    (_, out) = exact(nu, gamma, [0.5], t)
    rs = out[1]
    r = rs * tau**4
    dr = rs * 4 * tau**3 * wt
    (rho, v, P, u), _ = exact(nu, gamma, r, t, rho0, E)
    dV = SIGMA[nu] * r ** (nu - 1) * dr
    ekin, eth = np.sum(0.5 * rho * v * v * dV), np.sum(P / (gamma - 1) * dV)
    assert ekin + eth == pytest.approx(E, rel=1e-6)
    assert ekin / (ekin + eth) == pytest.approx(out[2], rel=1e-6)
    assert np.sum(rho * dV) == pytest.approx(rho0 * SIGMA[nu] * rs**nu / nu, rel=1e-6)


@pytest.mark.parametrize("nu,gamma", CASES)
def test_euler_residuals(nu, gamma):
    """Central differences in r and t at r/r_s in [0.3, 0.95]: the continuity equation
    rho_t + r^(1-nu) (r^(nu-1) rho v)_r = 0 and the adiabatic equation (d_t + v d_r)(ln P - gamma ln rho) = 0,
    relative to rho/t and 1/t; a wrong exponent in the profiles gives O(1) residuals."""
    t, eps = 1.0, 1e-5
    _, out = exact(nu, gamma, [0.5], t)
    lam = np.linspace(0.3, 0.95, 14)
    r = lam * out[1]
    f = lambda rr, tt: exact(nu, gamma, rr, tt)[0]  # noqa: E731
    (rho, v, P, _), (rp, vp, Pp, _), (rm, vm, Pm, _) = f(r, t), f(r, t + eps), f(r, t - eps)
    (rR, vR, PR, _), (rL, vL, PL, _) = f(r * (1 + eps), t), f(r * (1 - eps), t)
    dr = 2 * eps * r
    cont = (rp - rm) / (2 * eps) + ((r * (1 + eps)) ** (nu - 1) * rR * vR - (r * (1 - eps)) ** (nu - 1) * rL * vL) / (dr * r ** (nu - 1))
    assert np.max(np.abs(cont) / (rho / t)) < 1e-5
    s = lambda P_, r_: np.log(P_) - gamma * np.log(r_)  # noqa: E731
    ent = (s(Pp, rp) - s(Pm, rm)) / (2 * eps) + v * (s(PR, rR) - s(PL, rL)) / dr
    assert np.max(np.abs(ent)) * t < 1e-5


def test_bad_input():
    """gamma <= 1, the singular gamma = 2, nu outside 1..3 and E <= 0 are errors."""
    r = np.array([0.1])
    o = [np.zeros(1) for _ in range(5)]
    p = lambda a: a.ctypes.data_as(_pR)  # noqa: E731
    for nu, g, E in [(2, 1.0, 1.0), (2, 2.0, 1.0), (4, 1.4, 1.0), (2, 1.4, 0.0)]:
        assert _f(nu, g, 1.0, E, 1.0, 1, p(r), *map(p, o)) != 0
