/* ideal.c - the gamma-law gas P = (gamma - 1) rho u, c^2 = gamma P / rho (method.md 2.2), one gamma
   per material (the triple point, method.md 9.5, has gamma 1.5, 1.5, 1.4). */
#include <svph/private/svphimpl.h>

typedef struct {
  PetscReal *gamma; /* [eos->nmat] */
} EOS_Ideal;

static void SVPHEOSPressure_Ideal(SVPHEOS eos, PetscInt mat, PetscReal rho, PetscReal u, PetscReal *P, PetscReal *cs)
{
  const PetscReal g = ((EOS_Ideal *)eos->data)->gamma[mat];
  *P  = (g - 1.0) * rho * u;
  *cs = PetscSqrtReal(g * (g - 1.0) * PetscMax(u, 0.0));
}

static PetscReal SVPHEOSUFromP_Ideal(SVPHEOS eos, PetscInt mat, PetscReal rho, PetscReal P)
{
  const PetscReal g = ((EOS_Ideal *)eos->data)->gamma[mat];
  return P / ((g - 1.0) * rho);
}

/* Kept: the gammas of the remaining materials; new materials take material 0's */
static PetscErrorCode SVPHEOSSetNumMaterials_Ideal(SVPHEOS eos, PetscInt nmat)
{
  EOS_Ideal *ig = (EOS_Ideal *)eos->data;
  PetscReal *g;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(nmat, &g));
  for (PetscInt k = 0; k < nmat; k++) g[k] = k < eos->nmat ? ig->gamma[k] : ig->gamma[0];
  PetscCall(PetscFree(ig->gamma));
  ig->gamma = g;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* -svph_eos_gamma takes one value (every material) or one per material */
