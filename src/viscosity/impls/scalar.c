/* scalar.c - scalar artificial viscosities: "none", the talk's face form (method.md 6.1) and
   Spheral's 2013 unlimited Monaghan-Gingold face form (method.md 6.2); each also supplies the
   matching SPH pair form (method.md 8.1). */
#include <svph/private/svphimpl.h>

PETSC_EXTERN PetscErrorCode SVPHViscositySetFromOptions_Scalar(SVPHViscosity, PetscOptionItems *);
PETSC_EXTERN PetscErrorCode SVPHViscosityView_Scalar(SVPHViscosity, PetscViewer);

static PetscErrorCode SVPHViscosityView_None(SVPHViscosity visc, PetscViewer viewer)
{
  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Viscosity: none\n"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHVISCNONE - no artificial viscosity; the methods skip every viscosity loop

   Level: beginner
M*/
PetscErrorCode SVPHViscosityCreate_None(SVPHViscosity visc)
{
  PetscFunctionBeginUser;
  visc->active   = PETSC_FALSE;
  visc->ops.view = SVPHViscosityView_None;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* e = -C_l c min(0,mu) + C_q min(0,mu)^2 (units of velocity^2) */
static inline PetscReal ViscE(const SVPHViscosity visc, PetscReal c, PetscReal mu)
{
  const PetscReal m = PetscMin(mu, 0.0);
  return -visc->Cl * c * m + visc->Cq * m * m;
}

/* The face forms are called with a literal dim (FACE_DIM) so that their loops unroll; the arithmetic is
   the same in every dimension. */
#define FACE_DIM(F, fs, ...) ((fs)->dim == 2 ? F(2, fs, __VA_ARGS__) : (fs)->dim == 1 ? F(1, fs, __VA_ARGS__) : F(3, fs, __VA_ARGS__))

/* Talk form (6.1): q_f = sum_j w_fj rho_f e_fj with the face values c_f, h_f and eta_f = (x_f - x_j)/h_f */
static inline PetscReal FaceTalk(PetscInt dim, const SVPHFaceState *fs, SVPHViscosity visc, const struct _p_SVPHParticles *p, PetscInt n, const PetscInt idx[], const PetscReal w[])
{
  PetscReal q = 0.0;
  for (PetscInt k = 0; k < n; k++) {
    const PetscInt j = idx[k];
    PetscReal      eta[SVPH_MAX_DIM], dv[SVPH_MAX_DIM], num, mu;
    for (PetscInt d = 0; d < dim; d++) {
      eta[d] = (fs->xf[d] - p->x[j * dim + d]) / fs->hf;
      dv[d]  = fs->vf[d] - p->v[j * dim + d];
    }
    num = SVPHDot(dim, dv, eta);
    if (!(num < 0.0)) continue; /* mu >= 0: e_j = 0 */
    mu = num / (SVPHDot(dim, eta, eta) + visc->eps2);
    q += w[k] * fs->rhof * ViscE(visc, fs->cf, mu);
  }
  return q;
}

static PetscReal SVPHViscosityFace_Talk(SVPHViscosity visc, const SVPHFaceState *fs, const struct _p_SVPHParticles *p, PetscInt n, const PetscInt idx[], const PetscReal w[])
{
  return FACE_DIM(FaceTalk, fs, visc, p, n, idx, w);
}

/* Spheral 2013 form (6.2): each stencil member's own H_j, c_j, rho_j */
static inline PetscReal FaceMG(PetscInt dim, const SVPHFaceState *fs, SVPHViscosity visc, const struct _p_SVPHParticles *p, PetscInt n, const PetscInt idx[], const PetscReal w[])
{
  PetscReal q = 0.0;
  for (PetscInt k = 0; k < n; k++) {
    const PetscInt j = idx[k];
    PetscReal      r[SVPH_MAX_DIM], eta[SVPH_MAX_DIM], dv[SVPH_MAX_DIM], num, mu;
    for (PetscInt d = 0; d < dim; d++) {
      r[d]  = fs->xf[d] - p->x[j * dim + d];
      dv[d] = fs->vf[d] - p->v[j * dim + d];
    }
    SVPHMatVec(dim, &p->H[j * dim * dim], r, eta);
    num = SVPHDot(dim, dv, eta);
    if (!(num < 0.0)) continue; /* mu >= 0: e_j = 0 (a member at rest or in expansion relative to the face) */
    mu = num / (SVPHDot(dim, eta, eta) + visc->eps2);
    q += w[k] * p->rho[j] * ViscE(visc, p->cs[j], mu);
  }
  return q;
}

static PetscReal SVPHViscosityFace_MG(SVPHViscosity visc, const SVPHFaceState *fs, const struct _p_SVPHParticles *p, PetscInt n, const PetscInt idx[], const PetscReal w[])
{
  return FACE_DIM(FaceMG, fs, visc, p, n, idx, w);
}

/* SPH pair, Monaghan-Gingold with each particle's own H, c, rho: Pi_i = e_i/rho_i (method.md 8.1) */
static void SVPHViscosityPair_MG(SVPHViscosity visc, PetscInt dim, const PetscReal xij[], const PetscReal vij[], const PetscReal Hi[], const PetscReal Hj[], PetscReal hi, PetscReal hj, PetscReal ci, PetscReal cj, PetscReal rhoi, PetscReal rhoj, PetscReal *Pii, PetscReal *Pij)
{
  PetscReal etai[SVPH_MAX_DIM], etaj[SVPH_MAX_DIM], mui, muj;
  SVPHMatVec(dim, Hi, xij, etai);
  SVPHMatVec(dim, Hj, xij, etaj);
  mui  = SVPHDot(dim, vij, etai) / (SVPHDot(dim, etai, etai) + visc->eps2);
  muj  = SVPHDot(dim, vij, etaj) / (SVPHDot(dim, etaj, etaj) + visc->eps2);
  *Pii = ViscE(visc, ci, mui) / rhoi;
  *Pij = ViscE(visc, cj, muj) / rhoj;
}

/* SPH pair, classic Monaghan (1992) with pair averages, the pair analogue of the talk's face form */
static void SVPHViscosityPair_Talk(SVPHViscosity visc, PetscInt dim, const PetscReal xij[], const PetscReal vij[], const PetscReal Hi[], const PetscReal Hj[], PetscReal hi, PetscReal hj, PetscReal ci, PetscReal cj, PetscReal rhoi, PetscReal rhoj, PetscReal *Pii, PetscReal *Pij)
{
  const PetscReal hb = 0.5 * (hi + hj), cb = 0.5 * (ci + cj), rb = 0.5 * (rhoi + rhoj);
  const PetscReal mu = SVPHDot(dim, vij, xij) * hb / (SVPHDot(dim, xij, xij) + visc->eps2 * hb * hb);
  *Pii = *Pij = ViscE(visc, cb, mu) / rb;
}

/*MC
   SVPHVISCTALK - the talk's face viscosity q_f = sum_j w_fj rho_f e_fj with two-sided face values
   rho_f, c_f, h_f (method.md 6.1, read with the 1/rho of the SPH convention); SPH pairs use the
   classic Monaghan form with pair averages

   Options Database Keys:
+  -svph_visc_cl <1> - linear coefficient
.  -svph_visc_cq <1> - quadratic coefficient
-  -svph_visc_eps2 <1e-4> - regulariser

   Level: beginner
M*/
PetscErrorCode SVPHViscosityCreate_Talk(SVPHViscosity visc)
{
  PetscFunctionBeginUser;
  visc->ops.face           = SVPHViscosityFace_Talk;
  visc->ops.pair           = SVPHViscosityPair_Talk;
  visc->ops.setfromoptions = SVPHViscositySetFromOptions_Scalar;
  visc->ops.view           = SVPHViscosityView_Scalar;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHVISCMG - Spheral's 2013 unlimited Monaghan-Gingold face viscosity: q_f = sum_j w_fj rho_j e_j
   with each stencil member's own H_j, c_j, rho_j (method.md 6.2); SPH pairs use the same per-particle form

   Options Database Keys:
+  -svph_visc_cl <1> - linear coefficient
.  -svph_visc_cq <1> - quadratic coefficient
-  -svph_visc_eps2 <1e-4> - regulariser

   Level: beginner
M*/
PetscErrorCode SVPHViscosityCreate_MG(SVPHViscosity visc)
{
  PetscFunctionBeginUser;
  visc->ops.face           = SVPHViscosityFace_MG;
  visc->ops.pair           = SVPHViscosityPair_MG;
  visc->ops.setfromoptions = SVPHViscositySetFromOptions_Scalar;
  visc->ops.view           = SVPHViscosityView_Scalar;
  PetscFunctionReturn(PETSC_SUCCESS);
}
