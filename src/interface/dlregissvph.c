/* dlregissvph.c - package initialisation: class id, log events and stages, registries, citations. */
#include <svph/private/svphimpl.h>

PetscClassId  SVPH_CLASSID;
PetscLogEvent SVPH_StateUpdate, SVPH_Ghosts, SVPH_Halo, SVPH_VorBuild, SVPH_VorPlex, SVPH_VorCGAL, SVPH_VorCircum, SVPH_VorCells, SVPH_VorGeom;
PetscLogEvent SVPH_Neighbors, SVPH_Smoothing, SVPH_EOS, SVPH_FacePressure, SVPH_Viscosity, SVPH_Force;
PetscLogEvent SVPH_Density, SVPH_Energy, SVPH_Timestep, SVPH_Report, SVPH_Output, SVPH_HaloExchange, SVPH_Migrate, SVPH_Checkpoint;
PetscLogStage SVPH_StageSetup, SVPH_StageSolve, SVPH_StageOutput;

static PetscBool SVPHPackageInitialized = PETSC_FALSE;

static const char citation_owen2013[] = "@misc{Owen2013SVPH,\n"
                                        "  author = {J. Michael Owen},\n"
                                        "  title  = {Smoothed Voronoi Particle Hydrodynamics: a new meshless method},\n"
                                        "  note   = {Multimat 2013, LLNL-PRES-643294},\n"
                                        "  year   = {2013}\n}\n";
static PetscBool   cited_owen2013  = PETSC_FALSE;

PETSC_EXTERN PetscErrorCode SVPHKernelRegisterAll_Private(void);
PETSC_EXTERN PetscErrorCode SVPHRegisterAll_Private(void);

/*@C
   SVPHFinalizePackage - frees the registries; called from PetscFinalize()

   Level: developer
@*/
PetscErrorCode SVPHFinalizePackage(void)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFunctionListDestroy(&SVPHKernelList));
  PetscCall(PetscFunctionListDestroy(&SVPHEOSList));
  PetscCall(PetscFunctionListDestroy(&SVPHViscosityList));
  PetscCall(PetscFunctionListDestroy(&SVPHMethodList));
  PetscCall(PetscFunctionListDestroy(&SVPHProblemList));
  SVPHPackageInitialized = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHInitializePackage - registers the SVPH class, its log events and stages, and every built-in type

   Not Collective

   Notes:
   Event names are at most 16 characters (-log_view prints %-16s).

   Level: developer

.seealso: `SVPHCreate()`, `SVPHRegisterAll()`
@*/
PetscErrorCode SVPHInitializePackage(void)
{
  PetscFunctionBeginUser;
  if (SVPHPackageInitialized) PetscFunctionReturn(PETSC_SUCCESS);
  SVPHPackageInitialized = PETSC_TRUE;
  PetscCall(TSInitializePackage());
  PetscCall(DMInitializePackage());
  PetscCall(PetscClassIdRegister("SVPH", &SVPH_CLASSID));
  PetscCall(PetscLogEventRegister("SVPHStateUpdate", SVPH_CLASSID, &SVPH_StateUpdate));
  PetscCall(PetscLogEventRegister("SVPHGhosts", SVPH_CLASSID, &SVPH_Ghosts));
  PetscCall(PetscLogEventRegister("SVPHHalo", SVPH_CLASSID, &SVPH_Halo));
  PetscCall(PetscLogEventRegister("SVPHVorBuild", SVPH_CLASSID, &SVPH_VorBuild));
  PetscCall(PetscLogEventRegister("SVPHVorPlex", SVPH_CLASSID, &SVPH_VorPlex));
  PetscCall(PetscLogEventRegister("SVPHVorCGAL", SVPH_CLASSID, &SVPH_VorCGAL));
  PetscCall(PetscLogEventRegister("SVPHVorCircum", SVPH_CLASSID, &SVPH_VorCircum)); /* 3D: circumcentres, degeneracy rule */
  PetscCall(PetscLogEventRegister("SVPHVorCells", SVPH_CLASSID, &SVPH_VorCells));   /* 3D: polyhedra, clipping */
  PetscCall(PetscLogEventRegister("SVPHVorGeom", SVPH_CLASSID, &SVPH_VorGeom));     /* 3D: face and cell geometry, edges */
  PetscCall(PetscLogEventRegister("SVPHNeighbors", SVPH_CLASSID, &SVPH_Neighbors));
  PetscCall(PetscLogEventRegister("SVPHSmoothing", SVPH_CLASSID, &SVPH_Smoothing));
  PetscCall(PetscLogEventRegister("SVPHEOS", SVPH_CLASSID, &SVPH_EOS));
  PetscCall(PetscLogEventRegister("SVPHFacePressure", SVPH_CLASSID, &SVPH_FacePressure));
  PetscCall(PetscLogEventRegister("SVPHViscosity", SVPH_CLASSID, &SVPH_Viscosity));
  PetscCall(PetscLogEventRegister("SVPHForce", SVPH_CLASSID, &SVPH_Force));
  PetscCall(PetscLogEventRegister("SVPHDensity", SVPH_CLASSID, &SVPH_Density));
  PetscCall(PetscLogEventRegister("SVPHEnergy", SVPH_CLASSID, &SVPH_Energy));
  PetscCall(PetscLogEventRegister("SVPHTimestep", SVPH_CLASSID, &SVPH_Timestep));
  PetscCall(PetscLogEventRegister("SVPHReport", SVPH_CLASSID, &SVPH_Report));
  PetscCall(PetscLogEventRegister("SVPHOutput", SVPH_CLASSID, &SVPH_Output));
  PetscCall(PetscLogEventRegister("SVPHHaloExchange", SVPH_CLASSID, &SVPH_HaloExchange));
  PetscCall(PetscLogEventRegister("SVPHMigrate", SVPH_CLASSID, &SVPH_Migrate));
  PetscCall(PetscLogEventRegister("SVPHCheckpoint", SVPH_CLASSID, &SVPH_Checkpoint));
  PetscCall(PetscLogStageRegister("SVPH Setup", &SVPH_StageSetup));
  PetscCall(PetscLogStageRegister("SVPH Solve", &SVPH_StageSolve));
  PetscCall(PetscLogStageRegister("SVPH Output", &SVPH_StageOutput));
  {
    PetscClassId classids[1] = {SVPH_CLASSID};
    PetscBool    opt, pkg;
    char         logList[256];
    PetscCall(PetscInfoProcessClass("svph", 1, classids));
    PetscCall(PetscOptionsGetString(NULL, NULL, "-log_exclude", logList, sizeof(logList), &opt));
    if (opt) {
      PetscCall(PetscStrInList("svph", logList, ',', &pkg));
      if (pkg) PetscCall(PetscLogEventExcludeClass(SVPH_CLASSID));
    }
  }
  PetscCall(PetscCitationsRegister(citation_owen2013, &cited_owen2013));
  PetscCall(SVPHKernelRegisterAll_Private());
  PetscCall(SVPHRegisterAll_Private());
  PetscCall(TSRegister(TSSVPH, TSCreate_SVPH));
  PetscCall(PetscRegisterFinalize(SVPHFinalizePackage));
  PetscFunctionReturn(PETSC_SUCCESS);
}
