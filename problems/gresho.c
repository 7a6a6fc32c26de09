/* gresho.c - the Gresho-Chan vortex (Gresho & Chan 1990; Liska & Wendroff 2003): a steady, rotating
   ideal gas whose pressure gradient balances the centrifugal force, on a periodic unit box. The exact
   solution is the initial state at every time: a test of how well a method keeps a shear flow in
   balance (SPH's zeroth-order errors show as a noisy, decaying v_phi). */
#include <svph/private/svphimpl.h>

typedef struct {
  PetscInt  nx, n;
  PetscReal rho0, gamma, c[2]; /* gamma: the EOS's, for the exact eps */
} Problem_Gresho;

/* v_phi(r) = 5r (r < 0.2), 2 - 5r (0.2 <= r < 0.4), 0 beyond */
static PetscReal GreshoVphi(PetscReal r)
{
  if (r < 0.2) return 5.0 * r;
  if (r < 0.4) return 2.0 - 5.0 * r;
  return 0.0;
}

/* P(r) from dP/dr = rho v_phi^2 / r with P(0) = 5 (rho = 1): 5 + 12.5 r^2; 9 + 12.5 r^2 - 20 r + 4 ln(5 r);
   3 + 4 ln 2 beyond r = 0.4 (for rho0 != 1 the rise above P(0) = 5 scales with rho0) */
static PetscReal GreshoPressure(PetscReal rho0, PetscReal r)
{
  PetscReal dp;
  if (r < 0.2) dp = 12.5 * r * r;
  else if (r < 0.4) dp = 4.0 + 12.5 * r * r - 20.0 * r + 4.0 * PetscLogReal(5.0 * r);
  else dp = -2.0 + 4.0 * PetscLogReal(2.0);
  return 5.0 + rho0 * dp;
}

