/* sedovexact.c - the Sedov-Taylor similarity solution of a point blast of energy E in a uniform gas
   (rho0, zero pressure, gamma law) in nu = 1, 2, 3 dimensions, from Sedov's closed-form parametric
   solution in the similarity velocity V (Kamm & Timmes 2007, LA-UR-07-2849, eqs. for the "standard"
   case with uniform density, w = 0). The energy constant alpha comes from the energy integral, done
   by Gauss-Legendre quadrature in ln(V - V0), where the integrand is smooth and decays exponentially. */
#include <svph.h>
#include <svph/private/sedovexact.h>

/* Logarithms of Kamm & Timmes' x1..x4 at V = V0 + s (s > 0) */
static void SedovLogX(const SVPHSedovExact *se, PetscReal s, PetscReal lx[4])
{
  const PetscReal V = se->V0 + s;
  lx[0] = PetscLogReal(se->a * V);
  lx[1] = PetscLogReal(se->b * se->c * s); /* b (c V - 1) with c V0 = 1 */
  lx[2] = PetscLogReal(se->d * (1.0 - se->e * V));
  lx[3] = PetscLogReal(se->b * (1.0 - se->c * V / se->gamma));
}

/* ln lambda (lambda = r/r_s), ln f (v/v_s), ln g (rho/rho_s), ln h (P/P_s) and d ln lambda / d ln s */
static void SedovProfile(const SVPHSedovExact *se, PetscReal s, PetscReal *ll, PetscReal *lf, PetscReal *lg, PetscReal *lh, PetscReal *dll)
{
  const PetscReal *al = se->al, j = (PetscReal)se->nu;
  PetscReal        lx[4];

  SedovLogX(se, s, lx);
  *ll = -al[0] * lx[0] - al[2] * lx[1] - al[1] * lx[2];
  if (lf) *lf = lx[0] + *ll;
  if (lg) *lg = al[3] * lx[1] + al[4] * lx[2] + al[5] * lx[3];
  if (lh) *lh = al[0] * j * lx[0] + (al[4] - 2.0 * al[1]) * lx[2] + (1.0 + al[5]) * lx[3];
  if (dll) *dll = -al[0] * se->a * s / PetscExpReal(lx[0]) - al[2] + al[1] * se->d * se->e * s / PetscExpReal(lx[2]);
}

