/* polyhedron.c - a convex polyhedron from its half-spaces n . x <= c, the 3D clip region of the domain
   (method.md 3.1, 3.6; docs/3d.md "Domains"). The face of each plane is a square on the plane, larger
   than the region, cut by every other plane (Sutherland-Hodgman); the faces give the checks (bounded,
   non-empty, every plane a face), the vertices and the volume V = 1/3 sum_s (q_s - m) . S_s (q_s the
   mean of face s's vertices, m that of all of them), exact for the polyhedron up to rounding. */
#include <svph/private/svphimpl.h>

#define PH_PASSES 5 /* frame squares of half-size 4 S, 4e3 S, ... (S the largest |c|) before "unbounded" */

static inline void PhCross(const PetscReal a[], const PetscReal b[], PetscReal c[])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* The square of half-size H on plane pl about the foot of r, counter-clockwise seen from outside (from
   +n): corners q + H (-u - w), q + H (u - w), q + H (u + w), q + H (-u + w) with w = n x u; every edge
   a frame edge */
static void PhSquare(const PetscReal pl[], const PetscReal r[], PetscReal H, PetscReal x[], PetscBool fr[], PetscInt *m)
{
  const PetscReal s[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  PetscReal       e[3] = {0, 0, 0}, u[3], w[3], q[3], d = pl[3] - SVPHDot(3, pl, r), l;
  PetscInt        a = 0;

  for (PetscInt k = 1; k < 3; k++)
    if (PetscAbsReal(pl[k]) < PetscAbsReal(pl[a])) a = k;
  e[a] = 1.0;
  PhCross(pl, e, u);
  l = PetscSqrtReal(SVPHDot(3, u, u));
  for (PetscInt k = 0; k < 3; k++) u[k] /= l;
  PhCross(pl, u, w);
  for (PetscInt k = 0; k < 3; k++) q[k] = r[k] + d * pl[k];
  for (PetscInt v = 0; v < 4; v++) {
    for (PetscInt k = 0; k < 3; k++) x[3 * v + k] = q[k] + H * (s[v][0] * u[k] + s[v][1] * w[k]);
    fr[v] = PETSC_TRUE;
  }
  *m = 4;
}

/* The loop x[m] (fr[k]: its edge k -> k + 1 lies on the frame) cut by the half-space pl, into y[*my]:
   a vertex is kept if c - n . x >= 0; the new edge along the cut is not a frame edge */
static void PhClip(const PetscReal pl[], PetscInt m, const PetscReal x[], const PetscBool fr[], PetscReal dist[], PetscInt *my, PetscReal y[], PetscBool fy[])
{
  PetscInt o = 0;

  for (PetscInt k = 0; k < m; k++) dist[k] = pl[3] - SVPHDot(3, pl, &x[3 * k]);
  for (PetscInt k = 0; k < m; k++) {
    const PetscInt  b = (k + 1) % m;
    const PetscReal da = dist[k], db = dist[b];
    if (da >= 0.0) {
      for (PetscInt d = 0; d < 3; d++) y[3 * o + d] = x[3 * k + d];
      fy[o++] = (PetscBool)(fr[k] && !(db < 0.0 && da == 0.0)); /* on the plane and leaving: its edge is the cut */
      if (db < 0.0 && da > 0.0) { /* leaving: the crossing, then the cut */
        const PetscReal t = da / (da - db);
        for (PetscInt d = 0; d < 3; d++) y[3 * o + d] = x[3 * k + d] + t * (x[3 * b + d] - x[3 * k + d]);
        fy[o++] = PETSC_FALSE;
      }
    } else if (db > 0.0) { /* entering: the crossing, on the edge k -> b */
      const PetscReal t = da / (da - db);
      for (PetscInt d = 0; d < 3; d++) y[3 * o + d] = x[3 * k + d] + t * (x[3 * b + d] - x[3 * k + d]);
      fy[o++] = fr[k];
    }
  }
  *my = o < 3 ? 0 : o;
}

/* The area vector S = 1/2 sum_k (p_k - q) x (p_{k+1} - q) and the vertex mean q of a loop */
static void PhArea(PetscInt m, const PetscReal x[], PetscReal S[], PetscReal q[])
{
  S[0] = S[1] = S[2] = q[0] = q[1] = q[2] = 0.0;
  if (!m) return;
  for (PetscInt k = 0; k < m; k++)
    for (PetscInt d = 0; d < 3; d++) q[d] += x[3 * k + d] / m;
  for (PetscInt k = 0; k < m; k++) {
    const PetscInt b = (k + 1) % m;
    PetscReal      a[3], c[3], t[3];
    for (PetscInt d = 0; d < 3; d++) {
      a[d] = x[3 * k + d] - q[d];
      c[d] = x[3 * b + d] - q[d];
    }
    PhCross(a, c, t);
    for (PetscInt d = 0; d < 3; d++) S[d] += 0.5 * t[d];
  }
}

/* Every face with the frame squares of half-size H about r: loops into ph->fx/fstart (unmerged);
   *open = the first plane whose face keeps a frame edge (-1: none) */
static PetscErrorCode PhFaces(SVPHPolyhedron *ph, const PetscReal r[], PetscReal H, PetscReal *bx, PetscBool *bf, PetscReal *dist, PetscInt *open)
{
  const PetscInt n = ph->n, cap = n + 4;
  PetscReal     *x = bx, *y = bx + 3 * cap;
  PetscBool     *fx = bf, *fy = bf + cap;

  PetscFunctionBeginUser;
  *open         = -1;
  ph->fstart[0] = 0;
  for (PetscInt s = 0; s < n; s++) {
    PetscInt m, my;
    PhSquare(&ph->plane[4 * s], r, H, x, fx, &m);
    for (PetscInt j = 0; j < n && m; j++) {
      if (j == s) continue;
      PhClip(&ph->plane[4 * j], m, x, fx, dist, &my, y, fy);
      PetscCall(PetscArraycpy(x, y, 3 * my));
      PetscCall(PetscArraycpy(fx, fy, my));
      m = my;
    }
    for (PetscInt k = 0; k < m && *open < 0; k++)
      if (fx[k]) *open = s;
    if (ph->fstart[s] + m > ph->fx_alloc) {
      PetscReal *g;
      ph->fx_alloc = 2 * (ph->fstart[s] + m);
      PetscCall(PetscMalloc1(3 * ph->fx_alloc, &g));
      PetscCall(PetscArraycpy(g, ph->fx, 3 * ph->fstart[s]));
      PetscCall(PetscFree(ph->fx));
      ph->fx = g;
    }
    PetscCall(PetscArraycpy(&ph->fx[3 * ph->fstart[s]], x, 3 * m));
    ph->fstart[s + 1] = ph->fstart[s] + m;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*
   SVPHPolyhedronSetUp - the polyhedron {x : n_s . x <= c_s, s < n} from 4 n numbers (n_x, n_y, n_z, c)
   per plane (any normal length): normalised, checked (each plane finite with a nonzero normal, no plane
   repeated, bounded, non-empty with an interior, every plane a face of area above the on-the-plane band
   times the diameter), its face loops, volume, bounding box and vertex count. The errors name the
   plane and its values.
*/
PetscErrorCode SVPHPolyhedronSetUp(SVPHPolyhedron *ph, PetscInt n, const PetscReal planes[])
{
  PetscReal *bx = NULL, *dist = NULL, S = 0.0, r[3] = {0, 0, 0}, m[3] = {0, 0, 0}, diam2 = 0.0, tol;
  PetscBool *bf = NULL;
  PetscInt   open = -1, nv, nkeep;

  PetscFunctionBeginUser;
  PetscCall(SVPHPolyhedronReset(ph));
  PetscCheck(n >= 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "A clip polyhedron needs at least 4 planes, got %" PetscInt_FMT, n);
  PetscCall(PetscMalloc2(4 * n, &ph->plane, n + 1, &ph->fstart));
  ph->n = n;
  for (PetscInt s = 0; s < n; s++) {
    const PetscReal *p = &planes[4 * s];
    const PetscReal  l = PetscSqrtReal(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    PetscCheck(l > 0.0 && PetscIsNormalReal(l) && !PetscIsInfOrNanReal(p[3]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Clip polyhedron plane %" PetscInt_FMT ": normal (%g, %g, %g), offset %g is not a plane (the normal must be nonzero and finite)", s, (double)p[0], (double)p[1], (double)p[2], (double)p[3]);
    for (PetscInt k = 0; k < 4; k++) ph->plane[4 * s + k] = p[k] / l;
    S = PetscMax(S, PetscAbsReal(ph->plane[4 * s + 3]));
  }
  for (PetscInt s = 0; s < n; s++)
    for (PetscInt j = s + 1; j < n; j++) {
      const PetscReal *a = &ph->plane[4 * s], *b = &ph->plane[4 * j];
      PetscCheck(!(SVPHDot(3, a, b) >= 1.0 - 64.0 * PETSC_MACHINE_EPSILON && PetscAbsReal(a[3] - b[3]) <= 64.0 * PETSC_MACHINE_EPSILON * PetscMax(1.0, S)), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Clip polyhedron plane %" PetscInt_FMT " (n = (%g, %g, %g), c = %g) repeats plane %" PetscInt_FMT, j, (double)b[0], (double)b[1], (double)b[2], (double)b[3], s);
    }
  PetscCall(PetscMalloc3(6 * (n + 4), &bx, 2 * (n + 4), &bf, n + 4, &dist));
  /* 1. frames of growing size about the origin until no face reaches its frame */
  for (PetscInt pass = 0; pass < PH_PASSES; pass++) {
    PetscCall(PhFaces(ph, r, 4.0 * PetscMax(S, PETSC_SMALL) * PetscPowReal(1e3, (PetscReal)pass), bx, bf, dist, &open));
    if (open < 0) break;
  }
  if (open >= 0) {
    const PetscReal *p = &ph->plane[4 * open];
    PetscCall(PetscFree3(bx, bf, dist));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The %" PetscInt_FMT " clip polyhedron planes do not bound a finite region: the face on plane %" PetscInt_FMT " (n = (%g, %g, %g), c = %g) is unbounded", n, open, (double)p[0], (double)p[1], (double)p[2], (double)p[3]);
  }
  nv = ph->fstart[n];
  if (!nv) {
    PetscCall(PetscFree3(bx, bf, dist));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The %" PetscInt_FMT " clip polyhedron planes have no common point (the region n . x <= c is empty)", n);
  }
  /* 2. again about the vertex mean with a frame of twice the diameter: the faces to rounding of the region's size */
  for (PetscInt v = 0; v < nv; v++)
    for (PetscInt d = 0; d < 3; d++) r[d] += ph->fx[3 * v + d] / nv;
  for (PetscInt v = 0; v < nv; v++) {
    PetscReal d2 = 0.0;
    for (PetscInt d = 0; d < 3; d++) d2 += PetscSqr(ph->fx[3 * v + d] - r[d]);
    diam2 = PetscMax(diam2, d2);
  }
  PetscCall(PhFaces(ph, r, 4.0 * PetscSqrtReal(diam2) + PETSC_SMALL, bx, bf, dist, &open));
  PetscCall(PetscFree3(bx, bf, dist));
  PetscCheck(open < 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Clip polyhedron: the face on plane %" PetscInt_FMT " outgrew its frame on the second pass", open);
  /* 3. bounding box, tolerance, and the loops without repeated vertices (within the tolerance) */
  for (PetscInt d = 0; d < 3; d++) {
    ph->lo[d] = PETSC_MAX_REAL;
    ph->hi[d] = PETSC_MIN_REAL;
  }
  for (PetscInt v = 0; v < ph->fstart[n]; v++)
    for (PetscInt d = 0; d < 3; d++) {
      ph->lo[d] = PetscMin(ph->lo[d], ph->fx[3 * v + d]);
      ph->hi[d] = PetscMax(ph->hi[d], ph->fx[3 * v + d]);
    }
  diam2 = 0.0;
  for (PetscInt d = 0; d < 3; d++) diam2 += PetscSqr(ph->hi[d] - ph->lo[d]);
  tol   = 64.0 * PETSC_MACHINE_EPSILON * PetscSqrtReal(diam2);
  nkeep = 0;
  for (PetscInt s = 0; s < n; s++) {
    const PetscInt b = ph->fstart[s], e = ph->fstart[s + 1], k0 = nkeep;
    for (PetscInt v = b; v < e; v++) {
      PetscReal d2 = 0.0;
      if (nkeep > k0)
        for (PetscInt d = 0; d < 3; d++) d2 += PetscSqr(ph->fx[3 * v + d] - ph->fx[3 * (nkeep - 1) + d]);
      if (nkeep > k0 && !(d2 > tol * tol)) continue;
      for (PetscInt d = 0; d < 3; d++) ph->fx[3 * nkeep + d] = ph->fx[3 * v + d];
      nkeep++;
    }
    while (nkeep - k0 > 1) { /* the loop closes: its last vertex against its first */
      PetscReal d2 = 0.0;
      for (PetscInt d = 0; d < 3; d++) d2 += PetscSqr(ph->fx[3 * (nkeep - 1) + d] - ph->fx[3 * k0 + d]);
      if (d2 > tol * tol) break;
      nkeep--;
    }
    ph->fstart[s] = k0;
    {
      const PetscInt   mk = nkeep - k0;
      const PetscReal *p  = &ph->plane[4 * s];
      PetscReal        A[3], q[3];
      PhArea(mk >= 3 ? mk : 0, &ph->fx[3 * k0], A, q);
      PetscCheck(e > b && mk >= 3 && SVPHDot(3, A, p) > tol * PetscSqrtReal(diam2), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Clip polyhedron plane %" PetscInt_FMT " (n = (%g, %g, %g), c = %g) is not a face of the polyhedron (face area %g): the other planes' region lies inside it, or touches it only in an edge or a vertex", s, (double)p[0], (double)p[1], (double)p[2], (double)p[3], (double)(e > b ? SVPHDot(3, A, p) : 0.0));
    }
  }
  ph->fstart[n] = nkeep;
  /* 4. volume about the vertex mean, and the vertex count from Euler's formula */
  for (PetscInt v = 0; v < nkeep; v++)
    for (PetscInt d = 0; d < 3; d++) m[d] += ph->fx[3 * v + d] / nkeep;
  ph->volume = 0.0;
  for (PetscInt s = 0; s < n; s++) {
    PetscReal A[3], q[3];
    PhArea(ph->fstart[s + 1] - ph->fstart[s], &ph->fx[3 * ph->fstart[s]], A, q);
    for (PetscInt d = 0; d < 3; d++) q[d] -= m[d];
    ph->volume += SVPHDot(3, q, A) / 3.0;
  }
  PetscCheck(ph->volume > tol * diam2, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The %" PetscInt_FMT " clip polyhedron planes bound a region without interior (volume %g)", n, (double)ph->volume);
  ph->nvert = 2 + nkeep / 2 - n;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* SVPHPolyhedronReset - frees the planes and faces; n = 0 */
PetscErrorCode SVPHPolyhedronReset(SVPHPolyhedron *ph)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree2(ph->plane, ph->fstart));
  PetscCall(PetscFree(ph->fx));
  ph->fx_alloc = 0;
  ph->n        = 0;
  ph->volume = 0.0;
  ph->nvert  = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}
