/* points.c - a uniform ideal gas (rho0, v0, P0) on a chosen point set in 1D, 2D or 3D: a box (any
   dimension), a convex polygon or a disk (2D) (the regular K-gon inscribed in the circle), a convex
   polyhedron given as half-spaces or a ball (3D) (the polyhedron of the tangent planes at the vertices of
   a subdivided icosahedron); lattice, jittered, random or the talk's quantised random points (method.md
   10.1). The exact solution is the uniform state. It serves the tessellation and interpolation tests,
   benchmarks and "a uniform state at rest stays at rest". */
#include <svph/private/svphimpl.h>
#include <petsc/private/hashsetij.h>
#include <petsc/private/hashmapij.h>

typedef enum { POINTS_BOX, POINTS_POLYGON, POINTS_DISK, POINTS_POLYHEDRON, POINTS_BALL } PointsDomain;
static const char *const PointsDomains[] = {"box", "polygon", "disk", "polyhedron", "ball", "PointsDomain", "POINTS_", NULL};
typedef enum { POINTS_LATTICE, POINTS_JITTERED, POINTS_RANDOM, POINTS_QUANTISED } PointsDistribution;
static const char *const PointsDistributions[] = {"lattice", "jittered", "random", "quantised", "PointsDistribution", "POINTS_", NULL};

#define POINTS_MAX_VERT   1024 /* vertices of -svph_points_polygon */
#define POINTS_MAX_PLANES 256  /* planes of -svph_points_planes */
#define POINTS_MAX_REFINE 4    /* -svph_points_ball_refine: 10 4^4 + 2 = 2562 planes (the 3D tessellator re-clips a cube by every plane on each build: 0.7 s at L = 4, ~20 s at L = 5) */

typedef struct {
  PetscInt           dim;
  PointsDomain       domain;
  PointsDistribution dist;
  PetscReal          blo[SVPH_MAX_DIM], bhi[SVPH_MAX_DIM]; /* -svph_points_lo/hi */
  PetscReal          lo[SVPH_MAX_DIM], hi[SVPH_MAX_DIM];   /* the box, or the bounding box of the polygon */
  PetscInt           nvert;             /* polygon and disk: the vertices, counter-clockwise */
  PetscBool          poly_user;         /* the vertices came from -svph_points_polygon */
  PetscReal         *poly;
  PetscReal          center[SVPH_MAX_DIM], radius; /* disk, ball */
  PetscInt           sides;             /* disk */
  PetscInt           refine;            /* ball */
  PetscInt           nplane;            /* polyhedron and ball: the planes (unit normals, from shape) */
  PetscBool          planes_user;       /* the planes came from -svph_points_planes */
  PetscReal         *planes;
  SVPHDomain         shape;             /* polyhedron and ball: a 3D domain of their own, for the checks, faces and volume */
  PetscReal          area, area_err;    /* area (length in 1D, volume in 3D); disk: (area - pi R^2) / (pi R^2), ball: (V - 4/3 pi R^3) / (4/3 pi R^3) */
  SVPHBoundaryType   bcall, bc[SVPH_MAX_DIM];
  const char        *bcopt[SVPH_MAX_DIM]; /* the option that set bc[d], for the error messages */
  PetscInt           nx, ny, nz, n;       /* lattice size; number of points made */
  PetscReal          jitter;
  PetscInt           seed;
  PetscReal          rho0, p0, v0[SVPH_MAX_DIM], eps0;
} Problem_Points;

/* Signed distance from x to the polygon or polyhedron (> 0 inside), or to the box */
static PetscReal PointsInsideDistance(const Problem_Points *pt, const PetscReal x[])
{
  PetscReal dmin = PETSC_MAX_REAL;

  for (PetscInt d = 0; d < pt->dim; d++) dmin = PetscMin(dmin, PetscMin(x[d] - pt->lo[d], pt->hi[d] - x[d]));
  for (PetscInt s = 0; s < pt->nplane; s++) dmin = PetscMin(dmin, pt->planes[4 * s + 3] - SVPHDot(3, &pt->planes[4 * s], x));
  if (pt->domain == POINTS_POLYGON || pt->domain == POINTS_DISK) {
    for (PetscInt k = 0; k < pt->nvert; k++) {
      const PetscReal *a = &pt->poly[2 * k], *b = &pt->poly[2 * ((k + 1) % pt->nvert)];
      const PetscReal  ex = b[0] - a[0], ey = b[1] - a[1], len = PetscSqrtReal(ex * ex + ey * ey);
      dmin = PetscMin(dmin, (ex * (x[1] - a[1]) - ey * (x[0] - a[0])) / len);
    }
  }
  return dmin;
}

/* Strictly inside: farther than 1e-12 times the domain size from the boundary */
static PetscBool PointsInside(const Problem_Points *pt, const PetscReal x[])
{
  PetscReal size = 0.0;

  for (PetscInt d = 0; d < pt->dim; d++) size = PetscMax(size, pt->hi[d] - pt->lo[d]);
  return (PetscBool)(PointsInsideDistance(pt, x) > 1e-12 * size);
}

/* A point that repeats the position of another among the n points x[n dim], or -1: sort by x, then
   each run of equal x by y (O(n log n)); in 3D each run of equal x and y is compared pairwise in z */
