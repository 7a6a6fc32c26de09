/* sph.c - compatible SPH, the 2013 comparison baseline (method.md 8.1), with the mass factors of the
   general (unequal-mass) form: gather-scatter pairs, pressure + viscous pair force
   F_ij = -m_i m_j [P_i/rho_i^2 gradW_i + P_j/rho_j^2 gradW_j + (Pi_i gradW_i + Pi_j gradW_j)/2],
   summation density (or the talk's Voronoi-summed density, 8.2), h = n_h (m/rho)^{1/nu}. */
#include <svph/private/svphimpl.h>

static PetscErrorCode SVPHMethodRHS_SPH(SVPH svph, PetscReal tau)
{
  SVPHParticles     p   = svph->p;
  const PetscInt    dim = svph->dim, nl = p->nlocal, dd = dim * dim;
  SVPHInteractions *ia  = &svph->ia;
  const PetscBool   visc  = svph->visc->active;
  const PetscInt   *order;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Force, 0, 0, 0, 0));
  PetscCall(PetscArrayzero(svph->G, nl * dd));
  PetscCall(PetscArrayzero(svph->rhodot, nl));
  PetscCall(PetscArrayzero(svph->udot, nl));
  PetscCall(PetscArrayzero(svph->qmax, nl));
  ia->n = 0;
  /* i along the bin rows: successive searches are near each other and share their candidates */
  PetscCall(SVPHNeighborsLocalOrder(svph, &order));
  for (PetscInt ii = 0; ii < nl; ii++) {
    const PetscInt i = order[ii];
    PetscInt       n, *idx;
    PetscCall(SVPHNeighborsScatter(svph, &p->x[i * dim], svph->kernel->kappa * p->h[i], &n, &idx)); /* W_i or W_j can be nonzero */
    PetscCall(SVPHInteractionsReserve(ia, dim, ia->n + n));
    for (PetscInt k = 0; k < n; k++) {
      const PetscInt j = idx[k], q = SVPHPartner(p, j);
      PetscReal      xij[SVPH_MAX_DIM], vij[SVPH_MAX_DIM], gi[SVPH_MAX_DIM], gj[SVPH_MAX_DIM], Wi, Wj, Pii = 0.0, Pij = 0.0, vgi, vgj;
      if (j < nl && j <= i) continue; /* each local pair once */
      if (j >= nl && q >= 0 && p->gid[i] > p->gid[q]) continue; /* periodic pair once, by the smaller id */
      for (PetscInt d = 0; d < dim; d++) {
        xij[d] = p->x[i * dim + d] - p->x[j * dim + d];
        vij[d] = p->v[i * dim + d] - p->v[j * dim + d];
      }
      Wi = SVPHKernelAt(svph->kernel, dim, &p->H[i * dd], xij, gi);
      Wj = SVPHKernelAt(svph->kernel, dim, &p->H[j * dd], xij, gj);
      if (Wi == 0.0 && Wj == 0.0) continue;
      if (visc) {
        PetscCall(PetscLogEventBegin(SVPH_Viscosity, 0, 0, 0, 0));
        if (SVPHDot(dim, xij, vij) < 0.0) svph->visc->ops.pair(svph->visc, dim, xij, vij, &p->H[i * dd], &p->H[j * dd], p->h[i], p->h[j], p->cs[i], p->cs[j], p->rho[i], p->rho[j], &Pii, &Pij);
        PetscCall(PetscLogEventEnd(SVPH_Viscosity, 0, 0, 0, 0));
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
  PetscCall(SVPHAccelerationsFromInteractions(svph));
  for (PetscInt i = 0; i < nl; i++)
    for (PetscInt d = 0; d < dim; d++) svph->xdot[i * dim + d] = p->v[i * dim + d];
  PetscCall(PetscLogFlops(60.0 * ia->n));
  PetscCall(PetscLogEventEnd(SVPH_Force, 0, 0, 0, 0));
  (void)tau;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* h = clamp(n_h (m/rho)^{1/nu}, h_min, h_max) */
static PetscErrorCode SVPHMethodSmoothing_SPH(SVPH svph)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim;

  PetscFunctionBeginUser;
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
   sum m_j W_i / sum V_j W_i (method.md 8.2), or m/V */
static PetscErrorCode SVPHMethodDensity_SPH(SVPH svph)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, nl = p->nlocal, dd = dim * dim;
  PetscReal     *rho = svph->work;

  PetscFunctionBeginUser;
  if (svph->density == SVPH_DENSITY_INTEGRATE) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscLogEventBegin(SVPH_Density, 0, 0, 0, 0));
  if (svph->density == SVPH_DENSITY_VORONOICELL) {
    for (PetscInt i = 0; i < nl; i++) p->rho[i] = p->m[i] / p->vol[i];
  } else {
    const PetscBool vor = (PetscBool)(svph->density == SVPH_DENSITY_VORONOISUM);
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
  PetscCall(PetscLogEventEnd(SVPH_Density, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* method.md 7.1 and 8.1: the SVPH candidates with l_i = h_i */
static PetscErrorCode SVPHMethodTimestep_SPH(SVPH svph, PetscReal *dt)
{
  SVPHParticles   p   = svph->p;
  const PetscInt  dim = svph->dim, dd = dim * dim;
  const PetscReal tiny = 1.17549435e-38;
  PetscReal       m    = PETSC_MAX_REAL;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < p->nlocal; i++) {
    const PetscReal l = p->h[i];
    PetscReal       divv = 0.0, an = PetscSqrtReal(SVPHDot(dim, &svph->a[i * dim], &svph->a[i * dim]));
    for (PetscInt d = 0; d < dim; d++) divv += svph->G[i * dd + d * dim + d];
    m = PetscMin(m, l / (p->cs[i] + tiny));
    m = PetscMin(m, l / (PetscSqrtReal(svph->qmax[i] / p->rho[i]) + tiny));
    m = PetscMin(m, 1.0 / (PetscAbsReal(divv) + tiny));
    m = PetscMin(m, PetscSqrtReal(l / (an + tiny)));
  }
  *dt = m;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHMethodSetFromOptions_SPH(SVPHMethod m, SVPH svph, PetscOptionItems *PetscOptionsObject)
{
  PetscFunctionBeginUser;
  svph->density = svph->sph_density;
  PetscCheck(svph->density == SVPH_DENSITY_SPHSUM || svph->density == SVPH_DENSITY_VORONOISUM || svph->density == SVPH_DENSITY_VORONOICELL || svph->density == SVPH_DENSITY_INTEGRATE, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_sph_density %s is not an SPH density (use sphsum, voronoisum, voronoicell or integrate)", SVPHDensityUpdates[svph->density]);
  m->needs_tess = (PetscBool)(svph->density == SVPH_DENSITY_VORONOISUM || svph->density == SVPH_DENSITY_VORONOICELL);
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHMethodView_SPH(SVPHMethod m, SVPH svph, PetscViewer viewer)
{
  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Method: sph (compatible), density %s, tessellation %s\n", SVPHDensityUpdates[svph->density], m->needs_tess ? "every state update" : "for scoring only"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHMETHODSPH - compatible SPH with the pairwise energy split (Owen 2004; method.md 8.1)

   Options Database Key:
.  -svph_sph_density <sphsum> - sphsum, voronoisum (the talk's Voronoi-summed density), voronoicell or integrate

   Level: beginner
M*/
PetscErrorCode SVPHMethodCreate_SPH(SVPHMethod m)
{
  PetscFunctionBeginUser;
  m->needs_tess         = PETSC_FALSE;
  m->cheap_predictor    = PETSC_FALSE; /* measured: the cheap predictor grows round-off near walls at cfl 0.5 (SPH steps ~h, not V/2) */
  m->ops.rhs            = SVPHMethodRHS_SPH;
  m->ops.smoothing      = SVPHMethodSmoothing_SPH;
  m->ops.density        = SVPHMethodDensity_SPH;
  m->ops.timestep       = SVPHMethodTimestep_SPH;
  m->ops.view           = SVPHMethodView_SPH;
  m->ops.setfromoptions = SVPHMethodSetFromOptions_SPH;
  PetscFunctionReturn(PETSC_SUCCESS);
}
