/* smoothing.c - smoothing-scale updates (method.md 2.4-2.5, 8.3): the neighbour-based ideal H of SPH
   (zeroth moment and the kernel's n_h table) and ASPH (second-moment shape blended with the old one),
   its startup iteration and its place in the step, and the tensor mesh ideal H of SVPH. */
#include <svph/private/smoothingimpl.h>

/* ------------------------------------------------------------------ small symmetric tensors */
/* Cyclic Jacobi rotations; one rotation is the closed form in 2D, a few sweeps converge in 3D. */
void SVPHSymEig(PetscInt dim, const PetscReal A[], PetscReal lam[], PetscReal R[])
{
  PetscReal a[SVPH_MAX_DIM * SVPH_MAX_DIM];

  for (PetscInt k = 0; k < dim * dim; k++) {
    a[k] = A[k];
    R[k] = 0.0;
  }
  for (PetscInt d = 0; d < dim; d++) R[d * dim + d] = 1.0;
  for (PetscInt sweep = 0; sweep < 12 && dim > 1; sweep++) {
    PetscReal off = 0.0, diag = 0.0;
    for (PetscInt p = 0; p < dim; p++)
      for (PetscInt q = 0; q < dim; q++) {
        if (p == q) diag += a[p * dim + p] * a[p * dim + p];
        else off += a[p * dim + q] * a[p * dim + q];
      }
    if (off <= 1e-30 * diag || off == 0.0) break;
    for (PetscInt p = 0; p < dim - 1; p++)
      for (PetscInt q = p + 1; q < dim; q++) {
        const PetscReal apq = a[p * dim + q];
        PetscReal       theta, t, c, s;
        if (apq == 0.0) continue;
        theta = (a[q * dim + q] - a[p * dim + p]) / (2.0 * apq);
        t     = (theta >= 0.0 ? 1.0 : -1.0) / (PetscAbsReal(theta) + PetscSqrtReal(theta * theta + 1.0));
        c     = 1.0 / PetscSqrtReal(t * t + 1.0);
        s     = t * c;
        for (PetscInt k = 0; k < dim; k++) { /* a <- a J (columns p, q) */
          const PetscReal akp = a[k * dim + p], akq = a[k * dim + q];
          a[k * dim + p] = c * akp - s * akq;
          a[k * dim + q] = s * akp + c * akq;
        }
        for (PetscInt k = 0; k < dim; k++) { /* a <- J^T a (rows p, q) */
          const PetscReal apk = a[p * dim + k], aqk = a[q * dim + k];
          a[p * dim + k] = c * apk - s * aqk;
          a[q * dim + k] = s * apk + c * aqk;
        }
        a[p * dim + q] = a[q * dim + p] = 0.0;
        for (PetscInt k = 0; k < dim; k++) { /* R <- R J */
          const PetscReal rkp = R[k * dim + p], rkq = R[k * dim + q];
          R[k * dim + p] = c * rkp - s * rkq;
          R[k * dim + q] = s * rkp + c * rkq;
        }
      }
  }
  for (PetscInt d = 0; d < dim; d++) lam[d] = a[d * dim + d];
}

/* B = R diag(f) R^T */
static void SymCompose(PetscInt dim, const PetscReal R[], const PetscReal f[], PetscReal B[])
{
  for (PetscInt d = 0; d < dim; d++)
    for (PetscInt e = 0; e < dim; e++) {
      PetscReal s = 0.0;
      for (PetscInt k = 0; k < dim; k++) s += R[d * dim + k] * f[k] * R[e * dim + k];
      B[d * dim + e] = s;
    }
}

/* B = A^x for a symmetric positive definite A */
static void SymPow(PetscInt dim, const PetscReal A[], PetscReal x, PetscReal B[])
{
  PetscReal lam[SVPH_MAX_DIM], R[SVPH_MAX_DIM * SVPH_MAX_DIM];
  SVPHSymEig(dim, A, lam, R);
  for (PetscInt d = 0; d < dim; d++) lam[d] = PetscPowReal(PetscMax(lam[d], PETSC_SMALL * PETSC_SMALL), x);
  SymCompose(dim, R, lam, B);
}

