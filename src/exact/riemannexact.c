/* Exact Riemann solver for the 1D Euler equations of an ideal gas with a single gamma, after
   Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", ch. 4: pressure function
   f(p) = f_L + f_R + (u_R - u_L) (4.5)-(4.8), star velocity (4.9), Newton iteration for p* started
   from the TR/PV/TS guesses (4.46)-(4.49), sampling of the self-similar solution (Sect. 4.4) and
   the vacuum-generating case (Sect. 4.6). */
#include <svph.h> /* PETSC_SUCCESS with PETSc < 3.19 */
#include <svph/private/riemannexact.h>

#define SVPH_RIEMANN_TOL   1.0e-14
#define SVPH_RIEMANN_MAXIT 100

/* e^t - 1 without cancellation for small |t| (Kahan's trick; needed e.g. for gamma close to 1 and weak waves) */
static PetscReal ExpMinusOne(PetscReal t)
{
  PetscReal u;

  if (t < -1.0 || t > 1.0) return PetscExpReal(t) - 1.0;
  u = PetscExpReal(t);
  if (u == 1.0) return t;
  return (u - 1.0) * t / PetscLogReal(u);
}

/* f_K and D_K = p f_K'(p) for one side K (Toro 4.6-4.8), as functions of s = log(p): the iteration works on log(p) so
   that p* below the floating-point range (strong near-vacuum, gamma close to 1) neither underflows nor overflows f'. */
static void PressureFunction(PetscReal g, PetscReal s, PetscReal rhoK, PetscReal PK, PetscReal cK, PetscReal *f, PetscReal *D)
{
  if (!(PK > 0.0) || s > PetscLogReal(PK)) { /* shock: f = sqrt(A p) (1 - q)/sqrt(1 + G q), q = PK/p in [0, 1) */
    const PetscReal G = (g - 1.0) / (g + 1.0), A = 2.0 / ((g + 1.0) * rhoK);
    const PetscReal sqAp = PetscExpReal(0.5 * (PetscLogReal(A) + s));
    const PetscReal omq  = PK > 0.0 ? -ExpMinusOne(PetscLogReal(PK) - s) : 1.0, q = 1.0 - omq;
    const PetscReal w    = 1.0 / PetscSqrtReal(1.0 + G * q);

    *f = sqAp * omq * w;
    *D = sqAp * w * (1.0 - 0.5 * omq * w * w);
  } else { /* rarefaction: f = 2 cK/(g-1) ((p/PK)^z - 1), p f' = cK/g (p/PK)^z */
    const PetscReal t = 0.5 * (g - 1.0) / g * (s - PetscLogReal(PK));

    *f = 2.0 * cK / (g - 1.0) * ExpMinusOne(t);
    *D = cK / g * PetscExpReal(t);
  }
}

/* log of the initial guess for p* (Toro 4.46-4.49): PV guess if P_max/P_min <= 2 and it lies in [P_min, P_max], TR guess
   if it lies below P_min, TS guess otherwise, with fallbacks for cold sides (P = 0). Only called without vacuum. */
