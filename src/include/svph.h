/* svph.h - public C API of svph: Smoothed Voronoi Particle Hydrodynamics (Owen 2013) on PETSc.
   The SVPH object owns a DMSwarm of particles, the Voronoi dual (a DMPlex rebuilt every state
   update) and a TS; kernels, equations of state, viscosities, methods and problems are chosen
   from run-time registries (-svph_<family>_type). */
#ifndef SVPH_H
#define SVPH_H

#include <petscts.h>
#include <petscdmswarm.h>
#include <petscdmplex.h>

#if !defined(PETSC_SUCCESS)
  #define PETSC_SUCCESS 0
#endif

/*S
   SVPH - a particle hydrodynamics solver (SVPH, SPH) on a DMSwarm with a Voronoi-dual DMPlex

   Level: beginner

.seealso: `SVPHCreate()`, `SVPHSetFromOptions()`, `SVPHSolve()`
S*/
typedef struct _p_SVPH *SVPH;

PETSC_EXTERN PetscClassId SVPH_CLASSID;

/* Family type names (the registries hold exactly these built-ins) */
typedef const char *SVPHKernelType;
#define SVPHKERNELCUBIC      "cubic"
#define SVPHKERNELQUINTIC    "quintic"
#define SVPHKERNELWENDLANDC4 "wendlandc4"

typedef const char *SVPHEOSType;
#define SVPHEOSIDEAL "ideal"

typedef const char *SVPHViscosityType;
#define SVPHVISCNONE "none"
#define SVPHVISCTALK "talk"
#define SVPHVISCMG   "mg"
#define SVPHVISCTENSOR "tensor"

typedef const char *SVPHMethodType;
#define SVPHMETHODSVPH "svph"
#define SVPHMETHODSPH  "sph"

typedef const char *SVPHProblemType;
#define SVPHPROBLEMRIEMANN "riemann"
#define SVPHPROBLEMNOH     "noh"
#define SVPHPROBLEMPOINTS  "points"
#define SVPHPROBLEMSEDOV "sedov"
#define SVPHPROBLEMTRIPLEPOINT "triplepoint"

/* The compatible predictor-corrector, registered as a TS type */
#define TSSVPH "svph"

PETSC_EXTERN PetscErrorCode SVPHInitializePackage(void);
PETSC_EXTERN PetscErrorCode SVPHFinalizePackage(void);

PETSC_EXTERN PetscErrorCode SVPHCreate(MPI_Comm, SVPH *);
PETSC_EXTERN PetscErrorCode SVPHSetFromOptions(SVPH);
PETSC_EXTERN PetscErrorCode SVPHSetUp(SVPH);
PETSC_EXTERN PetscErrorCode SVPHSolve(SVPH);
PETSC_EXTERN PetscErrorCode SVPHView(SVPH, PetscViewer);
PETSC_EXTERN PetscErrorCode SVPHDestroy(SVPH *);

PETSC_EXTERN PetscErrorCode SVPHGetTS(SVPH, TS *);
PETSC_EXTERN PetscErrorCode SVPHGetSwarm(SVPH, DM *);
PETSC_EXTERN PetscErrorCode SVPHGetTessellation(SVPH, DM *);
PETSC_EXTERN PetscErrorCode SVPHGetDimension(SVPH, PetscInt *);

/* Report: errors against the exact solution, conservation drifts, run time */
PETSC_EXTERN PetscErrorCode SVPHReportView(SVPH, PetscViewer);
PETSC_EXTERN PetscErrorCode SVPHReportGetJSON(SVPH, const char **);
PETSC_EXTERN PetscErrorCode SVPHParticlesView(SVPH, PetscViewer);
PETSC_EXTERN PetscErrorCode SVPHVoronoiViewVTU(SVPH, const char[]);

/* Registries (PetscFunctionList), one per family */
typedef struct _n_SVPHKernel    *SVPHKernel;
typedef struct _n_SVPHEOS       *SVPHEOS;
typedef struct _n_SVPHViscosity *SVPHViscosity;
typedef struct _n_SVPHMethod    *SVPHMethod;
typedef struct _n_SVPHProblem   *SVPHProblem;

PETSC_EXTERN PetscErrorCode SVPHKernelRegister(const char[], PetscErrorCode (*)(SVPHKernel));
PETSC_EXTERN PetscErrorCode SVPHEOSRegister(const char[], PetscErrorCode (*)(SVPHEOS));
PETSC_EXTERN PetscErrorCode SVPHViscosityRegister(const char[], PetscErrorCode (*)(SVPHViscosity));
PETSC_EXTERN PetscErrorCode SVPHMethodRegister(const char[], PetscErrorCode (*)(SVPHMethod));
PETSC_EXTERN PetscErrorCode SVPHProblemRegister(const char[], PetscErrorCode (*)(SVPHProblem));
PETSC_EXTERN PetscErrorCode SVPHRegisterAll(void);
PETSC_EXTERN PetscErrorCode SVPHRegisteredNames(const char[], char *, size_t);

/* Kernel access for scripting and tests */
PETSC_EXTERN PetscErrorCode SVPHKernelCreate(const char[], SVPHKernel *);
PETSC_EXTERN PetscErrorCode SVPHKernelDestroy(SVPHKernel *);
PETSC_EXTERN PetscErrorCode SVPHKernelGetExtent(SVPHKernel, PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHKernelEvaluate(SVPHKernel, PetscInt, PetscReal, PetscReal *, PetscReal *);

/* Geometry and point-interpolation access (tests, scripting) */
PETSC_EXTERN PetscErrorCode SVPHGetLocalSize(SVPH, PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHGetCellGeometry(SVPH, const PetscReal **, const PetscReal **);
PETSC_EXTERN PetscErrorCode SVPHGetFaces(SVPH, PetscInt *, const PetscInt **, const PetscInt **, const PetscReal **, const PetscReal **);
PETSC_EXTERN PetscErrorCode SVPHGetFaceTags(SVPH, const PetscInt **);
PETSC_EXTERN PetscErrorCode SVPHGetGeometry(SVPH, Vec *, Vec *);
PETSC_EXTERN PetscErrorCode SVPHGetCellPolygons(SVPH, PetscInt *, const PetscReal **, const PetscInt **, const PetscInt **);
PETSC_EXTERN PetscErrorCode SVPHGetTessellationStats(SVPH, PetscInt *, PetscInt *, PetscInt *, PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHInterpolateAtParticles(SVPH, PetscBool, const PetscReal[], PetscReal[], PetscReal[]);
PETSC_EXTERN PetscErrorCode SVPHGetParticleField(SVPH, const char[], PetscInt *, const PetscReal **);
PETSC_EXTERN PetscErrorCode SVPHGetParticleIntField(SVPH, const char[], const PetscInt **);
PETSC_EXTERN PetscErrorCode SVPHGetNumFields(PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHGetFieldInfo(PetscInt, const char **, PetscInt *, PetscBool *);

#endif