static void MatMul(PetscInt dim, const PetscReal A[], const PetscReal B[], PetscReal C[])
{
  for (PetscInt d = 0; d < dim; d++)
    for (PetscInt e = 0; e < dim; e++) {
      PetscReal s = 0.0;
      for (PetscInt k = 0; k < dim; k++) s += A[d * dim + k] * B[k * dim + e];
      C[d * dim + e] = s;
    }
}

/* A <- A / det(A)^{1/nu} */
static void UnitDet(PetscInt dim, PetscReal A[])
{
  const PetscReal det = SVPHDet(dim, A), f = det > 0.0 ? PetscPowReal(det, -1.0 / dim) : 1.0;
  for (PetscInt k = 0; k < dim * dim; k++) A[k] *= f;
}

PetscReal SVPHHFromInverseLimited(PetscInt dim, const PetscReal lam_in[], const PetscReal R[], PetscReal hmin, PetscReal hmax, PetscReal ratio, PetscInt *nclamp, PetscReal H[])
{
  PetscReal lam[SVPH_MAX_DIM], inv[SVPH_MAX_DIM], lmax = 0.0, lo, out = 0.0;
  PetscBool clamped = PETSC_FALSE;

  for (PetscInt d = 0; d < dim; d++) lmax = PetscMax(lmax, lam_in[d]);
  lo = PetscMax(hmin, ratio * PetscMin(hmax, lmax));
  for (PetscInt d = 0; d < dim; d++) {
    lam[d] = lam_in[d];
    if (lam[d] < lo || lam[d] > hmax) {
      lam[d]  = PetscMin(PetscMax(lam[d], lo), hmax);
      clamped = PETSC_TRUE;
    }
    inv[d] = 1.0 / lam[d];
    out    = PetscMax(out, lam[d]);
  }
  if (clamped && nclamp) (*nclamp)++;
  SymCompose(dim, R, inv, H);
  return out;
}

