/* domain.c - the domain of a scene (architecture.md 4, "The domain"): the box [lo, hi] per axis with a
   boundary kind per side, the tessellation box, in 2D an optional convex polygon and in 3D an optional
   convex polyhedron (half-spaces, src/interface/polyhedron.c). The clip region (the polygon or
   polyhedron, else the tessellation box) is kept as half-spaces, computed once when the domain
   changes; SVPHDomainLocate() is the one point-inside test (the domain-error check, the tessellators'
   outside-particle errors, Python). Problems set the domain in their setup op through this API only. */
#include <svph/private/svphimpl.h>

const char *const SVPHBoundaryTypes[] = {"wall", "periodic", "open", "SVPHBoundaryType", "SVPH_BC_", NULL};
const char *const SVPHDomainRegions[] = {"domain", "tessellation", "SVPHDomainRegion", "SVPH_REGION_", NULL};

struct _n_SVPHDomain {
  PetscInt         dim;
  PetscReal        lo[SVPH_MAX_DIM], hi[SVPH_MAX_DIM];         /* the box */
  SVPHBoundaryType bc[SVPH_MAX_DIM][2];                        /* kind of the lo (0) and hi (1) side of each axis */
  PetscReal        box_lo[SVPH_MAX_DIM], box_hi[SVPH_MAX_DIM]; /* the tessellation box */
  PetscInt         npoly;                                      /* 2D: the problem's convex polygon, CCW (0: none) */
  PetscReal       *poly;                                       /* [2 npoly] */
  /* 2D: the clip region of the tessellation, the polygon or else the tessellation box (CCW from box_lo) */
  PetscInt        nclip, clip_alloc;
  PetscReal      *clip; /* [2 nclip] vertices */
  SVPHDomainSide *side; /* [nclip] half-spaces */
  PetscReal       tol;  /* 64 eps times the diameter of the clip region; 0 in 1D */
  SVPHDomainClipGrid grid; /* 2D: lower bounds of the distance to the clip boundary (SVPHDomainGetClipGrid()) */
  PetscInt           grid_alloc;
  SVPHPolyhedron ph; /* 3D: the problem's convex polyhedron (ph.n = 0: none) */
  /* 3D: the clip polyhedron of the tessellation as half-spaces n . x <= c: the polyhedron's planes, else
     the tessellation box's six */
  PetscInt   nplane, plane_alloc;
  PetscReal *plane; /* [4 nplane] */
};

/* Nodes per axis of the clip grid (over the longer side of the clip polygon's bounding box): 128^2
   nodes cost nclip side distances each, once per change of the domain */
#define SVPH_CLIP_GRID_N 128

/* The clip grid: on a uniform grid over the bounding box of the clip polygon, D(g) = min_s d_s(g), the
   signed distance (SVPHDomainSideDistance(), positive inside) to the nearest side line. For a convex
   polygon D is the distance to the boundary inside it, and as a minimum of 1-Lipschitz functions it
   is 1-Lipschitz: D(x) >= D(g) - |x - g| for any node g (SVPHDomainClipGridBound()). */