static PetscReal InitialGuessLog(const SVPHRiemannExact *rs)
{
  const PetscReal g = rs->gamma, du = rs->vR - rs->vL;
  const PetscReal AL = 2.0 / ((g + 1.0) * rs->rhoL), AR = 2.0 / ((g + 1.0) * rs->rhoR);
  const PetscReal BL = (g - 1.0) / (g + 1.0) * rs->PL, BR = (g - 1.0) / (g + 1.0) * rs->PR;
  const PetscReal pmin = PetscMin(rs->PL, rs->PR), pmax = PetscMax(rs->PL, rs->PR);
  PetscReal       ppv, pcold = 0.0, p0 = 0.0, den, num;
  PetscBool       haveTR = PETSC_FALSE;
  PetscReal       sTR    = 0.0;

  /* primitive-variable (linearised) guess, 4.47 */
  ppv = PetscMax(0.0, 0.5 * (rs->PL + rs->PR) - 0.125 * du * (rs->rhoL + rs->rhoR) * (rs->cL + rs->cR));
  /* two-rarefaction guess, 4.46, in log form, with c_K / P_K^z written as sqrt(g/rho_K) P_K^(1/(2g)) so that P_K = 0 is harmless */
  den = PetscSqrtReal(g / rs->rhoL) * PetscPowReal(rs->PL, 0.5 / g) + PetscSqrtReal(g / rs->rhoR) * PetscPowReal(rs->PR, 0.5 / g);
  num = rs->cL + rs->cR - 0.5 * (g - 1.0) * du;
  if (den > 0.0 && num > 0.0) {
    sTR    = 2.0 * g / (g - 1.0) * PetscLogReal(num / den);
    haveTR = PetscIsInfOrNanReal(sTR) ? PETSC_FALSE : PETSC_TRUE;
  }
  /* exact p* of two shocks running into cold gas (P_L = P_R = 0) */
  if (du < 0.0) pcold = du * du / PetscSqr(PetscSqrtReal(AL) + PetscSqrtReal(AR));

  if (pmin > 0.0 && pmax / pmin <= 2.0 && ppv >= pmin && ppv <= pmax) p0 = ppv;
  else if (ppv < pmin && haveTR) return sTR;
  else { /* two-shock guess, 4.48-4.49 */
    const PetscReal pref = PetscMax(ppv, pcold);
    if (pref > 0.0) {
      const PetscReal gL = PetscSqrtReal(AL / (pref + BL)), gR = PetscSqrtReal(AR / (pref + BR));
      p0 = (gL * rs->PL + gR * rs->PR - du) / (gL + gR);
    }
  }
  if (p0 > 0.0 && !PetscIsInfOrNanReal(p0)) return PetscLogReal(p0);
  if (haveTR) return sTR;
  if (pcold > 0.0 && !PetscIsInfOrNanReal(pcold)) return PetscLogReal(pcold);
  if (ppv > 0.0 && !PetscIsInfOrNanReal(ppv)) return PetscLogReal(ppv);
  if (pmax > 0.0) return PetscLogReal(0.5 * pmax);
  return 0.0;
}

/* Density behind the K wave for s = log(p*) (shock: Rankine-Hugoniot, finite also for PK = 0; rarefaction: isentrope) */
static PetscReal StarDensity(PetscReal g, PetscReal s, PetscReal rhoK, PetscReal PK)
{
  const PetscReal G = (g - 1.0) / (g + 1.0);

  if (!(PK > 0.0) || s > PetscLogReal(PK)) {
    const PetscReal q = PK > 0.0 ? PetscExpReal(PetscLogReal(PK) - s) : 0.0; /* PK/p* */
    return rhoK * (1.0 + G * q) / (G + q);
  }
  return rhoK * PetscExpReal((s - PetscLogReal(PK)) / g);
}

