/* kh.c - a Kelvin-Helmholtz shear layer, the smooth, seeded set-up of McNally, Lyra & Passy (2012, ApJS
   201, 18): two streams of density 1 and 2 moving at +-1/2 on the periodic unit box, with smooth
   (exponential) transition layers of width Delta at y = 1/4 and 3/4, seeded by a single mode
   v_y = A sin(4 pi x). The problem is well posed (the layers are resolved), so the growth of the seeded
   mode converges with resolution; its amplitude, measured as McNally et al. do, is the diagnostic. */
#include <svph/private/svphimpl.h>

typedef struct {
  PetscInt  nx, n;
  PetscReal rho1, rho2, u1, u2, delta, amp, P0, gamma;
} Problem_KH;

/* The layered profile of McNally et al. (2012) eq. 1-2 for a quantity with values q1 (outer stream,
   |y - 1/2| > 1/4) and q2 (inner stream): q1 - qm e^{(y - 1/4)/Delta} on [0, 1/4), q2 + qm e^{(1/4 - y)/Delta}
   on [1/4, 1/2), q2 + qm e^{(y - 3/4)/Delta} on [1/2, 3/4), q1 - qm e^{(3/4 - y)/Delta} on [3/4, 1],
   qm = (q1 - q2)/2: continuous, with the mean value at each interface */
static PetscReal KHLayer(PetscReal q1, PetscReal q2, PetscReal delta, PetscReal y)
{
  const PetscReal qm = 0.5 * (q1 - q2);

  y -= PetscFloorReal(y); /* periodic in y */
  if (y < 0.25) return q1 - qm * PetscExpReal((y - 0.25) / delta);
  if (y < 0.5) return q2 + qm * PetscExpReal((0.25 - y) / delta);
  if (y < 0.75) return q2 + qm * PetscExpReal((y - 0.75) / delta);
  return q1 - qm * PetscExpReal((0.75 - y) / delta);
}

