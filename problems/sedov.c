/* sedov.c - the Sedov-Taylor point blast (method.md 9.7): energy E (full space) released at the
   origin of a cold uniform gas rho0; the simulated sector (the half line x >= 0 in 1D, the quadrant
   x, y >= 0 in 2D, the octant in 3D) holds E/2^nu behind reflecting walls through the origin. Scored against the
   similarity solution (src/exact/sedovexact.c); t_final puts the exact shock at r_s = 0.8. */
#include <svph/private/svphimpl.h>
#include <svph/private/sedovexact.h>

typedef enum { SEDOV_PLANAR, SEDOV_CYLINDRICAL, SEDOV_SPHERICAL } SedovGeometry;
static const char *const SedovGeometries[] = {"planar", "cylindrical", "spherical", "SedovGeometry", "SEDOV_", NULL};
typedef enum { SEDOV_SPIKE_SMOOTH, SEDOV_SPIKE_TOPHAT, SEDOV_SPIKE_POINT } SedovSpike;
static const char *const SedovSpikes[] = {"smooth", "tophat", "point", "SedovSpike", "SEDOV_SPIKE_", NULL};

#define SEDOV_NSECTOR 6 /* angular sectors of 15 degrees for the symmetry measure (2D) */

typedef struct {
  SedovGeometry  geom;
  SedovSpike     spike;
  PetscReal      rho0, p0, E, scale, rs_final;
  PetscInt       nx, dim, n, nspike; /* nspike: particles that received spike energy */
  PetscReal      dx, esector, u0, gamma_tf;
  SVPHSedovExact ex;
} Problem_Sedov;