static PetscErrorCode CheckInput(PetscReal value, const char side[], const char what[], const char name[], PetscBool strict)
{
  PetscFunctionBeginUser;
  PetscCheck(!PetscIsInfOrNanReal(value), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Riemann %s %s %s = %.15g must be finite", side, what, name, (double)value);
  if (strict) PetscCheck(value > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Riemann %s %s %s = %.15g must be > 0", side, what, name, (double)value);
  else PetscCheck(value >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Riemann %s %s %s = %.15g must be >= 0", side, what, name, (double)value);
  PetscFunctionReturn(0);
}

/*@
  SVPHRiemannExactSetUp - Solves the Riemann problem for the 1D Euler equations of an ideal gas exactly, i.e. computes
  the star-region state (p*, v*, rho*_L, rho*_R) from the left and right primitive states.

  Not Collective

  Input Parameter:
. rs - the Riemann problem, with `gamma`, `rhoL`, `vL`, `PL`, `rhoR`, `vR`, `PR` set

  Output Parameter:
. rs - with `cL`, `cR`, `pstar`, `vstar`, `rhostarL`, `rhostarR`, `vacuum` and `iterations` filled in

  Level: developer

  Notes:
  Requires `gamma` > 1, densities > 0 and pressures >= 0 (a cold side, P = 0, is allowed), all finite; otherwise
  `PETSC_ERR_ARG_OUTOFRANGE` is raised naming the offending value.

  If 2 (cL + cR)/(gamma - 1) <= vR - vL the solution contains vacuum between two rarefactions: then `vacuum` is
  `PETSC_TRUE`, `pstar` = `rhostarL` = `rhostarR` = 0 and `vstar` is the midpoint of the two vacuum fronts
  vL + 2 cL/(gamma - 1) and vR - 2 cR/(gamma - 1) (for equality, e.g. two cold gases with vL = vR, the vacuum region
  has zero width). Otherwise p* > 0 is the root of f(p) = f_L(p) + f_R(p) + vR - vL, found by Newton's iteration started
  from the TR/PV/TS guess. The iteration is carried out on log(p) with the root kept bracketed, so iterates stay
  positive without any pressure floor or clamping and p* far below the floating-point range (strong near-vacuum,
  gamma close to 1) is handled; `pstar` then underflows to 0 while `vstar` and the star densities remain exact.
  It stops when 2 |p_k - p_(k-1)| / (p_k + p_(k-1)) <= 1e-14 (or when the residual of f is at round-off level);
  `PETSC_ERR_CONV_FAILED` is raised if that does not happen in 100 iterations.

.seealso: `SVPHRiemannExactSample()`, `SVPHRiemannExact`
@*/
PetscErrorCode SVPHRiemannExactSetUp(SVPHRiemannExact *rs)
{
  PetscReal g, du, fvac, s, slo, shi, fL, fR, DL, DR;
  PetscBool converged = PETSC_FALSE;
  PetscInt  it        = 0;

  PetscFunctionBeginUser;
  PetscCheck(rs, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "Riemann problem pointer is NULL");
  g = rs->gamma;
  PetscCheck(!PetscIsInfOrNanReal(g), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Riemann gamma = %.15g must be finite", (double)g);
  PetscCheck(g > 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Riemann gamma = %.15g must be > 1", (double)g);
  PetscCall(CheckInput(rs->rhoL, "left", "density", "rhoL", PETSC_TRUE));
  PetscCall(CheckInput(rs->rhoR, "right", "density", "rhoR", PETSC_TRUE));
  PetscCall(CheckInput(rs->PL, "left", "pressure", "PL", PETSC_FALSE));
  PetscCall(CheckInput(rs->PR, "right", "pressure", "PR", PETSC_FALSE));
  PetscCheck(!PetscIsInfOrNanReal(rs->vL), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Riemann left velocity vL = %.15g must be finite", (double)rs->vL);
  PetscCheck(!PetscIsInfOrNanReal(rs->vR), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Riemann right velocity vR = %.15g must be finite", (double)rs->vR);

  rs->cL = PetscSqrtReal(g * rs->PL / rs->rhoL);
  rs->cR = PetscSqrtReal(g * rs->PR / rs->rhoR);
  du     = rs->vR - rs->vL;

  /* f(0) = du - 2 (cL + cR)/(gamma - 1) >= 0: pressure positivity violated, vacuum is generated */
  fvac = du - 2.0 * (rs->cL + rs->cR) / (g - 1.0);
  if (fvac >= 0.0) {
    rs->vacuum     = PETSC_TRUE;
    rs->pstar      = 0.0;
    rs->rhostarL   = 0.0;
    rs->rhostarR   = 0.0;
    rs->vstar      = 0.5 * ((rs->vL + 2.0 * rs->cL / (g - 1.0)) + (rs->vR - 2.0 * rs->cR / (g - 1.0)));
    rs->iterations = 0;
    PetscFunctionReturn(0);
  }
  rs->vacuum = PETSC_FALSE;

  /* f is increasing (and concave in p) with f(0) < 0, so the root p* > 0 is unique. Iterate on s = log(p), keeping the
     root bracketed in (slo, shi); the step is Toro's Newton step in p, p_new = p (1 - f/(p f')), whenever it is
     positive and inside the bracket, else a Newton step in log(p), else bisection in log(p). */
  s   = InitialGuessLog(rs);
  slo = -PETSC_MAX_REAL;
  shi = PETSC_MAX_REAL;
  while (it < SVPH_RIEMANN_MAXIT) {
    PetscReal f, D, ratio, sn, scale;
    PetscBool ok;

    PressureFunction(g, s, rs->rhoL, rs->PL, rs->cL, &fL, &DL);
    PressureFunction(g, s, rs->rhoR, rs->PR, rs->cR, &fR, &DR);
    f = fL + fR + du;
    D = DL + DR; /* p f'(p) */
    if (f == 0.0) {
      converged = PETSC_TRUE;
      break;
    }
    if (f < 0.0) slo = PetscMax(slo, s);
    else shi = PetscMin(shi, s);
    scale = PetscAbsReal(fL) + PetscAbsReal(fR) + PetscAbsReal(du);
    ratio = f / D;
    ok    = (D > 0.0 && !PetscIsInfOrNanReal(ratio)) ? PETSC_TRUE : PETSC_FALSE;
    it++;
    sn = (ok && ratio < 1.0) ? s + PetscLogReal(1.0 - ratio) : s;
    if (ok && ratio < 1.0 && PetscAbsReal(sn - s) <= SVPH_RIEMANN_TOL) {
      s         = sn;
      converged = PETSC_TRUE;
      break;
    }
    if (!(ok && ratio < 1.0 && sn > slo && sn < shi)) {
      sn = s - ratio;
      if (!(ok && sn > slo && sn < shi)) {
        if (slo > -PETSC_MAX_REAL && shi < PETSC_MAX_REAL) sn = 0.5 * (slo + shi);
        else sn = (f > 0.0) ? s - 10.0 : s + 10.0;
      }
    }
    if (PetscAbsReal(sn - s) <= SVPH_RIEMANN_TOL || PetscAbsReal(f) <= 4.0 * PETSC_MACHINE_EPSILON * scale || (slo > -PETSC_MAX_REAL && shi < PETSC_MAX_REAL && shi - slo <= SVPH_RIEMANN_TOL)) converged = PETSC_TRUE;
    s = sn;
    if (converged) break;
  }
  PetscCheck(converged, PETSC_COMM_SELF, PETSC_ERR_CONV_FAILED,
             "Riemann exact solver: Newton iteration for p* did not converge in %d iterations (last p = %g) for gamma = %.17g, left state (rho, v, P) = (%.17g, %.17g, %.17g), right state (rho, v, P) = (%.17g, %.17g, %.17g)",
             (int)SVPH_RIEMANN_MAXIT, (double)PetscExpReal(s), (double)g, (double)rs->rhoL, (double)rs->vL, (double)rs->PL, (double)rs->rhoR, (double)rs->vR, (double)rs->PR);

  PressureFunction(g, s, rs->rhoL, rs->PL, rs->cL, &fL, &DL);
  PressureFunction(g, s, rs->rhoR, rs->PR, rs->cR, &fR, &DR);
  rs->pstar    = PetscExpReal(s); /* may underflow to 0 in extreme near-vacuum cases; the star densities stay consistent */
  rs->vstar    = 0.5 * (rs->vL + rs->vR) + 0.5 * (fR - fL);
  rs->rhostarL = StarDensity(g, s, rs->rhoL, rs->PL);
  rs->rhostarR = StarDensity(g, s, rs->rhoR, rs->PR);
  PetscCheck(!PetscIsInfOrNanReal(rs->pstar) && !PetscIsInfOrNanReal(rs->vstar) && !PetscIsInfOrNanReal(rs->rhostarL) && !PetscIsInfOrNanReal(rs->rhostarR), PETSC_COMM_SELF, PETSC_ERR_FP,
             "Riemann exact solver: non-finite star state p* = %g, v* = %g, rho*L = %g, rho*R = %g for gamma = %.17g, left state (rho, v, P) = (%.17g, %.17g, %.17g), right state (rho, v, P) = (%.17g, %.17g, %.17g)",
             (double)rs->pstar, (double)rs->vstar, (double)rs->rhostarL, (double)rs->rhostarR, (double)g, (double)rs->rhoL, (double)rs->vL, (double)rs->PL, (double)rs->rhoR, (double)rs->vR, (double)rs->PR);
  rs->iterations = it;
  PetscFunctionReturn(0);
}

/* Sound speed behind a rarefaction; if p* or rho* underflowed use the Riemann invariant value cinv */
static PetscReal StarSoundSpeed(PetscReal g, PetscReal pstar, PetscReal rhostar, PetscReal cinv)
{
  if (pstar > 0.0 && rhostar > 0.0) return PetscSqrtReal(g * pstar / rhostar);
  return PetscMax(cinv, 0.0);
}

/* State inside the left (sign = +1) or right (sign = -1) rarefaction fan; requires cK > 0 */
static void Fan(PetscReal g, PetscReal sign, PetscReal rhoK, PetscReal vK, PetscReal PK, PetscReal cK, PetscReal xi, PetscReal *rho, PetscReal *v, PetscReal *P)
{
  PetscReal c = 2.0 / (g + 1.0) * (cK + sign * 0.5 * (g - 1.0) * (vK - xi));
  PetscReal r;

  c    = PetscMax(c, 0.0); /* round-off only: c is in [0, cK] inside the fan */
  r    = c / cK;
  *v   = 2.0 / (g + 1.0) * (sign * cK + 0.5 * (g - 1.0) * vK + xi);
  *rho = rhoK * PetscPowReal(r, 2.0 / (g - 1.0));
  *P   = PK * PetscPowReal(r, 2.0 * g / (g - 1.0));
}

/*@
  SVPHRiemannExactSample - Evaluates the self-similar exact solution of a Riemann problem set up with
  `SVPHRiemannExactSetUp()` at similarity coordinate xi = (x - x0)/t.

  Not Collective

  Input Parameters:
+ rs - the solved Riemann problem
- xi - the similarity coordinate (x - x0)/t, with t > 0

  Output Parameters:
+ rho - density
. v   - velocity
- P   - pressure

  Level: developer

  Notes:
  A pure function that raises no errors. Left and right waves are shocks when p* > P_K and rarefactions otherwise;
  a point exactly on the contact (xi = v*) gets the left star state. Inside a vacuum region rho = P = 0 and v = xi.

.seealso: `SVPHRiemannExactSetUp()`, `SVPHRiemannExact`
@*/
void SVPHRiemannExactSample(const SVPHRiemannExact *rs, PetscReal xi, PetscReal *rho, PetscReal *v, PetscReal *P)
{
  const PetscReal g = rs->gamma;

  if (rs->vacuum) {
    const PetscReal sL = rs->vL + 2.0 * rs->cL / (g - 1.0), sR = rs->vR - 2.0 * rs->cR / (g - 1.0);

    if (xi <= rs->vL - rs->cL) {
      *rho = rs->rhoL;
      *v   = rs->vL;
      *P   = rs->PL;
    } else if (xi < sL && rs->cL > 0.0) {
      Fan(g, 1.0, rs->rhoL, rs->vL, rs->PL, rs->cL, xi, rho, v, P);
    } else if (xi <= sR) {
      *rho = 0.0;
      *v   = xi;
      *P   = 0.0;
    } else if (xi < rs->vR + rs->cR && rs->cR > 0.0) {
      Fan(g, -1.0, rs->rhoR, rs->vR, rs->PR, rs->cR, xi, rho, v, P);
    } else {
      *rho = rs->rhoR;
      *v   = rs->vR;
      *P   = rs->PR;
    }
    return;
  }

  if (xi <= rs->vstar) { /* left of the contact */
    if (rs->pstar > rs->PL || !(rs->cL > 0.0)) { /* shock (a cold side, P = 0, can only be shocked) */
      const PetscReal S = rs->vL - PetscSqrtReal(((g + 1.0) * rs->pstar + (g - 1.0) * rs->PL) / (2.0 * rs->rhoL));

      if (xi < S) {
        *rho = rs->rhoL;
        *v   = rs->vL;
        *P   = rs->PL;
      } else {
        *rho = rs->rhostarL;
        *v   = rs->vstar;
        *P   = rs->pstar;
      }
    } else {
      const PetscReal head = rs->vL - rs->cL, tail = rs->vstar - StarSoundSpeed(g, rs->pstar, rs->rhostarL, rs->cL + 0.5 * (g - 1.0) * (rs->vL - rs->vstar));

      if (xi <= head) {
        *rho = rs->rhoL;
        *v   = rs->vL;
        *P   = rs->PL;
      } else if (xi >= tail) {
        *rho = rs->rhostarL;
        *v   = rs->vstar;
        *P   = rs->pstar;
      } else Fan(g, 1.0, rs->rhoL, rs->vL, rs->PL, rs->cL, xi, rho, v, P);
    }
  } else { /* right of the contact */
    if (rs->pstar > rs->PR || !(rs->cR > 0.0)) {
      const PetscReal S = rs->vR + PetscSqrtReal(((g + 1.0) * rs->pstar + (g - 1.0) * rs->PR) / (2.0 * rs->rhoR));

      if (xi > S) {
        *rho = rs->rhoR;
        *v   = rs->vR;
        *P   = rs->PR;
      } else {
        *rho = rs->rhostarR;
        *v   = rs->vstar;
        *P   = rs->pstar;
      }
    } else {
      const PetscReal head = rs->vR + rs->cR, tail = rs->vstar + StarSoundSpeed(g, rs->pstar, rs->rhostarR, rs->cR - 0.5 * (g - 1.0) * (rs->vR - rs->vstar));

      if (xi >= head) {
        *rho = rs->rhoR;
        *v   = rs->vR;
        *P   = rs->PR;
      } else if (xi <= tail) {
        *rho = rs->rhostarR;
        *v   = rs->vstar;
        *P   = rs->pstar;
      } else Fan(g, -1.0, rs->rhoR, rs->vR, rs->PR, rs->cR, xi, rho, v, P);
    }
  }
}

/*@C
  SVPHRiemannExactEvaluate - a flat entry point (for ctypes and tests) of the exact Riemann solver: the star state of
  `SVPHRiemannExactSetUp()` and the self-similar solution of `SVPHRiemannExactSample()` at n points

  Not Collective

  Input Parameters:
+ gamma - ratio of specific heats (> 1)
. rhoL, vL, PL - left density (> 0), velocity and pressure (>= 0)
. rhoR, vR, PR - right density (> 0), velocity and pressure (>= 0)
. n - number of sample points (>= 0)
- xi - the similarity coordinates (x - x0)/t of the sample points

  Output Parameters:
+ rho, v, P - the solution at xi[] (may be NULL when n = 0)
- star - p*, u*, rho*_L, rho*_R: the root of f(p) = f_L(p) + f_R(p) + vR - vL (Toro 4.5-4.8), the star velocity
  u* = (vL + vR)/2 + (f_R(p*) - f_L(p*))/2 (4.9), and the densities behind the left and right waves (Rankine-Hugoniot
  behind a shock, the isentrope behind a rarefaction; Toro Sect. 4.4)

  Level: developer

  Notes:
  With vacuum generated between two rarefactions (2 (cL + cR)/(gamma - 1) <= vR - vL, Toro Sect. 4.6), star is
  (0, (sL + sR)/2, 0, 0) with the vacuum fronts sL = vL + 2 cL/(gamma - 1) and sR = vR - 2 cR/(gamma - 1), and the
  samples have rho = P = 0 and v = xi for sL <= xi <= sR. Bad input raises `PETSC_ERR_ARG_OUTOFRANGE` naming the side
  and the value.

.seealso: `SVPHRiemannExactSetUp()`, `SVPHRiemannExactSample()`, `SVPHSedovExactEvaluate()`
@*/
PetscErrorCode SVPHRiemannExactEvaluate(PetscReal gamma, PetscReal rhoL, PetscReal vL, PetscReal PL, PetscReal rhoR, PetscReal vR, PetscReal PR, PetscInt n, const PetscReal xi[], PetscReal rho[], PetscReal v[], PetscReal P[], PetscReal star[4])
{
  SVPHRiemannExact rs = {0};

  PetscFunctionBeginUser;
  PetscCheck(n >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Riemann exact solver: number of sample points %" PetscInt_FMT " must be >= 0", n);
  PetscCheck(star, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "Riemann exact solver: star[4] is NULL");
  PetscCheck(n == 0 || (xi && rho && v && P), PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "Riemann exact solver: xi, rho, v and P must be given for %" PetscInt_FMT " sample points", n);
  rs.gamma = gamma;
  rs.rhoL  = rhoL;
  rs.vL    = vL;
  rs.PL    = PL;
  rs.rhoR  = rhoR;
  rs.vR    = vR;
  rs.PR    = PR;
  PetscCall(SVPHRiemannExactSetUp(&rs));
  for (PetscInt i = 0; i < n; i++) SVPHRiemannExactSample(&rs, xi[i], &rho[i], &v[i], &P[i]);
  star[0] = rs.pstar;
  star[1] = rs.vstar;
  star[2] = rs.rhostarL;
  star[3] = rs.rhostarR;
  PetscFunctionReturn(PETSC_SUCCESS);
}
