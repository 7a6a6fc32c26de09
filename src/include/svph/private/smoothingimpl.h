/* smoothingimpl.h - smoothing-scale updates shared by the methods (src/hydro/smoothing.c):
   the neighbour-based ideal H of SPH and ASPH (method.md 8.3) with its n_h table and startup
   iteration, and the tensor mesh ideal H of SVPH (2.5), with small symmetric-tensor helpers. */
#ifndef SVPH_SMOOTHINGIMPL_H
#define SVPH_SMOOTHINGIMPL_H

#include <svph/private/svphimpl.h>

#define SVPHMETHODASPH "asph"

/* The state of a neighbour-based ideal H: the committed H of the last end-of-step update (Hn) and the
   H it started from (Hs), the densities at the commit (the predictor scales H with (rho/rho_n)^{1/nu},
   the integral of dH/dt = -(H/nu) tr G under continuity), and the zeroth-moment table psi(n). */
typedef struct _n_SVPHIdealH *SVPHIdealH;
struct _n_SVPHIdealH {
  PetscBool  tensor;         /* ASPH shape (second moment) or the isotropic SPH update */
  PetscInt   maxit;          /* startup iterations (-svph_idealh_max_it) */
  PetscReal  tol;            /* startup tolerance (-svph_idealh_tol) */
  /* the n_h table of the kernel: psi(n) = [sum_{k != 0} |W'(|k|/n)|]^{1/nu} on n in [n_h/5, 5 n_h] */
  PetscInt   tdim, nt;
  char       tkernel[32];
  PetscReal  tnperh, *tn, *tpsi;
  /* committed state of the local particles */
  PetscInt   nalloc;
  PetscReal *Hs, *Hn, *rhon;
  PetscBool  started;        /* the startup iteration has run */
  PetscBool  commit_due;     /* set by the method's poststep hook: the next smoothing commits (x^{n+1}) */
  PetscReal  reach;          /* ghost reach the commit was computed with */
  PetscBool  final;          /* the end-of-step density was just summed: re-anchor rhon */
  PetscInt   its;            /* startup iterations done */
  PetscReal  res;            /* last startup residual max_i |H_new - H_old|_F / |H_old|_F */
};

PETSC_INTERN PetscErrorCode SVPHIdealHCreate(PetscBool, SVPHIdealH *);
PETSC_INTERN PetscErrorCode SVPHIdealHDestroy(SVPHIdealH *);
PETSC_INTERN PetscErrorCode SVPHIdealHSmoothing(SVPH, SVPHIdealH);
PETSC_INTERN PetscErrorCode SVPHIdealHPostStep(SVPHIdealH);
PETSC_INTERN PetscErrorCode SVPHIdealHHistory(SVPH, SVPHIdealH, PetscBool, PetscInt, PetscReal[], PetscInt *);
PETSC_INTERN PetscErrorCode SVPHIdealHLookup(SVPH, SVPHIdealH, PetscReal, PetscReal *);
PETSC_INTERN PetscErrorCode SVPHIdealHView(SVPH, SVPHIdealH, PetscViewer);
PETSC_INTERN PetscErrorCode SVPHMeshIdealHTensor(SVPH, PetscInt, PetscReal[], PetscReal *);

/* symmetric dim x dim (row-major) eigen-decomposition A = R diag(lam) R^T, R's columns the vectors */
PETSC_INTERN void SVPHSymEig(PetscInt, const PetscReal[], PetscReal[], PetscReal[]);
/* H = R diag(1/lam) R^T from the eigenvalues lam of H^{-1} clamped to [max(hmin, ratio min(hmax, lam_max)), hmax];
   returns the largest clamped lam (the scalar h of the search radius) and counts clamp activations */
PETSC_INTERN PetscReal SVPHHFromInverseLimited(PetscInt, const PetscReal[], const PetscReal[], PetscReal, PetscReal, PetscReal, PetscInt *, PetscReal[]);

#endif
