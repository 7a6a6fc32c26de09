#ifndef SVPH_PRIVATE_RIEMANNEXACT_H
#define SVPH_PRIVATE_RIEMANNEXACT_H

/* Exact Riemann solver for the 1D Euler equations of an ideal (single gamma) gas,
   following Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", ch. 4. */

#include <petscsys.h>

typedef struct {
  PetscReal gamma;
  PetscReal rhoL, vL, PL, rhoR, vR, PR; /* inputs */
  /* filled by SVPHRiemannExactSetUp: */
  PetscReal cL, cR, pstar, vstar, rhostarL, rhostarR;
  PetscBool vacuum;     /* PETSC_TRUE if the solution contains a vacuum region */
  PetscInt  iterations; /* Newton iterations used */
} SVPHRiemannExact;

PETSC_EXTERN PetscErrorCode SVPHRiemannExactSetUp(SVPHRiemannExact *);
PETSC_EXTERN void           SVPHRiemannExactSample(const SVPHRiemannExact *, PetscReal, PetscReal *, PetscReal *, PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHRiemannExactEvaluate(PetscReal gamma, PetscReal rhoL, PetscReal vL, PetscReal PL, PetscReal rhoR, PetscReal vR, PetscReal PR, PetscInt n, const PetscReal xi[], PetscReal rho[], PetscReal v[], PetscReal P[], PetscReal star[4]);

#endif
