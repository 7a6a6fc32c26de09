/* noh.c - the Noh implosion (Noh 1987; method.md 9.3, 9.4): cold gas rho0 moving at -v0 towards the
   origin. Planar (1D): a wall at x = 0; cylindrical (2D): the quarter disk x, y >= 0, r <= R with
   walls on both axes; spherical (3D): the octant of the ball r <= R, walls on the coordinate planes. Closed form in nu dimensions: shock at D t with D = (gamma - 1) v0 / 2,
   post-shock rho0 ((gamma+1)/(gamma-1))^nu, u = v0^2/2, at rest; pre-shock rho0 (1 + v0 t / r)^(nu-1).
   The outer end (planar), arc (cylindrical) or sphere (spherical) is an open (free) surface. */
#include <svph/private/svphimpl.h>

typedef enum { NOH_PLANAR, NOH_CYLINDRICAL, NOH_SPHERICAL } NohGeometry;
static const char *const NohGeometries[] = {"planar", "cylindrical", "spherical", "NohGeometry", "", NULL};
typedef enum { NOH_PAVED, NOH_LATTICE } NohSeeding;
static const char *const NohSeedings[] = {"paved", "lattice", "NohSeeding", "NOH_", NULL};

#define NOH_NSECTOR 6 /* angular sectors of 15 degrees for the symmetry measure */

typedef struct {
  PetscReal   rho0, v0, p0, gamma;
  NohGeometry geom;
  /* cylindrical and spherical */
  NohSeeding seeding;
  PetscReal  R;
  PetscInt   nr, arc_sides, n, dim;
} Problem_Noh;

/* |x| in dimension dim */
static inline PetscReal NohRadius(PetscInt dim, const PetscReal x[])
{
  return PetscSqrtReal(SVPHDot(dim, x, x));
}

/* The cylindrical and spherical seedings: positions X[dim n] and masses M[n] (either may be NULL: count
   only). paved (2D; Spheral's "constantDTheta", method.md 9.4): ring k at r_k = (k + 1/2) dr, dr = R/nr,
   with n_k = max(1, int((pi/2) r_k/dr)) points at angles (j + 1/2)(pi/2)/n_k sharing the ring's area;
   lattice: the cell centres of an nr^dim lattice of [0, R]^dim with r < R (2D: and strictly inside the
   clip polygon, the arc's inscribed K-gon), each of volume dr^dim. */
