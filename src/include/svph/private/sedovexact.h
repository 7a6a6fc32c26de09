#ifndef SVPH_PRIVATE_SEDOVEXACT_H
#define SVPH_PRIVATE_SEDOVEXACT_H

/* The Sedov-Taylor point blast in a uniform gamma-law gas of negligible pressure, planar (nu = 1),
   cylindrical (2) or spherical (3): Sedov's closed-form parametric solution in the similarity
   velocity V, in the notation of Kamm & Timmes (2007), LA-UR-07-2849, for uniform ambient density
   (their w = 0). src/exact/sedovexact.c */

#include <petscsys.h>

typedef struct {
  PetscInt  nu;         /* 1, 2, 3 */
  PetscReal gamma;      /* ratio of specific heats */
  PetscReal rho0, p0;   /* ambient density; ambient pressure (returned outside the shock only) */
  PetscReal E;          /* blast energy of the full space (both half lines, the full plane, ...) */
  /* filled by SVPHSedovExactSetUp: */
  PetscReal alpha;                        /* r_s = (E t^2 / (alpha rho0))^(1/(nu+2)) */
  PetscReal ekin, eth;                    /* kinetic and thermal fractions of E (sum 1) */
  PetscReal a, b, c, d, e, al[6], V0, V2; /* constants of the parametric solution */
} SVPHSedovExact;

PETSC_EXTERN PetscErrorCode SVPHSedovExactSetUp(SVPHSedovExact *);
PETSC_EXTERN PetscReal      SVPHSedovExactShockRadius(const SVPHSedovExact *, PetscReal t);
PETSC_EXTERN PetscReal      SVPHSedovExactTime(const SVPHSedovExact *, PetscReal rs);
PETSC_EXTERN PetscErrorCode SVPHSedovExactSample(const SVPHSedovExact *, PetscReal r, PetscReal t, PetscReal *rho, PetscReal *v, PetscReal *P, PetscReal *u);
PETSC_EXTERN PetscErrorCode SVPHSedovExactEvaluate(PetscInt nu, PetscReal gamma, PetscReal rho0, PetscReal E, PetscReal t, PetscInt n, const PetscReal r[], PetscReal rho[], PetscReal v[], PetscReal P[], PetscReal u[], PetscReal out[4]);

#endif