static PetscErrorCode SVPHEOSSetFromOptions_Ideal(SVPHEOS eos, PetscOptionItems *PetscOptionsObject)
{
  EOS_Ideal     *ig   = (EOS_Ideal *)eos->data;
  const PetscInt nmat = eos->nmat;
  PetscInt       n = nmat, ncount = nmat + 1;
  PetscReal     *g, *count;
  PetscBool      set;
  char           help[512] = "Ratio of specific heats gamma (> 1): one value for every material, or one per material";

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc2(nmat, &g, nmat + 1, &count));
  PetscCall(PetscArraycpy(g, ig->gamma, nmat));
  if (nmat > 1) { /* -help prints only the first default of an array option: list them all in the text */
    size_t l;
    PetscCall(PetscStrlen(help, &l));
    PetscCall(PetscSNPrintf(help + l, sizeof(help) - l, " (%" PetscInt_FMT " materials, default", nmat));
    for (PetscInt k = 0; k < nmat; k++) {
      PetscCall(PetscStrlen(help, &l));
      if (l + 40 >= sizeof(help)) break;
      PetscCall(PetscSNPrintf(help + l, sizeof(help) - l, "%s%g", k ? "," : " ", (double)g[k]));
    }
    PetscCall(PetscStrlcat(help, ")", sizeof(help)));
  }
  /* how many values were given (PetscOptionsRealArray() stops silently at its capacity) */
  PetscCall(PetscOptionsGetRealArray(PetscOptionsObject->options, PetscOptionsObject->prefix, "-svph_eos_gamma", count, &ncount, &set));
  PetscOptionsHeadBegin(PetscOptionsObject, "Ideal-gas EOS");
  PetscCall(PetscOptionsRealArray("-svph_eos_gamma", help, "SVPHEOS", g, &n, &set));
  PetscOptionsHeadEnd();
  if (set) {
    PetscCheck(ncount == 1 || ncount == nmat, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_eos_gamma: %s%" PetscInt_FMT " values for %" PetscInt_FMT " materials; give one value (every material) or %" PetscInt_FMT, ncount > nmat ? "at least " : "", ncount, nmat, nmat);
    if (n == 1)
      for (PetscInt k = 1; k < nmat; k++) g[k] = g[0];
  }
  for (PetscInt k = 0; k < nmat; k++) PetscCheck(g[k] > 1.0 && PetscIsNormalReal(g[k]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_eos_gamma %g (material %" PetscInt_FMT "): the ideal-gas gamma must be a finite number > 1", (double)g[k], k);
  PetscCall(PetscArraycpy(ig->gamma, g, nmat));
  PetscCall(PetscFree2(g, count));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHEOSView_Ideal(SVPHEOS eos, PetscViewer viewer)
{
  const PetscReal *g = ((EOS_Ideal *)eos->data)->gamma;

  PetscFunctionBeginUser;
  if (eos->nmat == 1) PetscCall(PetscViewerASCIIPrintf(viewer, "EOS: ideal gas, gamma = %g\n", (double)g[0]));
  else {
    PetscCall(PetscViewerASCIIPrintf(viewer, "EOS: ideal gas, %" PetscInt_FMT " materials, gamma =", eos->nmat));
    PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_FALSE));
    for (PetscInt k = 0; k < eos->nmat; k++) PetscCall(PetscViewerASCIIPrintf(viewer, "%s %g (material %" PetscInt_FMT ")", k ? "," : "", (double)g[k], k));
    PetscCall(PetscViewerASCIIPrintf(viewer, "\n"));
    PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_TRUE));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* "gamma" (a number) only for one material, as before; "gamma_per_material" always */
static PetscErrorCode SVPHEOSParams_Ideal(SVPHEOS eos, char *buf, size_t len)
{
  const PetscReal *g = ((EOS_Ideal *)eos->data)->gamma;
  size_t           l;

  PetscFunctionBeginUser;
  if (eos->nmat == 1) PetscCall(PetscSNPrintf(buf, len, "\"eos\": \"ideal\", \"gamma\": %.17g, \"n_materials\": 1, \"gamma_per_material\": [", (double)g[0]));
  else PetscCall(PetscSNPrintf(buf, len, "\"eos\": \"ideal\", \"n_materials\": %" PetscInt_FMT ", \"gamma_per_material\": [", eos->nmat));
  for (PetscInt k = 0; k < eos->nmat; k++) {
    PetscCall(PetscStrlen(buf, &l));
    PetscCheck(l + 32 < len, PETSC_COMM_SELF, PETSC_ERR_PLIB, "EOS params: %" PetscInt_FMT " materials do not fit the JSON buffer", eos->nmat);
    PetscCall(PetscSNPrintf(buf + l, len - l, "%s%.17g", k ? ", " : "", (double)g[k]));
  }
  PetscCall(PetscStrlcat(buf, "]", len));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHEOSDestroy_Ideal(SVPHEOS eos)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(((EOS_Ideal *)eos->data)->gamma));
  PetscCall(PetscFree(eos->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHEOSIDEAL - the gamma-law ideal gas, P = (gamma - 1) rho u, c^2 = gamma (gamma - 1) u, with one gamma per material

   Options Database Key:
.  -svph_eos_gamma <1.4> - ratio of specific heats (> 1): one value for every material, or a comma-separated
   list with one value per material (e.g. 1.5,1.5,1.4 for the triple point)

   Notes:
   The problem declares its number of materials (`SVPHEOSSetNumMaterials()`) and its default gamma of each
   (`SVPHEOSIdealSetGamma()` for all, `SVPHEOSIdealSetMaterialGamma()` for one) before the option is read; a
   list of another length is an error. Each particle's field mat selects its gamma.

   Level: beginner

.seealso: `SVPHEOSIdealGetGamma()`, `SVPHEOSIdealGetMaterialGamma()`, `SVPHEOSSetNumMaterials()`
M*/
PetscErrorCode SVPHEOSCreate_Ideal(SVPHEOS eos)
{
  EOS_Ideal *ig;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&ig));
  PetscCall(PetscMalloc1(eos->nmat, &ig->gamma));
  for (PetscInt k = 0; k < eos->nmat; k++) ig->gamma[k] = 1.4;
  eos->data                = ig;
  eos->ops.pressure        = SVPHEOSPressure_Ideal;
  eos->ops.u_from_p        = SVPHEOSUFromP_Ideal;
  eos->ops.setnummaterials = SVPHEOSSetNumMaterials_Ideal;
  eos->ops.setfromoptions  = SVPHEOSSetFromOptions_Ideal;
  eos->ops.view            = SVPHEOSView_Ideal;
  eos->ops.params          = SVPHEOSParams_Ideal;
  eos->ops.destroy         = SVPHEOSDestroy_Ideal;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode EOSIdealCheck(SVPHEOS eos, const char *what)
{
  PetscBool isideal;

  PetscFunctionBeginUser;
  PetscCall(PetscStrcmp(eos->type, SVPHEOSIDEAL, &isideal));
  PetscCheck(isideal, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s needs -svph_eos_type ideal, not %s", what, eos->type);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHEOSIdealGetGamma - the gamma of a single-material ideal-gas EOS (problems need it for their exact solutions)

   Not Collective

   Level: intermediate

.seealso: `SVPHEOSIdealGetMaterialGamma()`
@*/
PetscErrorCode SVPHEOSIdealGetGamma(SVPHEOS eos, PetscReal *gamma)
{
  PetscFunctionBeginUser;
  PetscCall(EOSIdealCheck(eos, "This problem's exact solution"));
  PetscCheck(eos->nmat == 1, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "SVPHEOSIdealGetGamma(): the EOS serves %" PetscInt_FMT " materials; ask for one with SVPHEOSIdealGetMaterialGamma()", eos->nmat);
  *gamma = ((EOS_Ideal *)eos->data)->gamma[0];
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHEOSIdealGetMaterialGamma - the gamma of one material of an ideal-gas EOS

   Not Collective

   Level: intermediate

.seealso: `SVPHEOSIdealGetGamma()`, `SVPHEOSIdealSetMaterialGamma()`
@*/
PetscErrorCode SVPHEOSIdealGetMaterialGamma(SVPHEOS eos, PetscInt mat, PetscReal *gamma)
{
  PetscFunctionBeginUser;
  PetscCall(EOSIdealCheck(eos, "SVPHEOSIdealGetMaterialGamma()"));
  PetscCheck(mat >= 0 && mat < eos->nmat, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Material %" PetscInt_FMT ": the EOS serves materials 0 .. %" PetscInt_FMT, mat, eos->nmat - 1);
  *gamma = ((EOS_Ideal *)eos->data)->gamma[mat];
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Problems set their default gamma (every material) before options are read; a no-op for other EOS types. */
PetscErrorCode SVPHEOSIdealSetGamma(SVPHEOS eos, PetscReal gamma)
{
  PetscBool isideal;

  PetscFunctionBeginUser;
  PetscCall(PetscStrcmp(eos->type, SVPHEOSIDEAL, &isideal));
  if (isideal)
    for (PetscInt k = 0; k < eos->nmat; k++) ((EOS_Ideal *)eos->data)->gamma[k] = gamma;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The default gamma of one material (after SVPHEOSSetNumMaterials()); a no-op for other EOS types. */
PetscErrorCode SVPHEOSIdealSetMaterialGamma(SVPHEOS eos, PetscInt mat, PetscReal gamma)
{
  PetscBool isideal;

  PetscFunctionBeginUser;
  PetscCall(PetscStrcmp(eos->type, SVPHEOSIDEAL, &isideal));
  if (!isideal) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCheck(mat >= 0 && mat < eos->nmat, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Material %" PetscInt_FMT ": the EOS serves materials 0 .. %" PetscInt_FMT " (call SVPHEOSSetNumMaterials() first)", mat, eos->nmat - 1);
  ((EOS_Ideal *)eos->data)->gamma[mat] = gamma;
  PetscFunctionReturn(PETSC_SUCCESS);
}