static PetscErrorCode NohRadialPoints(const Problem_Noh *nh, PetscInt *n, PetscReal X[], PetscReal M[])
{
  const PetscReal dr = nh->R / nh->nr, half = 0.5 * PETSC_PI, dth = half / nh->arc_sides;
  PetscInt        c  = 0;

  PetscFunctionBeginUser;
  if (nh->seeding == NOH_PAVED) {
    for (PetscInt k = 0; k < nh->nr; k++) {
      const PetscReal rk = (k + 0.5) * dr;
      const PetscInt  nk = PetscMax(1, (PetscInt)(half * rk / dr));
      for (PetscInt j = 0; j < nk; j++, c++) {
        const PetscReal a = (j + 0.5) * half / nk;
        if (X) {
          X[2 * c]     = rk * PetscCosReal(a);
          X[2 * c + 1] = rk * PetscSinReal(a);
        }
        if (M) M[c] = nh->rho0 * half * rk * dr / nk; /* ring area (pi/4)(r_out^2 - r_in^2) = (pi/2) r_k dr */
      }
    }
  } else {
    const PetscReal rin = nh->R * PetscCosReal(0.5 * dth); /* 2D: the chords' distance from the origin */
    const PetscInt  dim = nh->dim;
    for (PetscInt k = 0; k < (dim == 3 ? nh->nr : 1); k++)
      for (PetscInt j = 0; j < nh->nr; j++)
        for (PetscInt i = 0; i < nh->nr; i++) {
          const PetscReal y[3] = {(i + 0.5) * dr, (j + 0.5) * dr, (k + 0.5) * dr}, r = NohRadius(dim, y);
          PetscBool       in = (PetscBool)(r < nh->R);
          PetscReal       m  = nh->rho0 * dr * dr;
          if (dim == 2 && in && r > rin) { /* between the inscribed polygon and the arc: inside the chord of its side? */
            const PetscInt  s  = PetscMin(nh->arc_sides - 1, (PetscInt)(PetscAtan2Real(y[1], y[0]) / dth));
            const PetscReal am = (s + 0.5) * dth;
            in                 = (PetscBool)(y[0] * PetscCosReal(am) + y[1] * PetscSinReal(am) < rin * (1.0 - 1e-12));
          }
          if (!in) continue;
          if (dim == 3) m *= dr;
          if (X)
            for (PetscInt d = 0; d < dim; d++) X[dim * c + d] = y[d];
          if (M) M[c] = m;
          c++;
        }
  }
  *n = c;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemSetFromOptions_Noh(SVPHProblem pr, SVPH svph, PetscOptionItems *PetscOptionsObject)
{
  Problem_Noh *nh = (Problem_Noh *)pr->data;
  PetscEnum    geom = (PetscEnum)nh->geom;
  PetscBool    nset = PETSC_FALSE, nrset = PETSC_FALSE;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(PetscOptionsObject->options, PetscOptionsObject->prefix, "-svph_problem_n", &nset));
  PetscOptionsHeadBegin(PetscOptionsObject, "Noh problem");
  PetscCall(PetscOptionsEnum("-svph_noh_geometry", "planar (1D), cylindrical (2D quarter disk) or spherical (3D octant of the ball)", "", NohGeometries, geom, &geom, NULL));
  PetscCall(PetscOptionsReal("-svph_noh_rho0", "Initial density", "", nh->rho0, &nh->rho0, NULL));
  PetscCall(PetscOptionsReal("-svph_noh_v0", "Inflow speed (towards the wall at x = 0, or the origin)", "", nh->v0, &nh->v0, NULL));
  PetscCall(PetscOptionsReal("-svph_noh_p0", "Initial pressure (0: the exact cold Noh problem)", "", nh->p0, &nh->p0, NULL));
  if (geom == (PetscEnum)NOH_CYLINDRICAL) {
    PetscCall(PetscOptionsEnum("-svph_noh_seeding", "Cylindrical: paved (rings of constant d theta, Spheral's constantDTheta) or lattice (square, cut at r < R)", "", NohSeedings, (PetscEnum)nh->seeding, (PetscEnum *)&nh->seeding, NULL));
    PetscCall(PetscOptionsInt("-svph_noh_arc_sides", "Cylindrical: sides K of the polygon inscribed in the outer arc (the clip polygon)", "", nh->arc_sides, &nh->arc_sides, NULL));
  }
  if (geom != (PetscEnum)NOH_PLANAR) {
    PetscCall(PetscOptionsInt("-svph_noh_nr", "Cylindrical/spherical: radial resolution nr (dr = R/nr; the lattice is nr^dim); -svph_problem_n, if given, sets it too", "", nh->nr, &nh->nr, &nrset));
    PetscCall(PetscOptionsReal("-svph_noh_radius", "Cylindrical/spherical: outer radius R of the quarter disk or ball octant", "", nh->R, &nh->R, NULL));
  }
  PetscOptionsHeadEnd();
  nh->geom = (NohGeometry)geom;
  if (nh->geom == NOH_SPHERICAL) nh->seeding = NOH_LATTICE; /* the octant's seeding */
  PetscCheck(nh->rho0 > 0.0 && nh->v0 > 0.0 && nh->p0 >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Noh: -svph_noh_rho0 %g and -svph_noh_v0 %g must be > 0, -svph_noh_p0 %g >= 0", (double)nh->rho0, (double)nh->v0, (double)nh->p0);
  PetscCall(SVPHEOSIdealSetGamma(svph->eos, 5.0 / 3.0));
  if (nh->geom == NOH_PLANAR) {
    svph->dim = 1;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  /* cylindrical, spherical: -svph_problem_n is the radial resolution nr (the "50 x 50"), not the particle count */
  {
    char what[96];
    PetscCall(PetscSNPrintf(what, sizeof(what), "the %s Noh both give the radial resolution nr", NohGeometries[nh->geom]));
    PetscCall(SVPHProblemTakeResolution(svph, nset, "-svph_noh_nr", nrset, what, &nh->nr));
  }
  PetscCheck(nh->nr >= 2 && nh->nr <= 100000, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_noh_nr %" PetscInt_FMT " must be in [2, 1e5]", nh->nr);
  PetscCheck(nh->R > 0.0 && PetscIsNormalReal(nh->R), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_noh_radius %g must be > 0", (double)nh->R);
  PetscCheck(nh->arc_sides >= 2 && nh->arc_sides <= 100000, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_noh_arc_sides %" PetscInt_FMT " must be in [2, 1e5]", nh->arc_sides);
  nh->dim = nh->geom == NOH_CYLINDRICAL ? 2 : 3;
  PetscCall(NohRadialPoints(nh, &nh->n, NULL, NULL));
  svph->n_global = nh->n;
  svph->dim      = nh->dim;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemSetUp_Noh(SVPHProblem pr, SVPH svph)
{
  Problem_Noh *nh = (Problem_Noh *)pr->data;
  SVPHDomain   dom;

  PetscFunctionBeginUser;
  PetscCall(SVPHEOSIdealGetGamma(svph->eos, &nh->gamma));
  PetscCall(SVPHGetDomain(svph, &dom));
  if (nh->geom == NOH_CYLINDRICAL) {
    const PetscInt  K      = nh->arc_sides;
    const PetscReal lo[2] = {0.0, 0.0}, hi[2] = {nh->R, nh->R};
    PetscReal      *poly;
    PetscCall(SVPHDomainSetBox(dom, lo, hi));
    PetscCall(SVPHDomainSetTessellationBox(dom, lo, hi));
    for (PetscInt d = 0; d < 2; d++) { /* walls on the axes, the other sides open (the arc clips there) */
      PetscCall(SVPHDomainSetBoundary(dom, d, 0, SVPH_BC_WALL));
      PetscCall(SVPHDomainSetBoundary(dom, d, 1, SVPH_BC_OPEN));
    }
    /* the quarter disk as a convex polygon: the origin, then K + 1 points on the arc, counter-clockwise */
    PetscCall(PetscMalloc1(2 * (K + 2), &poly));
    poly[0] = poly[1] = 0.0;
    for (PetscInt k = 0; k <= K; k++) {
      const PetscReal a = 0.5 * PETSC_PI * k / K;
      poly[2 * (k + 1)]     = k == K ? 0.0 : nh->R * PetscCosReal(a);
      poly[2 * (k + 1) + 1] = k == 0 ? 0.0 : k == K ? nh->R : nh->R * PetscSinReal(a);
    }
    PetscCall(SVPHDomainSetPolygon(dom, K + 2, poly));
    PetscCall(PetscFree(poly));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (nh->geom == NOH_SPHERICAL) { /* the box [0, R]^3: walls on the coordinate planes, the far sides open
                                      (the void generators close the outer sphere long before them) */
    const PetscReal lo[3] = {0.0, 0.0, 0.0}, hi[3] = {nh->R, nh->R, nh->R};
    PetscCall(SVPHDomainSetBox(dom, lo, hi));
    PetscCall(SVPHDomainSetTessellationBox(dom, lo, hi));
    for (PetscInt d = 0; d < 3; d++) {
      PetscCall(SVPHDomainSetBoundary(dom, d, 0, SVPH_BC_WALL));
      PetscCall(SVPHDomainSetBoundary(dom, d, 1, SVPH_BC_OPEN));
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  { /* planar: a wall at x = 0, open at x = 1; the tessellation box bounds the open end cell */
    const PetscReal lo = 0.0, hi = 1.0, boxhi = 2.0;
    PetscCall(SVPHDomainSetBox(dom, &lo, &hi));
    PetscCall(SVPHDomainSetTessellationBox(dom, &lo, &boxhi));
    PetscCall(SVPHDomainSetBoundary(dom, 0, 0, SVPH_BC_WALL));
    PetscCall(SVPHDomainSetBoundary(dom, 0, 1, SVPH_BC_OPEN));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemParticles_Noh(SVPHProblem pr, SVPH svph)
{
  Problem_Noh   *nh = (Problem_Noh *)pr->data;
  const PetscInt n  = svph->n_global;
  PetscReal     *x, *v, *m, *u, *rho, *X = NULL, *M = NULL;
  PetscInt      *gid, *mat;

  PetscFunctionBeginUser;
  if (nh->geom != NOH_PLANAR) {
    PetscInt nc;
    PetscCall(PetscMalloc2(nh->dim * n, &X, n, &M));
    PetscCall(NohRadialPoints(nh, &nc, X, M));
    PetscCheck(nc == n, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Noh %s: %" PetscInt_FMT " points made, %" PetscInt_FMT " expected", NohGeometries[nh->geom], nc, n);
  }
  PetscCall(DMSwarmSetLocalSizes(svph->swarm, n, 0));
  PetscCall(SVPHProblemGetFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  for (PetscInt i = 0; i < n; i++) {
    if (nh->geom != NOH_PLANAR) {
      const PetscInt  dim = nh->dim;
      const PetscReal r   = NohRadius(dim, &X[dim * i]);
      for (PetscInt d = 0; d < dim; d++) {
        x[dim * i + d] = X[dim * i + d];
        v[dim * i + d] = -nh->v0 * X[dim * i + d] / r;
      }
      m[i] = M[i];
    } else {
      x[i] = (i + 0.5) / n;
      v[i] = -nh->v0;
      m[i] = nh->rho0 / n;
    }
    rho[i] = nh->rho0;
    u[i]   = svph->eos->ops.u_from_p(svph->eos, 0, nh->rho0, nh->p0);
    gid[i] = i;
    mat[i] = 0;
  }
  PetscCall(SVPHProblemRestoreFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  PetscCall(PetscFree2(X, M));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemExact_Noh(SVPHProblem pr, PetscInt dim, const PetscReal x[], PetscReal t, PetscReal *rho, PetscReal v[], PetscReal *P, PetscReal *eps)
{
  Problem_Noh    *nh = (Problem_Noh *)pr->data;
  const PetscReal g = nh->gamma, xs = 0.5 * (g - 1.0) * nh->v0 * t;

  PetscFunctionBeginUser;
  if (nh->geom != NOH_PLANAR) { /* nu = dim: post-shock rho0 ((g+1)/(g-1))^nu, pre-shock rho0 (1 + v0 t/r)^(nu-1) */
    const PetscReal r = NohRadius(dim, x), q = (g + 1.0) / (g - 1.0);
    if (r < xs) {
      *rho = nh->rho0 * (dim == 2 ? PetscSqr(q) : q * q * q);
      for (PetscInt d = 0; d < dim; d++) v[d] = 0.0;
      *eps = 0.5 * nh->v0 * nh->v0;
      *P   = (g - 1.0) * *rho * *eps;
    } else {
      const PetscReal a = r > 0.0 ? 1.0 + nh->v0 * t / r : 1.0;
      *rho              = r > 0.0 ? nh->rho0 * a * (dim == 3 ? a : 1.0) : nh->rho0;
      for (PetscInt d = 0; d < dim; d++) v[d] = r > 0.0 ? -nh->v0 * x[d] / r : 0.0;
      *P   = nh->p0; /* cold: exact for p0 = 0 */
      *eps = nh->p0 / ((g - 1.0) * nh->rho0);
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (x[0] < xs) {
    *rho = nh->rho0 * (g + 1.0) / (g - 1.0);
    v[0] = 0.0;
    *eps = 0.5 * nh->v0 * nh->v0;
    *P   = (g - 1.0) * *rho * *eps;
  } else {
    *rho = nh->rho0;
    v[0] = -nh->v0;
    *P   = nh->p0;
    *eps = nh->p0 / ((g - 1.0) * nh->rho0);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Norms over x (planar) or r (cylindrical, times R) in [0.05, 0.35], away from the wall heating and
   the free edge (method.md 9.3, 9.4) */
static PetscBool SVPHProblemInErrorRegion_Noh(SVPHProblem pr, PetscInt dim, const PetscReal x[], PetscReal t)
{
  Problem_Noh *nh = (Problem_Noh *)pr->data;

  if (nh->geom != NOH_PLANAR) {
    const PetscReal r = NohRadius(dim, x);
    return (PetscBool)(r >= 0.05 * nh->R && r <= 0.35 * nh->R);
  }
  return (PetscBool)(x[0] >= 0.05 && x[0] <= 0.35);
}


/* Cylindrical: the shock radius where the radially binned (bins of dr = R/nr, volume-weighted)
   density crosses (plateau_mean + rho_pre(r_s))/2 (the half height of the measured jump; also with
   the exact rho_post: shock_radius_exact_threshold, -1 if the profile never reaches it), overall and in 6 sectors of 15
   degrees (their spread (max - min)/mean measures the symmetry); the plateau mean/scatter of rho over
   r in [0.25, 0.75] r_s (exact r_s) */
static PetscErrorCode NohDiagnosticsRadial(Problem_Noh *nh, SVPH svph, char *buf, size_t len)
{
  SVPHParticles   p   = svph->p;
  const PetscInt  dim = nh->dim;
  const PetscReal g = nh->gamma, q = (g + 1.0) / (g - 1.0), rpost = nh->rho0 * (dim == 2 ? PetscSqr(q) : q * q * q), w = nh->R / nh->nr;
  const PetscInt  nb = nh->nr, ns = NOH_NSECTOR, nsum = 3 * nb * (ns + 1) + 3;
  PetscReal       t, rs, rpre, thr, thr16, pmean, r16, *l, *gl, rsec[NOH_NSECTOR], rall, smin = PETSC_MAX_REAL, smax = -PETSC_MAX_REAL, ssum = 0.0;
  PetscInt        nvalid = 0;
  char            sec[512];
  size_t          off = 0;

  PetscFunctionBeginUser;
  PetscCall(TSGetTime(svph->ts, &t));
  rs   = 0.5 * (g - 1.0) * nh->v0 * t;
  rpre = rs > 0.0 ? nh->rho0 * (1.0 + nh->v0 * t / rs) * (dim == 3 ? 1.0 + nh->v0 * t / rs : 1.0) : nh->rho0;
  PetscCall(PetscCalloc2(nsum, &l, nsum, &gl));
  for (PetscInt i = 0; i < p->nlocal; i++) {
    const PetscReal *xi = &p->x[dim * i], r = NohRadius(dim, xi), V = p->vol[i];
    const PetscReal  th = dim == 2 ? PetscAtan2Real(xi[1], xi[0]) : PetscAtan2Real(PetscSqrtReal(xi[0] * xi[0] + xi[1] * xi[1]), xi[2]); /* 3D: the polar angle */
    const PetscInt   k = (PetscInt)(r / w), s = PetscMin(ns - 1, PetscMax(0, (PetscInt)(th / (0.5 * PETSC_PI / ns))));
    if (k >= 0 && k < nb) {
      PetscReal *all = l, *sc = l + 3 * nb * (1 + s);
      all[k] += V;
      all[nb + k] += V * p->rho[i];
      all[2 * nb + k] += V * r;
      sc[k] += V;
      sc[nb + k] += V * p->rho[i];
      sc[2 * nb + k] += V * r;
    }
    if (r >= 0.25 * rs && r <= 0.75 * rs) {
      l[nsum - 3] += V;
      l[nsum - 2] += V * p->rho[i];
      l[nsum - 1] += V * p->rho[i] * p->rho[i];
    }
  }
  PetscCall(MPIU_Allreduce(l, gl, (PetscMPIInt)nsum, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)svph)));
  pmean = gl[nsum - 3] > 0 ? gl[nsum - 2] / gl[nsum - 3] : 0.0;
  thr16 = 0.5 * (rpost + rpre);
  thr   = pmean > rpre ? 0.5 * (pmean + rpre) : thr16; /* the measured plateau: the scalar viscosity leaves it well below rho_post */
  rall  = SVPHProfileCrossing(nb, gl, gl + nb, gl + 2 * nb, thr);
  r16   = SVPHProfileCrossing(nb, gl, gl + nb, gl + 2 * nb, thr16);
  sec[0] = 0;
  for (PetscInt s = 0; s < ns; s++) {
    const PetscReal *sc = gl + 3 * nb * (1 + s);
    size_t           m;
    rsec[s] = SVPHProfileCrossing(nb, sc, sc + nb, sc + 2 * nb, thr);
    if (rsec[s] >= 0.0) {
      smin = PetscMin(smin, rsec[s]);
      smax = PetscMax(smax, rsec[s]);
      ssum += rsec[s];
      nvalid++;
    }
    PetscCall(PetscSNPrintf(sec + off, sizeof(sec) - off, "%s%.10g", s ? ", " : "", (double)rsec[s]));
    PetscCall(PetscStrlen(sec, &m));
    off = m;
  }
  {
    const PetscReal V = gl[nsum - 3], mean = V > 0 ? gl[nsum - 2] / V : 0.0, var = V > 0 ? gl[nsum - 1] / V - mean * mean : 0.0;
    const PetscReal spread = nvalid == ns && ssum > 0.0 ? (smax - smin) / (ssum / ns) : -1.0;
    PetscCall(PetscSNPrintf(buf, len, "\"shock_radius\": %.10g, \"shock_radius_exact\": %.10g, \"shock_threshold\": %.10g, \"shock_radius_exact_threshold\": %.10g, \"exact_threshold\": %.10g, \"plateau_mean\": %.10g, \"plateau_exact\": %.10g, \"plateau_std_over_mean\": %.10g, \"shock_radius_sectors\": [%s], \"shock_radius_sector_spread\": %.10g, \"bin_width\": %.10g", (double)rall, (double)rs, (double)thr, (double)r16, (double)thr16, (double)mean, (double)rpost,
                            (double)(mean > 0 ? PetscSqrtReal(PetscMax(var, 0.0)) / mean : 0.0), sec, (double)spread, (double)w));
  }
  PetscCall(PetscFree2(l, gl));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Shock position (outermost particle above the mean of the two densities) and the plateau
   mean/scatter of the density over [0.05, 0.9 x_s] */
static PetscErrorCode SVPHProblemDiagnostics_Noh(SVPHProblem pr, SVPH svph, char *buf, size_t len)
{
  Problem_Noh    *nh = (Problem_Noh *)pr->data;
  SVPHParticles   p  = svph->p;
  const PetscReal g = nh->gamma, rpost = nh->rho0 * (g + 1.0) / (g - 1.0);
  PetscReal       t, xs, l[4] = {0, 0, 0, 0}, gl[3], xmax = 0.0, gx;

  PetscFunctionBeginUser;
  if (nh->geom != NOH_PLANAR) {
    PetscCall(NohDiagnosticsRadial(nh, svph, buf, len));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(TSGetTime(svph->ts, &t));
  xs = 0.5 * (g - 1.0) * nh->v0 * t;
  for (PetscInt i = 0; i < p->nlocal; i++) {
    if (p->rho[i] > 0.5 * (rpost + nh->rho0)) xmax = PetscMax(xmax, p->x[i]);
    if (p->x[i] >= 0.05 && p->x[i] <= 0.9 * xs) {
      l[0] += p->vol[i];
      l[1] += p->vol[i] * p->rho[i];
      l[2] += p->vol[i] * p->rho[i] * p->rho[i];
    }
  }
  PetscCall(MPIU_Allreduce(l, gl, 3, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)svph)));
  PetscCall(MPIU_Allreduce(&xmax, &gx, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
  {
    const PetscReal mean = gl[0] > 0 ? gl[1] / gl[0] : 0.0, var = gl[0] > 0 ? gl[2] / gl[0] - mean * mean : 0.0;
    PetscCall(PetscSNPrintf(buf, len, "\"shock_position\": %.10g, \"shock_position_exact\": %.10g, \"plateau_mean\": %.10g, \"plateau_exact\": %.10g, \"plateau_std_over_mean\": %.10g", (double)gx, (double)xs, (double)mean, (double)rpost, (double)(mean > 0 ? PetscSqrtReal(PetscMax(var, 0.0)) / mean : 0.0)));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* JSON fragment; the EOS appends gamma */
static PetscErrorCode SVPHProblemParams_Noh(SVPHProblem pr, char *buf, size_t len)
{
  Problem_Noh *nh = (Problem_Noh *)pr->data;

  PetscFunctionBeginUser;
  if (nh->geom == NOH_CYLINDRICAL) {
    PetscCall(PetscSNPrintf(buf, len, "\"geometry\": \"cylindrical\", \"rho0\": %.17g, \"v0\": %.17g, \"p0\": %.17g, \"R\": %.17g, \"seeding\": \"%s\", \"nr\": %" PetscInt_FMT ", \"arc_sides\": %" PetscInt_FMT ", \"n\": %" PetscInt_FMT ", \"walls\": [\"x = 0\", \"y = 0\"], \"outer\": \"open\"", (double)nh->rho0, (double)nh->v0, (double)nh->p0, (double)nh->R, NohSeedings[nh->seeding], nh->nr, nh->arc_sides, nh->n));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (nh->geom == NOH_SPHERICAL) {
    PetscCall(PetscSNPrintf(buf, len, "\"geometry\": \"spherical\", \"rho0\": %.17g, \"v0\": %.17g, \"p0\": %.17g, \"R\": %.17g, \"seeding\": \"lattice\", \"nr\": %" PetscInt_FMT ", \"n\": %" PetscInt_FMT ", \"walls\": [\"x = 0\", \"y = 0\", \"z = 0\"], \"outer\": \"open\"", (double)nh->rho0, (double)nh->v0, (double)nh->p0, (double)nh->R, nh->nr, nh->n));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(PetscSNPrintf(buf, len, "\"geometry\": \"planar\", \"rho0\": %.17g, \"v0\": %.17g, \"p0\": %.17g, \"wall\": 0, \"outer\": \"open\"", (double)nh->rho0, (double)nh->v0, (double)nh->p0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemView_Noh(SVPHProblem pr, PetscViewer viewer)
{
  Problem_Noh *nh = (Problem_Noh *)pr->data;

  PetscFunctionBeginUser;
  if (nh->geom == NOH_CYLINDRICAL) {
    PetscCall(PetscViewerASCIIPrintf(viewer, "Noh cylindrical: rho0 %g, v0 %g, p0 %g; quarter disk r <= %g (arc: %" PetscInt_FMT " sides), walls at x = 0 and y = 0, open outer arc; %s seeding, nr %" PetscInt_FMT ", %" PetscInt_FMT " particles\n", (double)nh->rho0, (double)nh->v0, (double)nh->p0, (double)nh->R, nh->arc_sides, NohSeedings[nh->seeding], nh->nr, nh->n));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (nh->geom == NOH_SPHERICAL) {
    PetscCall(PetscViewerASCIIPrintf(viewer, "Noh spherical: rho0 %g, v0 %g, p0 %g; ball octant r < %g, walls on the coordinate planes, open outer sphere (void generators); lattice nr %" PetscInt_FMT ", %" PetscInt_FMT " particles\n", (double)nh->rho0, (double)nh->v0, (double)nh->p0, (double)nh->R, nh->nr, nh->n));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(PetscViewerASCIIPrintf(viewer, "Noh planar: rho0 %g, v0 %g, p0 %g; wall at x = 0, open outer end\n", (double)nh->rho0, (double)nh->v0, (double)nh->p0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemDestroy_Noh(SVPHProblem pr)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(pr->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHPROBLEMNOH - the Noh implosion: planar (1D; wall at x = 0, open outer end), cylindrical (2D;
   the quarter disk x, y >= 0, r <= R, walls on both axes, open outer arc; method.md 9.4) or spherical
   (3D; the octant of the ball r < R, walls on the coordinate planes, open outer sphere)

   Options Database Keys:
+  -svph_noh_geometry <planar> - planar or cylindrical
.  -svph_noh_rho0 <1> - initial density
.  -svph_noh_v0 <1> - inflow speed (planar: -v0 x_hat; cylindrical: -v0 r_hat)
.  -svph_noh_p0 <0> - initial pressure
.  -svph_noh_seeding <paved> - cylindrical: paved (Spheral's "constantDTheta" rings) or lattice
.  -svph_noh_nr <50> - cylindrical: radial resolution nr (dr = R/nr); -svph_problem_n, if given, sets it too
.  -svph_noh_radius <1> - cylindrical: outer radius R
-  -svph_noh_arc_sides <64> - cylindrical: sides K of the polygon inscribed in the outer arc

   Notes:
   Planar: -svph_problem_n particles (default 400) equally spaced on [0, 1].

   Cylindrical: the seedings of Spheral's Noh-cylindrical-2d. paved: ring k at r_k = (k + 1/2) dr
   carries n_k = max(1, int((pi/2) r_k/dr)) particles at angles (j + 1/2)(pi/2)/n_k, each of mass
   rho0 (pi/2) r_k dr / n_k (the ring's area shared); lattice: the cell centres of the nr x nr lattice
   of [0, R]^2 with r < R (and inside the clip polygon), each of mass rho0 dr^2. So rho = m/V is about
   rho0 at the start (a lattice cell cut by the arc starts denser). The velocity is -v0 r_hat.
   The cells are clipped to the quarter disk as a convex polygon: the origin, then K + 1 points on the
   arc (SVPHDomainSetPolygon()); the axes are reflecting walls (mirror images), the clip faces on the
   arc are open faces (b = -1) with the -svph_open_face rule (free: P_f = P_ext, no viscosity; its
   work is booked as boundary work). The arc is fixed while the gas moves inwards: the outermost
   cells grow to reach it (at t = 0.6 the outer ring sits near r = 0.4 and its cells span to r = R),
   so their density m/V and their smoothing scales are not those of the flow; the gas there is cold
   and free, so this does not feed back, and the error region r in [0.05, 0.35] R and the diagnostics
   (which look at r < ~2 r_s) stay away from it. Two consequences for the method settings: the
   smoothing scale of these cells must not be capped low (-svph_hmax 0.5, not 0.1), and with the
   isotropic h = n_h sqrt(V) the midpoints of their long radial faces drift out of every kernel
   ("empty kernel stencil"; at 50 x 50 with n_h 1.25 at t = 0.42), so the options files use [S13]'s
   n_h 2.01 (options/noh-cyl-2d-paved.opts).

   Exact solution (nu = 2): shock at r_s = (gamma - 1) v0 t / 2 (t/3 for gamma 5/3, v0 1), inside
   rho0 ((gamma+1)/(gamma-1))^2 (16), u = v0^2/2, at rest; outside rho0 (1 + v0 t/r), v = -v0 r_hat, cold.

   Spherical: the cell centres of the nr^3 lattice of [0, R]^3 with r < R, each of mass rho0 dr^3,
   velocity -v0 r_hat; the tessellation box is [0, R]^3 with walls at 0 and open far sides: the outer
   sphere is a free surface closed by the void generators (-svph_voids, method.md 3.2). Exact (nu = 3):
   inside r_s rho0 ((gamma+1)/(gamma-1))^3 (64), outside rho0 (1 + v0 t/r)^2. The diagnostics are the
   cylindrical ones with r = |x| and the sectors 6 bands of 15 degrees of the polar angle from the z axis.

   Diagnostics (cylindrical, spherical): shock_radius, where the radially binned (bins of dr, volume-weighted)
   density crosses (plateau_mean + rho_pre(r_s))/2, the half height of the measured jump, scanning
   inwards from outside (shock_radius_exact_threshold: with the exact rho_post instead, -1 if the
   profile stays below it, as with the scalar viscosity at low resolution); the same in 6 sectors of
   15 degrees (shock_radius_sectors) and their spread (max - min)/mean (shock_radius_sector_spread, the
   symmetry measure); plateau_mean and plateau_std_over_mean of rho over r in [0.25, 0.75] r_s.

   Level: beginner
M*/
PetscErrorCode SVPHProblemCreate_Noh(SVPHProblem pr)
{
  Problem_Noh *nh;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&nh));
  nh->rho0                   = 1.0;
  nh->v0                     = 1.0;
  nh->p0                     = 0.0;
  nh->geom                   = NOH_PLANAR;
  nh->seeding                = NOH_PAVED;
  nh->R                      = 1.0;
  nh->nr                     = 50;
  nh->arc_sides              = 64;
  pr->data                   = nh;
  pr->t_final                = 0.6;
  pr->ops.setfromoptions     = SVPHProblemSetFromOptions_Noh;
  pr->ops.setup              = SVPHProblemSetUp_Noh;
  pr->ops.particles          = SVPHProblemParticles_Noh;
  pr->ops.exact              = SVPHProblemExact_Noh;
  pr->ops.in_error_region    = SVPHProblemInErrorRegion_Noh;
  pr->ops.diagnostics        = SVPHProblemDiagnostics_Noh;
  pr->ops.params             = SVPHProblemParams_Noh;
  pr->ops.view               = SVPHProblemView_Noh;
  pr->ops.destroy            = SVPHProblemDestroy_Noh;
  PetscFunctionReturn(PETSC_SUCCESS);
}
