/* tensor.c - the tensor SVPH face viscosity (method.md 6.3): Owen's (2004) ASPH tensor viscosity
   moved to the Voronoi faces. Q_f = phi_f rho_f (-C_l c_f M_f + C_q M_f M_f), where M_f is h_f times
   the compressive part of the symmetrised meshless velocity gradient at the face point. */
#include <svph/private/smoothingimpl.h> /* SVPHSymEig() */

PETSC_EXTERN PetscErrorCode SVPHViscositySetFromOptions_Scalar(SVPHViscosity, PetscOptionItems *);

typedef struct {
  PetscReal fslice;  /* f_s: blend of the two-point difference along the line of centres (6.3 step 3) */
  PetscBool balsara; /* phi_f shear limiter (6.3 step 4) */
  PetscBool clip;    /* keep only the compressive eigenvalues (the 2013-09-07 form); else the talk-era form */
} Visc_Tensor;

/* Q_f (method.md 6.3, steps 2-6) into Q[dim*dim]; see SVPHVISCTENSOR. Called with a literal dim (the
   loops unroll; the arithmetic is that of every dimension). */
static inline void FaceTensor(PetscInt dim, SVPHViscosity visc, const SVPHFaceState *fs, const struct _p_SVPHParticles *p, PetscInt n, const PetscInt idx[], PetscReal Q[])
{
  const Visc_Tensor *vt  = (const Visc_Tensor *)visc->data;
  const PetscInt     dd  = dim * dim;
  PetscReal          G[SVPH_MAX_DIM * SVPH_MAX_DIM] = {0}, S[SVPH_MAX_DIM * SVPH_MAX_DIM], M[SVPH_MAX_DIM * SVPH_MAX_DIM] = {0};
  PetscReal          lam[SVPH_MAX_DIM], E[SVPH_MAX_DIM * SVPH_MAX_DIM], den = 1e-30, phi = 1.0, trM = 0.0;

  for (PetscInt d = 0; d < dd; d++) Q[d] = 0.0;
  /* 2. the meshless gradient G_f = sum_j V_j (v_j - v_f) (x) grad W_j(x_f) / (1e-30 + sum_j V_j W_fj), no RK */
  for (PetscInt k = 0; k < n; k++) {
    const PetscInt j = idx[k];
    PetscReal      r[SVPH_MAX_DIM], gW[SVPH_MAX_DIM], W;
    for (PetscInt d = 0; d < dim; d++) r[d] = fs->xf[d] - p->x[j * dim + d];
    W = SVPHKernelAt(fs->kernel, dim, &p->H[j * dd], r, gW);
    den += p->vol[j] * W;
    for (PetscInt d = 0; d < dim; d++)
      for (PetscInt e = 0; e < dim; e++) G[d * dim + e] += p->vol[j] * (p->v[j * dim + d] - fs->vf[d]) * gW[e];
  }
  for (PetscInt d = 0; d < dd; d++) G[d] /= den;
  /* 3. slice blend: rotating G to the line of centres r = x_a - x_b, replacing its first column and
        rotating back is the rank-one update G += f_s (|r| dv/(|r|^2 + eps^2 h_f^2) - G r^) (x) r^ */
  if (vt->fslice > 0.0 && fs->xb) {
    PetscReal r[SVPH_MAX_DIM], rr, rn, Gr[SVPH_MAX_DIM] = {0}, c[SVPH_MAX_DIM];
    for (PetscInt d = 0; d < dim; d++) r[d] = fs->xa[d] - fs->xb[d];
    rr = SVPHDot(dim, r, r);
    rn = PetscSqrtReal(rr);
    if (rn > 0.0) {
      for (PetscInt d = 0; d < dim; d++) r[d] /= rn;
      SVPHMatVec(dim, G, r, Gr);
      for (PetscInt d = 0; d < dim; d++) c[d] = vt->fslice * (rn * (fs->va[d] - fs->vb[d]) / (rr + visc->eps2 * fs->hf * fs->hf) - Gr[d]);
      for (PetscInt d = 0; d < dim; d++)
        for (PetscInt e = 0; e < dim; e++) G[d * dim + e] += c[d] * r[e];
    }
  }
  /* 4. Balsara factor phi_f = |div| / (|div| + |curl| + eps^2 max(c_min, c_f)/h_f) */
  if (vt->balsara) {
    PetscReal div = 0.0, curl = 0.0;
    for (PetscInt d = 0; d < dim; d++) div += G[d * dim + d];
    if (dim == 2) curl = PetscAbsReal(G[2] - G[1]);
    else if (dim == 3) {
      const PetscReal w0 = G[7] - G[5], w1 = G[2] - G[6], w2 = G[3] - G[1];
      curl = PetscSqrtReal(w0 * w0 + w1 * w1 + w2 * w2);
    }
    div = PetscAbsReal(div);
    phi = div / (div + curl + visc->eps2 * PetscMax(1e-10, fs->cf) / fs->hf);
  }
  /* 5. compressive strain M_f = h_f sum_k min(0, lam_k) e_k e_k^T of sym(G_f) (clip), or h_f sym(G_f) */
  for (PetscInt d = 0; d < dim; d++)
    for (PetscInt e = 0; e < dim; e++) S[d * dim + e] = 0.5 * (G[d * dim + e] + G[e * dim + d]);
  if (vt->clip) {
    SVPHSymEig(dim, S, lam, E);
    for (PetscInt k = 0; k < dim; k++) {
      if (lam[k] >= 0.0) continue;
      for (PetscInt d = 0; d < dim; d++)
        for (PetscInt e = 0; e < dim; e++) M[d * dim + e] += fs->hf * lam[k] * E[d * dim + k] * E[e * dim + k];
    }
  } else {
    for (PetscInt d = 0; d < dd; d++) M[d] = fs->hf * S[d];
  }
  for (PetscInt d = 0; d < dim; d++) trM += M[d * dim + d];
  if (!(trM < 0.0)) return; /* no compression (with clipping: M = 0) */
  /* 6. Q_f = phi rho_f (-C_l c_f M + C_q M M) */
  for (PetscInt d = 0; d < dim; d++)
    for (PetscInt e = 0; e < dim; e++) {
      PetscReal MM = 0.0;
      for (PetscInt k = 0; k < dim; k++) MM += M[d * dim + k] * M[k * dim + e];
      Q[d * dim + e] = phi * fs->rhof * (-visc->Cl * fs->cf * M[d * dim + e] + visc->Cq * MM);
    }
}