static PetscErrorCode SVPHProblemSetFromOptions_Sedov(SVPHProblem pr, SVPH svph, PetscOptionItems *PetscOptionsObject)
{
  Problem_Sedov *sd   = (Problem_Sedov *)pr->data;
  PetscEnum      geom = (PetscEnum)sd->geom;
  PetscBool      nset = PETSC_FALSE, nxset = PETSC_FALSE, gset = PETSC_FALSE;
  PetscReal      g    = 5.0 / 3.0;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(PetscOptionsObject->options, PetscOptionsObject->prefix, "-svph_problem_n", &nset));
  PetscOptionsHeadBegin(PetscOptionsObject, "Sedov blast wave");
  PetscCall(PetscOptionsEnum("-svph_sedov_geometry", "planar (1D half line), cylindrical (2D quadrant) or spherical (3D octant)", "", SedovGeometries, geom, &geom, NULL));
  PetscCall(PetscOptionsReal("-svph_sedov_rho0", "Ambient density rho0", "", sd->rho0, &sd->rho0, NULL));
  PetscCall(PetscOptionsReal("-svph_sedov_p0", "Ambient pressure P0 (the exact solution assumes P0 -> 0)", "", sd->p0, &sd->p0, NULL));
  PetscCall(PetscOptionsReal("-svph_sedov_energy", "Blast energy E of the full space (the simulated sector holds E/2^dim)", "", sd->E, &sd->E, NULL));
  PetscCall(PetscOptionsEnum("-svph_sedov_spike", "Energy deposition: smooth (kernel-weighted), tophat (uniform u inside the same support) or point (the particle nearest the origin)", "", SedovSpikes, (PetscEnum)sd->spike, (PetscEnum *)&sd->spike, NULL));
  PetscCall(PetscOptionsReal("-svph_sedov_spike_scale", "Spike width s: weights W(|x|/(s h)), h = n_h dx (smooth); radius kappa s h (tophat)", "", sd->scale, &sd->scale, NULL));
  PetscCall(PetscOptionsReal("-svph_sedov_shock_radius_final", "Exact shock radius at the default final time", "", sd->rs_final, &sd->rs_final, NULL));
  PetscCall(PetscOptionsInt("-svph_sedov_nx", "Lattice resolution nx (nx^dim on [0,1]^dim); -svph_problem_n, if given, sets it too", "", sd->nx, &sd->nx, &nxset));
  PetscOptionsHeadEnd();
  sd->geom = (SedovGeometry)geom;
  PetscCheck(sd->rho0 > 0.0 && PetscIsNormalReal(sd->rho0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_sedov_rho0 %g must be > 0", (double)sd->rho0);
  PetscCheck(sd->p0 >= 0.0 && !PetscIsInfOrNanReal(sd->p0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_sedov_p0 %g must be >= 0", (double)sd->p0);
  PetscCheck(sd->E > 0.0 && PetscIsNormalReal(sd->E), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_sedov_energy %g must be > 0", (double)sd->E);
  PetscCheck(sd->scale > 0.0 && PetscIsNormalReal(sd->scale), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_sedov_spike_scale %g must be > 0", (double)sd->scale);
  PetscCheck(sd->rs_final > 0.0 && sd->rs_final < 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_sedov_shock_radius_final %g must be in (0, 1) (the walls of [0,1]^dim)", (double)sd->rs_final);
  PetscCall(SVPHProblemTakeResolution(svph, nset, "-svph_sedov_nx", nxset, "Sedov both give the lattice resolution nx", &sd->nx));
  PetscCheck(sd->nx >= 2 && sd->nx <= 100000, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_sedov_nx %" PetscInt_FMT " must be in [2, 1e5]", sd->nx);
  sd->dim = sd->geom == SEDOV_PLANAR ? 1 : (sd->geom == SEDOV_CYLINDRICAL ? 2 : 3);
  sd->n   = sd->nx;
  for (PetscInt d = 1; d < sd->dim; d++) sd->n *= sd->nx;
  sd->dx  = 1.0 / sd->nx;
  PetscCall(SVPHEOSIdealSetGamma(svph->eos, 5.0 / 3.0));
  /* The default final time needs alpha(gamma) now, before the EOS reads -svph_eos_gamma: peek at it
     (SetUp checks that the EOS ends up with the same gamma) */
  PetscCall(PetscOptionsGetReal(PetscOptionsObject->options, PetscOptionsObject->prefix, "-svph_eos_gamma", &g, &gset));
  sd->ex.nu    = sd->dim;
  sd->ex.gamma = g;
  sd->ex.rho0  = sd->rho0;
  sd->ex.p0    = sd->p0;
  sd->ex.E     = sd->E;
  PetscCall(SVPHSedovExactSetUp(&sd->ex));
  sd->gamma_tf   = g;
  pr->t_final    = SVPHSedovExactTime(&sd->ex, sd->rs_final);
  svph->n_global = sd->n;
  svph->dim      = sd->dim;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemSetUp_Sedov(SVPHProblem pr, SVPH svph)
{
  Problem_Sedov *sd = (Problem_Sedov *)pr->data;
  PetscReal      g;

  PetscFunctionBeginUser;
  PetscCall(SVPHEOSIdealGetGamma(svph->eos, &g));
  PetscCheck(g == sd->gamma_tf, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "Sedov: the EOS gamma %g differs from the gamma %g the final time was computed with (set gamma with -svph_eos_gamma)", (double)g, (double)sd->gamma_tf);
  { /* walls on the planes through the origin and on the far sides */
    const PetscReal lo[3] = {0.0, 0.0, 0.0}, hi[3] = {1.0, 1.0, 1.0};
    SVPHDomain      dom;
    PetscCall(SVPHGetDomain(svph, &dom));
    PetscCall(SVPHDomainSetBox(dom, lo, hi));
    PetscCall(SVPHDomainSetTessellationBox(dom, lo, hi));
    for (PetscInt d = 0; d < sd->dim; d++) {
      PetscCall(SVPHDomainSetBoundary(dom, d, 0, SVPH_BC_WALL));
      PetscCall(SVPHDomainSetBoundary(dom, d, 1, SVPH_BC_WALL));
    }
  }
  sd->esector = sd->E / PetscPowRealInt(2.0, sd->dim);
  sd->u0      = svph->eos->ops.u_from_p(svph->eos, 0, sd->rho0, sd->p0);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Lattice position of particle i (cell centres of the nx^dim lattice of [0, 1]^dim, x fastest) */
static void SedovPosition(const Problem_Sedov *sd, PetscInt i, PetscReal x[])
{
  for (PetscInt d = 0, k = i; d < sd->dim; d++, k /= sd->nx) x[d] = (k % sd->nx + 0.5) * sd->dx;
}

static PetscErrorCode SVPHProblemParticles_Sedov(SVPHProblem pr, SVPH svph)
{
  Problem_Sedov  *sd = (Problem_Sedov *)pr->data;
  const PetscInt  n = sd->n, dim = sd->dim;
  const PetscReal h = svph->nperh * sd->dx, mi = sd->rho0 * PetscPowRealInt(sd->dx, dim), kappa = svph->kernel->kappa;
  PetscReal      *x, *v, *m, *u, *rho, *w, wsum = 0.0;
  PetscInt       *gid, *mat;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(n, &w));
  sd->nspike = 0;
  for (PetscInt i = 0; i < n; i++) { /* spike weights w_i; the sector energy is shared as m_i u_i = E_s w_i / sum w */
    PetscReal y[SVPH_MAX_DIM], r, W;
    SedovPosition(sd, i, y);
    r = PetscSqrtReal(SVPHDot(dim, y, y));
    switch (sd->spike) {
    case SEDOV_SPIKE_SMOOTH:
      SVPHKernelEval(svph->kernel, dim, r / (sd->scale * h), &W, NULL);
      w[i] = W;
      break;
    case SEDOV_SPIKE_TOPHAT:
      w[i] = r < kappa * sd->scale * h ? mi : 0.0;
      break;
    case SEDOV_SPIKE_POINT:
      w[i] = i == 0 ? 1.0 : 0.0; /* particle 0 sits at (dx/2, ...), nearest the origin */
      break;
    }
    wsum += w[i];
    if (w[i] > 0.0) sd->nspike++;
  }
  PetscCheck(wsum > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_sedov_spike_scale %g: no particle lies within the spike support kappa s h = %g (the nearest is at %g); increase the scale", (double)sd->scale, (double)(kappa * sd->scale * h), (double)(0.5 * sd->dx * PetscSqrtReal((PetscReal)dim)));
  PetscCall(DMSwarmSetLocalSizes(svph->swarm, n, 0));
  PetscCall(SVPHProblemGetFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  for (PetscInt i = 0; i < n; i++) {
    SedovPosition(sd, i, &x[dim * i]);
    for (PetscInt d = 0; d < dim; d++) v[dim * i + d] = 0.0;
    m[i]   = mi;
    rho[i] = sd->rho0;
    u[i]   = sd->u0 + sd->esector * w[i] / (mi * wsum);
    gid[i] = i;
    mat[i] = 0;
  }
  PetscCall(SVPHProblemRestoreFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  PetscCall(PetscFree(w));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemExact_Sedov(SVPHProblem pr, PetscInt dim, const PetscReal x[], PetscReal t, PetscReal *rho, PetscReal v[], PetscReal *P, PetscReal *eps)
{
  Problem_Sedov  *sd = (Problem_Sedov *)pr->data;
  const PetscReal r  = PetscSqrtReal(SVPHDot(dim, x, x));
  PetscReal       vr;

  PetscFunctionBeginUser;
  PetscCall(SVPHSedovExactSample(&sd->ex, r, t, rho, &vr, P, eps));
  for (PetscInt d = 0; d < dim; d++) v[d] = r > 0.0 ? vr * x[d] / r : 0.0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Norms over r in [0.1 r_s, max(1.25 r_s, 0.1)]: the blast and a margin of ambient gas (and a region
   that is not empty at t = 0); the core r < 0.1 r_s is left out because the exact u diverges there
   (rho -> 0 at finite P) */
static PetscBool SVPHProblemInErrorRegion_Sedov(SVPHProblem pr, PetscInt dim, const PetscReal x[], PetscReal t)
{
  Problem_Sedov  *sd = (Problem_Sedov *)pr->data;
  const PetscReal r = PetscSqrtReal(SVPHDot(dim, x, x)), rs = SVPHSedovExactShockRadius(&sd->ex, t);

  /* the blast region; at early times at least the particles of the lattice cell at the centre (r <= 0.1, or
     sqrt(dim) dx on a coarse lattice, where 0.1 holds no particle: an 8^3 octant at t = 0) */
  return (PetscBool)(r >= 0.1 * rs && r <= PetscMax(1.25 * rs, PetscMax(0.1, PetscSqrtReal((PetscReal)dim) * sd->dx)));
}

/* The shock radius of a binned density profile (bin k: volume V[k], sum V rho VR[k], sum V r Vr[k]):
   the half height (peak + rho0)/2 of the jump, found scanning inwards from the outside (the outermost
   non-empty bin at or above it, interpolated linearly towards the next non-empty bin outside); the
   peak is the largest bin mean. -1 if no bin is above rho0. */
static PetscReal SedovCrossing(PetscInt nb, const PetscReal V[], const PetscReal VR[], const PetscReal Vr[], PetscReal rho0, PetscReal *peak, PetscReal *rpeak)
{
  PetscReal pk = -1.0, thr;

  *rpeak = -1.0;
  for (PetscInt k = 0; k < nb; k++)
    if (V[k] > 0.0 && VR[k] / V[k] > pk) {
      pk     = VR[k] / V[k];
      *rpeak = Vr[k] / V[k];
    }
  *peak = pk;
  if (!(pk > rho0)) return -1.0;
  thr = 0.5 * (pk + rho0);
  return SVPHProfileCrossing(nb, V, VR, Vr, thr);
}

/* Diagnostics: the shock radius from the radially binned (bins of dx, volume-weighted) density,
   overall and (2D) in 6 sectors of 15 degrees with their spread (max - min)/mean (3D: 3 sectors of 30
   degrees of the polar angle from the z axis); the peak density
   (largest bin mean and largest particle value) against rho0 (gamma+1)/(gamma-1); the energies */
static PetscErrorCode SVPHProblemDiagnostics_Sedov(SVPHProblem pr, SVPH svph, char *buf, size_t len)
{
  Problem_Sedov  *sd = (Problem_Sedov *)pr->data;
  SVPHParticles   p  = svph->p;
  const PetscInt  dim = sd->dim, ns = dim == 2 ? SEDOV_NSECTOR : (dim == 3 ? 3 : 0), nb = (PetscInt)(PetscSqrtReal((PetscReal)dim) / sd->dx) + 2, nsum = 3 * nb * (ns + 1) + 3;
  const PetscReal g = sd->ex.gamma, rpost = sd->rho0 * (g + 1.0) / (g - 1.0);
  PetscReal       t, rs, *l, *gl, rall, peak, rpeak, pmax = 0.0, gpmax, smin = PETSC_MAX_REAL, smax = -PETSC_MAX_REAL, ssum = 0.0;
  PetscInt        nvalid = 0;
  char            sec[512];
  size_t          off = 0;

  PetscFunctionBeginUser;
  PetscCall(TSGetTime(svph->ts, &t));
  rs = SVPHSedovExactShockRadius(&sd->ex, t);
  PetscCall(PetscCalloc2(nsum, &l, nsum, &gl));
  for (PetscInt i = 0; i < p->nlocal; i++) {
    const PetscReal *x = &p->x[dim * i], r = PetscSqrtReal(SVPHDot(dim, x, x)), V = p->vol[i];
    const PetscInt   k = PetscMin(nb - 1, (PetscInt)(r / sd->dx));
    l[0 * nb + k] += V;
    l[1 * nb + k] += V * p->rho[i];
    l[2 * nb + k] += V * r;
    if (ns) {
      const PetscReal th = dim == 2 ? PetscAtan2Real(x[1], x[0]) : PetscAtan2Real(PetscSqrtReal(x[0] * x[0] + x[1] * x[1]), x[2]); /* 3D: the polar angle */
      const PetscInt  s  = PetscMin(ns - 1, PetscMax(0, (PetscInt)(th / (0.5 * PETSC_PI / ns))));
      PetscReal     *sc = l + 3 * nb * (1 + s);
      sc[k] += V;
      sc[nb + k] += V * p->rho[i];
      sc[2 * nb + k] += V * r;
    }
    pmax = PetscMax(pmax, p->rho[i]);
    l[nsum - 3] += 0.5 * p->m[i] * SVPHDot(dim, &p->v[dim * i], &p->v[dim * i]);
    l[nsum - 2] += p->m[i] * p->eps[i];
    l[nsum - 1] += p->m[i];
  }
  PetscCall(MPIU_Allreduce(l, gl, (PetscMPIInt)nsum, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)svph)));
  PetscCall(MPIU_Allreduce(&pmax, &gpmax, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
  rall   = SedovCrossing(nb, gl, gl + nb, gl + 2 * nb, sd->rho0, &peak, &rpeak);
  sec[0] = 0;
  for (PetscInt s = 0; s < ns; s++) {
    const PetscReal *sc = gl + 3 * nb * (1 + s);
    PetscReal        pk, rp, rsec;
    size_t           m;
    rsec = SedovCrossing(nb, sc, sc + nb, sc + 2 * nb, sd->rho0, &pk, &rp);
    if (rsec >= 0.0) {
      smin = PetscMin(smin, rsec);
      smax = PetscMax(smax, rsec);
      ssum += rsec;
      nvalid++;
    }
    PetscCall(PetscSNPrintf(sec + off, sizeof(sec) - off, "%s%.10g", s ? ", " : "", (double)rsec));
    PetscCall(PetscStrlen(sec, &m));
    off = m;
  }
  {
    const PetscReal spread = ns && nvalid == ns && ssum > 0.0 ? (smax - smin) / (ssum / ns) : -1.0;
    const PetscReal ekin = gl[nsum - 3], eth = gl[nsum - 2], M = gl[nsum - 1];
    PetscCall(PetscSNPrintf(buf, len, "\"shock_radius\": %.10g, \"shock_radius_exact\": %.10g, \"shock_radius_rel_err\": %.10g, \"peak_radius\": %.10g, \"peak_density_binned\": %.10g, \"peak_density_max\": %.10g, \"peak_density_exact\": %.10g, \"shock_radius_sectors\": [%s], \"shock_radius_sector_spread\": %.10g, \"bin_width\": %.10g, \"energy_kinetic\": %.10g, \"energy_thermal\": %.10g, \"energy_total\": %.10g, \"energy_total_exact\": %.10g, \"kinetic_fraction_exact\": %.10g, \"alpha\": %.10g", (double)rall, (double)rs,
                            (double)(rall > 0 ? (rall - rs) / rs : -1.0), (double)rpeak, (double)peak, (double)gpmax, (double)rpost, sec, (double)spread, (double)sd->dx, (double)ekin, (double)eth, (double)(ekin + eth), (double)(sd->esector + sd->u0 * M), (double)sd->ex.ekin, (double)sd->ex.alpha));
  }
  PetscCall(PetscFree2(l, gl));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* JSON fragment; the EOS appends gamma */
static PetscErrorCode SVPHProblemParams_Sedov(SVPHProblem pr, char *buf, size_t len)
{
  Problem_Sedov *sd = (Problem_Sedov *)pr->data;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(buf, len, "\"geometry\": \"%s\", \"rho0\": %.17g, \"p0\": %.17g, \"E\": %.17g, \"E_sector\": %.17g, \"center\": [0, 0], \"spike\": \"%s\", \"spike_scale\": %.17g, \"spike_particles\": %" PetscInt_FMT ", \"seeding\": \"lattice\", \"nx\": %" PetscInt_FMT ", \"n\": %" PetscInt_FMT ", \"shock_radius_final\": %.17g, \"t_final_default\": %.17g, \"alpha\": %.17g, \"walls\": \"all sides\"", SedovGeometries[sd->geom], (double)sd->rho0, (double)sd->p0, (double)sd->E,
                          (double)sd->esector, SedovSpikes[sd->spike], (double)sd->scale, sd->nspike, sd->nx, sd->n, (double)sd->rs_final, (double)SVPHSedovExactTime(&sd->ex, sd->rs_final), (double)sd->ex.alpha));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemView_Sedov(SVPHProblem pr, PetscViewer viewer)
{
  Problem_Sedov *sd = (Problem_Sedov *)pr->data;

  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Sedov %s: rho0 %g, P0 %g, E %g (sector %g), %s spike (scale %g, %" PetscInt_FMT " particles); %" PetscInt_FMT "^%" PetscInt_FMT " lattice on [0,1]^%" PetscInt_FMT ", walls on every side; alpha %.8g, r_s = %g at t = %.8g\n", SedovGeometries[sd->geom], (double)sd->rho0, (double)sd->p0, (double)sd->E, (double)sd->esector, SedovSpikes[sd->spike], (double)sd->scale, sd->nspike, sd->nx, sd->dim,
                                   sd->dim, (double)sd->ex.alpha, (double)sd->rs_final, (double)SVPHSedovExactTime(&sd->ex, sd->rs_final)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemDestroy_Sedov(SVPHProblem pr)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(pr->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHPROBLEMSEDOV - "sedov": the Sedov-Taylor point blast (method.md 9.7), planar (1D),
   cylindrical (2D) or spherical (3D)

   Options Database Keys:
+  -svph_sedov_geometry <planar> - planar (the half line [0, 1]), cylindrical (the quadrant [0, 1]^2) or spherical (the octant [0, 1]^3)
.  -svph_sedov_rho0 <1> - ambient density
.  -svph_sedov_p0 <1e-6> - ambient pressure
.  -svph_sedov_energy <1> - blast energy E of the full space
.  -svph_sedov_spike <smooth> - smooth, tophat or point
.  -svph_sedov_spike_scale <0.5> - spike width s (Spheral's smoothSpikeScale)
.  -svph_sedov_shock_radius_final <0.8> - exact shock radius at the default final time
-  -svph_sedov_nx <50> - lattice resolution (nx^dim particles); -svph_problem_n, if given, sets it too

   Notes:
   Cell centres of the nx^dim lattice of [0, 1]^dim, masses rho0 dx^dim, at rest, reflecting walls on
   every side (the planes through the origin are the symmetry planes; the shock stays inside r < 1).
   The sector holds E_s = E/2^dim on top of the ambient u0 = P0/((gamma-1) rho0):
   u_i = u0 + E_s w_i/(m_i sum_k w_k), with, for the smooth spike, w_i = W(|x_i|/(s h)), W the
   kernel profile without its det(H) factor and h = n_h dx the initial smoothing scale (method.md 9.7);
   tophat: w_i = m_i for |x_i| < kappa s h (uniform u there); point: all of E_s in the particle at
   (dx/2, dx/2). With the cubic B-spline, n_h 1 and s 0.5, the smooth spike reaches |x| < dx only:
   the one particle nearest the origin takes all the energy, as in Spheral's 2D script.
   Default gamma 5/3 (-svph_eos_gamma). Exact solution: SVPHSedovExactSample() (Kamm & Timmes 2007);
   r_s = (E t^2/(alpha rho0))^(1/(nu+2)) and the default final time t = (alpha rho0 r^(nu+2)/E)^(1/2)
   for r = 0.8 (gamma 5/3: alpha 0.6029 planar, 0.5643 cylindrical; t = 0.5556, 0.4808). The exact
   solution neglects P0; outside the shock it is the ambient state. Norms over r in [0.1 r_s, max(1.25 r_s, 0.1)].

   Diagnostics: shock_radius, where the radially binned (bins of dx, volume-weighted) density crosses
   its half height (peak + rho0)/2, scanning inwards from outside; the same in 6 sectors of 15 degrees
   (2D; their spread (max - min)/mean); the peak (largest bin mean, largest particle density) against
   rho0 (gamma+1)/(gamma-1); kinetic, thermal and total energy against E_s + u0 M and the exact
   kinetic fraction.

   Level: beginner
M*/
PetscErrorCode SVPHProblemCreate_Sedov(SVPHProblem pr)
{
  Problem_Sedov *sd;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&sd));
  sd->geom                = SEDOV_PLANAR;
  sd->spike               = SEDOV_SPIKE_SMOOTH;
  sd->rho0                = 1.0;
  sd->p0                  = 1e-6;
  sd->E                   = 1.0;
  sd->scale               = 0.5;
  sd->rs_final            = 0.8;
  sd->nx                  = 50;
  pr->data                = sd;
  pr->t_final             = 1.0;
  pr->ops.setfromoptions  = SVPHProblemSetFromOptions_Sedov;
  pr->ops.setup           = SVPHProblemSetUp_Sedov;
  pr->ops.particles       = SVPHProblemParticles_Sedov;
  pr->ops.exact           = SVPHProblemExact_Sedov;
  pr->ops.in_error_region = SVPHProblemInErrorRegion_Sedov;
  pr->ops.diagnostics     = SVPHProblemDiagnostics_Sedov;
  pr->ops.params          = SVPHProblemParams_Sedov;
  pr->ops.view            = SVPHProblemView_Sedov;
  pr->ops.destroy         = SVPHProblemDestroy_Sedov;
  PetscFunctionReturn(PETSC_SUCCESS);
}