/* ------------------------------------------------------------------ the n_h table (method.md 8.3, step 2) */
static PetscErrorCode TableBuild(SVPH svph, SVPHIdealH ih)
{
  const PetscInt  dim = svph->dim, nt = 200;
  const PetscReal kap = svph->kernel->kappa, n0 = svph->nperh / 5.0, n1 = 5.0 * svph->nperh;
  PetscBool       same;

  PetscFunctionBeginUser;
  PetscCall(PetscStrcmp(ih->tkernel, svph->kernel->type, &same));
  if (ih->tn && same && ih->tdim == dim && ih->tnperh == svph->nperh) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscFree2(ih->tn, ih->tpsi));
  PetscCall(PetscMalloc2(nt, &ih->tn, nt, &ih->tpsi));
  for (PetscInt t = 0; t < nt; t++) {
    const PetscReal n = n0 * PetscPowReal(n1 / n0, (PetscReal)t / (nt - 1));
    const PetscInt  K = (PetscInt)PetscFloorReal(kap * n);
    PetscInt        k[SVPH_MAX_DIM] = {0, 0, 0};
    PetscReal       sum = 0.0;
    /* every lattice point k/n with |k| < kappa n, k != 0 (dimension as data: an odometer over [-K, K]^dim) */
    for (PetscInt d = 0; d < dim; d++) k[d] = -K;
    for (;;) {
      PetscReal q2 = 0.0, W, dW;
      PetscInt  d;
      for (d = 0; d < dim; d++) q2 += (PetscReal)(k[d] * k[d]);
      if (q2 > 0.0) {
        const PetscReal q = PetscSqrtReal(q2) / n;
        if (q < kap) {
          SVPHKernelEval(svph->kernel, dim, q, &W, &dW);
          sum += PetscAbsReal(dW);
        }
      }
      for (d = 0; d < dim; d++) {
        if (++k[d] <= K) break;
        k[d] = -K;
      }
      if (d == dim) break;
    }
    ih->tn[t]   = n;
    ih->tpsi[t] = dim == 1 ? sum : PetscPowReal(sum, 1.0 / dim);
    if (t > 0) ih->tpsi[t] = PetscMax(ih->tpsi[t], ih->tpsi[t - 1]); /* monotone for the inverse lookup */
  }
  ih->nt     = nt;
  ih->tdim   = dim;
  ih->tnperh = svph->nperh;
  PetscCall(PetscStrncpy(ih->tkernel, svph->kernel->type, sizeof(ih->tkernel)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHIdealHLookup - the effective n of a zeroth moment psi: the inverse of the kernel's lattice curve
   psi(n) (method.md 8.3 step 2), by linear interpolation on the monotone table; clamped to the table's
   range [n_h/5, 5 n_h], which covers the clamp s = n_h/n in [0.25, 4] of step 3

   Level: developer
@*/
PetscErrorCode SVPHIdealHLookup(SVPH svph, SVPHIdealH ih, PetscReal psi, PetscReal *n)
{
  PetscInt lo = 0, hi;

  PetscFunctionBeginUser;
  PetscCall(TableBuild(svph, ih));
  hi = ih->nt - 1;
  if (psi <= ih->tpsi[0]) *n = ih->tn[0];
  else if (psi >= ih->tpsi[hi]) *n = ih->tn[hi];
  else {
    while (hi - lo > 1) { /* tpsi[lo] < psi <= tpsi[hi] */
      const PetscInt mid = (lo + hi) / 2;
      if (ih->tpsi[mid] < psi) lo = mid;
      else hi = mid;
    }
    *n = ih->tn[lo] + (ih->tn[hi] - ih->tn[lo]) * (psi - ih->tpsi[lo]) / (ih->tpsi[hi] - ih->tpsi[lo]);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ one ideal-H update (method.md 8.3) */
/* From H0 (per local particle) on the current positions: Hout, and the scalar h (largest eigenvalue
   of Hout^{-1}) in hout. The gather of particle i uses kappa times the largest principal h of H0_i,
   a superset of its support |H0_i x_ij| < kappa. */
static PetscErrorCode IdealHOnce(SVPH svph, SVPHIdealH ih, const PetscReal H0[], PetscReal Hout[], PetscReal hout[])
{
  SVPHParticles   p   = svph->p;
  const PetscInt  dim = svph->dim, dd = dim * dim, nl = p->nlocal, ng = nl + p->nghost;
  const PetscReal kap = svph->kernel->kappa, nh = svph->nperh;
  PetscReal       hmx = 0.0;

  PetscFunctionBeginUser;
  /* scalar h of H0 for the search, and the bins over the current positions (ghosts included) */
  for (PetscInt i = 0; i < nl; i++) {
    PetscReal lam[SVPH_MAX_DIM], R[SVPH_MAX_DIM * SVPH_MAX_DIM], l = 0.0;
    SVPHSymEig(dim, &H0[i * dd], lam, R);
    for (PetscInt d = 0; d < dim; d++) l = PetscMax(l, 1.0 / lam[d]);
    hout[i] = l;
    hmx     = PetscMax(hmx, l);
  }
  for (PetscInt g = nl; g < ng; g++) hmx = PetscMax(hmx, p->h[g]);
  PetscCall(SVPHCellListBuild(&svph->cl, dim, ng, p->x, kap * hmx));
  for (PetscInt i = 0; i < nl; i++) {
    const PetscReal *Hi = &H0[i * dd], deti = SVPHDet(dim, Hi);
    PetscReal        zeroth = 0.0, Psi[SVPH_MAX_DIM * SVPH_MAX_DIM] = {0}, psi, ni, s, a, fac, h0;
    PetscInt         n, *idx;

    PetscCall(SVPHNeighbors(svph, &p->x[i * dim], kap * hout[i], &n, &idx));
    for (PetscInt k = 0; k < n; k++) {
      const PetscInt j = idx[k];
      PetscReal      xij[SVPH_MAX_DIM], eta[SVPH_MAX_DIM], q, W, dW, f;
      if (j == i) continue;
      for (PetscInt d = 0; d < dim; d++) xij[d] = p->x[i * dim + d] - p->x[j * dim + d];
      SVPHMatVec(dim, Hi, xij, eta);
      q = PetscSqrtReal(SVPHDot(dim, eta, eta));
      if (!(q > 0.0) || q >= kap) continue;
      SVPHKernelEval(svph->kernel, dim, q, &W, &dW);
      f = p->mat[j] == p->mat[i] ? 1.0 : 0.2;
      zeroth += f * PetscAbsReal(dW);
      if (ih->tensor && dim > 1) {
        /* |grad W_i|^2 xhat xhat^T / (|x_ij|^{2(nu-1)} det(H_i)^2) = W'^2 |H_i^T eta|^2/q^2 x x^T / |x|^{2 nu} */
        PetscReal Ht[SVPH_MAX_DIM] = {0}, r2 = SVPHDot(dim, xij, xij), g2, w;
        for (PetscInt d = 0; d < dim; d++)
          for (PetscInt e = 0; e < dim; e++) Ht[d] += Hi[e * dim + d] * eta[e];
        g2 = dW * dW * SVPHDot(dim, Ht, Ht) / (q * q);
        w  = f * g2 / PetscPowRealInt(r2, dim);
        for (PetscInt d = 0; d < dim; d++)
          for (PetscInt e = 0; e < dim; e++) Psi[d * dim + e] += w * xij[d] * xij[e];
      }
    }
    psi = dim == 1 ? zeroth : PetscPowReal(zeroth, 1.0 / dim);
    PetscCall(SVPHIdealHLookup(svph, ih, psi, &ni));
    s   = PetscMin(PetscMax(nh / ni, 0.25), 4.0);
    a   = s < 1.0 ? 0.4 * (1.0 + s * s) : 0.4 * (1.0 + 1.0 / (s * s * s));
    fac = 1.0 - a + a * s;
    h0  = dim == 1 ? 1.0 / deti : PetscPowReal(deti, -1.0 / dim);
    if (!ih->tensor || dim == 1) { /* SPH: h_new = clamp(h (1 - a + a s), h_min, h_max), H = I/h_new */
      PetscReal h = h0 * fac;
      if (h < svph->hmin || h > svph->hmax) {
        h = PetscMin(PetscMax(h, svph->hmin), svph->hmax);
        svph->hclamp++;
      }
      for (PetscInt d = 0; d < dd; d++) Hout[i * dd + d] = 0.0;
      for (PetscInt d = 0; d < dim; d++) Hout[i * dd + d * dim + d] = 1.0 / h;
      hout[i] = h;
    } else { /* ASPH */
      PetscReal T0[SVPH_MAX_DIM * SVPH_MAX_DIM], T1[SVPH_MAX_DIM * SVPH_MAX_DIM], T1i[SVPH_MAX_DIM * SVPH_MAX_DIM], K[SVPH_MAX_DIM * SVPH_MAX_DIM];
      PetscReal A[SVPH_MAX_DIM * SVPH_MAX_DIM], B[SVPH_MAX_DIM * SVPH_MAX_DIM], C[SVPH_MAX_DIM * SVPH_MAX_DIM], T[SVPH_MAX_DIM * SVPH_MAX_DIM];
      PetscReal lam[SVPH_MAX_DIM], R[SVPH_MAX_DIM * SVPH_MAX_DIM], KK = 0.0, st, w1, w0, big = 0.0;
      PetscBool pd;
      /* 1. the ideal unit-determinant inverse shape T1 from Psi (identity if Psi is not usable) */
      SVPHSymEig(dim, Psi, lam, R);
      pd = (PetscBool)(2.0 / s - 1.0 > 0.0);
      for (PetscInt d = 0; d < dim; d++) pd = (PetscBool)(pd && lam[d] > 0.0);
      for (PetscInt d = 0; d < dd; d++) T1[d] = (d % (dim + 1) == 0) ? 1.0 : 0.0;
      if (pd) {
        PetscReal det, lmax = 0.0, prod = 1.0;
        for (PetscInt d = 0; d < dd; d++) big = PetscMax(big, PetscAbsReal(Psi[d]));
        for (PetscInt d = 0; d < dim; d++) lam[d] /= big;            /* a. by the largest entry, */
        det = 1.0;
        for (PetscInt d = 0; d < dim; d++) det *= lam[d];
        if (det >= 1e-10) {
          for (PetscInt d = 0; d < dim; d++) lam[d] *= PetscPowReal(det, -1.0 / dim); /* then unit det */
          for (PetscInt d = 0; d < dim; d++) {
            lam[d] = PetscPowReal(lam[d], -1.0 / (2.0 * (dim - 1)));  /* b. inverse-shape eigenvalues */
            lmax   = PetscMax(lmax, lam[d]);
          }
          for (PetscInt d = 0; d < dim; d++) {
            lam[d] = PetscMax(lam[d], svph->hminratio * lmax);       /* c. */
            prod *= lam[d];
          }
          for (PetscInt d = 0; d < dim; d++) lam[d] *= PetscPowReal(prod, -1.0 / dim); /* d. */
          SymCompose(dim, R, lam, T1);                               /* e. kept as the inverse shape */
        }
      }
      /* 3. blend with the old unit-determinant inverse shape T0 */
      PetscCheck(SVPHSmallInverse(dim, Hi, T0), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "Singular H of particle %" PetscInt_FMT, p->id[i]);
      UnitDet(dim, T0);
      PetscCheck(SVPHSmallInverse(dim, T1, T1i), PETSC_COMM_SELF, PETSC_ERR_PLIB, "Singular ideal shape of particle %" PetscInt_FMT, p->id[i]);
      MatMul(dim, T1i, T0, K);
      for (PetscInt d = 0; d < dim; d++) K[d * dim + d] -= 1.0;
      for (PetscInt d = 0; d < dd; d++) KK += K[d] * K[d];
      st = PetscSqrtReal(1.0 - PetscMin(1.0, KK));
      w1 = 0.2 * (1.0 + st);
      w0 = 1.0 - w1;
      SymPow(dim, T1, 0.5 * w1, A);
      SymPow(dim, T0, w0, B);
      MatMul(dim, A, B, C);
      MatMul(dim, C, A, T);
      for (PetscInt d = 0; d < dim; d++) /* symmetrise the round-off */
        for (PetscInt e = d + 1; e < dim; e++) T[d * dim + e] = T[e * dim + d] = 0.5 * (T[d * dim + e] + T[e * dim + d]);
      UnitDet(dim, T);
      /* 2./3d. the ideal determinant: det(H^{-1})^{1/nu} = h (1 - a + a s); 4. eigenvalue limits */
      for (PetscInt d = 0; d < dd; d++) T[d] *= h0 * fac;
      SVPHSymEig(dim, T, lam, R);
      hout[i] = SVPHHFromInverseLimited(dim, lam, R, svph->hmin, svph->hmax, svph->hminratio, &svph->hclamp, &Hout[i * dd]);
    }
  }
  PetscCall(PetscLogFlops(40.0 * nl));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ the smoothing op of SPH (idealh) and ASPH */
static PetscErrorCode Reserve(SVPHIdealH ih, PetscInt n, PetscInt dd)
{
  PetscFunctionBeginUser;
  if (n > ih->nalloc) {
    PetscReal *Hs, *Hn, *rn;
    PetscCall(PetscMalloc3(n * dd, &Hs, n * dd, &Hn, n, &rn));
    if (ih->nalloc) {
      PetscCall(PetscArraycpy(Hs, ih->Hs, ih->nalloc * dd));
      PetscCall(PetscArraycpy(Hn, ih->Hn, ih->nalloc * dd));
      PetscCall(PetscArraycpy(rn, ih->rhon, ih->nalloc));
    }
    PetscCall(PetscFree3(ih->Hs, ih->Hn, ih->rhon));
    ih->Hs     = Hs;
    ih->Hn     = Hn;
    ih->rhon   = rn;
    ih->nalloc = n;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Hn <- ideal H from Hs, iterated its times or until the relative change is below tol */
static PetscErrorCode Commit(SVPH svph, SVPHIdealH ih, PetscInt maxit)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, dd = dim * dim, nl = p->nlocal;
  PetscReal     *Hw  = svph->work; /* n (2 dim + 4) reals >= nl dim^2 for dim <= 3 */

  PetscFunctionBeginUser;
  PetscCheck(svph->work_alloc >= nl * dd, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Scratch too small for the ideal H");
  PetscCall(PetscArraycpy(ih->Hn, ih->Hs, nl * dd));
  ih->its = 0;
  ih->res = 0.0;
  for (PetscInt it = 0; it < maxit; it++) {
    PetscReal res = 0.0;
    PetscCall(IdealHOnce(svph, ih, ih->Hn, Hw, p->h));
    for (PetscInt i = 0; i < nl; i++) {
      PetscReal num = 0.0, den = 0.0;
      for (PetscInt d = 0; d < dd; d++) {
        num += PetscSqr(Hw[i * dd + d] - ih->Hn[i * dd + d]);
        den += PetscSqr(ih->Hn[i * dd + d]);
      }
      res = PetscMax(res, PetscSqrtReal(num / den));
    }
    PetscCall(PetscArraycpy(ih->Hn, Hw, nl * dd));
    if (maxit > 1) { /* every rank iterates as long as the slowest particle anywhere */
      PetscReal g;
      PetscCall(MPIU_Allreduce(&res, &g, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
      res = g;
    }
    ih->its = it + 1;
    ih->res = res;
    if (maxit > 1 && res < ih->tol) break;
  }
  if (maxit > 1) PetscCall(PetscInfo(svph, "Ideal H startup: %" PetscInt_FMT " iterations, residual %g\n", ih->its, (double)ih->res));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHIdealHSmoothing - the smoothing op of SPH with -svph_sph_hupdate idealh and of ASPH (method.md 8.3)

   Notes:
   The state update calls the smoothing op several times per step; this one is idempotent between
   end-of-step updates. It keeps the committed H_n and the densities rho_n it was committed with:
.  startup (first call) - H from the density (h = n_h (m/rho)^{1/nu}), then the ideal H iterated up to
   -svph_idealh_max_it times until max_i |H_new - H_old|_F/|H_old|_F < -svph_idealh_tol
.  end-of-step update (the first call after the method's poststep hook, SVPHIdealHPostStep(), i.e. the
   update on x^{n+1}) - one ideal-H update from H_n (rho/rho_n)^{1/nu}, committed
.  any other state update (t^n, predictor, after the end-of-step density) - H = H_n (rho/rho_n)^{1/nu}:
   with rho advanced by continuity, rho' = -rho tr G, this is the integral of dH/dt = -(H/nu) tr G
   (the predictor increment of 8.3). After the end-of-step density sum, rho_n is re-anchored.
   If the ghost layer is widened after a commit (larger smoothing scales), the commit is recomputed.
   p->h is the largest principal smoothing scale, the largest eigenvalue of H^{-1}: kappa p->h bounds
   the support |H(x - x_j)| < kappa, so every neighbour search stays a superset.

   Level: developer
@*/
PetscErrorCode SVPHIdealHSmoothing(SVPH svph, SVPHIdealH ih)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, dd = dim * dim, nl = p->nlocal;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Smoothing, 0, 0, 0, 0));
  PetscCall(Reserve(ih, nl, dd));
  if (!ih->started || (svph->phase == SVPH_PHASE_SETUP && svph->ghost_reach > ih->reach)) { /* startup (again with a wider ghost layer) */
    for (PetscInt i = 0; i < nl; i++) {
      const PetscReal dx = p->m[i] / p->rho[i];
      PetscReal       h  = svph->nperh * (dim == 1 ? dx : PetscPowReal(dx, 1.0 / dim));
      h = PetscMin(PetscMax(h, svph->hmin), svph->hmax);
      for (PetscInt d = 0; d < dd; d++) ih->Hs[i * dd + d] = 0.0;
      for (PetscInt d = 0; d < dim; d++) ih->Hs[i * dd + d * dim + d] = 1.0 / h;
    }
    PetscCall(Commit(svph, ih, ih->maxit));
    ih->started = PETSC_TRUE;
    ih->reach   = svph->ghost_reach;
    for (PetscInt i = 0; i < nl; i++) ih->rhon[i] = p->rho[i];
  } else if (ih->commit_due) { /* end-of-step update */
    for (PetscInt i = 0; i < nl; i++) {
      const PetscReal f = PetscPowReal(p->rho[i] / ih->rhon[i], 1.0 / dim);
      for (PetscInt d = 0; d < dd; d++) ih->Hs[i * dd + d] = f * ih->Hn[i * dd + d];
    }
    PetscCall(Commit(svph, ih, 1));
    ih->commit_due = PETSC_FALSE;
    ih->reach      = svph->ghost_reach;
    for (PetscInt i = 0; i < nl; i++) ih->rhon[i] = p->rho[i];
  } else if (svph->ghost_reach > ih->reach) { /* same commit with the widened ghost layer (a narrowed one holds every support: SVPHStateUpdate()) */
    PetscCall(Commit(svph, ih, 1));
    ih->reach = svph->ghost_reach;
  } else if (ih->final) {
    for (PetscInt i = 0; i < nl; i++) ih->rhon[i] = p->rho[i];
  }
  ih->final = PETSC_FALSE;
  for (PetscInt i = 0; i < nl; i++) {
    const PetscReal f = PetscPowReal(p->rho[i] / ih->rhon[i], 1.0 / dim);
    PetscReal       lam[SVPH_MAX_DIM], R[SVPH_MAX_DIM * SVPH_MAX_DIM], Hinv[SVPH_MAX_DIM * SVPH_MAX_DIM];
    for (PetscInt d = 0; d < dd; d++) p->H[i * dd + d] = f * ih->Hn[i * dd + d];
    PetscCheck(SVPHSmallInverse(dim, &p->H[i * dd], Hinv), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "Singular H of particle %" PetscInt_FMT, p->id[i]);
    SVPHSymEig(dim, Hinv, lam, R);
    p->h[i] = 0.0;
    for (PetscInt d = 0; d < dim; d++) p->h[i] = PetscMax(p->h[i], lam[d]);
  }
  PetscCall(PetscLogEventEnd(SVPH_Smoothing, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHIdealHCreate(PetscBool tensor, SVPHIdealH *ih)
{
  PetscFunctionBeginUser;
  PetscCall(PetscNew(ih));
  (*ih)->tensor = tensor;
  (*ih)->maxit  = 50;
  (*ih)->tol    = 1e-4;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The method's poststep hook: the step is accepted and the next state update is on x^{n+1}, where the
   ideal H commits (method.md 8.3: one update per step). */
PetscErrorCode SVPHIdealHPostStep(SVPHIdealH ih)
{
  PetscFunctionBeginUser;
  ih->commit_due = PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHIdealHHistory - the committed ideal-H state of the local particles, which persists from one step
   to the next (H_s, H_n and rho_n of method.md 8.3: 2 dim^2 + 1 reals per particle), packed into or
   unpacked from buf[i stride + ...] when particles move between ranks or a run restarts from a checkpoint;
   with buf NULL only *nper is set

   Level: developer
@*/
PetscErrorCode SVPHIdealHHistory(SVPH svph, SVPHIdealH ih, PetscBool pack, PetscInt stride, PetscReal buf[], PetscInt *nper)
{
  const PetscInt dim = svph->dim, dd = dim * dim;
  PetscInt       nl;

  PetscFunctionBeginUser;
  *nper = 2 * dd + 1;
  if (!buf) PetscFunctionReturn(PETSC_SUCCESS); /* the size is asked before the particles exist */
  nl = svph->p->nlocal;
  PetscCheck(stride >= *nper, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "History stride %" PetscInt_FMT " < %" PetscInt_FMT, stride, *nper);
  if (!pack) PetscCall(Reserve(ih, nl, dd));
  if (!ih->started) PetscFunctionReturn(PETSC_SUCCESS); /* nothing committed yet */
  for (PetscInt i = 0; i < nl; i++) {
    PetscReal *b = &buf[i * stride];
    if (pack) {
      PetscCall(PetscArraycpy(b, &ih->Hs[i * dd], dd));
      PetscCall(PetscArraycpy(b + dd, &ih->Hn[i * dd], dd));
      b[2 * dd] = ih->rhon[i];
    } else {
      PetscCall(PetscArraycpy(&ih->Hs[i * dd], b, dd));
      PetscCall(PetscArraycpy(&ih->Hn[i * dd], b + dd, dd));
      ih->rhon[i] = b[2 * dd];
    }
  }
  /* particles are unpacked between two state updates (a migration after a step, a restart from a
     checkpoint), where the commit is in step with the ghost reach and no end-of-step density waits to be
     re-anchored: a no-op after a migration; after a restart it discards the set-up's own startup state */
  if (!pack) {
    ih->reach = svph->ghost_reach;
    ih->final = PETSC_FALSE;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHIdealHDestroy(SVPHIdealH *ih)
{
  PetscFunctionBeginUser;
  if (!*ih) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscFree2((*ih)->tn, (*ih)->tpsi));
  PetscCall(PetscFree3((*ih)->Hs, (*ih)->Hn, (*ih)->rhon));
  PetscCall(PetscFree(*ih));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHIdealHView(SVPH svph, SVPHIdealH ih, PetscViewer viewer)
{
  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "  ideal H (%s, method.md 8.3): startup %" PetscInt_FMT " of at most %" PetscInt_FMT " iterations (tol %g, residual %g), hminratio %g\n", ih->tensor ? "ASPH tensor" : "SPH isotropic", ih->its, ih->maxit, (double)ih->tol, (double)ih->res, (double)svph->hminratio));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ SVPH tensor mesh H (method.md 2.5) */
/*@C
   SVPHMeshIdealHTensor - the ASPH variant of the mesh ideal H of local cell i (2D and 3D): the vertex
   second moment Psi = (1/N_v) sum_p (x_p - c_i)(x_p - c_i)^T over the cell's N_v distinct vertices (the
   polygon's cycle in 2D, each polyhedron vertex once in 3D: tess.cvoff/cvert) about the cell centroid c_i
   (svph->tess.cen), H^{-1} = 2 n_h Psi^{1/2}, its eigenvalues limited to
   [max(h_min, hminratio min(h_max, lam_max)), h_max]. On a box cell of sides s_d, Psi = diag(s_d^2/4)
   and H^{-1} = n_h diag(s_d): the scalar n_h V^{1/nu} on a square or a cube.

   Output: H (dim x dim) and h, the largest eigenvalue of the limited H^{-1}

   Level: developer
@*/
PetscErrorCode SVPHMeshIdealHTensor(SVPH svph, PetscInt i, PetscReal H[], PetscReal *h)
{
  const SVPHTess *t   = &svph->tess;
  const PetscInt  dim = svph->dim;
  PetscReal       Psi[SVPH_MAX_DIM * SVPH_MAX_DIM] = {0}, lam[SVPH_MAX_DIM], R[SVPH_MAX_DIM * SVPH_MAX_DIM];
  PetscInt        nv;

  PetscFunctionBeginUser;
  PetscCheck(dim >= 2 && t->cvoff, PETSC_COMM_SELF, PETSC_ERR_SUP, "-svph_svph_hupdate tensor: the vertex moment needs the cell vertex lists of a 2D or 3D tessellation (dimension %" PetscInt_FMT ")", dim);
  nv = t->cvoff[i + 1] - t->cvoff[i];
  PetscCheck(nv > dim, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "Cell of particle %" PetscInt_FMT " has %" PetscInt_FMT " vertices (a %" PetscInt_FMT "D cell has at least %" PetscInt_FMT ")", svph->p->id[i], nv, dim, dim + 1);
  for (PetscInt k = t->cvoff[i]; k < t->cvoff[i + 1]; k++) {
    const PetscReal *xv = &t->vx[t->cvert[k] * dim];
    PetscReal        r[SVPH_MAX_DIM] = {0};
    for (PetscInt d = 0; d < dim; d++) r[d] = xv[d] - t->cen[i * dim + d];
    for (PetscInt d = 0; d < dim; d++)
      for (PetscInt e = 0; e < dim; e++) Psi[d * dim + e] += r[d] * r[e] / nv;
  }
  SVPHSymEig(dim, Psi, lam, R);
  for (PetscInt d = 0; d < dim; d++) lam[d] = 2.0 * svph->nperh * PetscSqrtReal(PetscMax(lam[d], 0.0));
  *h = SVPHHFromInverseLimited(dim, lam, R, svph->hmin, svph->hmax, svph->hminratio, &svph->hclamp, H);
  PetscFunctionReturn(PETSC_SUCCESS);
}