static PetscErrorCode DomainSetClipGrid(SVPHDomain dom, const PetscReal lo[], const PetscReal hi[])
{
  SVPHDomainClipGrid *g = &dom->grid;
  const PetscReal     ext = PetscMax(hi[0] - lo[0], hi[1] - lo[1]);
  PetscInt            nn;

  PetscFunctionBeginUser;
  g->n[0] = g->n[1] = 0;
  if (!(ext > 0.0)) PetscFunctionReturn(PETSC_SUCCESS);
  for (PetscInt d = 0; d < 2; d++) {
    g->n[d]  = PetscMax(2, (PetscInt)PetscCeilReal(SVPH_CLIP_GRID_N * (hi[d] - lo[d]) / ext) + 1);
    g->lo[d] = lo[d];
    g->h[d]  = (hi[d] - lo[d]) / (g->n[d] - 1);
    g->ih[d] = g->h[d] > 0.0 ? 1.0 / g->h[d] : 0.0;
  }
  nn = g->n[0] * g->n[1];
  if (nn > dom->grid_alloc) {
    PetscCall(PetscFree(g->d));
    PetscCall(PetscMalloc1(nn, &g->d));
    dom->grid_alloc = nn;
  }
  for (PetscInt j = 0; j < g->n[1]; j++)
    for (PetscInt i = 0; i < g->n[0]; i++) {
      const PetscReal x[2] = {g->lo[0] + i * g->h[0], g->lo[1] + j * g->h[1]};
      PetscReal       D    = PETSC_MAX_REAL;
      for (PetscInt s = 0; s < dom->nclip; s++) D = PetscMin(D, SVPHDomainSideDistance(&dom->side[s], x));
      g->d[j * g->n[0] + i] = D;
    }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* 3D: the polyhedron's planes and the on-the-plane band 64 eps times the diagonal of its bounding box;
   else the tessellation box as the half-spaces -x, +x, -y, +y, -z, +z (plane 2 d + 0/1 is the lo/hi
   side of axis d, the side numbers of SVPHDomainLocate()), the band 64 eps times its diagonal */
static PetscErrorCode DomainSetClipPlanes(SVPHDomain dom)
{
  const PetscInt np    = dom->ph.n ? dom->ph.n : 2 * dom->dim;
  PetscReal      diag2 = 0.0;

  PetscFunctionBeginUser;
  if (np > dom->plane_alloc) {
    PetscCall(PetscFree(dom->plane));
    PetscCall(PetscMalloc1(4 * np, &dom->plane));
    dom->plane_alloc = np;
  }
  dom->nplane = np;
  if (dom->ph.n) {
    PetscCall(PetscArraycpy(dom->plane, dom->ph.plane, 4 * np));
    for (PetscInt d = 0; d < 3; d++) diag2 += PetscSqr(dom->ph.hi[d] - dom->ph.lo[d]);
    dom->tol = 64.0 * PETSC_MACHINE_EPSILON * PetscSqrtReal(diag2);
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  for (PetscInt k = 0; k < 4 * dom->nplane; k++) dom->plane[k] = 0.0;
  for (PetscInt d = 0; d < dom->dim; d++) {
    dom->plane[4 * (2 * d) + d]         = -1.0;
    dom->plane[4 * (2 * d) + 3]         = -dom->box_lo[d];
    dom->plane[4 * (2 * d + 1) + d]     = 1.0;
    dom->plane[4 * (2 * d + 1) + 3]     = dom->box_hi[d];
    diag2 += PetscSqr(dom->box_hi[d] - dom->box_lo[d]);
  }
  dom->tol = 64.0 * PETSC_MACHINE_EPSILON * PetscSqrtReal(diag2);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The clip region and its half-spaces, from the polygon or the tessellation box */
static PetscErrorCode DomainSetClip(SVPHDomain dom)
{
  PetscReal box[8], lo[2] = {PETSC_MAX_REAL, PETSC_MAX_REAL}, hi[2] = {PETSC_MIN_REAL, PETSC_MIN_REAL};
  const PetscReal *xy;
  PetscInt         n;

  PetscFunctionBeginUser;
  dom->nclip     = 0;
  dom->nplane    = 0;
  dom->tol       = 0.0;
  dom->grid.n[0] = dom->grid.n[1] = 0;
  if (dom->dim == 3) PetscCall(DomainSetClipPlanes(dom));
  if (dom->dim != 2) PetscFunctionReturn(PETSC_SUCCESS);
  if (dom->npoly) {
    n  = dom->npoly;
    xy = dom->poly;
  } else {
    box[0] = dom->box_lo[0], box[1] = dom->box_lo[1], box[2] = dom->box_hi[0], box[3] = dom->box_lo[1];
    box[4] = dom->box_hi[0], box[5] = dom->box_hi[1], box[6] = dom->box_lo[0], box[7] = dom->box_hi[1];
    n  = 4;
    xy = box;
  }
  if (n > dom->clip_alloc) {
    PetscCall(PetscFree2(dom->clip, dom->side));
    PetscCall(PetscMalloc2(2 * n, &dom->clip, n, &dom->side));
    dom->clip_alloc = n;
  }
  dom->nclip = n;
  PetscCall(PetscArraycpy(dom->clip, xy, 2 * n));
  for (PetscInt s = 0; s < n; s++) {
    const PetscReal *a = &dom->clip[2 * s], *b = &dom->clip[2 * ((s + 1) % n)];
    SVPHDomainSide  *sd = &dom->side[s];
    sd->a[0] = a[0];
    sd->a[1] = a[1];
    sd->e[0] = b[0] - a[0];
    sd->e[1] = b[1] - a[1];
    sd->len  = PetscSqrtReal(sd->e[0] * sd->e[0] + sd->e[1] * sd->e[1]);
    sd->ilen = 1.0 / sd->len;
    sd->n[0] = sd->e[1] / sd->len; /* outward: the interior is to the left of a CCW edge */
    sd->n[1] = -sd->e[0] / sd->len;
    sd->c    = sd->n[0] * a[0] + sd->n[1] * a[1];
  }
  for (PetscInt k = 0; k < n; k++)
    for (PetscInt d = 0; d < 2; d++) {
      lo[d] = PetscMin(lo[d], dom->clip[2 * k + d]);
      hi[d] = PetscMax(hi[d], dom->clip[2 * k + d]);
    }
  dom->tol = 64.0 * PETSC_MACHINE_EPSILON * PetscSqrtReal(PetscSqr(hi[0] - lo[0]) + PetscSqr(hi[1] - lo[1]));
  PetscCall(DomainSetClipGrid(dom, lo, hi));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainCreate - creates a domain: the box [0, 1] on every axis with walls on every side, the
   tessellation box equal to the box, no polygon

   Not Collective

   Input Parameter:
.  dim - the dimension (1, 2 or 3)

   Output Parameter:
.  dom - the domain

   Notes:
   The solver owns one (SVPHGetDomain()), which the problem's setup op sets; a domain of one's own
   serves scripts and tests (the Python voronoi2d() uses one for its clip polygon).

   Level: intermediate

.seealso: `SVPHDomainDestroy()`, `SVPHGetDomain()`, `SVPHDomainSetBox()`, `SVPHDomainSetPolygon()`
@*/
PetscErrorCode SVPHDomainCreate(PetscInt dim, SVPHDomain *dom)
{
  SVPHDomain d;

  PetscFunctionBeginUser;
  PetscValidPointer(dom, 2);
  PetscCall(PetscNew(&d));
  for (PetscInt k = 0; k < SVPH_MAX_DIM; k++) {
    d->lo[k]     = 0.0;
    d->hi[k]     = 1.0;
    d->box_lo[k] = 0.0;
    d->box_hi[k] = 1.0;
    d->bc[k][0] = d->bc[k][1] = SVPH_BC_WALL;
  }
  *dom = d;
  PetscCall(SVPHDomainSetDimension(d, dim));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainDestroy - destroys a domain

   Not Collective

   Input Parameter:
.  dom - the domain (set to NULL)

   Level: intermediate

.seealso: `SVPHDomainCreate()`
@*/
PetscErrorCode SVPHDomainDestroy(SVPHDomain *dom)
{
  PetscFunctionBeginUser;
  if (!dom || !*dom) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscFree((*dom)->poly));
  PetscCall(PetscFree2((*dom)->clip, (*dom)->side));
  PetscCall(PetscFree((*dom)->grid.d));
  PetscCall(SVPHPolyhedronReset(&(*dom)->ph));
  PetscCall(PetscFree((*dom)->plane));
  PetscCall(PetscFree(*dom));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainSetDimension - sets the dimension of the domain (the solver does, from the problem's)

   Not Collective

   Input Parameters:
+  dom - the domain
-  dim - 1, 2 or 3

   Notes:
   The box, boundary kinds and tessellation box of every axis are kept; a polygon or polyhedron is
   dropped when the dimension changes.

   Level: developer

.seealso: `SVPHDomainGetDimension()`
@*/
PetscErrorCode SVPHDomainSetDimension(SVPHDomain dom, PetscInt dim)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  PetscCheck(dim >= 1 && dim <= SVPH_MAX_DIM, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Domain dimension %" PetscInt_FMT " must be 1, 2 or 3", dim);
  if (dim != dom->dim) {
    PetscCall(PetscFree(dom->poly));
    dom->npoly = 0;
    PetscCall(SVPHPolyhedronReset(&dom->ph));
  }
  dom->dim = dim;
  PetscCall(DomainSetClip(dom));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetDimension - the dimension of the domain

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameter:
.  dim - the dimension

   Level: intermediate

.seealso: `SVPHDomainSetDimension()`
@*/
PetscErrorCode SVPHDomainGetDimension(SVPHDomain dom, PetscInt *dim)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  *dim = dom->dim;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainSetBox - sets the box [lo, hi] of the domain: the planes of the walls and the periods

   Not Collective

   Input Parameters:
+  dom - the domain
.  lo - the lower corner, dim numbers
-  hi - the upper corner, dim numbers

   Notes:
   The tessellation box is set separately (SVPHDomainSetTessellationBox()): it may reach beyond an
   open or periodic side.

   Level: intermediate

.seealso: `SVPHDomainGetBox()`, `SVPHDomainSetBoundary()`, `SVPHDomainSetTessellationBox()`
@*/
PetscErrorCode SVPHDomainSetBox(SVPHDomain dom, const PetscReal lo[], const PetscReal hi[])
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  for (PetscInt d = 0; d < dom->dim; d++) {
    dom->lo[d] = lo[d];
    dom->hi[d] = hi[d];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetBox - the box [lo, hi] of the domain

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameters:
+  lo - the lower corner (dim numbers, owned by the domain; NULL if not wanted)
-  hi - the upper corner

   Level: intermediate

.seealso: `SVPHDomainSetBox()`
@*/
PetscErrorCode SVPHDomainGetBox(SVPHDomain dom, const PetscReal **lo, const PetscReal **hi)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  if (lo) *lo = dom->lo;
  if (hi) *hi = dom->hi;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainSetBoundary - sets the kind of one side of the box

   Not Collective

   Input Parameters:
+  dom - the domain
.  axis - the axis, 0 .. dim - 1
.  side - 0 for the lo side, 1 for the hi side
-  kind - `SVPH_BC_WALL`, `SVPH_BC_PERIODIC` or `SVPH_BC_OPEN`

   Notes:
   A periodic axis has both sides periodic (checked by SVPHDomainSetUp()).

   Level: intermediate

.seealso: `SVPHDomainGetBoundary()`, `SVPHBoundaryType`
@*/
PetscErrorCode SVPHDomainSetBoundary(SVPHDomain dom, PetscInt axis, PetscInt side, SVPHBoundaryType kind)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  PetscCheck(axis >= 0 && axis < dom->dim, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Domain axis %" PetscInt_FMT " not in [0, %" PetscInt_FMT ")", axis, dom->dim);
  PetscCheck(side == 0 || side == 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Domain side %" PetscInt_FMT " must be 0 (lo) or 1 (hi)", side);
  PetscCheck(kind >= SVPH_BC_WALL && kind <= SVPH_BC_OPEN, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Unknown boundary kind %d", (int)kind);
  dom->bc[axis][side] = kind;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetBoundary - the kind of one side of the box

   Not Collective

   Input Parameters:
+  dom - the domain
.  axis - the axis, 0 .. dim - 1
-  side - 0 for the lo side, 1 for the hi side

   Output Parameter:
.  kind - the boundary kind

   Level: intermediate

.seealso: `SVPHDomainSetBoundary()`
@*/
PetscErrorCode SVPHDomainGetBoundary(SVPHDomain dom, PetscInt axis, PetscInt side, SVPHBoundaryType *kind)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  PetscCheck(axis >= 0 && axis < dom->dim && (side == 0 || side == 1), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Domain axis %" PetscInt_FMT " side %" PetscInt_FMT " out of range", axis, side);
  *kind = dom->bc[axis][side];
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainHasBoundary - whether any side of the box has the given kind

   Not Collective

   Input Parameters:
+  dom - the domain
-  kind - the boundary kind

   Output Parameter:
.  has - `PETSC_TRUE` if some side has it

   Level: developer

.seealso: `SVPHDomainGetBoundary()`
@*/
PetscErrorCode SVPHDomainHasBoundary(SVPHDomain dom, SVPHBoundaryType kind, PetscBool *has)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  *has = PETSC_FALSE;
  for (PetscInt d = 0; d < dom->dim; d++) *has = (PetscBool)(*has || dom->bc[d][0] == kind || dom->bc[d][1] == kind);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetWalls - which sides of the box are reflecting walls

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameter:
.  wall - wall[d][s] is `PETSC_TRUE` if side s (0 low, 1 high) of axis d < dim is a wall (an array of
          at least dim rows)

   Level: developer

.seealso: `SVPHDomainGetBoundary()`, `SVPHDomainHasBoundary()`
@*/
PetscErrorCode SVPHDomainGetWalls(SVPHDomain dom, PetscBool wall[][2])
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  for (PetscInt d = 0; d < dom->dim; d++)
    for (PetscInt s = 0; s < 2; s++) wall[d][s] = (PetscBool)(dom->bc[d][s] == SVPH_BC_WALL);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainSetTessellationBox - sets the box the tessellation covers (the clip region in 2D when
   there is no polygon; the ends of the outermost 1D cells)

   Not Collective

   Input Parameters:
+  dom - the domain
.  lo - the lower corner, dim numbers
-  hi - the upper corner, dim numbers

   Notes:
   Beyond a periodic side it reaches one period, so that the cells there are not clipped; beyond an
   open 1D end it bounds the end cell.

   Level: intermediate

.seealso: `SVPHDomainGetTessellationBox()`, `SVPHDomainSetBox()`
@*/
PetscErrorCode SVPHDomainSetTessellationBox(SVPHDomain dom, const PetscReal lo[], const PetscReal hi[])
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  for (PetscInt d = 0; d < dom->dim; d++) {
    dom->box_lo[d] = lo[d];
    dom->box_hi[d] = hi[d];
  }
  PetscCall(DomainSetClip(dom));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainSetPeriodicBox - the box [lo, hi] periodic on every axis, its tessellation box one period
   beyond each side (the periodic images of the cells there are then not clipped)

   Not Collective

   Input Parameters:
+  dom - the domain
.  lo - the lower corner, dim numbers
-  hi - the upper corner, dim numbers

   Level: intermediate

.seealso: `SVPHDomainSetBox()`, `SVPHDomainSetTessellationBox()`, `SVPHDomainSetBoundary()`
@*/
PetscErrorCode SVPHDomainSetPeriodicBox(SVPHDomain dom, const PetscReal lo[], const PetscReal hi[])
{
  PetscReal blo[SVPH_MAX_DIM], bhi[SVPH_MAX_DIM];

  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  PetscCall(SVPHDomainSetBox(dom, lo, hi));
  for (PetscInt d = 0; d < dom->dim; d++) {
    blo[d] = lo[d] - (hi[d] - lo[d]);
    bhi[d] = hi[d] + (hi[d] - lo[d]);
  }
  PetscCall(SVPHDomainSetTessellationBox(dom, blo, bhi));
  for (PetscInt d = 0; d < dom->dim; d++) {
    PetscCall(SVPHDomainSetBoundary(dom, d, 0, SVPH_BC_PERIODIC));
    PetscCall(SVPHDomainSetBoundary(dom, d, 1, SVPH_BC_PERIODIC));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetTessellationBox - the box the tessellation covers

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameters:
+  lo - the lower corner (dim numbers, owned by the domain; NULL if not wanted)
-  hi - the upper corner

   Level: intermediate

.seealso: `SVPHDomainSetTessellationBox()`
@*/
PetscErrorCode SVPHDomainGetTessellationBox(SVPHDomain dom, const PetscReal **lo, const PetscReal **hi)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  if (lo) *lo = dom->box_lo;
  if (hi) *hi = dom->box_hi;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainSetPolygon - sets the convex polygon of a 2D domain: the 2D Voronoi cells are clipped to
   it (the talk's "constrained Voronoi diagram") and particles must stay inside it

   Not Collective

   Input Parameters:
+  dom - the domain (2D)
.  n - number of vertices (at least 3)
-  xy - the vertices, 2 n numbers, clockwise or counter-clockwise (stored counter-clockwise)

   Notes:
   The polygon must be strictly convex: every vertex turns the same way, no repeated vertex. Without
   a polygon the tessellation box is the clip region. Side s runs from vertex s to vertex s + 1; open
   faces on it carry the tag s (SVPHGetFaceTags()).

   Level: intermediate

.seealso: `SVPHDomainGetPolygon()`, `SVPHDomainGetClipPolygon()`, `SVPHDomainGetHalfSpace()`, `SVPHDomainLocate()`
@*/
PetscErrorCode SVPHDomainSetPolygon(SVPHDomain dom, PetscInt n, const PetscReal xy[])
{
  PetscReal  area2 = 0.0;
  PetscReal *poly;

  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  PetscCheck(dom->dim == 2, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "A clip polygon needs a 2D domain, not %" PetscInt_FMT "D", dom->dim);
  PetscCheck(n >= 3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "A clip polygon needs at least 3 vertices, got %" PetscInt_FMT, n);
  for (PetscInt k = 0; k < n; k++) {
    const PetscInt l = (k + 1) % n;
    area2 += xy[2 * k] * xy[2 * l + 1] - xy[2 * l] * xy[2 * k + 1];
  }
  PetscCheck(area2 != 0.0 && PetscIsNormalReal(area2), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The clip polygon has zero (or non-finite) area");
  PetscCall(PetscMalloc1(2 * n, &poly));
  for (PetscInt k = 0; k < n; k++) { /* counter-clockwise */
    const PetscInt s = area2 > 0.0 ? k : n - 1 - k;
    poly[2 * k]     = xy[2 * s];
    poly[2 * k + 1] = xy[2 * s + 1];
  }
  for (PetscInt k = 0; k < n; k++) {
    const PetscReal *a = &poly[2 * k], *b = &poly[2 * ((k + 1) % n)], *c = &poly[2 * ((k + 2) % n)];
    const PetscReal  cr = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
    if (!(cr > 0.0)) {
      const PetscReal bx = b[0], by = b[1];
      PetscCall(PetscFree(poly));
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The clip polygon is not strictly convex at vertex %" PetscInt_FMT " (%g, %g)", (k + 1) % n, (double)bx, (double)by);
    }
  }
  PetscCall(PetscFree(dom->poly));
  dom->poly  = poly;
  dom->npoly = n;
  PetscCall(DomainSetClip(dom));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetPolygon - the polygon set by SVPHDomainSetPolygon()

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameters:
+  n - number of vertices (0: no polygon)
-  xy - the vertices, counter-clockwise (owned by the domain; NULL if not wanted)

   Level: intermediate

.seealso: `SVPHDomainSetPolygon()`, `SVPHDomainGetClipPolygon()`
@*/
PetscErrorCode SVPHDomainGetPolygon(SVPHDomain dom, PetscInt *n, const PetscReal **xy)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  if (n) *n = dom->npoly;
  if (xy) *xy = dom->poly;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainSetPolyhedron - sets the convex polyhedron of a 3D domain as half-spaces: the 3D Voronoi cells
   are clipped to it and particles must stay inside it

   Not Collective

   Input Parameters:
+  dom - the domain (3D)
.  n - number of planes (at least 4)
-  planes - 4 n numbers, per plane an outward normal (any nonzero length) and an offset: (n_x, n_y, n_z, c),
            the inside is n . x <= c

   Notes:
   The planes are stored normalised (unit normals) and become the clip planes of the tessellation in their
   order, with nothing else (SVPHDomainGetClipPlanes()): open faces on plane s carry the tag s. The
   polyhedron must be bounded, have an interior, and every plane must be one of its faces (no plane
   repeated, redundant, or touching it only in an edge or vertex); the errors name the plane and its
   values. Its faces, vertices and exact volume are computed here (method.md 3.1; each plane's face is a
   square on it cut by the other planes, SVPHDomainGetPolyhedronFace(), SVPHDomainGetVolume()). The on-the-plane band
   (SVPHDomainGetTolerance()) becomes 64 machine epsilons times the diagonal of its bounding box. Its
   sides are open (cells clipped, no images): SVPHDomainSetUp() rejects wall and periodic sides with a
   polyhedron. Without a polyhedron the tessellation box is the clip region.

   Level: intermediate

.seealso: `SVPHDomainGetPolyhedron()`, `SVPHDomainGetPolyhedronFace()`, `SVPHDomainGetVolume()`, `SVPHDomainGetClipPlanes()`, `SVPHDomainSetPolygon()`
@*/
PetscErrorCode SVPHDomainSetPolyhedron(SVPHDomain dom, PetscInt n, const PetscReal planes[])
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  PetscCheck(dom->dim == 3, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "A clip polyhedron needs a 3D domain, not %" PetscInt_FMT "D", dom->dim);
  if (n) PetscValidRealPointer(planes, 3);
  PetscCall(SVPHPolyhedronSetUp(&dom->ph, n, planes));
  PetscCall(DomainSetClip(dom));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetPolyhedron - the polyhedron set by SVPHDomainSetPolyhedron()

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameters:
+  n - number of planes (0: no polyhedron)
.  planes - 4 n numbers (n_x, n_y, n_z, c) per plane, unit outward normals, inside n . x <= c (owned by the
            domain; NULL if not wanted)
-  nvert - number of its vertices (NULL if not wanted)

   Level: intermediate

.seealso: `SVPHDomainSetPolyhedron()`, `SVPHDomainGetPolyhedronFace()`
@*/
PetscErrorCode SVPHDomainGetPolyhedron(SVPHDomain dom, PetscInt *n, const PetscReal **planes, PetscInt *nvert)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  if (n) *n = dom->ph.n;
  if (planes) *planes = dom->ph.n ? dom->ph.plane : NULL;
  if (nvert) *nvert = dom->ph.nvert;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetPolyhedronFace - the face of the polyhedron on one of its planes

   Not Collective

   Input Parameters:
+  dom - the domain (with a polyhedron)
-  s - the plane, 0 .. n - 1

   Output Parameters:
+  m - number of vertices of the face (at least 3)
-  xyz - its vertices, 3 m numbers, counter-clockwise seen from outside (owned by the domain)

   Notes:
   The area vector 1/2 sum_k (x_k - q) x (x_{k+1} - q) points along the plane's outward normal, and over
   the faces these vectors sum to zero up to rounding.

   Level: intermediate

.seealso: `SVPHDomainSetPolyhedron()`, `SVPHDomainGetVolume()`
@*/
PetscErrorCode SVPHDomainGetPolyhedronFace(SVPHDomain dom, PetscInt s, PetscInt *m, const PetscReal **xyz)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  PetscCheck(s >= 0 && s < dom->ph.n, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Polyhedron face %" PetscInt_FMT " not in [0, %" PetscInt_FMT ")", s, dom->ph.n);
  *m   = dom->ph.fstart[s + 1] - dom->ph.fstart[s];
  *xyz = &dom->ph.fx[3 * dom->ph.fstart[s]];
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetVolume - the measure of the domain: the length, area or volume of its polyhedron, polygon
   or box (exact up to rounding)

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameter:
.  vol - the 3D polyhedron's volume, else the 2D polygon's area, else the product of the box's sides

   Level: intermediate

.seealso: `SVPHDomainSetPolyhedron()`, `SVPHDomainSetPolygon()`, `SVPHDomainSetBox()`
@*/
PetscErrorCode SVPHDomainGetVolume(SVPHDomain dom, PetscReal *vol)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  if (dom->dim == 3 && dom->ph.n) *vol = dom->ph.volume;
  else if (dom->dim == 2 && dom->npoly) {
    PetscReal a2 = 0.0;
    for (PetscInt k = 0; k < dom->npoly; k++) {
      const PetscInt l = (k + 1) % dom->npoly;
      a2 += dom->poly[2 * k] * dom->poly[2 * l + 1] - dom->poly[2 * l] * dom->poly[2 * k + 1];
    }
    *vol = 0.5 * a2;
  } else {
    *vol = 1.0;
    for (PetscInt d = 0; d < dom->dim; d++) *vol *= dom->hi[d] - dom->lo[d];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetClipPolygon - the convex polygon the 2D tessellation is clipped to: the domain's
   polygon, else the tessellation box (counter-clockwise from its lower corner)

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameters:
+  n - number of vertices (0 unless 2D)
-  xy - the vertices, counter-clockwise (owned by the domain; NULL if not wanted)

   Level: intermediate

.seealso: `SVPHDomainSetPolygon()`, `SVPHDomainGetHalfSpace()`
@*/
PetscErrorCode SVPHDomainGetClipPolygon(SVPHDomain dom, PetscInt *n, const PetscReal **xy)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  if (n) *n = dom->nclip;
  if (xy) *xy = dom->clip;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetClipSides - the clip polygon with its sides as half-spaces (the tessellator's view)

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameters:
+  n - number of sides (0 unless 2D)
.  xy - the vertices, counter-clockwise
-  side - the sides as `SVPHDomainSide` (owned by the domain)

   Level: developer

.seealso: `SVPHDomainGetClipPolygon()`, `SVPHDomainSideDistance()`
@*/
PetscErrorCode SVPHDomainGetClipSides(SVPHDomain dom, PetscInt *n, const PetscReal **xy, const SVPHDomainSide **side)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  if (n) *n = dom->nclip;
  if (xy) *xy = dom->clip;
  if (side) *side = dom->side;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetClipGrid - lower bounds of the distance from a point to the boundary of the 2D clip
   polygon, for the tessellator's fast tests

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameter:
.  grid - the grid (owned by the domain, valid until the domain changes); its n[0] is 0 unless 2D

   Notes:
   SVPHDomainClipGridBound(grid, x) <= min_s SVPHDomainSideDistance(side s, x) up to a few rounding
   errors of size eps times the polygon's diameter (far below SVPHDomainGetTolerance()): a point
   whose bound exceeds a margin of the tolerance lies inside every side by that much, and the
   side-by-side tests of the clipping and of the inside check can be skipped, with the same outcome.

   Level: developer

.seealso: `SVPHDomainGetClipSides()`, `SVPHDomainGetTolerance()`
@*/
PetscErrorCode SVPHDomainGetClipGrid(SVPHDomain dom, const SVPHDomainClipGrid **grid)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  *grid = &dom->grid;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetClipPlanes - the convex polyhedron the 3D tessellation is clipped to, as half-spaces
   n . x <= c: the domain's polyhedron (SVPHDomainSetPolyhedron(), its planes in order), else the
   tessellation box, planes -x, +x, -y, +y, -z, +z (plane 2 d + 0/1 is the lo/hi side of axis d, as
   SVPHDomainLocate() numbers the sides)

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameters:
+  n - number of planes (0 unless 3D)
-  plane - 4 n numbers (n_x, n_y, n_z, c) per plane, unit normals (owned by the domain; NULL if not wanted)

   Notes:
   Open faces on plane s carry the tag s (SVPHGetFaceTags()). A wall side of the box clips the cells at
   the wall; beyond a periodic side the box reaches one period, so the cells there are not clipped. The
   sides of a polyhedron are open.

   Level: developer

.seealso: `SVPHDomainGetClipSides()`, `SVPHDomainSetTessellationBox()`, `SVPHDomainGetTolerance()`
@*/
PetscErrorCode SVPHDomainGetClipPlanes(SVPHDomain dom, PetscInt *n, const PetscReal **plane)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  if (plane) *plane = dom->nplane ? dom->plane : NULL;
  if (n) *n = dom->nplane;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetHalfSpace - side s of the 2D clip polygon, or plane s of the 3D clip polyhedron, as a
   half-space n . x <= c

   Not Collective

   Input Parameters:
+  dom - the domain (2D or 3D)
-  s - the side, 0 .. n - 1 (2D: from vertex s to vertex s + 1 of SVPHDomainGetClipPolygon(); 3D: plane s
       of SVPHDomainGetClipPlanes())

   Output Parameters:
+  normal - the unit outward normal (dim numbers; NULL if not wanted)
-  offset - c (NULL if not wanted)

   Level: intermediate

.seealso: `SVPHDomainGetClipPolygon()`, `SVPHDomainLocate()`
@*/
PetscErrorCode SVPHDomainGetHalfSpace(SVPHDomain dom, PetscInt s, PetscReal normal[], PetscReal *offset)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  if (dom->dim == 3) {
    PetscCheck(s >= 0 && s < dom->nplane, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Clip plane %" PetscInt_FMT " not in [0, %" PetscInt_FMT ")", s, dom->nplane);
    if (normal)
      for (PetscInt d = 0; d < 3; d++) normal[d] = dom->plane[4 * s + d];
    if (offset) *offset = dom->plane[4 * s + 3];
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCheck(s >= 0 && s < dom->nclip, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Side %" PetscInt_FMT " not in [0, %" PetscInt_FMT ")", s, dom->nclip);
  if (normal) {
    normal[0] = dom->side[s].n[0];
    normal[1] = dom->side[s].n[1];
  }
  if (offset) *offset = dom->side[s].c;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainGetTolerance - the distance within which a point counts as on a side: 64 machine
   epsilons times the diameter of the 2D clip polygon, or of the 3D polyhedron's bounding box, else of
   the 3D tessellation box; 0 in 1D (the 1D cells end exactly at the tessellation box)

   Not Collective

   Input Parameter:
.  dom - the domain

   Output Parameter:
.  tol - the tolerance

   Notes:
   The tessellator clips with it, the domain-error check and the outside-particle errors test with it.

   Level: intermediate

.seealso: `SVPHDomainLocate()`
@*/
PetscErrorCode SVPHDomainGetTolerance(SVPHDomain dom, PetscReal *tol)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  *tol = dom->tol;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainLocate - the point-inside test: is x inside a region of the domain, within tol?

   Not Collective

   Input Parameters:
+  dom - the domain
.  region - `SVPH_REGION_DOMAIN` (the polygon or polyhedron, else the box at its wall sides) or
            `SVPH_REGION_TESSELLATION` (the polygon or polyhedron, else the tessellation box, every side)
.  x - the point, dim numbers
-  tol - the distance beyond a side still counted inside (>= 0; usually SVPHDomainGetTolerance())

   Output Parameters:
+  inside - `PETSC_TRUE` if x lies inside, or within tol beyond, every side
.  side - the first side x lies beyond: a polygon side s (2D) or polyhedron plane s (3D), else
          2 axis + (0 lo, 1 hi) of the box; -1 if inside (NULL if not wanted)
-  dist - how far beyond that side x lies (> tol); 0 if inside (NULL if not wanted)

   Notes:
   A polygon side's distance is (e x (x - a)) / |e| for the side from a to a + e, the same formula the
   tessellator clips with; a polyhedron plane's distance is c - n . x (unit n), as the 3D tessellator's;
   a box side's test is x_d >= lo_d - tol and x_d <= hi_d + tol. A coordinate that is NaN lies outside.

   Level: intermediate

.seealso: `SVPHDomainGetTolerance()`, `SVPHDomainGetHalfSpace()`, `SVPHDomainRegion`
@*/
PetscErrorCode SVPHDomainLocate(SVPHDomain dom, SVPHDomainRegion region, const PetscReal x[], PetscReal tol, PetscBool *inside, PetscInt *side, PetscReal *dist)
{
  PetscInt  s = -1;
  PetscReal beyond = 0.0;

  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  PetscCheck(region == SVPH_REGION_DOMAIN || region == SVPH_REGION_TESSELLATION, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Unknown domain region %d", (int)region);
  if (dom->dim == 2 && (dom->npoly || region == SVPH_REGION_TESSELLATION)) {
    /* a point inside every side by more than the clip grid's rounding (and than -tol) passes every side test */
    const PetscBool deep = (PetscBool)(SVPHDomainClipGridBound(&dom->grid, x) > PetscMax(0.0, -tol) + dom->tol);
    for (PetscInt k = 0; k < dom->nclip && !deep; k++) {
      const SVPHDomainSide *sd = &dom->side[k];
      const PetscReal       cr = sd->e[0] * (x[1] - sd->a[1]) - sd->e[1] * (x[0] - sd->a[0]);
      PetscReal             d;
      if (cr >= 0.0 && tol >= 0.0) continue; /* inside this side: no division needed */
      d = cr / sd->len;
      if (!(d >= -tol)) {
        s      = k;
        beyond = -d;
        break;
      }
    }
  } else if (dom->dim == 3 && dom->ph.n) {
    for (PetscInt k = 0; k < dom->nplane; k++) {
      const PetscReal *pl = &dom->plane[4 * k], d = pl[3] - (pl[0] * x[0] + pl[1] * x[1] + pl[2] * x[2]);
      if (!(d >= -tol)) {
        s      = k;
        beyond = -d;
        break;
      }
    }
  } else {
    const PetscReal *lo = region == SVPH_REGION_DOMAIN ? dom->lo : dom->box_lo, *hi = region == SVPH_REGION_DOMAIN ? dom->hi : dom->box_hi;
    for (PetscInt d = 0; d < dom->dim && s < 0; d++) {
      if ((region == SVPH_REGION_TESSELLATION || dom->bc[d][0] == SVPH_BC_WALL) && !(x[d] >= lo[d] - tol)) {
        s      = 2 * d;
        beyond = lo[d] - x[d];
      } else if ((region == SVPH_REGION_TESSELLATION || dom->bc[d][1] == SVPH_BC_WALL) && !(x[d] <= hi[d] + tol)) {
        s      = 2 * d + 1;
        beyond = x[d] - hi[d];
      }
    }
  }
  *inside = (PetscBool)(s < 0);
  if (side) *side = s;
  if (dist) *dist = beyond;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainSetUp - checks that the domain is consistent (called by SVPHSetUp() after the problem
   set it)

   Not Collective

   Input Parameter:
.  dom - the domain

   Notes:
   Every axis needs lo < hi inside the tessellation box, and a periodic axis periodic sides at both
   ends; a polygon domain may not have periodic sides. A polyhedron's sides are open: wall and periodic
   sides are not supported with one (mirror and periodic images across oblique planes are not
   implemented), and its vertices must lie in the tessellation box (the partition's key range).

   Level: developer

.seealso: `SVPHDomainSetBox()`, `SVPHDomainSetBoundary()`
@*/
PetscErrorCode SVPHDomainSetUp(SVPHDomain dom)
{
  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  for (PetscInt d = 0; d < dom->dim; d++) {
    PetscCheck(dom->lo[d] < dom->hi[d], PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Domain axis %" PetscInt_FMT ": the box [%g, %g] is empty", d, (double)dom->lo[d], (double)dom->hi[d]);
    PetscCheck(dom->box_lo[d] <= dom->lo[d] && dom->box_hi[d] >= dom->hi[d], PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Domain axis %" PetscInt_FMT ": the tessellation box [%g, %g] does not contain the box [%g, %g]", d, (double)dom->box_lo[d], (double)dom->box_hi[d], (double)dom->lo[d], (double)dom->hi[d]);
    PetscCheck((dom->bc[d][0] == SVPH_BC_PERIODIC) == (dom->bc[d][1] == SVPH_BC_PERIODIC), PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "Domain axis %" PetscInt_FMT ": boundaries %s / %s; a periodic axis is periodic at both sides", d, SVPHBoundaryTypes[dom->bc[d][0]], SVPHBoundaryTypes[dom->bc[d][1]]);
    PetscCheck(!dom->npoly || dom->bc[d][0] != SVPH_BC_PERIODIC, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "Domain axis %" PetscInt_FMT ": a polygon domain cannot be periodic", d);
    for (PetscInt side = 0; side < 2 && dom->ph.n; side++)
      PetscCheck(dom->bc[d][side] == SVPH_BC_OPEN, PETSC_COMM_SELF, PETSC_ERR_SUP, "Domain axis %" PetscInt_FMT " %s side: %s boundaries are not supported on a polyhedron domain (its sides are open: cells clipped, no images)", d, side ? "hi" : "lo", SVPHBoundaryTypes[dom->bc[d][side]]);
    PetscCheck(!dom->ph.n || (dom->ph.lo[d] >= dom->box_lo[d] - dom->tol && dom->ph.hi[d] <= dom->box_hi[d] + dom->tol), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Domain axis %" PetscInt_FMT ": the polyhedron's vertices span [%g, %g], beyond the tessellation box [%g, %g]", d, (double)dom->ph.lo[d], (double)dom->ph.hi[d], (double)dom->box_lo[d], (double)dom->box_hi[d]);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainView - prints the domain: per axis the box, the boundary kinds and the tessellation box;
   the polygon's vertices in 2D; the polyhedron's planes, vertex count and volume in 3D

   Collective on the viewer

   Input Parameters:
+  dom - the domain
-  viewer - an ASCII viewer

   Level: intermediate

.seealso: `SVPHView()`
@*/
PetscErrorCode SVPHDomainView(SVPHDomain dom, PetscViewer viewer)
{
  PetscBool iascii;

  PetscFunctionBeginUser;
  PetscValidPointer(dom, 1);
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &iascii));
  if (!iascii) PetscFunctionReturn(PETSC_SUCCESS);
  for (PetscInt d = 0; d < dom->dim; d++) PetscCall(PetscViewerASCIIPrintf(viewer, "Domain axis %" PetscInt_FMT ": [%g, %g], boundaries %s / %s; tessellation box [%g, %g]\n", d, (double)dom->lo[d], (double)dom->hi[d], SVPHBoundaryTypes[dom->bc[d][0]], SVPHBoundaryTypes[dom->bc[d][1]], (double)dom->box_lo[d], (double)dom->box_hi[d]));
  if (dom->npoly) { /* the vertices themselves for a small polygon only */
    PetscReal lo[2] = {PETSC_MAX_REAL, PETSC_MAX_REAL}, hi[2] = {PETSC_MIN_REAL, PETSC_MIN_REAL};
    for (PetscInt k = 0; k < dom->npoly; k++)
      for (PetscInt d = 0; d < 2; d++) {
        lo[d] = PetscMin(lo[d], dom->poly[2 * k + d]);
        hi[d] = PetscMax(hi[d], dom->poly[2 * k + d]);
      }
    PetscCall(PetscViewerASCIIPrintf(viewer, "Domain polygon: %" PetscInt_FMT " vertices, counter-clockwise, in [%g, %g] x [%g, %g]%s", dom->npoly, (double)lo[0], (double)hi[0], (double)lo[1], (double)hi[1], dom->npoly <= 8 ? ":" : "\n"));
    if (dom->npoly <= 8) {
      PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_FALSE));
      for (PetscInt k = 0; k < dom->npoly; k++) PetscCall(PetscViewerASCIIPrintf(viewer, " (%g, %g)", (double)dom->poly[2 * k], (double)dom->poly[2 * k + 1]));
      PetscCall(PetscViewerASCIIPrintf(viewer, "\n"));
      PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_TRUE));
    }
  }
  if (dom->dim == 3 && dom->ph.n) { /* the planes themselves for a small polyhedron only */
    const SVPHPolyhedron *ph = &dom->ph;
    PetscCall(PetscViewerASCIIPrintf(viewer, "Domain polyhedron: %" PetscInt_FMT " planes, %" PetscInt_FMT " vertices, volume %.15g, in [%g, %g] x [%g, %g] x [%g, %g]%s\n", ph->n, ph->nvert, (double)ph->volume, (double)ph->lo[0], (double)ph->hi[0], (double)ph->lo[1], (double)ph->hi[1], (double)ph->lo[2], (double)ph->hi[2], ph->n <= 8 ? "; planes n . x <= c:" : ""));
    for (PetscInt s = 0; s < ph->n && ph->n <= 8; s++) PetscCall(PetscViewerASCIIPrintf(viewer, "  plane %" PetscInt_FMT ": n = (%g, %g, %g), c = %g\n", s, (double)ph->plane[4 * s], (double)ph->plane[4 * s + 1], (double)ph->plane[4 * s + 2], (double)ph->plane[4 * s + 3]));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetDomain - the domain of the solver (set by the problem's setup op, read by the boundaries,
   the tessellation and the domain checks)

   Not Collective

   Input Parameter:
.  svph - the solver

   Output Parameter:
.  dom - the domain (owned by the solver)

   Level: intermediate

.seealso: `SVPHDomain`, `SVPHDomainSetBox()`, `SVPHDomainLocate()`
@*/
PetscErrorCode SVPHGetDomain(SVPH svph, SVPHDomain *dom)
{
  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  PetscValidPointer(dom, 2);
  *dom = svph->domain;
  PetscFunctionReturn(PETSC_SUCCESS);
}