static PetscErrorCode SVPHProblemSetFromOptions_Gresho(SVPHProblem pr, SVPH svph, PetscOptionItems *PetscOptionsObject)
{
  Problem_Gresho *gr = (Problem_Gresho *)pr->data;
  PetscBool       nset, nxset;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(PetscOptionsObject->options, PetscOptionsObject->prefix, "-svph_problem_n", &nset));
  PetscOptionsHeadBegin(PetscOptionsObject, "Gresho-Chan vortex");
  PetscCall(PetscOptionsInt("-svph_gresho_nx", "Lattice resolution nx (nx x nx particles on the periodic unit box); -svph_problem_n, if given, sets it too", "", gr->nx, &gr->nx, &nxset));
  PetscCall(PetscOptionsReal("-svph_gresho_rho0", "Density of the gas (the pressure rise above P(0) = 5 scales with it)", "", gr->rho0, &gr->rho0, NULL));
  PetscOptionsHeadEnd();
  PetscCall(SVPHProblemTakeResolution(svph, nset, "-svph_gresho_nx", nxset, "the vortex both give the lattice resolution nx", &gr->nx));
  PetscCheck(gr->nx >= 4 && gr->nx <= 100000, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_gresho_nx %" PetscInt_FMT " must be in [4, 1e5]", gr->nx);
  PetscCheck(gr->rho0 > 0.0 && PetscIsNormalReal(gr->rho0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_gresho_rho0 %g must be > 0", (double)gr->rho0);
  gr->n = gr->nx * gr->nx;
  PetscCall(SVPHEOSIdealSetGamma(svph->eos, 5.0 / 3.0));
  svph->n_global = gr->n;
  svph->dim      = 2;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemSetUp_Gresho(SVPHProblem pr, SVPH svph)
{
  const PetscReal lo[2] = {0.0, 0.0}, hi[2] = {1.0, 1.0};
  SVPHDomain      dom;

  PetscFunctionBeginUser;
  PetscCall(SVPHEOSIdealGetGamma(svph->eos, &((Problem_Gresho *)pr->data)->gamma));
  PetscCall(SVPHGetDomain(svph, &dom));
  PetscCall(SVPHDomainSetPeriodicBox(dom, lo, hi)); /* the periodic unit box; the images reach one period beyond */
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* the exact (steady) state at x: rho0, v = v_phi(r) e_phi about the centre, P(r), eps = P/((gamma-1) rho) */
static PetscErrorCode GreshoState(const Problem_Gresho *gr, const PetscReal x[], PetscReal *rho, PetscReal v[], PetscReal *P, PetscReal *eps)
{
  const PetscReal dx = x[0] - gr->c[0], dy = x[1] - gr->c[1], r = PetscSqrtReal(dx * dx + dy * dy), w = GreshoVphi(r);

  PetscFunctionBeginUser;
  *rho = gr->rho0;
  *P   = GreshoPressure(gr->rho0, r);
  v[0] = r > 0.0 ? -w * dy / r : 0.0;
  v[1] = r > 0.0 ? w * dx / r : 0.0;
  *eps = *P / ((gr->gamma - 1.0) * *rho);
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemParticles_Gresho(SVPHProblem pr, SVPH svph)
{
  Problem_Gresho *gr = (Problem_Gresho *)pr->data;
  const PetscReal dx = 1.0 / gr->nx, mi = gr->rho0 * dx * dx;
  PetscReal      *x, *v, *m, *u, *rho, P;
  PetscInt       *gid, *mat;

  PetscFunctionBeginUser;
  PetscCall(DMSwarmSetLocalSizes(svph->swarm, gr->n, 0));
  PetscCall(SVPHProblemGetFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  for (PetscInt i = 0; i < gr->n; i++) {
    x[2 * i]     = (i % gr->nx + 0.5) * dx;
    x[2 * i + 1] = (i / gr->nx + 0.5) * dx;
    PetscCall(GreshoState(gr, &x[2 * i], &rho[i], &v[2 * i], &P, &u[i]));
    m[i]   = mi;
    gid[i] = i;
    mat[i] = 0;
  }
  PetscCall(SVPHProblemRestoreFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemExact_Gresho(SVPHProblem pr, PetscInt dim, const PetscReal x[], PetscReal t, PetscReal *rho, PetscReal v[], PetscReal *P, PetscReal *eps)
{
  Problem_Gresho *gr = (Problem_Gresho *)pr->data;
  PetscReal       y[2] = {x[0], x[1]};

  PetscFunctionBeginUser;
  (void)t;
  (void)dim;
  PetscCall(GreshoState(gr, y, rho, v, P, eps));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* the norms: the vortex and a margin of gas at rest, r <= 0.5 (the inscribed disk of the box) */
static PetscBool SVPHProblemInErrorRegion_Gresho(SVPHProblem pr, PetscInt dim, const PetscReal x[], PetscReal t)
{
  Problem_Gresho *gr = (Problem_Gresho *)pr->data;
  const PetscReal dx = x[0] - gr->c[0], dy = x[1] - gr->c[1];

  (void)dim;
  (void)t;
  return (PetscBool)(dx * dx + dy * dy <= 0.25);
}

/* Diagnostics: L1 of v_phi and of v_r against the exact profile over r <= 0.5 (volume-weighted),
   the kinetic energy against its exact (constant) value, the peak v_phi (exact 1 at r = 0.2) */
static PetscErrorCode SVPHProblemDiagnostics_Gresho(SVPHProblem pr, SVPH svph, char *buf, size_t len)
{
  Problem_Gresho *gr = (Problem_Gresho *)pr->data;
  SVPHParticles   p  = svph->p;
  PetscReal       l[4] = {0, 0, 0, 0}, g[4], pk = 0.0, gpk, ek0 = 0.0; /* volume, V |dv_phi|, V |v_r| (r <= 0.5), kinetic energy */

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < p->nlocal; i++) {
    const PetscReal *x = &p->x[2 * i], *v = &p->v[2 * i], dx = x[0] - gr->c[0], dy = x[1] - gr->c[1], r = PetscSqrtReal(dx * dx + dy * dy), V = p->vol[i];
    const PetscReal  vphi = r > 0.0 ? (-v[0] * dy + v[1] * dx) / r : 0.0, vr = r > 0.0 ? (v[0] * dx + v[1] * dy) / r : 0.0;
    if (r <= 0.5) {
      l[0] += V;
      l[1] += V * PetscAbsReal(vphi - GreshoVphi(r));
      l[2] += V * PetscAbsReal(vr);
    }
    l[3] += 0.5 * p->m[i] * SVPHDot(2, v, v);
    pk = PetscMax(pk, vphi);
  }
  PetscCall(MPIU_Allreduce(l, g, 4, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)svph)));
  PetscCall(MPIU_Allreduce(&pk, &gpk, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
  /* the exact kinetic energy, (1/2) int rho v^2 dA = rho0 pi int_0^0.4 v_phi^2 r dr
     = rho0 pi (25 a^4/4 + [2 r^2 - 20 r^3/3 + 25 r^4/4]_a^b), a = 0.2, b = 0.4: 0.0837758 rho0 */
  {
    const PetscReal a = 0.2, b = 0.4;
    ek0 = PETSC_PI * gr->rho0 * (6.25 * a * a * a * a + (2.0 * b * b - 20.0 / 3.0 * b * b * b + 6.25 * b * b * b * b) - (2.0 * a * a - 20.0 / 3.0 * a * a * a + 6.25 * a * a * a * a));
  }
  PetscCall(PetscSNPrintf(buf, len, "\"L1_vphi\": %.10g, \"L1_vr\": %.10g, \"vphi_max\": %.10g, \"vphi_max_exact\": 1, \"energy_kinetic\": %.10g, \"energy_kinetic_exact\": %.10g", (double)(g[0] > 0 ? g[1] / g[0] : -1.0), (double)(g[0] > 0 ? g[2] / g[0] : -1.0), (double)gpk, (double)g[3], (double)ek0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemParams_Gresho(SVPHProblem pr, char *buf, size_t len)
{
  Problem_Gresho *gr = (Problem_Gresho *)pr->data;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(buf, len, "\"rho0\": %.17g, \"center\": [0.5, 0.5], \"p_center\": 5, \"seeding\": \"lattice\", \"nx\": %" PetscInt_FMT ", \"n\": %" PetscInt_FMT ", \"boundaries\": \"periodic\"", (double)gr->rho0, gr->nx, gr->n));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemView_Gresho(SVPHProblem pr, PetscViewer viewer)
{
  Problem_Gresho *gr = (Problem_Gresho *)pr->data;

  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Gresho-Chan vortex: rho0 %g, P(0) = 5, %" PetscInt_FMT "^2 lattice on the periodic unit box\n", (double)gr->rho0, gr->nx));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemDestroy_Gresho(SVPHProblem pr)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(pr->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHPROBLEMGRESHO - "gresho": the Gresho-Chan vortex, a steady rotating gas on the periodic unit box

   Options Database Keys:
+  -svph_gresho_nx <50> - lattice resolution (nx x nx particles); -svph_problem_n, if given, sets it too
-  -svph_gresho_rho0 <1> - density

   Notes:
   About the centre (0.5, 0.5): v_phi = 5r (r < 0.2), 2 - 5r (0.2 <= r < 0.4), 0 beyond; rho = rho0;
   P = 5 + rho0 (12.5 r^2), 5 + rho0 (4 + 12.5 r^2 - 20 r + 4 ln 5r), 5 + rho0 (4 ln 2 - 2), which solves
   dP/dr = rho v_phi^2 / r: the state is steady and is its own exact solution at every time. gamma 5/3.
   Cell centres of the nx x nx lattice, masses rho0 / nx^2, periodic on both axes. Norms over r <= 0.5.

   Diagnostics: L1_vphi and L1_vr (volume-weighted over r <= 0.5, against the profile and 0), the
   largest v_phi (exact 1 at r = 0.2), the kinetic energy against its exact constant.

   Level: beginner
M*/
PetscErrorCode SVPHProblemCreate_Gresho(SVPHProblem pr)
{
  Problem_Gresho *gr;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&gr));
  gr->nx                  = 50;
  gr->rho0                = 1.0;
  gr->c[0]                = 0.5;
  gr->c[1]                = 0.5;
  pr->data                = gr;
  pr->t_final             = 1.0;
  pr->ops.setfromoptions  = SVPHProblemSetFromOptions_Gresho;
  pr->ops.setup           = SVPHProblemSetUp_Gresho;
  pr->ops.particles       = SVPHProblemParticles_Gresho;
  pr->ops.exact           = SVPHProblemExact_Gresho;
  pr->ops.in_error_region = SVPHProblemInErrorRegion_Gresho;
  pr->ops.diagnostics     = SVPHProblemDiagnostics_Gresho;
  pr->ops.params          = SVPHProblemParams_Gresho;
  pr->ops.view            = SVPHProblemView_Gresho;
  pr->ops.destroy         = SVPHProblemDestroy_Gresho;
  PetscFunctionReturn(PETSC_SUCCESS);
}
