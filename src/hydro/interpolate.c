/* interpolate.c - the point-based SVPH interpolant and gradient at the particle positions (method.md 4.5):
   F_i = [V_i W_i(0) F_i + sum_j V_j (1 + B_i.r_ij) W_j(x_i) F_j] / [same with F = 1], with the linear
   reproducing-kernel correction B_i = -m2^{-1} m1 and its gradient; used by the interpolation tests. */
#include <svph/private/svphimpl.h>

/*@C
   SVPHInterpolateAtParticles - the SVPH interpolant and gradient of a field given at the local particles

   Collective

   Input Parameters:
+  svph - a set-up solver (its current tessellation volumes and smoothing scales are used)
.  rk - apply the linear reproducing-kernel correction
-  f - the field at the local particles (ghosts take their source's value)

   Output Parameters:
+  fhat - the interpolant at the local particles (may be NULL)
-  grad - its gradient, dim per particle (may be NULL)

   Level: intermediate
@*/
PetscErrorCode SVPHInterpolateAtParticles(SVPH svph, PetscBool rk, const PetscReal f[], PetscReal fhat[], PetscReal grad[])
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, dd = dim * dim, nl = p->nlocal, n = nl + p->nghost;
  PetscReal     *fe;
  PetscReal      W0;

  PetscFunctionBeginUser;
  PetscCheck(svph->setupcalled, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() first");
  PetscCall(SVPHParticlesOpen(p));
  PetscCall(PetscMalloc1(n, &fe));
  for (PetscInt i = 0; i < nl; i++) fe[i] = f[i];
  PetscCall(SVPHGhostsScatter(p, 1, SVPH_GHOST_COPY, fe));
  SVPHKernelEval(svph->kernel, dim, 0.0, &W0, NULL);
  for (PetscInt i = 0; i < nl; i++) {
    PetscInt  nn, *idx;
    PetscReal self = p->vol[i] * SVPHDet(dim, &p->H[i * dd]) * W0;
    PetscReal m1[SVPH_MAX_DIM] = {0}, m2[9] = {0}, dm1[9] = {0}, dm2[27] = {0}, B[SVPH_MAX_DIM] = {0}, dB[9] = {0}, m2inv[9];
    PetscReal num = self * fe[i], den = self, gnum[SVPH_MAX_DIM] = {0};
    PetscCall(SVPHNeighborsScatter(svph, &p->x[i * dim], 0.0, &nn, &idx)); /* W_j(x_i) can be nonzero */
    if (rk) {
      for (PetscInt a = 0; a < dim; a++) dm1[a * dim + a] = self;
      for (PetscInt k = 0; k < nn; k++) {
        const PetscInt j = idx[k];
        PetscReal      r[SVPH_MAX_DIM], gW[SVPH_MAX_DIM], W;
        if (j == i || p->mat[j] != p->mat[i]) continue;
        for (PetscInt d = 0; d < dim; d++) r[d] = p->x[i * dim + d] - p->x[j * dim + d];
        W = SVPHKernelAt(svph->kernel, dim, &p->H[j * dd], r, gW);
        if (W == 0.0 && gW[0] == 0.0) continue;
        for (PetscInt a = 0; a < dim; a++) {
          m1[a] += p->vol[j] * W * r[a];
          for (PetscInt c = 0; c < dim; c++) dm1[a * dim + c] += p->vol[j] * ((a == c ? W : 0.0) + r[a] * gW[c]);
          for (PetscInt b = 0; b < dim; b++) {
            m2[a * dim + b] += p->vol[j] * W * r[a] * r[b];
            for (PetscInt c = 0; c < dim; c++) dm2[(a * dim + b) * dim + c] += p->vol[j] * (W * ((a == c ? r[b] : 0.0) + (b == c ? r[a] : 0.0)) + gW[c] * r[a] * r[b]);
          }
        }
      }
      if (SVPHSmallInverse(dim, m2, m2inv)) {
        SVPHMatVec(dim, m2inv, m1, B);
        for (PetscInt a = 0; a < dim; a++) B[a] = -B[a];
        for (PetscInt a = 0; a < dim; a++)
          for (PetscInt c = 0; c < dim; c++) {
            PetscReal s = 0.0;
            for (PetscInt b = 0; b < dim; b++) {
              PetscReal t = dm1[b * dim + c];
              for (PetscInt e = 0; e < dim; e++) t += dm2[(b * dim + e) * dim + c] * B[e];
              s += m2inv[a * dim + b] * t;
            }
            dB[a * dim + c] = -s;
          }
      }
    }
    for (PetscInt k = 0; k < nn; k++) {
      const PetscInt j = idx[k];
      PetscReal      r[SVPH_MAX_DIM], gW[SVPH_MAX_DIM], W, c1;
      if (j == i || p->mat[j] != p->mat[i]) continue;
      for (PetscInt d = 0; d < dim; d++) r[d] = p->x[i * dim + d] - p->x[j * dim + d];
      W = SVPHKernelAt(svph->kernel, dim, &p->H[j * dd], r, gW);
      c1 = 1.0 + SVPHDot(dim, B, r);
      num += p->vol[j] * c1 * W * fe[j];
      den += p->vol[j] * c1 * W;
      for (PetscInt c = 0; c < dim; c++) {
        PetscReal rdB = 0.0;
        for (PetscInt a = 0; a < dim; a++) rdB += r[a] * dB[a * dim + c];
        gnum[c] += p->vol[j] * (fe[j] - fe[i]) * (c1 * gW[c] + (B[c] + rdB) * W);
      }
    }
    if (fhat) fhat[i] = num / den;
    if (grad)
      for (PetscInt c = 0; c < dim; c++) grad[i * dim + c] = gnum[c] / den;
  }
  PetscCall(PetscFree(fe));
  PetscFunctionReturn(PETSC_SUCCESS);
}
