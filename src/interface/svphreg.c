/* svphreg.c - the registries of methods and problems, and one line per built-in of every family. */
#include <svph/private/smoothingimpl.h>

PetscFunctionList SVPHMethodList = NULL, SVPHProblemList = NULL;

PETSC_EXTERN PetscErrorCode SVPHEOSCreate_Ideal(SVPHEOS);
PETSC_EXTERN PetscErrorCode SVPHViscosityCreate_None(SVPHViscosity);
PETSC_EXTERN PetscErrorCode SVPHViscosityCreate_Talk(SVPHViscosity);
PETSC_EXTERN PetscErrorCode SVPHViscosityCreate_MG(SVPHViscosity);
PETSC_EXTERN PetscErrorCode SVPHViscosityCreate_Tensor(SVPHViscosity);
PETSC_EXTERN PetscErrorCode SVPHMethodCreate_SVPH(SVPHMethod);
PETSC_EXTERN PetscErrorCode SVPHMethodCreate_SPH(SVPHMethod);
PETSC_EXTERN PetscErrorCode SVPHMethodCreate_ASPH(SVPHMethod);
PETSC_EXTERN PetscErrorCode SVPHProblemCreate_Riemann(SVPHProblem);
PETSC_EXTERN PetscErrorCode SVPHProblemCreate_Noh(SVPHProblem);
PETSC_EXTERN PetscErrorCode SVPHProblemCreate_Points(SVPHProblem);
PETSC_EXTERN PetscErrorCode SVPHProblemCreate_Sedov(SVPHProblem);
PETSC_EXTERN PetscErrorCode SVPHProblemCreate_Gresho(SVPHProblem);
PETSC_EXTERN PetscErrorCode SVPHProblemCreate_KH(SVPHProblem);
PETSC_EXTERN PetscErrorCode SVPHProblemCreate_TriplePoint(SVPHProblem);

/* Built-ins; called once from SVPHInitializePackage() */
PetscErrorCode SVPHRegisterAll_Private(void)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFunctionListAdd(&SVPHEOSList, SVPHEOSIDEAL, SVPHEOSCreate_Ideal));
  PetscCall(PetscFunctionListAdd(&SVPHViscosityList, SVPHVISCNONE, SVPHViscosityCreate_None));
  PetscCall(PetscFunctionListAdd(&SVPHViscosityList, SVPHVISCTALK, SVPHViscosityCreate_Talk));
  PetscCall(PetscFunctionListAdd(&SVPHViscosityList, SVPHVISCMG, SVPHViscosityCreate_MG));
  PetscCall(PetscFunctionListAdd(&SVPHViscosityList, SVPHVISCTENSOR, SVPHViscosityCreate_Tensor));
  PetscCall(PetscFunctionListAdd(&SVPHMethodList, SVPHMETHODSVPH, SVPHMethodCreate_SVPH));
  PetscCall(PetscFunctionListAdd(&SVPHMethodList, SVPHMETHODSPH, SVPHMethodCreate_SPH));
  PetscCall(PetscFunctionListAdd(&SVPHMethodList, SVPHMETHODASPH, SVPHMethodCreate_ASPH));
  PetscCall(PetscFunctionListAdd(&SVPHProblemList, SVPHPROBLEMRIEMANN, SVPHProblemCreate_Riemann));
  PetscCall(PetscFunctionListAdd(&SVPHProblemList, SVPHPROBLEMNOH, SVPHProblemCreate_Noh));
  PetscCall(PetscFunctionListAdd(&SVPHProblemList, SVPHPROBLEMPOINTS, SVPHProblemCreate_Points));
  PetscCall(PetscFunctionListAdd(&SVPHProblemList, SVPHPROBLEMSEDOV, SVPHProblemCreate_Sedov));
  PetscCall(PetscFunctionListAdd(&SVPHProblemList, SVPHPROBLEMGRESHO, SVPHProblemCreate_Gresho));
  PetscCall(PetscFunctionListAdd(&SVPHProblemList, SVPHPROBLEMKH, SVPHProblemCreate_KH));
  PetscCall(PetscFunctionListAdd(&SVPHProblemList, SVPHPROBLEMTRIPLEPOINT, SVPHProblemCreate_TriplePoint));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHRegisterAll - registers every built-in kernel, EOS, viscosity, method, problem and the TS type "svph"

   Not Collective

   Level: advanced