static void SVPHViscosityFaceTensor_Tensor(SVPHViscosity visc, const SVPHFaceState *fs, const struct _p_SVPHParticles *p, PetscInt n, const PetscInt idx[], PetscReal Q[])
{
  if (fs->dim == 2) FaceTensor(2, visc, fs, p, n, idx, Q);
  else if (fs->dim == 1) FaceTensor(1, visc, fs, p, n, idx, Q);
  else FaceTensor(3, visc, fs, p, n, idx, Q);
}

static PetscErrorCode SVPHViscositySetFromOptions_Tensor(SVPHViscosity visc, PetscOptionItems *PetscOptionsObject)
{
  Visc_Tensor *vt = (Visc_Tensor *)visc->data;

  PetscFunctionBeginUser;
  PetscCall(SVPHViscositySetFromOptions_Scalar(visc, PetscOptionsObject));
  PetscOptionsHeadBegin(PetscOptionsObject, "Tensor SVPH viscosity");
  PetscCall(PetscOptionsReal("-svph_visc_fslice", "Blend f_s in [0,1] of the two-point difference along the line of centres (method.md 6.3)", "SVPHViscosity", vt->fslice, &vt->fslice, NULL));
  PetscCall(PetscOptionsBool("-svph_visc_balsara", "Balsara shear factor |div|/(|div| + |curl| + eps^2 c/h)", "SVPHViscosity", vt->balsara, &vt->balsara, NULL));
  PetscCall(PetscOptionsBool("-svph_visc_clip", "Keep only the compressive eigenvalues of the strain (false: the talk-era form h_f sym(G), Q = 0 unless tr < 0)", "SVPHViscosity", vt->clip, &vt->clip, NULL));
  PetscOptionsHeadEnd();
  PetscCheck(vt->fslice >= 0.0 && vt->fslice <= 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_visc_fslice %g must be in [0, 1]", (double)vt->fslice);
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHViscosityView_Tensor(SVPHViscosity visc, PetscViewer viewer)
{
  Visc_Tensor *vt = (Visc_Tensor *)visc->data;

  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Viscosity: tensor (faces), C_l = %g, C_q = %g, eps^2 = %g, fslice = %g, Balsara %s, eigenvalue clipping %s\n", (double)visc->Cl, (double)visc->Cq, (double)visc->eps2, (double)vt->fslice, PetscBools[vt->balsara], PetscBools[vt->clip]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHViscosityDestroy_Tensor(SVPHViscosity visc)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(visc->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHVISCTENSOR - the tensor SVPH viscosity (method.md 6.3; Owen 2004 moved to faces), for -svph_method_type svph

   On each face f with two-sided averages v_f, rho_f, c_f and h_f = tr((H_a^{-1} + H_b^{-1})/2)/nu:
+  1. - G_f = sum_j V_j (v_j - v_f) (x) grad W_j(x_f) / (1e-30 + sum_j V_j W_fj), the meshless SVPH gradient
.  2. - slice blend (faces with two particles): G_f += f_s (|r| (v_a - v_b)/(|r|^2 + eps^2 h_f^2) - G_f r^) (x) r^,
        r = x_a - x_b, which is the rotate / replace-first-column / rotate-back of method.md 6.3 step 3
.  3. - phi_f = |tr G| / (|tr G| + |curl G| + eps^2 max(1e-10, c_f)/h_f) with -svph_visc_balsara, else 1
.  4. - M_f = h_f sum_k min(0, lam_k) e_k e_k^T over the eigenpairs of sym(G_f) (-svph_visc_clip, default),
        or M_f = h_f sym(G_f) with Q_f = 0 unless tr M_f < 0 (the talk-era form)
-  5. - Q_f = phi_f rho_f (-C_l c_f M_f + C_q M_f M_f)

   Q_f enters the face force F = -(P_f I + Q_f) A_f (5.1), the pdV rate through tr(Qbar_i)/nu and the time
   step through the largest diagonal entry of the area average Qbar_i (5.4, 6.2). With clipping Q_f is
   symmetric positive semi-definite. The tensor form has no SPH pair form: SPH and ASPH refuse it.

   Options Database Keys:
+  -svph_visc_cl <1> - linear coefficient
.  -svph_visc_cq <1> - quadratic coefficient
.  -svph_visc_eps2 <1e-4> - regulariser
.  -svph_visc_fslice <0.5> - slice blend f_s (0.5: the later talk-era code, 6.3)
.  -svph_visc_balsara <false> - Balsara shear factor
-  -svph_visc_clip <true> - eigenvalue clipping of the strain

   Level: intermediate

.seealso: `SVPHVISCMG`, `SVPHVISCTALK`
M*/
PetscErrorCode SVPHViscosityCreate_Tensor(SVPHViscosity visc)
{
  Visc_Tensor *vt;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&vt));
  vt->fslice               = 0.5;
  vt->balsara              = PETSC_FALSE;
  vt->clip                 = PETSC_TRUE;
  visc->data               = vt;
  visc->ops.facetensor     = SVPHViscosityFaceTensor_Tensor;
  visc->ops.setfromoptions = SVPHViscositySetFromOptions_Tensor;
  visc->ops.view           = SVPHViscosityView_Tensor;
  visc->ops.destroy        = SVPHViscosityDestroy_Tensor;
  PetscFunctionReturn(PETSC_SUCCESS);
}
