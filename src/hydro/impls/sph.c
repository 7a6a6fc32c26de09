/* sph.c - compatible SPH, the 2013 comparison baseline (method.md 8.1), with the mass factors of the
   general (unequal-mass) form: gather-scatter pairs, pressure + viscous pair force
   F_ij = -m_i m_j [P_i/rho_i^2 gradW_i + P_j/rho_j^2 gradW_j + (Pi_i gradW_i + Pi_j gradW_j)/2],
   summation density (or the talk's Voronoi-summed density, 8.2), h = n_h (m/rho)^{1/nu} or the
   neighbour-based ideal H (8.3); ASPH: the same equations with the tensor ideal H. */
#include <svph/private/smoothingimpl.h>

typedef enum { SVPH_HUPDATE_DENSITY, SVPH_HUPDATE_IDEALH } SVPHSPHHUpdate;
static const char *const SVPHSPHHUpdates[] = {"density", "idealh", "SVPHSPHHUpdate", "SVPH_HUPDATE_", NULL};

typedef struct {
  SVPHSPHHUpdate hupdate; /* sph: density (h = n_h (m/rho)^{1/nu}) or idealh; asph: always the tensor ideal H */
  PetscBool      tensor;  /* asph */
  SVPHIdealH     ih;
} Method_SPH;

/* particles i per batched pair search (one log event per batch, as the SVPH face loop) */
#define SPH_PAIR_BATCH 64

/* The pair loop: forces, rates and G of every pair, appended to svph->ia. Called with a literal dim
   (and always inlined) so that the short loops and the kernel evaluations are unrolled; the
   arithmetic is the same. */
#if defined(__GNUC__)
  #define SPH_ALWAYS_INLINE __attribute__((always_inline))
#else
  #define SPH_ALWAYS_INLINE