static PetscErrorCode PointsFindDuplicate(PetscInt dim, PetscInt n, const PetscReal x[], PetscInt *dup)
{
  PetscInt  *perm, *idx;
  PetscReal *key, *y;

  PetscFunctionBeginUser;
  *dup = -1;
  PetscCall(PetscMalloc4(n, &perm, n, &idx, n, &key, n, &y));
  for (PetscInt i = 0; i < n; i++) {
    perm[i] = i;
    key[i]  = x[i * dim];
  }
  PetscCall(PetscSortRealWithPermutation(n, key, perm));
  for (PetscInt a = 0, b; a < n && *dup < 0; a = b) {
    for (b = a + 1; b < n && x[perm[b] * dim] == x[perm[a] * dim]; b++) { }
    if (b - a < 2) continue;
    if (dim == 1) {
      *dup = perm[a + 1];
      break;
    }
    for (PetscInt k = 0; k < b - a; k++) {
      idx[k] = k;
      y[k]   = x[perm[a + k] * dim + 1];
    }
    PetscCall(PetscSortRealWithPermutation(b - a, y, idx));
    for (PetscInt k = 0; k + 1 < b - a && *dup < 0; k++)
      for (PetscInt l = k + 1; l < b - a && y[idx[l]] == y[idx[k]] && *dup < 0; l++)
        if (dim == 2 || x[perm[a + idx[k]] * dim + 2] == x[perm[a + idx[l]] * dim + 2]) *dup = perm[a + idx[l]];
  }
  PetscCall(PetscFree4(perm, idx, key, y));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The midpoint of the edge a - b on the unit sphere, made once per edge (mid: edge -> vertex) */
static PetscErrorCode PointsEdgeMidpoint(PetscHMapIJ mid, PetscInt a, PetscInt b, PetscInt *nv, PetscReal x[], PetscInt *m)
{
  PetscHashIJKey key = {PetscMin(a, b), PetscMax(a, b)};
  PetscReal      l   = 0.0;

  PetscFunctionBeginUser;
  PetscCall(PetscHMapIJGet(mid, key, m));
  if (*m >= 0) PetscFunctionReturn(PETSC_SUCCESS);
  *m = (*nv)++;
  for (PetscInt d = 0; d < 3; d++) {
    x[3 * *m + d] = 0.5 * (x[3 * a + d] + x[3 * b + d]);
    l += PetscSqr(x[3 * *m + d]);
  }
  for (PetscInt d = 0; d < 3; d++) x[3 * *m + d] /= PetscSqrtReal(l);
  PetscCall(PetscHMapIJSet(mid, key, *m));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The ball's directions: the 12 vertices of the icosahedron (cyclic permutations of (0, +-1, +-phi))
   on the unit sphere, its 20 faces (the vertex triples at the edge length 2), then `level` times every
   triangle cut into 4 at its edge midpoints pushed out to the sphere: 10 4^level + 2 unit vectors x[3 nv],
   in the order made (the same on every rank and run) */
static PetscErrorCode PointsIcosphere(PetscInt level, PetscInt *nv, PetscReal **x)
{
  const PetscReal phi = 0.5 * (1.0 + PetscSqrtReal(5.0));
  const PetscInt  nvmax = 10 * ((PetscInt)1 << (2 * level)) + 2, nfmax = 20 * ((PetscInt)1 << (2 * level));
  PetscInt       *f, *g, nf = 0, n = 0;
  PetscReal      *v;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(3 * nvmax, &v));
  PetscCall(PetscMalloc1(3 * nfmax, &f)); /* two allocations: they swap every level */
  PetscCall(PetscMalloc1(3 * nfmax, &g));
  for (PetscInt c = 0; c < 3; c++) /* (0, s1, s2 phi) and its cyclic permutations */
    for (PetscInt k = 0; k < 4; k++) {
      const PetscReal p[3] = {0.0, k & 1 ? -1.0 : 1.0, k & 2 ? -phi : phi}, l = PetscSqrtReal(1.0 + phi * phi);
      for (PetscInt d = 0; d < 3; d++) v[3 * n + (d + c) % 3] = p[d] / l;
      n++;
    }
  for (PetscInt a = 0; a < 12; a++) /* the faces: three vertices pairwise at the edge length (2 / |(0, 1, phi)| on the unit sphere) */
    for (PetscInt b = a + 1; b < 12; b++)
      for (PetscInt c = b + 1; c < 12; c++) {
        const PetscInt t[3] = {a, b, c};
        PetscBool      edge = PETSC_TRUE;
        for (PetscInt e = 0; e < 3; e++) {
          PetscReal d2 = 0.0;
          for (PetscInt d = 0; d < 3; d++) d2 += PetscSqr(v[3 * t[e] + d] - v[3 * t[(e + 1) % 3] + d]);
          edge = (PetscBool)(edge && PetscAbsReal(d2 * (1.0 + phi * phi) - 4.0) < 1e-9);
        }
        if (!edge) continue;
        for (PetscInt e = 0; e < 3; e++) f[3 * nf + e] = t[e];
        nf++;
      }
  PetscCheck(nf == 20, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The icosahedron has %" PetscInt_FMT " faces, not 20", nf);
  for (PetscInt l = 0; l < level; l++) {
    PetscHMapIJ mid;
    PetscCall(PetscHMapIJCreate(&mid));
    for (PetscInt q = 0; q < nf; q++) {
      const PetscInt *t = &f[3 * q];
      PetscInt        m[3];
      for (PetscInt e = 0; e < 3; e++) PetscCall(PointsEdgeMidpoint(mid, t[e], t[(e + 1) % 3], &n, v, &m[e]));
      const PetscInt sub[4][3] = {{t[0], m[0], m[2]}, {t[1], m[1], m[0]}, {t[2], m[2], m[1]}, {m[0], m[1], m[2]}};
      for (PetscInt k = 0; k < 4; k++)
        for (PetscInt e = 0; e < 3; e++) g[3 * (4 * q + k) + e] = sub[k][e];
    }
    PetscCall(PetscHMapIJDestroy(&mid));
    nf *= 4;
    {
      PetscInt *tmp = f;
      f             = g;
      g             = tmp;
    }
  }
  PetscCheck(n == nvmax, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The subdivided icosahedron has %" PetscInt_FMT " vertices, not %" PetscInt_FMT, n, nvmax);
  PetscCall(PetscFree(f));
  PetscCall(PetscFree(g));
  *nv = n;
  *x  = v;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Polyhedron and ball: the planes checked and normalised by a 3D domain of the problem's own; its volume
   and bounding box become the domain's measure and box */
static PetscErrorCode PointsSetPolyhedron(Problem_Points *pt)
{
  const PetscReal *pl;
  PetscInt         n;

  PetscFunctionBeginUser;
  if (!pt->shape) PetscCall(SVPHDomainCreate(3, &pt->shape));
  PetscCall(SVPHDomainSetPolyhedron(pt->shape, pt->nplane, pt->planes));
  PetscCall(SVPHDomainGetPolyhedron(pt->shape, &n, &pl, NULL));
  PetscCall(PetscArraycpy(pt->planes, pl, 4 * n));
  PetscCall(SVPHDomainGetVolume(pt->shape, &pt->area));
  for (PetscInt d = 0; d < 3; d++) {
    pt->lo[d] = PETSC_MAX_REAL;
    pt->hi[d] = PETSC_MIN_REAL;
  }
  for (PetscInt s = 0; s < n; s++) {
    const PetscReal *xyz;
    PetscInt         m;
    PetscCall(SVPHDomainGetPolyhedronFace(pt->shape, s, &m, &xyz));
    for (PetscInt k = 0; k < m; k++)
      for (PetscInt d = 0; d < 3; d++) {
        pt->lo[d] = PetscMin(pt->lo[d], xyz[3 * k + d]);
        pt->hi[d] = PetscMax(pt->hi[d], xyz[3 * k + d]);
      }
  }
  if (pt->domain == POINTS_BALL) {
    const PetscReal vb = 4.0 / 3.0 * PETSC_PI * pt->radius * pt->radius * pt->radius;
    pt->area_err       = (pt->area - vb) / vb;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemSetFromOptions_Points(SVPHProblem pr, SVPH svph, PetscOptionItems *PetscOptionsObject)
{
  Problem_Points *pt = (Problem_Points *)pr->data;
  PetscInt        nlo = SVPH_MAX_DIM, nhi = SVPH_MAX_DIM, nv0 = SVPH_MAX_DIM, ncen = 2, npoly = 2 * POINTS_MAX_VERT, nplanes = 4 * POINTS_MAX_PLANES;
  PetscBool       loset = PETSC_FALSE, hiset = PETSC_FALSE, v0set = PETSC_FALSE, censet = PETSC_FALSE, polyset = PETSC_FALSE, planeset = PETSC_FALSE, nxset = PETSC_FALSE, nyset = PETSC_FALSE, nzset = PETSC_FALSE, nset = PETSC_FALSE, set;
  PetscReal       polybuf[2 * POINTS_MAX_VERT], planebuf[4 * POINTS_MAX_PLANES], lo[SVPH_MAX_DIM], hi[SVPH_MAX_DIM], v0[SVPH_MAX_DIM], cen[SVPH_MAX_DIM]; /* on the stack: PetscOptionsHeadEnd() may return early */

  PetscFunctionBeginUser;
  polybuf[0] = planebuf[0] = 0.0;
  for (PetscInt k = 0; k < 2 * pt->nvert && pt->poly_user; k++) polybuf[k] = pt->poly[k];
  for (PetscInt k = 0; k < 4 * pt->nplane && pt->planes_user; k++) planebuf[k] = pt->planes[k];
  for (PetscInt d = 0; d < SVPH_MAX_DIM; d++) {
    lo[d]  = pt->blo[d];
    hi[d]  = pt->bhi[d];
    v0[d]  = pt->v0[d];
    cen[d] = pt->center[d];
  }
  PetscCall(PetscOptionsHasName(PetscOptionsObject->options, PetscOptionsObject->prefix, "-svph_problem_n", &nset));
  PetscOptionsHeadBegin(PetscOptionsObject, "Points: a uniform gas on a point set");
  PetscCall(PetscOptionsInt("-svph_points_dim", "Space dimension: 1, 2 or 3", "", pt->dim, &pt->dim, NULL));
  PetscCall(PetscOptionsEnum("-svph_points_domain", "Domain: box, polygon (convex, 2D), disk (the regular K-gon inscribed in a circle, 2D), polyhedron (convex, half-spaces, 3D) or ball (the polyhedron of tangent planes at a subdivided icosahedron's vertices, 3D)", "", PointsDomains, (PetscEnum)pt->domain, (PetscEnum *)&pt->domain, NULL));
  switch (pt->domain) {
  case POINTS_BOX:
    PetscCall(PetscOptionsRealArray("-svph_points_lo", "Lower corner of the box, dim values (default 0)", "", lo, &nlo, &loset));
    PetscCall(PetscOptionsRealArray("-svph_points_hi", "Upper corner of the box, dim values (default 1)", "", hi, &nhi, &hiset));
    break;
  case POINTS_POLYGON:
    PetscCall(PetscOptionsRealArray("-svph_points_polygon", "Vertices x0,y0,x1,y1,... of a strictly convex polygon (at least 3, either orientation)", "", polybuf, &npoly, &polyset));
    break;
  case POINTS_DISK:
    PetscCall(PetscOptionsRealArray("-svph_points_disk_center", "Centre x,y of the disk", "", cen, &ncen, &censet));
    PetscCall(PetscOptionsReal("-svph_points_disk_radius", "Radius R of the disk (the polygon's circumradius)", "", pt->radius, &pt->radius, NULL));
    PetscCall(PetscOptionsInt("-svph_points_disk_sides", "Sides K of the regular polygon approximating the disk (vertices at angles 2 pi k/K)", "", pt->sides, &pt->sides, NULL));
    break;
  case POINTS_POLYHEDRON:
    PetscCall(PetscOptionsRealArray("-svph_points_planes", "Planes nx,ny,nz,c,... of a convex polyhedron, inside n . x <= c (at least 4, normals of any length; bounded, every plane a face)", "", planebuf, &nplanes, &planeset));
    break;
  case POINTS_BALL:
    ncen = 3;
    PetscCall(PetscOptionsRealArray("-svph_points_ball_center", "Centre x,y,z of the ball", "", cen, &ncen, &censet));
    PetscCall(PetscOptionsReal("-svph_points_ball_radius", "Radius R of the ball (the inradius of its circumscribed polyhedron)", "", pt->radius, &pt->radius, NULL));
    PetscCall(PetscOptionsInt("-svph_points_ball_refine", "Level L: the ball is the polyhedron of the tangent planes at the 10 4^L + 2 vertices of the icosahedron subdivided L times (0 .. 4; it contains the ball, volume error in the report)", "", pt->refine, &pt->refine, NULL));
    break;
  }
  PetscCall(PetscOptionsEnum("-svph_points_bc", "Boundary of every side: open (cells clipped at the domain, no images), wall or periodic (box only)", "", SVPHBoundaryTypes, (PetscEnum)pt->bcall, (PetscEnum *)&pt->bcall, NULL));
  pt->bc[0] = pt->bc[1] = pt->bc[2] = pt->bcall;
  pt->bcopt[0] = pt->bcopt[1] = pt->bcopt[2] = "-svph_points_bc";
  PetscCall(PetscOptionsEnum("-svph_points_bc_x", "Boundary of the two x sides (overrides -svph_points_bc)", "", SVPHBoundaryTypes, (PetscEnum)pt->bc[0], (PetscEnum *)&pt->bc[0], &set));
  if (set) pt->bcopt[0] = "-svph_points_bc_x";
  if (pt->dim >= 2) {
    PetscCall(PetscOptionsEnum("-svph_points_bc_y", "Boundary of the two y sides (overrides -svph_points_bc)", "", SVPHBoundaryTypes, (PetscEnum)pt->bc[1], (PetscEnum *)&pt->bc[1], &set));
    if (set) pt->bcopt[1] = "-svph_points_bc_y";
  }
  if (pt->dim == 3) {
    PetscCall(PetscOptionsEnum("-svph_points_bc_z", "Boundary of the two z sides (overrides -svph_points_bc)", "", SVPHBoundaryTypes, (PetscEnum)pt->bc[2], (PetscEnum *)&pt->bc[2], &set));
    if (set) pt->bcopt[2] = "-svph_points_bc_z";
  }
  PetscCall(PetscOptionsEnum("-svph_points_distribution", "Points: lattice (cell-centred), jittered lattice, random (uniform) or quantised (1D/2D: random on a 2^16 x 2^16 grid, method.md 10.1)", "", PointsDistributions, (PetscEnum)pt->dist, (PetscEnum *)&pt->dist, NULL));
  if ((pt->dist == POINTS_LATTICE || pt->dist == POINTS_JITTERED) && pt->dim >= 2) {
    PetscCall(PetscOptionsInt("-svph_points_nx", "Lattice points along x (default -svph_problem_n^(1/dim) if that is given and a perfect square (cube), else 20)", "", pt->nx, &pt->nx, &nxset));
    PetscCall(PetscOptionsInt("-svph_points_ny", "Lattice points along y (default as -svph_points_nx)", "", pt->ny, &pt->ny, &nyset));
    if (pt->dim == 3) PetscCall(PetscOptionsInt("-svph_points_nz", "3D: lattice points along z (default as -svph_points_nx)", "", pt->nz, &pt->nz, &nzset));
  }
  if (pt->dist == POINTS_JITTERED) PetscCall(PetscOptionsReal("-svph_points_jitter", "Lattice displacement per axis: this fraction of the spacing times U(-1,1), in [0, 0.5)", "", pt->jitter, &pt->jitter, NULL));
  if (pt->dist != POINTS_LATTICE) PetscCall(PetscOptionsInt("-svph_points_seed", "Seed of the random points (PetscRandom rander48)", "", pt->seed, &pt->seed, NULL));
  PetscCall(PetscOptionsReal("-svph_points_rho0", "Density rho0 (> 0)", "", pt->rho0, &pt->rho0, NULL));
  PetscCall(PetscOptionsReal("-svph_points_p0", "Pressure P0 (>= 0)", "", pt->p0, &pt->p0, NULL));
  PetscCall(PetscOptionsRealArray("-svph_points_v0", "Velocity v0, dim values (default 0)", "", v0, &nv0, &v0set));
  PetscOptionsHeadEnd();

  PetscCheck(pt->dim >= 1 && pt->dim <= 3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_dim %" PetscInt_FMT ": the points problem is 1D, 2D or 3D", pt->dim);
  PetscCheck(pt->dist != POINTS_QUANTISED || pt->dim <= 2, PETSC_COMM_SELF, PETSC_ERR_SUP, "-svph_points_distribution quantised is 1D or 2D (the talk's grid); -svph_points_dim 3 has lattice, jittered and random");
  {
    const PetscInt need = pt->domain == POINTS_POLYGON || pt->domain == POINTS_DISK ? 2 : (pt->domain == POINTS_BOX ? pt->dim : 3);
    PetscCheck(pt->dim == need, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_points_domain %s needs -svph_points_dim %" PetscInt_FMT " (got %" PetscInt_FMT ")", PointsDomains[pt->domain], need, pt->dim);
  }
  PetscCheck(pt->rho0 > 0.0 && PetscIsNormalReal(pt->rho0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_rho0 %g must be > 0", (double)pt->rho0);
  PetscCheck(pt->p0 >= 0.0 && !PetscIsInfOrNanReal(pt->p0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_p0 %g must be >= 0", (double)pt->p0);
  PetscCheck(!v0set || nv0 == pt->dim, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_v0 needs %" PetscInt_FMT " values (the dimension), got %" PetscInt_FMT, pt->dim, nv0);
  for (PetscInt d = 0; d < SVPH_MAX_DIM; d++) pt->v0[d] = d < pt->dim ? v0[d] : 0.0;

  switch (pt->domain) {
  case POINTS_BOX:
    PetscCheck(!loset || nlo == pt->dim, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_lo needs %" PetscInt_FMT " values (the dimension), got %" PetscInt_FMT, pt->dim, nlo);
    PetscCheck(!hiset || nhi == pt->dim, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_hi needs %" PetscInt_FMT " values (the dimension), got %" PetscInt_FMT, pt->dim, nhi);
    pt->area = 1.0;
    for (PetscInt d = 0; d < pt->dim; d++) {
      PetscCheck(lo[d] < hi[d] && PetscIsNormalReal(hi[d] - lo[d]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_lo %g must be below -svph_points_hi %g on axis %" PetscInt_FMT, (double)lo[d], (double)hi[d], d);
      pt->lo[d] = pt->blo[d] = lo[d];
      pt->hi[d] = pt->bhi[d] = hi[d];
      pt->area *= hi[d] - lo[d];
    }
    break;
  case POINTS_POLYGON:
    PetscCheck(polyset || pt->poly_user, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "-svph_points_domain polygon needs -svph_points_polygon x0,y0,x1,y1,...");
    if (polyset) {
      PetscCheck(npoly < 2 * POINTS_MAX_VERT, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_polygon: at most %d vertices", POINTS_MAX_VERT - 1);
      PetscCheck(npoly % 2 == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_polygon has %" PetscInt_FMT " numbers: it needs an even count (x,y pairs)", npoly);
      PetscCheck(npoly >= 6, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_polygon has %" PetscInt_FMT " vertices: it needs at least 3", npoly / 2);
      PetscCall(PetscFree(pt->poly));
      PetscCall(PetscMalloc1(npoly, &pt->poly));
      pt->nvert     = npoly / 2;
      pt->poly_user = PETSC_TRUE;
      for (PetscInt k = 0; k < npoly; k++) {
        PetscCheck(!PetscIsInfOrNanReal(polybuf[k]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_polygon: coordinate %" PetscInt_FMT " is not finite", k);
        pt->poly[k] = polybuf[k];
      }
    }
    break;
  case POINTS_DISK:
    PetscCheck(!censet || ncen == 2, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_disk_center needs 2 values, got %" PetscInt_FMT, ncen);
    PetscCheck(pt->radius > 0.0 && PetscIsNormalReal(pt->radius), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_disk_radius %g must be > 0", (double)pt->radius);
    PetscCheck(pt->sides >= 3 && pt->sides <= 1000000, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_disk_sides %" PetscInt_FMT " must be in [3, 1e6]", pt->sides);
    pt->center[0] = cen[0];
    pt->center[1] = cen[1];
    PetscCall(PetscFree(pt->poly));
    PetscCall(PetscMalloc1(2 * pt->sides, &pt->poly));
    pt->nvert     = pt->sides;
    pt->poly_user = PETSC_FALSE;
    for (PetscInt k = 0; k < pt->sides; k++) {
      const PetscReal a = 2.0 * PETSC_PI * k / pt->sides;
      pt->poly[2 * k]     = pt->center[0] + pt->radius * PetscCosReal(a);
      pt->poly[2 * k + 1] = pt->center[1] + pt->radius * PetscSinReal(a);
    }
    break;
  case POINTS_POLYHEDRON:
    PetscCheck(planeset || pt->planes_user, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "-svph_points_domain polyhedron needs -svph_points_planes nx,ny,nz,c,...");
    if (planeset) {
      PetscCheck(nplanes < 4 * POINTS_MAX_PLANES, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_planes: at most %d planes", POINTS_MAX_PLANES - 1);
      PetscCheck(nplanes % 4 == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_planes has %" PetscInt_FMT " numbers: it needs 4 per plane (nx,ny,nz,c)", nplanes);
      PetscCheck(nplanes >= 16, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_planes has %" PetscInt_FMT " planes: a polyhedron needs at least 4", nplanes / 4);
      for (PetscInt k = 0; k < nplanes; k++) PetscCheck(!PetscIsInfOrNanReal(planebuf[k]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_planes: number %" PetscInt_FMT " (plane %" PetscInt_FMT ") is not finite", k, k / 4);
      PetscCall(PetscFree(pt->planes));
      PetscCall(PetscMalloc1(nplanes, &pt->planes));
      PetscCall(PetscArraycpy(pt->planes, planebuf, nplanes));
      pt->nplane      = nplanes / 4;
      pt->planes_user = PETSC_TRUE;
    }
    break;
  case POINTS_BALL: {
    PetscReal *dir = NULL;
    PetscInt   nd  = 0;
    PetscCheck(!censet || ncen == 3, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "-svph_points_ball_center needs 3 values, got %" PetscInt_FMT, ncen);
    PetscCheck(pt->radius > 0.0 && PetscIsNormalReal(pt->radius), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_ball_radius %g must be > 0", (double)pt->radius);
    PetscCheck(pt->refine >= 0 && pt->refine <= POINTS_MAX_REFINE, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_ball_refine %" PetscInt_FMT " must be in [0, %d]", pt->refine, POINTS_MAX_REFINE);
    for (PetscInt d = 0; d < 3; d++) pt->center[d] = cen[d];
    PetscCall(PointsIcosphere(pt->refine, &nd, &dir));
    PetscCall(PetscFree(pt->planes));
    PetscCall(PetscMalloc1(4 * nd, &pt->planes));
    for (PetscInt k = 0; k < nd; k++) { /* tangent at centre + R u: u . x <= u . centre + R */
      for (PetscInt d = 0; d < 3; d++) pt->planes[4 * k + d] = dir[3 * k + d];
      pt->planes[4 * k + 3] = SVPHDot(3, &dir[3 * k], pt->center) + pt->radius;
    }
    PetscCall(PetscFree(dir));
    pt->nplane      = nd;
    pt->planes_user = PETSC_FALSE;
  } break;
  }
  if (pt->domain == POINTS_POLYHEDRON || pt->domain == POINTS_BALL) {
    PetscCall(PointsSetPolyhedron(pt));
    for (PetscInt d = 0; d < 3; d++) PetscCheck(pt->bc[d] == SVPH_BC_OPEN, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s %s: a %s's sides are open (cells clipped, no images); wall and periodic boundaries need -svph_points_domain box", pt->bcopt[d], SVPHBoundaryTypes[pt->bc[d]], PointsDomains[pt->domain]);
  } else pt->nplane = 0;
  if (pt->domain == POINTS_POLYGON || pt->domain == POINTS_DISK) { /* orientation (counter-clockwise), area and bounding box; convexity is checked by SVPHDomainSetPolygon */
    PetscReal a2 = 0.0;
    for (PetscInt k = 0; k < pt->nvert; k++) {
      const PetscInt l = (k + 1) % pt->nvert;
      a2 += pt->poly[2 * k] * pt->poly[2 * l + 1] - pt->poly[2 * l] * pt->poly[2 * k + 1];
    }
    PetscCheck(a2 != 0.0 && PetscIsNormalReal(a2), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_%s: the polygon has zero or non-finite area", pt->domain == POINTS_DISK ? "disk_radius" : "polygon");
    if (a2 < 0.0)
      for (PetscInt k = 0; k < pt->nvert / 2; k++) {
        const PetscInt l = pt->nvert - 1 - k;
        PetscReal      tx = pt->poly[2 * k], ty = pt->poly[2 * k + 1];
        pt->poly[2 * k]     = pt->poly[2 * l];
        pt->poly[2 * k + 1] = pt->poly[2 * l + 1];
        pt->poly[2 * l]     = tx;
        pt->poly[2 * l + 1] = ty;
      }
    for (PetscInt k = 0; k < pt->nvert; k++) { /* strictly convex (SVPHDomainSetPolygon checks it again) */
      const PetscReal *a = &pt->poly[2 * k], *b = &pt->poly[2 * ((k + 1) % pt->nvert)], *c = &pt->poly[2 * ((k + 2) % pt->nvert)];
      PetscCheck((b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_polygon: not strictly convex at vertex (%g, %g) (a reflex or straight angle, or a repeated vertex)", (double)b[0], (double)b[1]);
    }
    pt->area = 0.5 * PetscAbsReal(a2);
    for (PetscInt d = 0; d < 2; d++) {
      pt->lo[d] = PETSC_MAX_REAL;
      pt->hi[d] = PETSC_MIN_REAL;
      for (PetscInt k = 0; k < pt->nvert; k++) {
        pt->lo[d] = PetscMin(pt->lo[d], pt->poly[2 * k + d]);
        pt->hi[d] = PetscMax(pt->hi[d], pt->poly[2 * k + d]);
      }
    }
    if (pt->domain == POINTS_DISK) pt->area_err = (pt->area - PETSC_PI * pt->radius * pt->radius) / (PETSC_PI * pt->radius * pt->radius);
    for (PetscInt d = 0; d < 2; d++) PetscCheck(pt->bc[d] == SVPH_BC_OPEN, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "%s %s: wall and periodic boundaries need -svph_points_domain box (not %s)", pt->bcopt[d], SVPHBoundaryTypes[pt->bc[d]], PointsDomains[pt->domain]);
  }

  /* the lattice: -svph_points_nx/ny(/nz), else -svph_problem_n^(1/dim) if given, else 20 per axis */
  if ((pt->dist == POINTS_LATTICE || pt->dist == POINTS_JITTERED) && pt->dim == 3) {
    if (nxset || nyset || nzset) {
      PetscCheck(pt->nx >= 1 && pt->ny >= 1 && pt->nz >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_nx %" PetscInt_FMT ", -svph_points_ny %" PetscInt_FMT " and -svph_points_nz %" PetscInt_FMT " must be >= 1", pt->nx, pt->ny, pt->nz);
      PetscCheck(!nset || svph->n_global == pt->nx * pt->ny * pt->nz, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_problem_n %" PetscInt_FMT " contradicts the lattice -svph_points_nx %" PetscInt_FMT " x -svph_points_ny %" PetscInt_FMT " x -svph_points_nz %" PetscInt_FMT " (give one or the other)", svph->n_global, pt->nx, pt->ny, pt->nz);
    } else if (nset) {
      const PetscInt s = (PetscInt)PetscFloorReal(PetscPowReal((PetscReal)svph->n_global, 1.0 / 3.0) + 0.5);
      PetscCheck(s * s * s == svph->n_global, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_problem_n %" PetscInt_FMT " is not a perfect cube: give the lattice as -svph_points_nx, -svph_points_ny and -svph_points_nz", svph->n_global);
      pt->nx = pt->ny = pt->nz = s;
    }
    PetscCheck(pt->nx * pt->ny * pt->nz >= 2, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_nx %" PetscInt_FMT " x -svph_points_ny %" PetscInt_FMT " x -svph_points_nz %" PetscInt_FMT ": a scene needs at least 2 points", pt->nx, pt->ny, pt->nz);
  }
  if ((pt->dist == POINTS_LATTICE || pt->dist == POINTS_JITTERED) && pt->dim == 2) {
    if (nxset || nyset) {
      PetscCheck(pt->nx >= 1 && pt->ny >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_nx %" PetscInt_FMT " and -svph_points_ny %" PetscInt_FMT " must be >= 1", pt->nx, pt->ny);
      PetscCheck(!nset || svph->n_global == pt->nx * pt->ny, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_problem_n %" PetscInt_FMT " contradicts the lattice -svph_points_nx %" PetscInt_FMT " x -svph_points_ny %" PetscInt_FMT " (give one or the other)", svph->n_global, pt->nx, pt->ny);
    } else if (nset) {
      const PetscInt s = (PetscInt)PetscFloorReal(PetscSqrtReal((PetscReal)svph->n_global) + 0.5);
      PetscCheck(s * s == svph->n_global, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_problem_n %" PetscInt_FMT " is not a perfect square: give the lattice as -svph_points_nx and -svph_points_ny", svph->n_global);
      pt->nx = pt->ny = s;
    }
    PetscCheck(pt->nx * pt->ny >= 2, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_nx %" PetscInt_FMT " x -svph_points_ny %" PetscInt_FMT ": a scene needs at least 2 points", pt->nx, pt->ny);
  }
  PetscCheck(pt->jitter >= 0.0 && pt->jitter < 0.5, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_jitter %g must be in [0, 0.5)", (double)pt->jitter);
  PetscCheck(pt->seed >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_seed %" PetscInt_FMT " must be >= 0", pt->seed);
  svph->dim = pt->dim;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemSetUp_Points(SVPHProblem pr, SVPH svph)
{
  Problem_Points *pt = (Problem_Points *)pr->data;
  SVPHDomain      dom;
  PetscReal       blo[SVPH_MAX_DIM], bhi[SVPH_MAX_DIM];

  PetscFunctionBeginUser;
  PetscCall(SVPHGetDomain(svph, &dom));
  for (PetscInt d = 0; d < pt->dim; d++) { /* a periodic cell may reach past the side (to its neighbours' images): no clip there */
    const PetscReal L = pt->bc[d] == SVPH_BC_PERIODIC ? pt->hi[d] - pt->lo[d] : 0.0;
    blo[d]            = pt->lo[d] - L;
    bhi[d]            = pt->hi[d] + L;
    PetscCall(SVPHDomainSetBoundary(dom, d, 0, pt->bc[d]));
    PetscCall(SVPHDomainSetBoundary(dom, d, 1, pt->bc[d]));
  }
  PetscCall(SVPHDomainSetBox(dom, pt->lo, pt->hi));
  PetscCall(SVPHDomainSetTessellationBox(dom, blo, bhi));
  if (pt->domain == POINTS_POLYGON || pt->domain == POINTS_DISK) PetscCall(SVPHDomainSetPolygon(dom, pt->nvert, pt->poly));
  if (pt->nplane) PetscCall(SVPHDomainSetPolyhedron(dom, pt->nplane, pt->planes));
  pt->eps0 = svph->eos->ops.u_from_p(svph->eos, 0, pt->rho0, pt->p0);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The lattice centres of the box [lo, hi] (nx x ny (x nz) in 2D (3D), n in 1D) that are inside the domain,
   x fastest, then y, then z */
static PetscErrorCode PointsLattice(Problem_Points *pt, PetscInt n1d, PetscInt *n, PetscReal **x, PetscReal dx[])
{
  const PetscInt nk[SVPH_MAX_DIM] = {pt->dim == 1 ? n1d : pt->nx, pt->dim == 1 ? 1 : pt->ny, pt->dim == 3 ? pt->nz : 1};
  PetscInt       c = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(nk[0] * nk[1] * nk[2] * pt->dim, x));
  for (PetscInt d = 0; d < pt->dim; d++) dx[d] = (pt->hi[d] - pt->lo[d]) / nk[d];
  for (PetscInt k = 0; k < nk[2]; k++)
    for (PetscInt j = 0; j < nk[1]; j++)
      for (PetscInt i = 0; i < nk[0]; i++) {
        const PetscInt ijk[SVPH_MAX_DIM] = {i, j, k};
        PetscReal     *y                 = &(*x)[c * pt->dim];
        for (PetscInt d = 0; d < pt->dim; d++) y[d] = pt->lo[d] + (ijk[d] + 0.5) * dx[d];
        if (PointsInside(pt, y)) c++;
      }
  *n = c;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Fill x[i dim] for i in [i0, n) with uniform points of the bounding box that are inside the domain */
static PetscErrorCode PointsUniform(Problem_Points *pt, PetscRandom rnd, PetscInt i0, PetscInt n, PetscReal x[], PetscInt64 *tries)
{
  const PetscInt64 maxtry = 1000 * (PetscInt64)n + 1000000;

  PetscFunctionBeginUser;
  for (PetscInt i = i0; i < n; i++) {
    PetscReal *y = &x[i * pt->dim];
    do {
      PetscCheck(++*tries <= maxtry, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_domain %s: rejection sampling accepted only %" PetscInt_FMT " of %" PetscInt_FMT " points in %" PetscInt64_FMT " draws", PointsDomains[pt->domain], i, n, *tries);
      for (PetscInt d = 0; d < pt->dim; d++) {
        PetscReal u;
        PetscCall(PetscRandomGetValueReal(rnd, &u));
        y[d] = pt->lo[d] + u * (pt->hi[d] - pt->lo[d]);
      }
    } while (!PointsInside(pt, y));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The talk's quantised points: k uniform in [0, 2^32); 2D: x = lo + (k mod 2^16 + 1/2)/2^16 (hi - lo),
   y likewise with floor(k / 2^16); 1D: x = lo + (k + 1/2)/2^32 (hi - lo). Repeated k are redrawn. */
static PetscErrorCode PointsQuantised(Problem_Points *pt, PetscRandom rnd, PetscInt n, PetscReal x[])
{
  const PetscInt64 maxtry = 1000 * (PetscInt64)n + 1000000;
  const PetscReal  two16 = 65536.0, two32 = 4294967296.0;
  PetscInt64       tries = 0;
  PetscInt         nrep  = 0;
  PetscHSetIJ      seen;

  PetscFunctionBeginUser;
  PetscCall(PetscHSetIJCreate(&seen));
  PetscCall(PetscHSetIJResize(seen, 2 * n));
  for (PetscInt i = 0; i < n; i++) {
    PetscReal *y = &x[i * pt->dim];
    for (;;) {
      PetscReal      u;
      PetscInt64     k;
      PetscHashIJKey key;
      PetscBool      missing;
      PetscCheck(++tries <= maxtry, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_distribution quantised: only %" PetscInt_FMT " of %" PetscInt_FMT " distinct grid points inside the domain in %" PetscInt64_FMT " draws", i, n, tries);
      PetscCall(PetscRandomGetValueReal(rnd, &u));
      k = PetscMin((PetscInt64)(u * two32), (PetscInt64)4294967295LL);
      if (pt->dim == 1) y[0] = pt->lo[0] + ((PetscReal)k + 0.5) / two32 * (pt->hi[0] - pt->lo[0]);
      else {
        y[0] = pt->lo[0] + ((PetscReal)(k % 65536) + 0.5) / two16 * (pt->hi[0] - pt->lo[0]);
        y[1] = pt->lo[1] + ((PetscReal)(k / 65536) + 0.5) / two16 * (pt->hi[1] - pt->lo[1]);
      }
      if (!PointsInside(pt, y)) continue;
      key.i = (PetscInt)(k / 65536);
      key.j = (PetscInt)(k % 65536);
      PetscCall(PetscHSetIJQueryAdd(seen, key, &missing));
      if (missing) break;
      nrep++;
    }
  }
  PetscCall(PetscHSetIJDestroy(&seen));
  PetscCall(PetscInfo(NULL, "points: quantised: %" PetscInt_FMT " repeated grid points redrawn, %" PetscInt64_FMT " draws for %" PetscInt_FMT " points\n", nrep, tries, n));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The point set, then equal masses m = rho0 |domain| / n and the uniform state */
static PetscErrorCode SVPHProblemParticles_Points(SVPHProblem pr, SVPH svph)
{
  Problem_Points *pt  = (Problem_Points *)pr->data;
  const PetscInt  dim = pt->dim;
  PetscInt        n   = 0, dup;
  PetscReal      *X = NULL, dx[SVPH_MAX_DIM] = {0, 0, 0};
  PetscRandom     rnd;
  PetscReal      *x, *v, *m, *u, *rho;
  PetscInt       *gid, *mat;

  PetscFunctionBeginUser;
  PetscCall(PetscRandomCreate(PETSC_COMM_SELF, &rnd));
  PetscCall(PetscRandomSetType(rnd, PETSCRANDER48)); /* PETSc's own rand48: the same stream on every platform */
  PetscCall(PetscRandomSetSeed(rnd, (unsigned long)pt->seed));
  PetscCall(PetscRandomSeed(rnd));
  switch (pt->dist) {
  case POINTS_LATTICE:
  case POINTS_JITTERED:
    PetscCall(PointsLattice(pt, svph->n_global, &n, &X, dx));
    PetscCheck(n >= 2, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_points_distribution %s: only %" PetscInt_FMT " lattice points (-svph_points_nx %" PetscInt_FMT " x -svph_points_ny %" PetscInt_FMT ") lie inside the %s; a scene needs at least 2", PointsDistributions[pt->dist], n, pt->nx, pt->ny, PointsDomains[pt->domain]);
    if (pt->dist == POINTS_JITTERED && pt->jitter > 0.0) {
      const PetscInt64 maxtry = 100000;
      PetscCall(PetscRandomSetInterval(rnd, -1.0, 1.0));
      for (PetscInt i = 0; i < n; i++) { /* reject and redraw a displacement that leaves the domain */
        PetscReal  c[SVPH_MAX_DIM], *y = &X[i * dim];
        PetscInt64 tries = 0;
        for (PetscInt d = 0; d < dim; d++) c[d] = y[d];
        do {
          PetscCheck(++tries <= maxtry, PETSC_COMM_SELF, PETSC_ERR_PLIB, "-svph_points_jitter: no displacement of lattice point %" PetscInt_FMT " stays inside the domain in %" PetscInt64_FMT " draws", i, maxtry);
          for (PetscInt d = 0; d < dim; d++) {
            PetscReal r;
            PetscCall(PetscRandomGetValueReal(rnd, &r));
            y[d] = c[d] + pt->jitter * dx[d] * r;
          }
        } while (!PointsInside(pt, y));
      }
    }
    break;
  case POINTS_RANDOM: {
    PetscInt64 tries = 0;
    n                = svph->n_global;
    PetscCall(PetscMalloc1(n * dim, &X));
    PetscCall(PointsUniform(pt, rnd, 0, n, X, &tries));
    for (;;) { /* a repeated position (possible in principle) is redrawn */
      PetscCall(PointsFindDuplicate(dim, n, X, &dup));
      if (dup < 0) break;
      PetscCall(PetscInfo(NULL, "points: redrawing particle %" PetscInt_FMT " (repeated position)\n", dup));
      {
        PetscReal y[SVPH_MAX_DIM];
        for (PetscInt d = 0; d < dim; d++) y[d] = X[(n - 1) * dim + d];
        for (PetscInt d = 0; d < dim; d++) X[dup * dim + d] = y[d];
        PetscCall(PointsUniform(pt, rnd, n - 1, n, X, &tries));
      }
    }
  } break;
  case POINTS_QUANTISED:
    n = svph->n_global;
    PetscCall(PetscMalloc1(n * dim, &X));
    PetscCall(PointsQuantised(pt, rnd, n, X));
    break;
  }
  PetscCall(PetscRandomDestroy(&rnd));
  /* the contract, whatever the distribution: distinct points strictly inside the domain */
  PetscCall(PointsFindDuplicate(dim, n, X, &dup));
  PetscCheck(dup < 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "points: particle %" PetscInt_FMT " repeats the position of another (%s distribution)", dup, PointsDistributions[pt->dist]);
  for (PetscInt i = 0; i < n; i++) PetscCheck(PointsInside(pt, &X[i * dim]), PETSC_COMM_SELF, PETSC_ERR_PLIB, "points: particle %" PetscInt_FMT " at (%g, %g, %g) is not strictly inside the domain", i, (double)X[i * dim], (double)(dim > 1 ? X[i * dim + 1] : 0.0), (double)(dim > 2 ? X[i * dim + 2] : 0.0));

  pt->n          = n;
  svph->n_global = n;
  pt->eps0       = svph->eos->ops.u_from_p(svph->eos, 0, pt->rho0, pt->p0);
  PetscCall(DMSwarmSetLocalSizes(svph->swarm, n, 0));
  PetscCall(SVPHProblemGetFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  for (PetscInt i = 0; i < n; i++) {
    for (PetscInt d = 0; d < dim; d++) {
      x[i * dim + d] = X[i * dim + d];
      v[i * dim + d] = pt->v0[d];
    }
    m[i]   = pt->rho0 * pt->area / n;
    rho[i] = pt->rho0;
    u[i]   = pt->eps0;
    gid[i] = i;
    mat[i] = 0;
  }
  PetscCall(SVPHProblemRestoreFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  PetscCall(PetscFree(X));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemExact_Points(SVPHProblem pr, PetscInt dim, const PetscReal x[], PetscReal t, PetscReal *rho, PetscReal v[], PetscReal *P, PetscReal *eps)
{
  Problem_Points *pt = (Problem_Points *)pr->data;

  PetscFunctionBeginUser;
  *rho = pt->rho0;
  for (PetscInt d = 0; d < dim; d++) v[d] = pt->v0[d];
  *P   = pt->p0;
  *eps = pt->eps0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* JSON fragment; the EOS appends its own parameters (gamma) to problem_params */
static PetscErrorCode SVPHProblemParams_Points(SVPHProblem pr, char *buf, size_t len)
{
  Problem_Points *pt = (Problem_Points *)pr->data;
  char            dom[1024], dist[256], st[256];

  PetscFunctionBeginUser;
  switch (pt->domain) {
  case POINTS_BOX:
    if (pt->dim == 1) PetscCall(PetscSNPrintf(dom, sizeof(dom), "\"domain\": \"box\", \"lo\": [%.17g], \"hi\": [%.17g]", (double)pt->lo[0], (double)pt->hi[0]));
    else if (pt->dim == 2) PetscCall(PetscSNPrintf(dom, sizeof(dom), "\"domain\": \"box\", \"lo\": [%.17g, %.17g], \"hi\": [%.17g, %.17g]", (double)pt->lo[0], (double)pt->lo[1], (double)pt->hi[0], (double)pt->hi[1]));
    else PetscCall(PetscSNPrintf(dom, sizeof(dom), "\"domain\": \"box\", \"lo\": [%.17g, %.17g, %.17g], \"hi\": [%.17g, %.17g, %.17g]", (double)pt->lo[0], (double)pt->lo[1], (double)pt->lo[2], (double)pt->hi[0], (double)pt->hi[1], (double)pt->hi[2]));
    break;
  case POINTS_POLYGON:
    PetscCall(PetscSNPrintf(dom, sizeof(dom), "\"domain\": \"polygon\", \"polygon_nvert\": %" PetscInt_FMT ", \"polygon_area\": %.17g, \"bbox_lo\": [%.17g, %.17g], \"bbox_hi\": [%.17g, %.17g]", pt->nvert, (double)pt->area, (double)pt->lo[0], (double)pt->lo[1], (double)pt->hi[0], (double)pt->hi[1]));
    break;
  case POINTS_DISK:
    PetscCall(PetscSNPrintf(dom, sizeof(dom), "\"domain\": \"disk\", \"disk_center\": [%.17g, %.17g], \"disk_radius\": %.17g, \"disk_sides\": %" PetscInt_FMT ", \"polygon_area\": %.17g, \"area_error_rel\": %.17g", (double)pt->center[0], (double)pt->center[1], (double)pt->radius, pt->sides, (double)pt->area, (double)pt->area_err));
    break;
  case POINTS_POLYHEDRON:
  case POINTS_BALL: {
    char     ball[256] = "";
    PetscInt nvert;
    PetscCall(SVPHDomainGetPolyhedron(pt->shape, NULL, NULL, &nvert));
    if (pt->domain == POINTS_BALL) PetscCall(PetscSNPrintf(ball, sizeof(ball), ", \"ball_center\": [%.17g, %.17g, %.17g], \"ball_radius\": %.17g, \"ball_refine\": %" PetscInt_FMT ", \"volume_error_rel\": %.17g", (double)pt->center[0], (double)pt->center[1], (double)pt->center[2], (double)pt->radius, pt->refine, (double)pt->area_err));
    PetscCall(PetscSNPrintf(dom, sizeof(dom), "\"domain\": \"%s\", \"polyhedron_nplane\": %" PetscInt_FMT ", \"polyhedron_nvert\": %" PetscInt_FMT ", \"polyhedron_volume\": %.17g, \"bbox_lo\": [%.17g, %.17g, %.17g], \"bbox_hi\": [%.17g, %.17g, %.17g]%s", PointsDomains[pt->domain], pt->nplane, nvert, (double)pt->area, (double)pt->lo[0], (double)pt->lo[1], (double)pt->lo[2], (double)pt->hi[0], (double)pt->hi[1], (double)pt->hi[2], ball));
  } break;
  }
  switch (pt->dist) {
  case POINTS_LATTICE:
    PetscCall(PetscSNPrintf(dist, sizeof(dist), "\"distribution\": \"lattice\", \"nx\": %" PetscInt_FMT ", \"ny\": %" PetscInt_FMT, pt->dim == 1 ? pt->n : pt->nx, pt->dim == 1 ? 1 : pt->ny));
    break;
  case POINTS_JITTERED:
    PetscCall(PetscSNPrintf(dist, sizeof(dist), "\"distribution\": \"jittered\", \"nx\": %" PetscInt_FMT ", \"ny\": %" PetscInt_FMT ", \"jitter\": %.17g, \"seed\": %" PetscInt_FMT, pt->dim == 1 ? pt->n : pt->nx, pt->dim == 1 ? 1 : pt->ny, (double)pt->jitter, pt->seed));
    break;
  default:
    PetscCall(PetscSNPrintf(dist, sizeof(dist), "\"distribution\": \"%s\", \"seed\": %" PetscInt_FMT, PointsDistributions[pt->dist], pt->seed));
  }
  if (pt->dim == 1) PetscCall(PetscSNPrintf(st, sizeof(st), "\"v0\": [%.17g], \"bc\": [\"%s\"]", (double)pt->v0[0], SVPHBoundaryTypes[pt->bc[0]]));
  else if (pt->dim == 2) PetscCall(PetscSNPrintf(st, sizeof(st), "\"v0\": [%.17g, %.17g], \"bc\": [\"%s\", \"%s\"]", (double)pt->v0[0], (double)pt->v0[1], SVPHBoundaryTypes[pt->bc[0]], SVPHBoundaryTypes[pt->bc[1]]));
  else PetscCall(PetscSNPrintf(st, sizeof(st), "\"v0\": [%.17g, %.17g, %.17g], \"bc\": [\"%s\", \"%s\", \"%s\"], \"nz\": %" PetscInt_FMT, (double)pt->v0[0], (double)pt->v0[1], (double)pt->v0[2], SVPHBoundaryTypes[pt->bc[0]], SVPHBoundaryTypes[pt->bc[1]], SVPHBoundaryTypes[pt->bc[2]], pt->nz));
  PetscCall(PetscSNPrintf(buf, len, "\"dim\": %" PetscInt_FMT ", %s, \"domain_area\": %.17g, %s, \"n\": %" PetscInt_FMT ", \"rho0\": %.17g, \"p0\": %.17g, \"eps0\": %.17g, %s", pt->dim, dom, (double)pt->area, dist, pt->n, (double)pt->rho0, (double)pt->p0, (double)pt->eps0, st));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemDiagnostics_Points(SVPHProblem pr, SVPH svph, char *buf, size_t len)
{
  Problem_Points *pt = (Problem_Points *)pr->data;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(buf, len, "\"domain_area\": %.17g", (double)pt->area));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemView_Points(SVPHProblem pr, PetscViewer viewer)
{
  Problem_Points *pt = (Problem_Points *)pr->data;

  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Points: %" PetscInt_FMT "D, uniform gas rho0 %g, P0 %g, ", pt->dim, (double)pt->rho0, (double)pt->p0));
  PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_FALSE));
  if (pt->dim == 1) PetscCall(PetscViewerASCIIPrintf(viewer, "v0 %g; ", (double)pt->v0[0]));
  else if (pt->dim == 2) PetscCall(PetscViewerASCIIPrintf(viewer, "v0 (%g, %g); ", (double)pt->v0[0], (double)pt->v0[1]));
  else PetscCall(PetscViewerASCIIPrintf(viewer, "v0 (%g, %g, %g); ", (double)pt->v0[0], (double)pt->v0[1], (double)pt->v0[2]));
  switch (pt->domain) {
  case POINTS_BOX:
    PetscCall(PetscViewerASCIIPrintf(viewer, "box"));
    break;
  case POINTS_POLYGON:
    PetscCall(PetscViewerASCIIPrintf(viewer, "convex polygon of %" PetscInt_FMT " vertices", pt->nvert));
    break;
  case POINTS_DISK:
    PetscCall(PetscViewerASCIIPrintf(viewer, "disk centre (%g, %g), radius %g as a regular %" PetscInt_FMT "-gon (area error %.3g)", (double)pt->center[0], (double)pt->center[1], (double)pt->radius, pt->sides, (double)pt->area_err));
    break;
  case POINTS_POLYHEDRON:
    PetscCall(PetscViewerASCIIPrintf(viewer, "convex polyhedron of %" PetscInt_FMT " planes", pt->nplane));
    break;
  case POINTS_BALL:
    PetscCall(PetscViewerASCIIPrintf(viewer, "ball centre (%g, %g, %g), radius %g as the polyhedron of %" PetscInt_FMT " tangent planes (refine %" PetscInt_FMT ", volume error %.3g)", (double)pt->center[0], (double)pt->center[1], (double)pt->center[2], (double)pt->radius, pt->nplane, pt->refine, (double)pt->area_err));
    break;
  }
  PetscCall(PetscViewerASCIIPrintf(viewer, ", %s %g; %" PetscInt_FMT " %s points", pt->dim == 1 ? "length" : (pt->dim == 2 ? "area" : "volume"), (double)pt->area, pt->n, PointsDistributions[pt->dist]));
  if ((pt->dist == POINTS_LATTICE || pt->dist == POINTS_JITTERED) && pt->dim == 2) PetscCall(PetscViewerASCIIPrintf(viewer, " (lattice %" PetscInt_FMT " x %" PetscInt_FMT " of the bounding box)", pt->nx, pt->ny));
  if ((pt->dist == POINTS_LATTICE || pt->dist == POINTS_JITTERED) && pt->dim == 3) PetscCall(PetscViewerASCIIPrintf(viewer, " (lattice %" PetscInt_FMT " x %" PetscInt_FMT " x %" PetscInt_FMT ")", pt->nx, pt->ny, pt->nz));
  if (pt->dist == POINTS_JITTERED) PetscCall(PetscViewerASCIIPrintf(viewer, ", jitter %g", (double)pt->jitter));
  if (pt->dist != POINTS_LATTICE) PetscCall(PetscViewerASCIIPrintf(viewer, ", seed %" PetscInt_FMT, pt->seed));
  PetscCall(PetscViewerASCIIPrintf(viewer, "\n"));
  PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_TRUE));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemDestroy_Points(SVPHProblem pr)
{
  Problem_Points *pt = (Problem_Points *)pr->data;

  PetscFunctionBeginUser;
  PetscCall(PetscFree(pt->poly));
  PetscCall(PetscFree(pt->planes));
  PetscCall(SVPHDomainDestroy(&pt->shape));
  PetscCall(PetscFree(pr->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHPROBLEMPOINTS - "points": a uniform ideal gas (rho0, v0, P0; gamma from -svph_eos_gamma) on a
   chosen point set in 1D, 2D or 3D; the exact solution is that uniform state at every x and t

   Options Database Keys:
+  -svph_points_dim <2> - 1, 2 or 3
.  -svph_points_domain <box> - box, polygon (convex, 2D), disk (2D), polyhedron (convex, 3D) or ball (3D)
.  -svph_points_lo <0,0>, -svph_points_hi <1,1> - the box (dim values each)
.  -svph_points_polygon <x0,y0,x1,y1,...> - the vertices of a strictly convex polygon, either orientation
.  -svph_points_disk_center <0,0>, -svph_points_disk_radius <1>, -svph_points_disk_sides <64> - the disk as the
   regular K-gon inscribed in the circle (vertices at angles 2 pi k/K)
.  -svph_points_planes <nx,ny,nz,c,...> - the planes of a convex polyhedron, inside n . x <= c (at least 4;
   bounded, every plane a face; SVPHDomainSetPolyhedron() checks them and names a bad plane)
.  -svph_points_ball_center <0,0,0>, -svph_points_ball_radius <1>, -svph_points_ball_refine <2> - the ball as the
   polyhedron of the tangent planes at the 10 4^L + 2 vertices of the icosahedron subdivided L times (0 .. 4)
.  -svph_points_bc <open> - open, wall or periodic, every side; wall and periodic need the box
.  -svph_points_bc_x, -svph_points_bc_y - per-axis overrides
.  -svph_points_distribution <random> - lattice, jittered, random or quantised
.  -svph_points_nx <20>, -svph_points_ny <20> - the 2D lattice (lattice, jittered)
.  -svph_points_jitter <0.25> - jittered: displacement per axis, this fraction of the spacing times U(-1,1)
.  -svph_points_seed <14892042> - seed of the random distributions
.  -svph_points_rho0 <1>, -svph_points_p0 <1> - density and pressure
-  -svph_points_v0 <0,0> - velocity

   3D: the box, a polyhedron or a ball (lo, hi, v0 of 3 values; -svph_points_bc_z; the lattice nx x ny x nz
   with -svph_points_nz, nx = ny = nz = N^(1/3) from a perfect cube -svph_problem_n, over the bounding box);
   no quantised points.

   The ball is circumscribed, not inscribed: given as planes, every tangent plane is a face (its point of
   tangency lies strictly inside every other plane), while the planes of the inscribed hull's triangles
   repeat where four of the symmetric points are concyclic. It contains the ball; the report gives its
   volume and the relative volume error (V - 4/3 pi R^3) / (4/3 pi R^3), about 4x smaller per level
   (docs/3d.md, "Domains"). The masses use the polyhedron's volume, as the disk's use the polygon's area.

   Notes:
   The number of points is -svph_problem_n (default 400) for random and quantised, and for the 1D
   lattice; the 2D lattice is nx x ny with nx = ny = sqrt(-svph_problem_n) when that option is given (it
   must then be a perfect square), else -svph_points_nx x -svph_points_ny. The lattice is cell-centred on
   the bounding box; in a polygon, disk, polyhedron or ball only its points strictly inside are kept. Every distribution
   gives distinct points farther than 1e-12 times the domain size from the boundary: a jittered or
   random point that would leave the domain is redrawn, never clamped. All particles have the same
   mass m = rho0 |domain| / N (the talk's m = 1/400 for 400 points in the unit square).

   "quantised" is the construction of Spheral's testSVPHInterpolation-2d.py (method.md 10.1): an integer
   k uniform in [0, 2^32) gives x = lo + (k mod 2^16 + 1/2)/2^16 (hi - lo), y = lo + (floor(k/2^16) +
   1/2)/2^16 (hi - lo) on the bounding box, and a repeated k is redrawn. The random stream is PETSc's
   rander48, not Python's Mersenne Twister, so the points are not those of the script (same law). In
   1D, x = lo + (k + 1/2)/2^32 (hi - lo).

   The options of a domain or a distribution are read (and listed by -help) only when it is chosen, so a
   leftover one is reported as unused.

   The open boundary (the default) clips the cells at the domain and makes no images: the talk's
   interpolation-test setting. The uniform state is then an exact solution of the equations only with
   -svph_open_pressure P0; with walls (at rest) or periodic sides it is exact as it stands.

   References:
   J. M. Owen, "Smoothed Voronoi Particle Hydrodynamics", LLNL-PRES-643294, Multimat 2013 (the
   interpolation tests on random points; method.md 10.1).

   Level: beginner
M*/
PetscErrorCode SVPHProblemCreate_Points(SVPHProblem pr)
{
  Problem_Points *pt;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&pt));
  pt->dim       = 2;
  pt->domain    = POINTS_BOX;
  pt->dist      = POINTS_RANDOM;
  pt->blo[0]    = pt->blo[1] = pt->blo[2] = 0.0;
  pt->bhi[0]    = pt->bhi[1] = pt->bhi[2] = 1.0;
  pt->radius    = 1.0;
  pt->sides     = 64;
  pt->refine    = 2;
  pt->bcall     = SVPH_BC_OPEN;
  pt->bc[0]     = pt->bc[1] = pt->bc[2] = SVPH_BC_OPEN;
  pt->nx        = 20;
  pt->ny        = 20;
  pt->nz        = 20;
  pt->jitter    = 0.25;
  pt->seed      = 14892042;
  pt->rho0      = 1.0;
  pt->p0        = 1.0;
  pr->data                = pt;
  pr->t_final             = 0.1;
  pr->ops.setfromoptions  = SVPHProblemSetFromOptions_Points;
  pr->ops.setup           = SVPHProblemSetUp_Points;
  pr->ops.particles       = SVPHProblemParticles_Points;
  pr->ops.exact           = SVPHProblemExact_Points;
  pr->ops.params          = SVPHProblemParams_Points;
  pr->ops.diagnostics     = SVPHProblemDiagnostics_Points;
  pr->ops.view            = SVPHProblemView_Points;
  pr->ops.destroy         = SVPHProblemDestroy_Points;
  PetscFunctionReturn(PETSC_SUCCESS);
}
