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

/* The svph version, written into checkpoints (src/io/checkpoint.c) */
#define SVPH_VERSION_MAJOR    0
#define SVPH_VERSION_MINOR    9
#define SVPH_VERSION_SUBMINOR 0
#define SVPH_VERSION_STRING   "0.9.0"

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
#define SVPHPROBLEMGRESHO "gresho"
#define SVPHPROBLEMKH "kh"

/* The compatible predictor-corrector, registered as a TS type */
#define TSSVPH "svph"

PETSC_EXTERN PetscErrorCode SVPHInitializePackage(void);
PETSC_EXTERN void           SVPHProgressInterrupt(void);
PETSC_EXTERN PetscErrorCode SVPHFinalizePackage(void);

PETSC_EXTERN PetscErrorCode SVPHCreate(MPI_Comm, SVPH *);
PETSC_EXTERN PetscErrorCode SVPHSetFromOptions(SVPH);
PETSC_EXTERN PetscErrorCode SVPHSetInitialParticles(SVPH, PetscInt, const PetscReal[], const PetscReal[], const PetscReal[], const PetscReal[], const PetscReal[], const PetscInt[]);
PETSC_EXTERN PetscErrorCode SVPHSetUp(SVPH);
PETSC_EXTERN PetscErrorCode SVPHSolve(SVPH);
PETSC_EXTERN PetscErrorCode SVPHSolveTo(SVPH, PetscReal, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHGetDivergence(SVPH, PetscBool *, PetscReal *, PetscInt *, PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHView(SVPH, PetscViewer);
PETSC_EXTERN PetscErrorCode SVPHDestroy(SVPH *);

PETSC_EXTERN PetscErrorCode SVPHGetTS(SVPH, TS *);
PETSC_EXTERN PetscErrorCode SVPHGetSwarm(SVPH, DM *);
PETSC_EXTERN PetscErrorCode SVPHGetTessellation(SVPH, DM *);
PETSC_EXTERN PetscErrorCode SVPHGetDimension(SVPH, PetscInt *);

/*S
   SVPHDomain - the domain of a scene: the box [lo, hi] per axis with a boundary kind per side, the
   tessellation box, and in 2D an optional convex polygon, kept also as half-spaces (src/interface/domain.c)

   Level: intermediate

.seealso: `SVPHGetDomain()`, `SVPHDomainCreate()`, `SVPHDomainLocate()`
S*/
typedef struct _n_SVPHDomain *SVPHDomain;

/*E
   SVPHBoundaryType - the kind of one side of the domain box

$  SVPH_BC_WALL     - reflecting wall: mirror images (ghosts), particles mirrored back after a step
$  SVPH_BC_PERIODIC - periodic: translated images; both sides of the axis are periodic
$  SVPH_BC_OPEN     - open: no images; cells end at the clip polygon (or at void generators)

   Level: intermediate

.seealso: `SVPHDomainSetBoundary()`
E*/
typedef enum {
  SVPH_BC_WALL,
  SVPH_BC_PERIODIC,
  SVPH_BC_OPEN
} SVPHBoundaryType;
PETSC_EXTERN const char *const SVPHBoundaryTypes[];

/*E
   SVPHDomainRegion - the region SVPHDomainLocate() tests a point against

$  SVPH_REGION_DOMAIN       - where the particles must stay: the polygon (2D, if set), else the box
$                             [lo, hi] at its wall sides (a periodic side wraps, an open side confines nothing)
$  SVPH_REGION_TESSELLATION - what the tessellation covers: the polygon (2D, if set), else the
$                             tessellation box, every side

   Level: intermediate

.seealso: `SVPHDomainLocate()`
E*/
typedef enum {
  SVPH_REGION_DOMAIN,
  SVPH_REGION_TESSELLATION
} SVPHDomainRegion;
PETSC_EXTERN const char *const SVPHDomainRegions[];

PETSC_EXTERN PetscErrorCode SVPHGetDomain(SVPH, SVPHDomain *);
PETSC_EXTERN PetscErrorCode SVPHDomainCreate(PetscInt, SVPHDomain *);
PETSC_EXTERN PetscErrorCode SVPHDomainDestroy(SVPHDomain *);
PETSC_EXTERN PetscErrorCode SVPHDomainSetDimension(SVPHDomain, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHDomainGetDimension(SVPHDomain, PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHDomainSetBox(SVPHDomain, const PetscReal[], const PetscReal[]);
PETSC_EXTERN PetscErrorCode SVPHDomainGetBox(SVPHDomain, const PetscReal **, const PetscReal **);
PETSC_EXTERN PetscErrorCode SVPHDomainSetBoundary(SVPHDomain, PetscInt, PetscInt, SVPHBoundaryType);
PETSC_EXTERN PetscErrorCode SVPHDomainGetBoundary(SVPHDomain, PetscInt, PetscInt, SVPHBoundaryType *);
PETSC_EXTERN PetscErrorCode SVPHDomainHasBoundary(SVPHDomain, SVPHBoundaryType, PetscBool *);
PETSC_EXTERN PetscErrorCode SVPHDomainGetWalls(SVPHDomain, PetscBool[][2]);
PETSC_EXTERN PetscErrorCode SVPHDomainSetTessellationBox(SVPHDomain, const PetscReal[], const PetscReal[]);
PETSC_EXTERN PetscErrorCode SVPHDomainSetPeriodicBox(SVPHDomain, const PetscReal[], const PetscReal[]);
PETSC_EXTERN PetscErrorCode SVPHDomainGetTessellationBox(SVPHDomain, const PetscReal **, const PetscReal **);
PETSC_EXTERN PetscErrorCode SVPHDomainSetPolygon(SVPHDomain, PetscInt, const PetscReal[]);
PETSC_EXTERN PetscErrorCode SVPHDomainGetPolygon(SVPHDomain, PetscInt *, const PetscReal **);
PETSC_EXTERN PetscErrorCode SVPHDomainGetClipPolygon(SVPHDomain, PetscInt *, const PetscReal **);
PETSC_EXTERN PetscErrorCode SVPHDomainSetPolyhedron(SVPHDomain, PetscInt, const PetscReal[]);
PETSC_EXTERN PetscErrorCode SVPHDomainGetPolyhedron(SVPHDomain, PetscInt *, const PetscReal **, PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHDomainGetPolyhedronFace(SVPHDomain, PetscInt, PetscInt *, const PetscReal **);
PETSC_EXTERN PetscErrorCode SVPHDomainGetVolume(SVPHDomain, PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHDomainGetHalfSpace(SVPHDomain, PetscInt, PetscReal[], PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHDomainGetTolerance(SVPHDomain, PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHDomainLocate(SVPHDomain, SVPHDomainRegion, const PetscReal[], PetscReal, PetscBool *, PetscInt *, PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHDomainSetUp(SVPHDomain);
PETSC_EXTERN PetscErrorCode SVPHDomainView(SVPHDomain, PetscViewer);

/* Report: errors against the exact solution, conservation drifts, run time */
PETSC_EXTERN PetscErrorCode SVPHReportView(SVPH, PetscViewer);
PETSC_EXTERN PetscErrorCode SVPHReportGetJSON(SVPH, const char **);
PETSC_EXTERN PetscErrorCode SVPHParticlesView(SVPH, PetscViewer);
PETSC_EXTERN PetscErrorCode SVPHVoronoiViewVTU(SVPH, const char[]);
PETSC_EXTERN PetscErrorCode SVPHCheckpointWrite(SVPH, const char[]);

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
PETSC_EXTERN PetscErrorCode SVPHGetCellPolyhedra(SVPH, PetscInt *, const PetscReal **, const PetscInt **, const PetscInt **, const PetscInt **);
PETSC_EXTERN PetscErrorCode SVPHGetTessellationStats(SVPH, PetscInt *, PetscInt *, PetscInt *, PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHInterpolateAtParticles(SVPH, PetscBool, const PetscReal[], PetscReal[], PetscReal[]);
PETSC_EXTERN PetscErrorCode SVPHGetParticleField(SVPH, const char[], PetscInt *, const PetscReal **);
PETSC_EXTERN PetscErrorCode SVPHGetParticleIntField(SVPH, const char[], const PetscInt **);
PETSC_EXTERN PetscErrorCode SVPHGetNumFields(PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHGetFieldInfo(PetscInt, const char **, PetscInt *, PetscBool *);

#endif