static PetscErrorCode SVPHProblemSetFromOptions_KH(SVPHProblem pr, SVPH svph, PetscOptionItems *PetscOptionsObject)
{
  Problem_KH *kh = (Problem_KH *)pr->data;
  PetscBool   nset, nxset;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(PetscOptionsObject->options, PetscOptionsObject->prefix, "-svph_problem_n", &nset));
  PetscOptionsHeadBegin(PetscOptionsObject, "Kelvin-Helmholtz shear layer (McNally et al. 2012)");
  PetscCall(PetscOptionsInt("-svph_kh_nx", "Lattice resolution nx (nx x nx particles on the periodic unit box); -svph_problem_n, if given, sets it too", "", kh->nx, &kh->nx, &nxset));
  PetscCall(PetscOptionsReal("-svph_kh_rho1", "Density of the outer stream (|y - 1/2| > 1/4)", "", kh->rho1, &kh->rho1, NULL));
  PetscCall(PetscOptionsReal("-svph_kh_rho2", "Density of the inner stream", "", kh->rho2, &kh->rho2, NULL));
  PetscCall(PetscOptionsReal("-svph_kh_u1", "x velocity of the outer stream", "", kh->u1, &kh->u1, NULL));
  PetscCall(PetscOptionsReal("-svph_kh_u2", "x velocity of the inner stream", "", kh->u2, &kh->u2, NULL));
  PetscCall(PetscOptionsReal("-svph_kh_delta", "Width Delta of the exponential transition layers", "", kh->delta, &kh->delta, NULL));
  PetscCall(PetscOptionsReal("-svph_kh_amplitude", "Amplitude A of the seed v_y = A sin(4 pi x)", "", kh->amp, &kh->amp, NULL));
  PetscCall(PetscOptionsReal("-svph_kh_pressure", "Uniform pressure", "", kh->P0, &kh->P0, NULL));
  PetscOptionsHeadEnd();
  PetscCall(SVPHProblemTakeResolution(svph, nset, "-svph_kh_nx", nxset, "the shear layer both give the lattice resolution nx", &kh->nx));
  PetscCheck(kh->nx >= 8 && kh->nx <= 100000 && kh->nx % 4 == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_kh_nx %" PetscInt_FMT " must be a multiple of 4 in [8, 1e5] (the layers at y = 1/4 and 3/4 fall between lattice rows)", kh->nx);
  PetscCheck(kh->rho1 > 0.0 && PetscIsNormalReal(kh->rho1), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_kh_rho1 %g must be > 0", (double)kh->rho1);
  PetscCheck(kh->rho2 > 0.0 && PetscIsNormalReal(kh->rho2), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_kh_rho2 %g must be > 0", (double)kh->rho2);
  PetscCheck(kh->delta > 0.0 && kh->delta <= 0.1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_kh_delta %g must be in (0, 0.1] (the layers at 1/4 and 3/4 must stay apart)", (double)kh->delta);
  PetscCheck(kh->P0 > 0.0 && PetscIsNormalReal(kh->P0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_kh_pressure %g must be > 0", (double)kh->P0);
  PetscCheck(PetscIsNormalReal(kh->u1) || kh->u1 == 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_kh_u1 %g must be finite", (double)kh->u1);
  PetscCheck(PetscIsNormalReal(kh->u2) || kh->u2 == 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_kh_u2 %g must be finite", (double)kh->u2);
  PetscCheck((PetscIsNormalReal(kh->amp) || kh->amp == 0.0) && PetscAbsReal(kh->amp) < 0.5, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_kh_amplitude %g must be a finite seed, |A| < 0.5", (double)kh->amp);
  kh->n = kh->nx * kh->nx;
  PetscCall(SVPHEOSIdealSetGamma(svph->eos, 5.0 / 3.0));
  svph->n_global = kh->n;
  svph->dim      = 2;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemSetUp_KH(SVPHProblem pr, SVPH svph)
{
  const PetscReal lo[2] = {0.0, 0.0}, hi[2] = {1.0, 1.0};
  SVPHDomain      dom;

  PetscFunctionBeginUser;
  PetscCall(SVPHEOSIdealGetGamma(svph->eos, &((Problem_KH *)pr->data)->gamma));
  PetscCall(SVPHGetDomain(svph, &dom));
  PetscCall(SVPHDomainSetPeriodicBox(dom, lo, hi)); /* the periodic unit box; the images reach one period beyond */
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Cell centres of the nx x nx lattice; the masses carry the density profile (m = rho(y) dx^2), the
   velocities the streams and the seed, the pressure is uniform */
static PetscErrorCode SVPHProblemParticles_KH(SVPHProblem pr, SVPH svph)
{
  Problem_KH     *kh = (Problem_KH *)pr->data;
  const PetscReal dx = 1.0 / kh->nx;
  PetscReal      *x, *v, *m, *u, *rho;
  PetscInt       *gid, *mat;

  PetscFunctionBeginUser;
  PetscCall(DMSwarmSetLocalSizes(svph->swarm, kh->n, 0));
  PetscCall(SVPHProblemGetFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  for (PetscInt i = 0; i < kh->n; i++) {
    const PetscReal xi = (i % kh->nx + 0.5) * dx, yi = (i / kh->nx + 0.5) * dx;
    x[2 * i]     = xi;
    x[2 * i + 1] = yi;
    rho[i]       = KHLayer(kh->rho1, kh->rho2, kh->delta, yi);
    v[2 * i]     = KHLayer(kh->u1, kh->u2, kh->delta, yi);
    v[2 * i + 1] = kh->amp * PetscSinReal(4.0 * PETSC_PI * xi);
    u[i]         = kh->P0 / ((kh->gamma - 1.0) * rho[i]);
    m[i]         = rho[i] * dx * dx;
    gid[i]       = i;
    mat[i]       = 0;
  }
  PetscCall(SVPHProblemRestoreFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* SVPHKHModeAmplitude - the amplitude of the seeded mode of the shear layer, McNally et al. (2012) eq. 11-13:
   M = 2 sqrt((S/D)^2 + (C/D)^2), with S, C, D the volume integrals of v_y sin(4 pi x) w, v_y cos(4 pi x) w
   and w, w = exp(-4 pi |y - 1/4|) below y = 1/2 and exp(-4 pi |(1 - y) - 1/4|) above (the mode's
   decay away from each layer). Also the mixed mass: the fraction of the mass whose density lies
   between 10 % and 90 % of the way from one stream's density to the other's (collective) */
static PetscErrorCode SVPHKHModeAmplitude(const Problem_KH *kh, SVPH svph, PetscReal *M, PetscReal *mixed)
{
  SVPHParticles   p  = svph->p;
  PetscReal       l[5] = {0, 0, 0, 0, 0}, g[5];
  const PetscReal lo = PetscMin(kh->rho1, kh->rho2), dr = PetscAbsReal(kh->rho2 - kh->rho1);

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < p->nlocal; i++) {
    const PetscReal x = p->x[2 * i], y = p->x[2 * i + 1], vy = p->v[2 * i + 1], V = p->vol[i];
    const PetscReal w = y < 0.5 ? PetscExpReal(-4.0 * PETSC_PI * PetscAbsReal(y - 0.25)) : PetscExpReal(-4.0 * PETSC_PI * PetscAbsReal((1.0 - y) - 0.25));
    const PetscReal f = dr > 0.0 ? (p->rho[i] - lo) / dr : 0.0;
    l[0] += V * vy * PetscSinReal(4.0 * PETSC_PI * x) * w;
    l[1] += V * vy * PetscCosReal(4.0 * PETSC_PI * x) * w;
    l[2] += V * w;
    l[3] += (f > 0.1 && f < 0.9) ? p->m[i] : 0.0;
    l[4] += p->m[i];
  }
  PetscCall(MPIU_Allreduce(l, g, 5, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)svph)));
  *M     = g[2] > 0.0 ? 2.0 * PetscSqrtReal(PetscSqr(g[0] / g[2]) + PetscSqr(g[1] / g[2])) : 0.0;
  *mixed = g[4] > 0.0 ? g[3] / g[4] : 0.0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Diagnostics: the mode amplitude and the mixed-mass fraction of the state reached; the growth rate of
   an inviscid, incompressible vortex sheet with the same streams, sigma = k |u1 - u2| sqrt(rho1 rho2) /
   (rho1 + rho2), k = 4 pi: the smooth layers grow more slowly (an upper bound of the linear phase) */
static PetscErrorCode SVPHProblemDiagnostics_KH(SVPHProblem pr, SVPH svph, char *buf, size_t len)
{
  Problem_KH *kh = (Problem_KH *)pr->data;
  PetscReal   M, mixed, sigma;

  PetscFunctionBeginUser;
  PetscCall(SVPHKHModeAmplitude(kh, svph, &M, &mixed));
  sigma = 4.0 * PETSC_PI * PetscAbsReal(kh->u1 - kh->u2) * PetscSqrtReal(kh->rho1 * kh->rho2) / (kh->rho1 + kh->rho2);
  PetscCall(PetscSNPrintf(buf, len, "\"mode_amplitude\": %.10g, \"mode_amplitude_initial\": %.10g, \"mixed_mass_fraction\": %.10g, \"sheet_growth_rate\": %.10g", (double)M, (double)PetscAbsReal(kh->amp), (double)mixed, (double)sigma));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemParams_KH(SVPHProblem pr, char *buf, size_t len)
{
  Problem_KH *kh = (Problem_KH *)pr->data;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(buf, len, "\"rho1\": %.17g, \"rho2\": %.17g, \"u1\": %.17g, \"u2\": %.17g, \"delta\": %.17g, \"amplitude\": %.17g, \"pressure\": %.17g, \"seeding\": \"lattice\", \"nx\": %" PetscInt_FMT ", \"n\": %" PetscInt_FMT ", \"boundaries\": \"periodic\"", (double)kh->rho1, (double)kh->rho2, (double)kh->u1, (double)kh->u2, (double)kh->delta, (double)kh->amp, (double)kh->P0, kh->nx, kh->n));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemView_KH(SVPHProblem pr, PetscViewer viewer)
{
  Problem_KH *kh = (Problem_KH *)pr->data;

  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Kelvin-Helmholtz shear layer (McNally et al. 2012): rho %g / %g, u %g / %g, Delta %g, seed %g sin(4 pi x), P %g, %" PetscInt_FMT "^2 lattice on the periodic unit box\n", (double)kh->rho1, (double)kh->rho2, (double)kh->u1, (double)kh->u2, (double)kh->delta, (double)kh->amp, (double)kh->P0, kh->nx));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemDestroy_KH(SVPHProblem pr)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(pr->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHPROBLEMKH - "kh": a Kelvin-Helmholtz shear layer with smooth transition layers and a seeded mode
   (McNally, Lyra & Passy 2012), on the periodic unit box

   Options Database Keys:
+  -svph_kh_nx <64> - lattice resolution (nx x nx particles, nx a multiple of 4); -svph_problem_n sets it too
.  -svph_kh_rho1 <1>, -svph_kh_rho2 <2> - densities of the outer and inner streams
.  -svph_kh_u1 <0.5>, -svph_kh_u2 <-0.5> - their x velocities
.  -svph_kh_delta <0.025> - width of the exponential layers
.  -svph_kh_amplitude <0.01> - the seed v_y = A sin(4 pi x)
-  -svph_kh_pressure <2.5> - the uniform pressure

   Notes:
   rho(y) and v_x(y) follow McNally et al.'s eq. 1-2 (exponential layers at y = 1/4 and 3/4, continuous,
   the mean value at each interface), v_y = A sin(4 pi x), P uniform, gamma 5/3. Cell centres of the
   lattice with m = rho(y) dx^2. No exact solution: the diagnostics are the seeded mode's amplitude
   (their eq. 11-13; it starts near A and grows by about an order of magnitude before the billows
   saturate), the mixed-mass fraction, and the vortex-sheet growth rate for comparison.

   Level: beginner
M*/
PetscErrorCode SVPHProblemCreate_KH(SVPHProblem pr)
{
  Problem_KH *kh;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&kh));
  kh->nx              = 64;
  kh->rho1            = 1.0;
  kh->rho2            = 2.0;
  kh->u1              = 0.5;
  kh->u2              = -0.5;
  kh->delta           = 0.025;
  kh->amp             = 0.01;
  kh->P0              = 2.5;
  pr->data            = kh;
  pr->t_final         = 1.5;
  pr->ops.setfromoptions = SVPHProblemSetFromOptions_KH;
  pr->ops.setup          = SVPHProblemSetUp_KH;
  pr->ops.particles      = SVPHProblemParticles_KH;
  pr->ops.diagnostics    = SVPHProblemDiagnostics_KH;
  pr->ops.params         = SVPHProblemParams_KH;
  pr->ops.view           = SVPHProblemView_KH;
  pr->ops.destroy        = SVPHProblemDestroy_KH;
  PetscFunctionReturn(PETSC_SUCCESS);
}