/*@C
   SVPHSedovExactSetUp - computes the constants of the similarity solution and the energy constant alpha

   Not Collective

   Input Parameter:
.  se - nu, gamma, rho0, p0 and E set

   Notes:
   Kamm & Timmes' constants with w = 0 (j = nu): a = (j+2)(gamma+1)/4, b = (gamma+1)/(gamma-1),
   c = (j+2) gamma/2, d = (j+2)(gamma+1)/((j+2)(gamma+1) - 2(2 + j(gamma-1))), e = (2 + j(gamma-1))/2,
   alpha0 = 2/(j+2), alpha2 = -(gamma-1)/(2(gamma-1)+j), alpha1 = (j+2) gamma/(2+j(gamma-1))
   (2(2-gamma)/(gamma (j+2)^2) j - alpha2), alpha3 = j/(2(gamma-1)+j), alpha4 = (j+2) alpha1/(2-gamma),
   alpha5 = -2/(2-gamma). With x1 = a V, x2 = b(c V - 1), x3 = d(1 - e V), x4 = b(1 - c V/gamma), V from
   V0 = 2/((j+2) gamma) (the centre) to V2 = 4/((j+2)(gamma+1)) (the shock):
   lambda = x1^-alpha0 x2^-alpha2 x3^-alpha1, f = x1 lambda, g = x2^alpha3 x3^alpha4 x4^alpha5,
   h = x1^(j alpha0) x3^(alpha4 - 2 alpha1) x4^(1 + alpha5); rho = b rho0 g, v = (2/(gamma+1)) Ds f,
   P = (2/(gamma+1)) rho0 Ds^2 h with Ds = dr_s/dt = 2 r_s/((j+2) t).
   The energy E = sigma_j int (rho v^2/2 + P/(gamma-1)) r^(j-1) dr (sigma = 2, 2 pi, 4 pi: the full
   space) gives alpha = sigma_j 8/((j+2)^2 (gamma^2-1)) int_0^1 (g f^2 + h) lambda^(j-1) dlambda.
   gamma = 2 (and gamma = 7 in 3D) are singular cases of these formulas and are rejected; so is any
   gamma for which the parametrisation is not monotone.

   Level: developer

.seealso: SVPHSedovExactSample()
@*/
PetscErrorCode SVPHSedovExactSetUp(SVPHSedovExact *se)
{
  const PetscReal g = se->gamma;
  PetscReal       j, *al = se->al, s2, u2, L, Iq[2] = {0.0, 0.0};
  const PetscInt  npanel = 400;
  /* 8-point Gauss-Legendre on [-1, 1] */
  const PetscReal xg[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498, 0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  const PetscReal wg[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620, 0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

  PetscFunctionBeginUser;
  PetscCheck(se->nu >= 1 && se->nu <= 3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Sedov: dimension nu = %" PetscInt_FMT " must be 1, 2 or 3", se->nu);
  PetscCheck(g > 1.0 && PetscIsNormalReal(g), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Sedov: gamma %g must be > 1", (double)g);
  PetscCheck(PetscAbsReal(g - 2.0) > 1e-6, PETSC_COMM_SELF, PETSC_ERR_SUP, "Sedov: gamma %g is (near) the singular case gamma = 2 of the parametric solution, not implemented", (double)g);
  PetscCheck(se->nu != 3 || PetscAbsReal(g - 7.0) > 1e-6, PETSC_COMM_SELF, PETSC_ERR_SUP, "Sedov: gamma %g is (near) the singular case gamma = 7 of the spherical solution, not implemented", (double)g);
  PetscCheck(se->rho0 > 0.0 && se->E > 0.0 && se->p0 >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Sedov: rho0 %g and E %g must be > 0, p0 %g >= 0", (double)se->rho0, (double)se->E, (double)se->p0);
  j      = (PetscReal)se->nu;
  se->a  = (j + 2.0) * (g + 1.0) / 4.0;
  se->b  = (g + 1.0) / (g - 1.0);
  se->c  = (j + 2.0) * g / 2.0;
  se->d  = (j + 2.0) * (g + 1.0) / ((j + 2.0) * (g + 1.0) - 2.0 * (2.0 + j * (g - 1.0)));
  se->e  = (2.0 + j * (g - 1.0)) / 2.0;
  al[0]  = 2.0 / (j + 2.0);
  al[2]  = -(g - 1.0) / (2.0 * (g - 1.0) + j);
  al[1]  = (j + 2.0) * g / (2.0 + j * (g - 1.0)) * (2.0 * j * (2.0 - g) / (g * (j + 2.0) * (j + 2.0)) - al[2]);
  al[3]  = j / (2.0 * (g - 1.0) + j);
  al[4]  = (j + 2.0) * al[1] / (2.0 - g);
  al[5]  = -2.0 / (2.0 - g);
  se->V0 = 2.0 / ((j + 2.0) * g);
  se->V2 = 4.0 / ((j + 2.0) * (g + 1.0));
  s2     = se->V2 - se->V0;
  u2     = PetscLogReal(s2);
  /* lambda ~ s^(-alpha2) at the centre: integrate ln s over [u2 - L, u2], L such that lambda^j < 1e-16 */
  L = PetscMin(700.0, 37.0 / (-al[2] * j));
  {
    PetscReal llprev = -PETSC_MAX_REAL;
    for (PetscInt k = 0; k <= 2000; k++) { /* the standard case: x1..x4 > 0 and lambda increasing along the path */
      const PetscReal s = PetscExpReal(u2 - L * (2000 - k) / 2000.0), V = se->V0 + s;
      PetscReal       ll;
      PetscCheck(se->a * V > 0.0 && se->d * (1.0 - se->e * V) > 0.0 && 1.0 - se->c * V / g > 0.0, PETSC_COMM_SELF, PETSC_ERR_SUP, "Sedov: gamma %g, nu %" PetscInt_FMT " is not a standard (regular) case of the parametric solution", (double)g, se->nu);
      SedovProfile(se, s, &ll, NULL, NULL, NULL, NULL);
      PetscCheck(ll > llprev, PETSC_COMM_SELF, PETSC_ERR_SUP, "Sedov: gamma %g, nu %" PetscInt_FMT ": r/r_s is not monotone in V (not a standard case)", (double)g, se->nu);
      llprev = ll;
    }
  }
  for (PetscInt p = 0; p < npanel; p++) {
    const PetscReal ua = u2 - L + L * p / npanel, hw = 0.5 * L / npanel;
    for (PetscInt q = 0; q < 8; q++) {
      const PetscReal u = ua + hw * (1.0 + xg[q]);
      PetscReal       ll, lf, lg, lh, dll, lam;
      SedovProfile(se, PetscExpReal(u), &ll, &lf, &lg, &lh, &dll);
      lam = PetscExpReal(j * ll) * dll * hw * wg[q]; /* lambda^(j-1) dlambda = lambda^j dln(lambda)/du du */
      Iq[0] += PetscExpReal(lg + 2.0 * lf) * lam;
      Iq[1] += PetscExpReal(lh) * lam;
    }
  }
  {
    const PetscReal sigma = se->nu == 1 ? 2.0 : se->nu == 2 ? 2.0 * PETSC_PI : 4.0 * PETSC_PI;
    se->alpha = sigma * 8.0 / ((j + 2.0) * (j + 2.0) * (g * g - 1.0)) * (Iq[0] + Iq[1]);
    se->ekin  = Iq[0] / (Iq[0] + Iq[1]);
    se->eth   = Iq[1] / (Iq[0] + Iq[1]);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* r_s(t) = (E t^2/(alpha rho0))^(1/(nu+2)) */
PetscReal SVPHSedovExactShockRadius(const SVPHSedovExact *se, PetscReal t)
{
  return t > 0.0 ? PetscPowReal(se->E * t * t / (se->alpha * se->rho0), 1.0 / (se->nu + 2.0)) : 0.0;
}

/* The time at which the shock reaches rs */
PetscReal SVPHSedovExactTime(const SVPHSedovExact *se, PetscReal rs)
{
  return PetscSqrtReal(se->alpha * se->rho0 * PetscPowReal(rs, se->nu + 2.0) / se->E);
}

/*@C
   SVPHSedovExactSample - the exact density, radial velocity, pressure and specific energy at radius r
   and time t: the similarity solution inside the shock, the ambient gas (rho0, at rest, p0) outside

   Not Collective

   Notes:
   lambda = r/r_s is inverted for V by bisection in ln(V - V0) (lambda is monotone in V, see
   SVPHSedovExactSetUp()). At r = 0 the density vanishes and u is +infinity.

   Level: developer

.seealso: SVPHSedovExactSetUp()
@*/
PetscErrorCode SVPHSedovExactSample(const SVPHSedovExact *se, PetscReal r, PetscReal t, PetscReal *rho, PetscReal *v, PetscReal *P, PetscReal *u)
{
  const PetscReal g = se->gamma, rs = SVPHSedovExactShockRadius(se, t);
  PetscReal       Ds, lf, lg, lh, ll;

  PetscFunctionBeginUser;
  PetscCheck(r >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Sedov: radius %g must be >= 0", (double)r);
  if (!(r < rs)) {
    *rho = se->rho0;
    *v   = 0.0;
    *P   = se->p0;
    *u   = se->p0 / ((g - 1.0) * se->rho0);
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  Ds = 2.0 * rs / ((se->nu + 2.0) * t);
  if (r == 0.0) { /* the centre, V = V0: x2 = 0 */
    PetscReal lx[4];
    SedovLogX(se, 0.0, lx);
    lh   = se->al[0] * se->nu * lx[0] + (se->al[4] - 2.0 * se->al[1]) * lx[2] + (1.0 + se->al[5]) * lx[3];
    *rho = 0.0;
    *v   = 0.0;
    *P   = 2.0 / (g + 1.0) * se->rho0 * Ds * Ds * PetscExpReal(lh);
    *u   = PETSC_INFINITY;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  {
    const PetscReal target = PetscLogReal(r / rs);
    PetscReal       hi = PetscLogReal(se->V2 - se->V0), lo = hi - 700.0;
    for (PetscInt it = 0; it < 100; it++) {
      const PetscReal mid = 0.5 * (lo + hi);
      SedovProfile(se, PetscExpReal(mid), &ll, NULL, NULL, NULL, NULL);
      if (ll < target) lo = mid;
      else hi = mid;
    }
    SedovProfile(se, PetscExpReal(0.5 * (lo + hi)), &ll, &lf, &lg, &lh, NULL);
  }
  *rho = se->b * se->rho0 * PetscExpReal(lg);
  *v   = 2.0 / (g + 1.0) * Ds * PetscExpReal(lf);
  *P   = 2.0 / (g + 1.0) * se->rho0 * Ds * Ds * PetscExpReal(lh);
  *u   = *P / ((g - 1.0) * *rho);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHSedovExactEvaluate - a flat entry point (for ctypes and tests): the exact solution at n radii

   Not Collective

   Input Parameters:
+  nu, gamma, rho0, E - dimension, ratio of specific heats, ambient density, full-space blast energy
.  t - time
-  n, r - the radii

   Output Parameters:
+  rho, v, P, u - the solution at r[] (ambient pressure 0 outside the shock); any may be NULL when n = 0
-  out - alpha, r_s(t), and the kinetic and thermal fractions of E

   Level: developer
@*/
PetscErrorCode SVPHSedovExactEvaluate(PetscInt nu, PetscReal gamma, PetscReal rho0, PetscReal E, PetscReal t, PetscInt n, const PetscReal r[], PetscReal rho[], PetscReal v[], PetscReal P[], PetscReal u[], PetscReal out[4])
{
  SVPHSedovExact se = {0};

  PetscFunctionBeginUser;
  se.nu    = nu;
  se.gamma = gamma;
  se.rho0  = rho0;
  se.E     = E;
  se.p0    = 0.0;
  PetscCall(SVPHSedovExactSetUp(&se));
  for (PetscInt i = 0; i < n; i++) PetscCall(SVPHSedovExactSample(&se, r[i], t, &rho[i], &v[i], &P[i], &u[i]));
  out[0] = se.alpha;
  out[1] = SVPHSedovExactShockRadius(&se, t);
  out[2] = se.ekin;
  out[3] = se.eth;
  PetscFunctionReturn(PETSC_SUCCESS);
}