#endif
static inline SPH_ALWAYS_INLINE PetscErrorCode SPHPairs(const PetscInt dim, SVPH svph, const PetscBool visc, const PetscBool aniso)
{
  SVPHParticles     p  = svph->p;
  const PetscInt    nl = p->nlocal, dd = dim * dim;
  SVPHInteractions *ia = &svph->ia;
  const PetscInt   *order, *boff = NULL, *bidx = NULL;
  PetscReal         bx[SPH_PAIR_BATCH * SVPH_MAX_DIM], br[SPH_PAIR_BATCH];

  PetscFunctionBeginUser;
  /* i along the bin rows: successive searches are near each other and share their candidates */
  PetscCall(SVPHNeighborsLocalOrder(svph, &order));
  for (PetscInt ii = 0; ii < nl; ii++) {
    const PetscInt i = order[ii];
    PetscInt       n;
    const PetscInt *idx;
    if (ii % SPH_PAIR_BATCH == 0) { /* the scatter searches (W_i or W_j can be nonzero) of the next batch of i, one log event */
      const PetscInt nb = PetscMin(SPH_PAIR_BATCH, nl - ii);
      for (PetscInt b = 0; b < nb; b++) {
        for (PetscInt d = 0; d < dim; d++) bx[b * dim + d] = p->x[order[ii + b] * dim + d];
        br[b] = svph->kernel->kappa * p->h[order[ii + b]];
      }
      PetscCall(SVPHNeighborsBatch(svph, nb, bx, br, PETSC_TRUE, &boff, &bidx));
    }
    idx = &bidx[boff[ii % SPH_PAIR_BATCH]];
    n   = boff[ii % SPH_PAIR_BATCH + 1] - boff[ii % SPH_PAIR_BATCH];
    PetscCall(SVPHInteractionsReserve(ia, dim, ia->n + n));
    for (PetscInt k = 0; k < n; k++) {
      const PetscInt j = idx[k], q = SVPHPartner(p, j);
      PetscReal      xij[SVPH_MAX_DIM], vij[SVPH_MAX_DIM], gi[SVPH_MAX_DIM], gj[SVPH_MAX_DIM], Wi, Wj, Pii = 0.0, Pij = 0.0, vgi, vgj;
      if (j < nl && j <= i) continue; /* each local pair once */
      if (j >= nl && q >= 0 && p->id[i] > p->id[q]) continue; /* periodic (or another rank's) pair once, by the smaller id */
      for (PetscInt d = 0; d < dim; d++) {
        xij[d] = p->x[i * dim + d] - p->x[j * dim + d];
        vij[d] = p->v[i * dim + d] - p->v[j * dim + d];
      }
      Wi = SVPHKernelAt(svph->kernel, dim, &p->H[i * dd], xij, gi);
      Wj = SVPHKernelAt(svph->kernel, dim, &p->H[j * dd], xij, gj);
      if (Wi == 0.0 && Wj == 0.0) continue;
      if (visc && SVPHDot(dim, xij, vij) < 0.0) {
        PetscReal hi = p->h[i], hj = p->h[j];
        if (aniso) { /* ASPH: each particle's smoothing scale along the pair, |x_ij| / |H x_ij| */
          PetscReal e[SVPH_MAX_DIM], r = PetscSqrtReal(SVPHDot(dim, xij, xij));
          SVPHMatVec(dim, &p->H[i * dd], xij, e);
          hi = r / PetscSqrtReal(SVPHDot(dim, e, e));
          SVPHMatVec(dim, &p->H[j * dd], xij, e);
          hj = r / PetscSqrtReal(SVPHDot(dim, e, e));
        }
        svph->visc->ops.pair(svph->visc, dim, xij, vij, &p->H[i * dd], &p->H[j * dd], hi, hj, p->cs[i], p->cs[j], p->rho[i], p->rho[j], &Pii, &Pij);
      }
      {
        const PetscReal ai = p->P[i] / (p->rho[i] * p->rho[i]), aj = p->P[j] / (p->rho[j] * p->rho[j]);
        PetscReal      *F  = &ia->F[ia->n * dim];
        for (PetscInt d = 0; d < dim; d++) F[d] = -p->m[i] * p->m[j] * ((ai + 0.5 * Pii) * gi[d] + (aj + 0.5 * Pij) * gj[d]);
        ia->a[ia->n] = i;
        ia->b[ia->n] = j;
        ia->n++;
        vgi = SVPHDot(dim, vij, gi);
        vgj = SVPHDot(dim, vij, gj);
        svph->rhodot[i] += p->m[j] * vgi;
        svph->udot[i] += p->m[j] * (ai + 0.5 * Pii) * vgi;
        svph->qmax[i] = PetscMax(svph->qmax[i], Pii * p->rho[i] * p->rho[i]);
        for (PetscInt d = 0; d < dim; d++)
          for (PetscInt e = 0; e < dim; e++) svph->G[i * dd + d * dim + e] -= p->m[j] / p->rho[i] * vij[d] * gi[e];
        if (q >= 0) {
          svph->rhodot[q] += p->m[i] * vgj;
          svph->udot[q] += p->m[i] * (aj + 0.5 * Pij) * vgj;
          svph->qmax[q] = PetscMax(svph->qmax[q], Pij * p->rho[j] * p->rho[j]);
          for (PetscInt d = 0; d < dim; d++)
            for (PetscInt e = 0; e < dim; e++) svph->G[q * dd + d * dim + e] -= p->m[i] / p->rho[j] * vij[d] * gj[e];
        }
      }
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHMethodRHS_SPH(SVPH svph, PetscReal tau)
{
  SVPHParticles     p   = svph->p;
  const PetscInt    dim = svph->dim, nl = p->nlocal, dd = dim * dim;
  SVPHInteractions *ia  = &svph->ia;
  const PetscBool   visc  = svph->visc->active;
  const PetscBool   aniso = ((Method_SPH *)svph->method->data)->tensor;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Force, 0, 0, 0, 0));
  /* the pair viscosity is timed inside SVPH_Force: an event per pair cost ~20 % of the loop; SVPH_Viscosity
     is logged once (zero length) per evaluation that computes it, so its count still says it ran */
  if (visc) {
    PetscCall(PetscLogEventBegin(SVPH_Viscosity, 0, 0, 0, 0));
    PetscCall(PetscLogEventEnd(SVPH_Viscosity, 0, 0, 0, 0));
  }
  PetscCall(PetscArrayzero(svph->G, nl * dd));
  PetscCall(PetscArrayzero(svph->rhodot, nl));
  PetscCall(PetscArrayzero(svph->udot, nl));
  PetscCall(PetscArrayzero(svph->qmax, nl));
  SVPHReactionsZero(p, dd, svph->G);
  SVPHReactionsZero(p, 1, svph->rhodot);
  SVPHReactionsZero(p, 1, svph->udot);
  SVPHReactionsZero(p, 1, svph->qmax);
  ia->n = 0;
  if (dim == 1) PetscCall(SPHPairs(1, svph, visc, aniso));
  else if (dim == 2) PetscCall(SPHPairs(2, svph, visc, aniso));
  else PetscCall(SPHPairs(3, svph, visc, aniso));
  PetscCall(SVPHGhostsReduce(p, dd, MPI_SUM, svph->G)); /* the partners' halves computed on other ranks */
  PetscCall(SVPHGhostsReduce(p, 1, MPI_SUM, svph->rhodot));
  PetscCall(SVPHGhostsReduce(p, 1, MPI_SUM, svph->udot));
  PetscCall(SVPHGhostsReduce(p, 1, MPI_MAX, svph->qmax));
  PetscCall(SVPHAccelerationsFromInteractions(svph));
  for (PetscInt i = 0; i < nl; i++)
    for (PetscInt d = 0; d < dim; d++) svph->xdot[i * dim + d] = p->v[i * dim + d];
  PetscCall(PetscLogFlops(60.0 * ia->n));
  PetscCall(PetscLogEventEnd(SVPH_Force, 0, 0, 0, 0));
  (void)tau;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* the accepted step: the ideal H commits at the update on x^{n+1} */
static PetscErrorCode SVPHMethodPostStep_SPH(SVPH svph)
{
  Method_SPH *s = (Method_SPH *)svph->method->data;

  PetscFunctionBeginUser;
  if (s->tensor || s->hupdate == SVPH_HUPDATE_IDEALH) PetscCall(SVPHIdealHPostStep(s->ih));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The committed ideal H travels with a particle to another rank; h from the density has no history */
static PetscErrorCode SVPHMethodHistory_SPH(SVPH svph, PetscBool pack, PetscInt stride, PetscReal buf[], PetscInt *nper)
{
  Method_SPH *s = (Method_SPH *)svph->method->data;

  PetscFunctionBeginUser;
  *nper = 0;
  if (s->tensor || s->hupdate == SVPH_HUPDATE_IDEALH) PetscCall(SVPHIdealHHistory(svph, s->ih, pack, stride, buf, nper));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* h = clamp(n_h (m/rho)^{1/nu}, h_min, h_max), or the neighbour-based ideal H (method.md 8.3) */
static PetscErrorCode SVPHMethodSmoothing_SPH(SVPH svph)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim;
  Method_SPH    *s   = (Method_SPH *)svph->method->data;

  PetscFunctionBeginUser;
  if (s->tensor || s->hupdate == SVPH_HUPDATE_IDEALH) {
    PetscCall(SVPHIdealHSmoothing(svph, s->ih));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(PetscLogEventBegin(SVPH_Smoothing, 0, 0, 0, 0));
  for (PetscInt i = 0; i < p->nlocal; i++) {
    const PetscReal dx = p->m[i] / p->rho[i];
    PetscReal       h  = svph->nperh * (dim == 1 ? dx : PetscPowReal(dx, 1.0 / dim));
    if (h < svph->hmin || h > svph->hmax) {
      h = PetscMin(PetscMax(h, svph->hmin), svph->hmax);
      svph->hclamp++;
    }
    p->h[i] = h;
    for (PetscInt d = 0; d < dim * dim; d++) p->H[i * dim * dim + d] = 0.0;
    for (PetscInt d = 0; d < dim; d++) p->H[i * dim * dim + d * dim + d] = 1.0 / h;
  }
  PetscCall(PetscLogEventEnd(SVPH_Smoothing, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* rho_i = sum_j m_j W_i (gather, same material, self included), or the Voronoi sum
   sum m_j W_i / sum V_j W_i (method.md 8.2), or m/V, on the current positions and H */
static PetscErrorCode SumDensity(SVPH svph, SVPHDensityUpdate kind)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, nl = p->nlocal, dd = dim * dim;
  PetscReal     *rho = svph->work;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Density, 0, 0, 0, 0));
  if (kind == SVPH_DENSITY_VORONOICELL) {
    for (PetscInt i = 0; i < nl; i++) p->rho[i] = p->m[i] / p->vol[i];
  } else {
    const PetscBool vor = (PetscBool)(kind == SVPH_DENSITY_VORONOISUM);
    for (PetscInt i = 0; i < nl; i++) {
      PetscInt  n, *idx;
      PetscReal M = 0.0, V = 0.0;
      PetscCall(SVPHNeighbors(svph, &p->x[i * dim], svph->kernel->kappa * p->h[i], &n, &idx));
      for (PetscInt k = 0; k < n; k++) {
        const PetscInt j = idx[k];
        PetscReal      r[SVPH_MAX_DIM], W;
        if (p->mat[j] != p->mat[i]) continue;
        for (PetscInt d = 0; d < dim; d++) r[d] = p->x[i * dim + d] - p->x[j * dim + d];
        W = SVPHKernelAt(svph->kernel, dim, &p->H[i * dd], r, NULL);
        M += p->m[j] * W;
        V += p->vol[j] * W;
      }
      rho[i] = vor ? M / V : M;
    }
    for (PetscInt i = 0; i < nl; i++) p->rho[i] = rho[i];
  }
  ((Method_SPH *)svph->method->data)->ih->final = PETSC_TRUE; /* the ideal H re-anchors its densities */
  PetscCall(PetscLogEventEnd(SVPH_Density, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* the end-of-step density of the sum options (an integrated density is left alone) */
static PetscErrorCode SVPHMethodDensity_SPH(SVPH svph)
{
  PetscFunctionBeginUser;
  if (svph->density == SVPH_DENSITY_INTEGRATE) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(SumDensity(svph, svph->density));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* -svph_sph_density integrate: the starting density is the kernel sum of method.md 8.1, iterated with
   the smoothing scale it sets (h = n_h (m/rho)^{1/nu}) to a fixed point.

   The continuity rate rho'_i = sum_j m_j v_ij . grad W_i (8.1) is the time derivative of that sum at
   fixed H, so the integrated density keeps whatever offset rho_i - sum_j m_j W_i it starts with. The
   problem's density is a step at a contact: on the Sod tube (400 particles, quintic, n_h 1) the first
   particle right of x = 0.5 has rho = 0.125 but a kernel sum of 0.366 (its h = n_h m/rho is eight
   left spacings, so its support reaches 24 particles of the dense side). The offset -0.24 is carried
   along; the rarefaction thins the dense side, the sum falls below 0.24 and the density through zero
   (t = 0.023), while h = n_h m/rho grows with the falling density and takes in more of the rarefying
   side. Starting from the sum, the integrated density follows the summed one up to the change of H. */
static PetscErrorCode SVPHMethodInitialDensity_SPH(SVPH svph, Vec X)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, bs = 2 * dim + 2, nl = p->nlocal;
  const PetscInt maxit = 200;
  PetscReal      change = 0.0, *rho0;
  PetscInt       it;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(nl, &rho0));
  for (it = 0; it < maxit; it++) {
    PetscReal    lc = 0.0;
    PetscScalar *x;
    PetscCall(PetscArraycpy(rho0, p->rho, nl));
    PetscCall(SumDensity(svph, SVPH_DENSITY_SPHSUM));
    for (PetscInt i = 0; i < nl; i++) {
      lc        = PetscMax(lc, PetscAbsReal(p->rho[i] - rho0[i]) / rho0[i]);
      p->rho[i] = PetscSqrtReal(rho0[i] * p->rho[i]); /* damped: the plain iteration alternates (slowly) at a jump */
    }
    PetscCall(MPIU_Allreduce(&lc, &change, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
    PetscCall(VecGetArray(X, &x));
    for (PetscInt i = 0; i < nl; i++) x[i * bs + 2 * dim + 1] = p->rho[i];
    PetscCall(VecRestoreArray(X, &x));
    PetscCall(SVPHStateUpdate(svph, X)); /* H, ghosts, EOS from the summed density */
    if (change < 1e-12) break;
  }
  PetscCall(PetscFree(rho0));
  PetscCheck(change < 1e-12, PetscObjectComm((PetscObject)svph), PETSC_ERR_NOT_CONVERGED, "-svph_sph_density integrate: the starting kernel-sum density did not converge in %" PetscInt_FMT " iterations (last relative change %g)", maxit, (double)change);
  PetscCall(PetscInfo(svph, "Starting density for -svph_sph_density integrate: kernel sum, %" PetscInt_FMT " iterations with h\n", it + 1));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* method.md 7.1 and 8.1: the SVPH candidates with l_i = h_i. ASPH: l_i is the smallest principal scale
   1/lambda_max(H_i), not 8.1's det(H_i)^{-1/nu} (the geometric mean): measured on the extruded 2D Sod
   lattice, the geometric mean oversteps the short axis and breaks the y symmetry (|v_y| 0.4 vs 2e-11). */
static PetscErrorCode SVPHMethodTimestep_SPH(SVPH svph, PetscReal *dt)
{
  SVPHParticles   p     = svph->p;
  const PetscInt  dim   = svph->dim, dd = dim * dim;
  const PetscBool aniso = ((Method_SPH *)svph->method->data)->tensor;
  SVPHDtLimiter  *lim   = &svph->dtlim;
  PetscReal       m     = PETSC_MAX_REAL;

  PetscFunctionBeginUser;
  lim->i = -1;
  for (PetscInt i = 0; i < p->nlocal; i++) {
    PetscReal l = p->h[i];
    if (aniso && dim > 1) { /* the smallest principal smoothing scale, 1/lambda_max(H) */
      PetscReal lam[SVPH_MAX_DIM], R[SVPH_MAX_DIM * SVPH_MAX_DIM], big = 0.0;
      SVPHSymEig(dim, &p->H[i * dd], lam, R);
      for (PetscInt d = 0; d < dim; d++) big = PetscMax(big, lam[d]);
      l = 1.0 / big;
    }
    m = SVPHDtVote(dim, i, l, p->cs[i], svph->qmax[i], p->rho[i], &svph->G[i * dd], &svph->a[i * dim], PETSC_MAX_REAL, m, lim);
  }
  *dt = m;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHMethodSetFromOptions_SPH(SVPHMethod m, SVPH svph, PetscOptionItems *PetscOptionsObject)
{
  Method_SPH *s = (Method_SPH *)m->data;

  PetscFunctionBeginUser;
  svph->density = svph->sph_density;
  PetscCheck(svph->density == SVPH_DENSITY_SPHSUM || svph->density == SVPH_DENSITY_VORONOISUM || svph->density == SVPH_DENSITY_VORONOICELL || svph->density == SVPH_DENSITY_INTEGRATE, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_sph_density %s is not an SPH density (use sphsum, voronoisum, voronoicell or integrate)", SVPHDensityUpdates[svph->density]);
  m->needs_tess = (PetscBool)(svph->density == SVPH_DENSITY_VORONOISUM || svph->density == SVPH_DENSITY_VORONOICELL);
  PetscOptionsHeadBegin(PetscOptionsObject, s->tensor ? "ASPH smoothing scales" : "SPH smoothing scales");
  if (!s->tensor) PetscCall(PetscOptionsEnum("-svph_sph_hupdate", "SPH smoothing scale: density (h = n_h (m/rho)^{1/nu}) or idealh (the neighbour-based ideal H, method.md 8.3)", "SVPHMETHODSPH", SVPHSPHHUpdates, (PetscEnum)s->hupdate, (PetscEnum *)&s->hupdate, NULL));
  if (s->tensor || s->hupdate == SVPH_HUPDATE_IDEALH) {
    PetscCall(PetscOptionsInt("-svph_idealh_max_it", "Startup iterations of the ideal H (method.md 8.3)", "SVPHMETHODASPH", s->ih->maxit, &s->ih->maxit, NULL));
    PetscCheck(s->ih->maxit >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_idealh_max_it %" PetscInt_FMT " must be >= 1", s->ih->maxit);
    PetscCall(PetscOptionsReal("-svph_idealh_tol", "Startup tolerance of the ideal H: max relative change of H", "SVPHMETHODASPH", s->ih->tol, &s->ih->tol, NULL));
    PetscCheck(s->ih->tol > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_idealh_tol %g must be > 0", (double)s->ih->tol);
  }
  PetscOptionsHeadEnd();
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHMethodView_SPH(SVPHMethod m, SVPH svph, PetscViewer viewer)
{
  Method_SPH *s = (Method_SPH *)m->data;

  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Method: %s (compatible), density %s, H update %s, tessellation %s\n", m->type, SVPHDensityUpdates[svph->density], s->tensor ? "tensor ideal H" : SVPHSPHHUpdates[s->hupdate], m->needs_tess ? "every state update" : "for scoring only"));
  if (s->tensor || s->hupdate == SVPH_HUPDATE_IDEALH) PetscCall(SVPHIdealHView(svph, s->ih, viewer));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHMethodDestroy_SPH(SVPHMethod m)
{
  Method_SPH *s = (Method_SPH *)m->data;

  PetscFunctionBeginUser;
  PetscCall(SVPHIdealHDestroy(&s->ih));
  PetscCall(PetscFree(m->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode MethodCreate_SPH(SVPHMethod m, PetscBool tensor)
{
  Method_SPH *s;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&s));
  s->tensor             = tensor;
  s->hupdate            = tensor ? SVPH_HUPDATE_IDEALH : SVPH_HUPDATE_DENSITY;
  PetscCall(SVPHIdealHCreate(tensor, &s->ih));
  m->data               = s;
  m->needs_tess         = PETSC_FALSE;
  m->cheap_predictor    = PETSC_FALSE; /* measured: the cheap predictor grows round-off near walls at cfl 0.5 (SPH steps ~h, not V/2) */
  m->ops.rhs            = SVPHMethodRHS_SPH;
  m->ops.smoothing      = SVPHMethodSmoothing_SPH;
  m->ops.density        = SVPHMethodDensity_SPH;
  m->ops.initialdensity = SVPHMethodInitialDensity_SPH;
  m->ops.timestep       = SVPHMethodTimestep_SPH;
  m->ops.poststep       = SVPHMethodPostStep_SPH;
  m->ops.history        = SVPHMethodHistory_SPH;
  m->ops.view           = SVPHMethodView_SPH;
  m->ops.setfromoptions = SVPHMethodSetFromOptions_SPH;
  m->ops.destroy        = SVPHMethodDestroy_SPH;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHMETHODSPH - compatible SPH with the pairwise energy split (Owen 2004; method.md 8.1)

   Options Database Keys:
+  -svph_sph_density <sphsum> - sphsum, voronoisum (the talk's Voronoi-summed density), voronoicell or integrate (the
   continuity rate of method.md 8.1, from the kernel-sum density iterated with h at set-up)
.  -svph_sph_hupdate <density> - density: h = clamp(n_h (m/rho)^{1/nu}, h_min, h_max) at every state update;
   idealh: the neighbour-based SPH ideal H of method.md 8.3 (see SVPHMETHODASPH for its place in the step)
.  -svph_idealh_max_it <50> - startup iterations of the ideal H
-  -svph_idealh_tol <1e-4> - startup tolerance: max_i |H_new - H_old|_F / |H_old|_F

   Level: beginner

.seealso: SVPHMETHODASPH
M*/
PetscErrorCode SVPHMethodCreate_SPH(SVPHMethod m)
{
  PetscFunctionBeginUser;
  PetscCall(MethodCreate_SPH(m, PETSC_FALSE));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHMETHODASPH - compatible ASPH: the SPH equations of method.md 8.1 with a tensor H from the
   neighbour-based ASPH ideal H of method.md 8.3 (Owen 2013's cylindrical-Noh baseline, 8.4)

   Notes:
   Ideal H (8.3): zeroth moment psi_i = [sum_j f_ij |W'(|H_i x_ij|)|]^{1/nu} (f_ij = 1 within a
   material, 0.2 across), n_i from the kernel's lattice table psi(n) (built once per kernel, dimension
   and n_h), s = clamp(n_h/n_i, 1/4, 4), a = 0.4(1 + s^2) (s < 1) or 0.4(1 + s^{-3}), the scale
   det(H)^{-1/nu}(1 - a + a s); shape from the second moment Psi_i = sum_j f_ij |grad W_i|^2 xhat xhat^T /
   (|x_ij|^{2(nu-1)} det(H_i)^2), normalised, eigenvalues lambda^{-1/(2(nu-1))}, at least hminratio times
   the largest, unit determinant; blended with the old shape, T = T1^{w1/2} T0^{w0} T1^{w1/2} with
   w1 = 0.2(1 + sqrt(1 - min(1, K:K))), K = T1^{-1} T0 - I; eigenvalues of H^{-1} limited to
   [max(h_min, hminratio min(h_max, lambda_max)), h_max]. In 1D this is the SPH update.

   Place in the step: at set-up the ideal H is iterated from h = n_h (m/rho)^{1/nu} (-svph_idealh_max_it,
   -svph_idealh_tol). The end-of-step state update (on x^{n+1}) applies one ideal-H update to
   H_n (rho^{n+1}/rho^n)^{1/nu}; every other state update (t^n, the predictor) uses
   H = H_n (rho/rho_n)^{1/nu}, the integral of the predictor increment dH/dt = -(H/nu) tr G under the
   continuity rate (tr G_i = -rho'_i/rho_i in these equations). Spheral evaluates the ideal H at mid-step
   and applies it at the end of the step; here it is evaluated on the end-of-step positions.

   p->h, the scalar of the neighbour search and of the ghost reach, is the largest eigenvalue of H^{-1}:
   |H(x - x_j)| >= |x - x_j|/h, so the search radius kappa h covers the support. The time step uses
   l_i = det(H_i)^{-1/nu} (8.1); the pair viscosity gets each particle's scale along the pair,
   |x_ij|/|H x_ij|.

   Options Database Keys:
+  -svph_sph_density <sphsum> - as for sph
.  -svph_hminratio <0.1> - smallest ratio of the principal smoothing scales
.  -svph_idealh_max_it <50> - startup iterations of the ideal H
-  -svph_idealh_tol <1e-4> - startup tolerance: max_i |H_new - H_old|_F / |H_old|_F

   Level: beginner

.seealso: SVPHMETHODSPH
M*/
PetscErrorCode SVPHMethodCreate_ASPH(SVPHMethod m)
{
  PetscFunctionBeginUser;
  PetscCall(MethodCreate_SPH(m, PETSC_TRUE));
  PetscFunctionReturn(PETSC_SUCCESS);
}