@*/
PetscErrorCode SVPHRegisterAll(void)
{
  PetscFunctionBeginUser;
  PetscCall(SVPHInitializePackage());
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHMethodRegister - adds a hydrodynamics method, selectable with -svph_method_type

   Level: advanced
@*/
PetscErrorCode SVPHMethodRegister(const char name[], PetscErrorCode (*create)(SVPHMethod))
{
  PetscFunctionBeginUser;
  PetscCall(SVPHInitializePackage());
  PetscCall(PetscFunctionListAdd(&SVPHMethodList, name, create));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHProblemTakeResolution - a problem's SetFromOptions: -svph_problem_n, if given, sets the problem's
   own resolution knob (a lattice side, a ring count); given together with the knob, the two must agree

   Input Parameters:
+  svph - the solver (svph->n_global holds -svph_problem_n)
.  nset - whether -svph_problem_n was given
.  opt - the knob's option name, e.g. "-svph_gresho_nx"
.  optset - whether the knob was given
-  what - what both set, for the message: "(for <what>; give one)"

   Input/Output Parameter:
.  knob - the knob's value

   Level: developer
@*/
PetscErrorCode SVPHProblemTakeResolution(SVPH svph, PetscBool nset, const char opt[], PetscBool optset, const char what[], PetscInt *knob)
{
  PetscFunctionBeginUser;
  if (!nset) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCheck(!optset || *knob == svph->n_global, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_problem_n %" PetscInt_FMT " contradicts %s %" PetscInt_FMT " (for %s; give one)", svph->n_global, opt, *knob, what);
  *knob = svph->n_global;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHProblemRegister - adds a problem (scene), selectable with -svph_problem_type

   Level: advanced
@*/
PetscErrorCode SVPHProblemRegister(const char name[], PetscErrorCode (*create)(SVPHProblem))
{
  PetscFunctionBeginUser;
  PetscCall(SVPHInitializePackage());
  PetscCall(PetscFunctionListAdd(&SVPHProblemList, name, create));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHFunctionListNames - the names registered in a family's list, comma separated, for the message
   that refuses an unknown type (what the user can choose instead)

   Not Collective

   Input Parameters:
+  list - the family's list (SVPHMethodList, ...)
-  len - the size of names[]

   Output Parameter:
.  names - "a, b, c" (cut at len)

   Level: developer
@*/
PetscErrorCode SVPHFunctionListNames(PetscFunctionList list, size_t len, char names[])
{
  const char **array;
  int          n;

  PetscFunctionBeginUser;
  names[0] = 0;
  PetscCall(PetscFunctionListGet(list, &array, &n));
  for (int k = 0; k < n; k++) {
    if (!array[k] || !array[k][0]) continue;
    if (names[0]) PetscCall(PetscStrlcat(names, ", ", len));
    PetscCall(PetscStrlcat(names, array[k], len));
  }
  PetscCall(PetscFree(array));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHMethodCreate(const char type[], SVPHMethod *m)
{
  PetscErrorCode (*create)(SVPHMethod);

  PetscFunctionBeginUser;
  PetscCall(PetscFunctionListFind(SVPHMethodList, type, &create));
  if (!create) {
    char names[256];
    PetscCall(SVPHFunctionListNames(SVPHMethodList, sizeof(names), names));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown method type \"%s\" (-svph_method_type); registered: %s", type, names);
  }
  PetscCall(PetscNew(m));
  PetscCall(PetscStrncpy((*m)->type, type, sizeof((*m)->type)));
  PetscCall((*create)(*m));
  PetscCheck((*m)->ops.rhs && (*m)->ops.smoothing && (*m)->ops.timestep, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Method %s must set the rhs, smoothing and timestep ops", type);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHMethodDestroy(SVPHMethod *m)
{
  PetscFunctionBeginUser;
  if (!*m) PetscFunctionReturn(PETSC_SUCCESS);
  if ((*m)->ops.destroy) PetscCall((*m)->ops.destroy(*m));
  PetscCall(PetscFree(*m));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHProblemCreate(const char type[], SVPHProblem *pr)
{
  PetscErrorCode (*create)(SVPHProblem);

  PetscFunctionBeginUser;
  PetscCall(PetscFunctionListFind(SVPHProblemList, type, &create));
  if (!create) {
    char names[256];
    PetscCall(SVPHFunctionListNames(SVPHProblemList, sizeof(names), names));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown problem type \"%s\" (-svph_problem_type); registered: %s", type, names);
  }
  PetscCall(PetscNew(pr));
  PetscCall(PetscStrncpy((*pr)->type, type, sizeof((*pr)->type)));
  PetscCall((*create)(*pr));
  PetscCheck((*pr)->ops.setup && (*pr)->ops.particles, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Problem %s must set the setup and particles ops", type);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHProblemDestroy(SVPHProblem *pr)
{
  PetscFunctionBeginUser;
  if (!*pr) PetscFunctionReturn(PETSC_SUCCESS);
  if ((*pr)->ops.destroy) PetscCall((*pr)->ops.destroy(*pr));
  PetscCall(PetscFree(*pr));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHRegisteredNames - the registered type names of one family, comma separated

   Input Parameter:
.  family - "kernel", "eos", "visc", "method" or "problem"

   Level: intermediate
@*/
PetscErrorCode SVPHRegisteredNames(const char family[], char *buf, size_t len)
{
  PetscFunctionList list = NULL;
  PetscBool         f;
  const char      **names;
  int               n;

  PetscFunctionBeginUser;
  PetscCall(SVPHInitializePackage());
  PetscCall(PetscStrcmp(family, "kernel", &f));
  if (f) list = SVPHKernelList;
  PetscCall(PetscStrcmp(family, "eos", &f));
  if (f) list = SVPHEOSList;
  PetscCall(PetscStrcmp(family, "visc", &f));
  if (f) list = SVPHViscosityList;
  PetscCall(PetscStrcmp(family, "method", &f));
  if (f) list = SVPHMethodList;
  PetscCall(PetscStrcmp(family, "problem", &f));
  if (f) list = SVPHProblemList;
  PetscCheck(list, PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown family \"%s\": kernel, eos, visc, method or problem", family);
  PetscCall(PetscFunctionListGet(list, &names, &n));
  buf[0] = 0;
  for (int i = 0; i < n; i++) {
    if (i) PetscCall(PetscStrlcat(buf, ",", len));
    PetscCall(PetscStrlcat(buf, names[i], len));
  }
  PetscCall(PetscFree(names));
  PetscFunctionReturn(PETSC_SUCCESS);
}
