/* tess.c - the Voronoi dual of the generators (local particles + ghosts), dispatched by dimension,
   and its DMPlex topology store (cells -> faces [-> edges] -> vertices) with our own geometry
   (method.md 3; toolchain.md 3: PETSc's FVM geometry cannot be used on Voronoi cells). */
#include <svph/private/svphimpl.h>

/* Grow the face arrays of the tessellation to hold n faces. */
PetscErrorCode SVPHTessReserveFaces(SVPHTess *t, PetscInt n)
{
  PetscFunctionBeginUser;
  if (n <= t->nface_alloc) PetscFunctionReturn(PETSC_SUCCESS);
  n = PetscMax(n, 2 * t->nface_alloc);
  PetscCall(PetscFree6(t->fa, t->fb, t->fA, t->fx, t->ftag, t->fpoint));
  PetscCall(PetscMalloc6(n, &t->fa, n, &t->fb, n * t->dim, &t->fA, n * t->dim, &t->fx, n, &t->ftag, n, &t->fpoint));
  t->nface_alloc = n;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Scratch of one build: ni ints and nr reals, kept across steps. */
PetscErrorCode SVPHTessReserveScratch(SVPHTess *t, PetscInt ni, PetscInt nr)
{
  PetscFunctionBeginUser;
  if (ni > t->iscratch_alloc) {
    PetscCall(PetscFree(t->iscratch));
    PetscCall(PetscMalloc1(2 * ni, &t->iscratch));
    t->iscratch_alloc = 2 * ni;
  }
  if (nr > t->rscratch_alloc) {
    PetscCall(PetscFree(t->rscratch));
    PetscCall(PetscMalloc1(2 * nr, &t->rscratch));
    t->rscratch_alloc = 2 * nr;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Cell arrays for ncell cells (keeps nothing). */
PetscErrorCode SVPHTessReserveCells(SVPHTess *t, PetscInt ncell, PetscInt ngen)
{
  PetscFunctionBeginUser;
  if (ngen > t->perm_alloc) {
    PetscCall(PetscFree2(t->perm, t->key));
    PetscCall(PetscMalloc2(2 * ngen, &t->perm, 2 * ngen, &t->key));
    t->perm_alloc = 2 * ngen;
  }
  if (ncell != t->ncell || !t->vol) {
    PetscCall(PetscFree3(t->vol, t->cen, t->cellgen));
    PetscCall(PetscMalloc3(ncell, &t->vol, ncell * t->dim, &t->cen, ncell, &t->cellgen));
    t->ncell = ncell;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The vertex coordinates of the plex (vertices are the points [vStart, vStart + nvert)): the
   coordinate section is laid out with a new topology, the vector reused with an unchanged one. */
PetscErrorCode SVPHTessPlexSetCoordinates(SVPHTess *t, PetscInt dim, PetscInt vStart, PetscInt nvert, const PetscReal vx[], PetscBool reuse)
{
  Vec          coords = NULL;
  PetscScalar *a;

  PetscFunctionBeginUser;
  if (!reuse) {
    PetscSection cs;
    PetscCall(DMSetCoordinateDim(t->plex, dim));
    PetscCall(DMGetCoordinateSection(t->plex, &cs));
    PetscCall(PetscSectionSetNumFields(cs, 1));
    PetscCall(PetscSectionSetFieldComponents(cs, 0, dim));
    PetscCall(PetscSectionSetChart(cs, vStart, vStart + nvert));
    for (PetscInt v = vStart; v < vStart + nvert; v++) {
      PetscCall(PetscSectionSetDof(cs, v, dim));
      PetscCall(PetscSectionSetFieldDof(cs, v, 0, dim));
    }
    PetscCall(PetscSectionSetUp(cs));
  }
  if (reuse) PetscCall(DMGetCoordinatesLocal(t->plex, &coords));
  if (coords) PetscCall(PetscObjectReference((PetscObject)coords));
  else {
    PetscCall(VecCreateSeq(PETSC_COMM_SELF, nvert * dim, &coords));
    PetscCall(VecSetBlockSize(coords, dim));
    PetscCall(PetscObjectSetName((PetscObject)coords, "coordinates"));
  }
  PetscCall(VecGetArrayWrite(coords, &a));
  for (PetscInt k = 0; k < nvert * dim; k++) a[k] = vx[k];
  PetscCall(VecRestoreArrayWrite(coords, &a));
  PetscCall(DMSetCoordinatesLocal(t->plex, coords)); /* also invalidates any cached global coordinates */
  PetscCall(VecDestroy(&coords));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Build (or reuse, when the cones are unchanged) a DMPlex whose cells have ncone[c] = cone size
   entries in cone[] (vertex numbers from 0), and set the vertex coordinates. */
PetscErrorCode SVPHTessPlexFromCones(SVPH svph, PetscInt dim, PetscInt ncell, PetscInt nvert, PetscInt conesize, const PetscInt cone[], const PetscReal vx[])
{
  SVPHTess *t     = &svph->tess;
  PetscBool reuse = PETSC_FALSE;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_VorPlex, 0, 0, 0, 0));
  if (t->plex && t->ncone == ncell * conesize) PetscCall(PetscArraycmp(t->cone, cone, ncell * conesize, &reuse));
  if (t->plex) {
    PetscInt pStart, pEnd;
    PetscCall(DMPlexGetChart(t->plex, &pStart, &pEnd));
    if (pEnd != ncell + nvert) reuse = PETSC_FALSE;
  }
  if (!reuse) {
    PetscInt *cc;
    PetscCall(DMDestroy(&t->plex));
    PetscCall(DMPlexCreate(PETSC_COMM_SELF, &t->plex));
    PetscCall(PetscObjectSetName((PetscObject)t->plex, "Voronoi dual"));
    PetscCall(PetscObjectSetOptionsPrefix((PetscObject)t->plex, "vor_"));
    PetscCall(DMSetDimension(t->plex, dim));
    PetscCall(DMPlexSetChart(t->plex, 0, ncell + nvert));
    for (PetscInt c = 0; c < ncell; c++) PetscCall(DMPlexSetConeSize(t->plex, c, conesize));
    PetscCall(DMSetUp(t->plex));
    PetscCall(PetscMalloc1(conesize, &cc));
    for (PetscInt c = 0; c < ncell; c++) {
      for (PetscInt k = 0; k < conesize; k++) cc[k] = ncell + cone[c * conesize + k];
      PetscCall(DMPlexSetCone(t->plex, c, cc));
    }
    PetscCall(PetscFree(cc));
    PetscCall(DMPlexSymmetrize(t->plex));
    PetscCall(DMPlexStratify(t->plex));
    PetscCall(DMCreateLabel(t->plex, "celltype"));
    for (PetscInt c = 0; c < ncell; c++) PetscCall(DMPlexSetCellType(t->plex, c, dim == 1 ? DM_POLYTOPE_SEGMENT : DM_POLYTOPE_UNKNOWN));
    for (PetscInt v = 0; v < nvert; v++) PetscCall(DMPlexSetCellType(t->plex, ncell + v, DM_POLYTOPE_POINT));
    if (ncell * conesize > t->cone_alloc) {
      PetscCall(PetscFree(t->cone));
      PetscCall(PetscMalloc1(2 * ncell * conesize, &t->cone));
      t->cone_alloc = 2 * ncell * conesize;
    }
    PetscCall(PetscArraycpy(t->cone, cone, ncell * conesize));
    t->ncone = ncell * conesize;
  }
  PetscCall(SVPHTessPlexSetCoordinates(t, dim, ncell, nvert, vx, reuse));
  PetscCall(PetscLogEventEnd(SVPH_VorPlex, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The vertices of the dual (nvert points) and the vertex lists of ncell cells (ncv entries in all) */
PetscErrorCode SVPHTessReserveVertices(SVPHTess *t, PetscInt ncell, PetscInt nvert, PetscInt ncv)
{
  PetscFunctionBeginUser;
  if (t->dim * nvert > t->vert_alloc) {
    PetscCall(PetscFree(t->vx));
    t->vert_alloc = 2 * t->dim * nvert;
    PetscCall(PetscMalloc1(t->vert_alloc, &t->vx));
  }
  if (ncv + ncell + 1 > t->cvert_alloc) {
    PetscCall(PetscFree(t->cvoff));
    PetscCall(PetscFree(t->cvert));
    t->cvert_alloc = 2 * (ncv + ncell + 1);
    PetscCall(PetscMalloc1(t->cvert_alloc, &t->cvoff));
    PetscCall(PetscMalloc1(t->cvert_alloc, &t->cvert));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* An array of at least n entries of size sz (contents dropped), its capacity *cap kept across steps */
PetscErrorCode SVPHTessGrow(void **a, PetscInt *cap, PetscInt n, size_t sz)
{
  PetscFunctionBeginUser;
  if (n > *cap) {
    PetscCall(PetscFree(*a));
    *cap = n + n / 4 + 16;
    PetscCall(PetscMalloc((size_t)*cap * sz, a));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Room for m generators of dimension dim in t->xgen / t->ggen (the tessellators' generator lists, kept
   across steps), keeping the first keep */
PetscErrorCode SVPHTessReserveGenerators(SVPHTess *t, PetscInt dim, PetscInt m, PetscInt keep)
{
  PetscFunctionBeginUser;
  if (dim * m > t->gen_alloc) {
    const PetscInt cap = dim * m + dim * (m / 4) + 64;
    PetscReal     *x;
    PetscInt      *g;
    PetscCall(PetscMalloc2(cap, &x, cap / dim, &g));
    if (keep) {
      PetscCall(PetscArraycpy(x, t->xgen, dim * keep));
      PetscCall(PetscArraycpy(g, t->ggen, keep));
    }
    PetscCall(PetscFree2(t->xgen, t->ggen));
    t->xgen      = x;
    t->ggen      = g;
    t->gen_alloc = cap;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The arrays of an SVPHTessCellFaces of nl cells and m faces in dimension dim, kept across steps:
   start [nl + 1] and nbr [m]; with lists (N ranks: the void rule reads the faces' vertices) vstart
   [m + 1] and vert [nv], else NULL; xf [dim m]. start[0] and vstart[0] are set to 0. */
PetscErrorCode SVPHTessReserveCellFaces(SVPHTess *t, PetscInt nl, PetscInt m, PetscBool lists, PetscInt nv, PetscInt dim, PetscInt **start, PetscInt **nbr, PetscInt **vstart, PetscInt **vert, PetscReal **xf)
{
  PetscFunctionBeginUser;
  PetscCall(SVPHTessGrow((void **)&t->vfint, &t->vfint_alloc, nl + 1 + m + (lists ? m + 1 + nv : 0), sizeof(PetscInt)));
  PetscCall(SVPHTessGrow((void **)&t->vfreal, &t->vfreal_alloc, dim * m, sizeof(PetscReal)));
  *start  = t->vfint;
  *nbr    = *start + nl + 1;
  *vstart = lists ? *nbr + m : NULL;
  *vert   = lists ? *vstart + m + 1 : NULL;
  *xf     = t->vfreal;
  (*start)[0] = 0;
  if (lists) (*vstart)[0] = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Orientation scratch of a plex build: n ints, kept across steps. */
PetscErrorCode SVPHTessReserveOrientations(SVPHTess *t, PetscInt n)
{
  PetscFunctionBeginUser;
  PetscCall(SVPHTessGrow((void **)&t->oscratch, &t->oscratch_alloc, n, sizeof(PetscInt)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Keep the face between local a and the periodic image b of a local particle? A periodic face appears
   twice (once per cell, against the other's image); the copy kept is the one whose cell has the smaller
   global id (method.md 3.5), and a cell against its own image keeps the face upward. */
PetscBool SVPHTessPeriodicKeep(const struct _p_SVPHParticles *p, PetscInt a, PetscInt b)
{
  const PetscInt k = b - p->nlocal, dim = p->dim, ga = p->id[a], gb = p->id[b];
  if (ga != gb) return (PetscBool)(ga < gb);
  for (PetscInt d = 0; d < dim; d++)
    if (p->off[k * dim + d] != 0.0) return (PetscBool)(p->off[k * dim + d] > 0.0);
  return PETSC_TRUE;
}

/* The polytope type of a point of depth depth (1 edges, 2 polygons, 3 polyhedra) with a cone of k points */
static DMPolytopeType StratumPolytope(PetscInt depth, PetscInt k)
{
  if (depth == 1) return DM_POLYTOPE_SEGMENT;
  if (depth == 2) return k == 3 ? DM_POLYTOPE_TRIANGLE : (k == 4 ? DM_POLYTOPE_QUADRILATERAL : DM_POLYTOPE_UNKNOWN);
  return DM_POLYTOPE_UNKNOWN; /* a Voronoi polyhedron: the geometry is ours (toolchain.md 3) */
}

/* The cone of point k of stratum s: its size and offset into s->cone */
static inline PetscInt StratumCone(const SVPHTessStratum *s, PetscInt k, PetscInt *off)
{
  if (!s->start) {
    *off = s->size * k;
    return s->size;
  }
  {
    const PetscInt q = s->slot ? s->slot[k] : k;
    *off             = s->start[q];
    return s->start[q + 1] - s->start[q];
  }
}

/* The stratum (index into s of SVPHTessPlexFromStrata()) of the c-th group of points with cones in
   chart order: the cells, then (after the vertices) the edges, then (3D) the polygons */
static inline PetscInt ChartStratum(PetscInt dim, PetscInt c)
{
  return c == 0 ? 0 : dim - c;
}

/* Whether the signature sig of the last plex (SVPHTessPlexFromStrata(): dim, nv, the stratum sizes,
   then per point with a cone, in chart order, its size and its cone points with their orientations,
   2 q + 1 for a reversed one) is that of these strata; stops at the first difference */
static PetscBool SameSignature(const PetscInt sig[], PetscInt dim, PetscInt nv, const SVPHTessStratum s[])
{
  PetscInt o = 2 + dim;
  if (sig[0] != dim || sig[1] != nv) return PETSC_FALSE;
  for (PetscInt k = 0; k < dim; k++)
    if (sig[2 + k] != s[k].n) return PETSC_FALSE;
  for (PetscInt c = 0; c < dim; c++) {
    const PetscInt k = ChartStratum(dim, c);
    for (PetscInt j = 0, off; j < s[k].n; j++) {
      const PetscInt m = StratumCone(&s[k], j, &off);
      if (sig[o++] != m) return PETSC_FALSE;
      for (PetscInt q = 0; q < m; q++)
        if (sig[o++] != 2 * s[k].cone[off + q] + (s[k].ornt && s[k].ornt[off + q] ? 1 : 0)) return PETSC_FALSE;
    }
  }
  return PETSC_TRUE;
}

/*
   SVPHTessPlexFromStrata - the DMPlex of a dim-dimensional dual from its strata, built in bulk (cones
   written straight into the plex's arrays, the supports transposed from the strata and the depth
   label set as one stride per stratum instead of DMPlexSymmetrize() and DMPlexStratify(), cell types
   set by hand in one stratum IS per type), or reused when the topology equals the previous build's
   (only the vertices move)

   Input Parameters:
+  svph - the solver (its tess.plex is replaced or reused)
.  dim - the dimension of the cells (2 or 3)
.  nv - number of vertices, coordinates vx[dim nv]
-  s - dim strata from the top: s[0] the cells (cones into s[1]), ..., s[dim - 1] the edges (cones of
       two vertices)

   Notes:
   Plex points: cells [0, nc), vertices [nc, nc + nv), then the edges, then (3D) the polygons, so that
   stratum k >= 1 starts at nc + nv + (the sizes of the strata below it). The orientations are 0 or -1
   (reversed). The signature of a topology (the counts, every cone point with its orientation) is kept
   in tess.cone for the reuse test.
*/
PetscErrorCode SVPHTessPlexFromStrata(SVPH svph, PetscInt dim, PetscInt nv, const PetscReal vx[], const SVPHTessStratum s[])
{
  SVPHTess      *t  = &svph->tess;
  const PetscInt nc = s[0].n;
  PetscInt       base[SVPH_MAX_DIM], npt = nc + nv, nsig = 2 + dim, ncone = 0, *sig;
  PetscBool      reuse = PETSC_FALSE;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_VorPlex, 0, 0, 0, 0));
  base[0] = 0;
  for (PetscInt k = dim - 1; k >= 1; k--) {
    base[k] = npt;
    npt += s[k].n;
  }
  for (PetscInt k = 0; k < dim; k++)
    for (PetscInt j = 0, off, m; j < s[k].n; j++) {
      m = StratumCone(&s[k], j, &off);
      nsig += 1 + m;
      ncone += m;
    }
  if (t->plex && t->ncone == nsig) reuse = SameSignature(t->cone, dim, nv, s);
  if (!reuse) {
    DM           dm;
    PetscSection cs;
    PetscInt    *cones, *ornt, cnt[DM_NUM_POLYTOPES] = {0}, start[DM_NUM_POLYTOPES + 1], *ids, *soff, *sup, coff = 0, o = 2 + dim, nstored;
    DMLabel      label;
    PetscCall(SVPHTessReserveScratch(t, npt + 1 + ncone, 0));
    ids  = t->iscratch; /* the cell types' point lists, once the supports are set */
    soff = t->iscratch;
    sup  = soff + npt + 1;
    if (nsig > t->cone_alloc) {
      PetscCall(PetscFree(t->cone));
      t->cone_alloc = nsig + nsig / 4;
      PetscCall(PetscMalloc1(t->cone_alloc, &t->cone));
    }
    t->ncone = 0; /* until the new signature is complete */
    sig      = t->cone;
    sig[0]   = dim;
    sig[1]   = nv;
    for (PetscInt k = 0; k < dim; k++) sig[2 + k] = s[k].n;
    PetscCall(DMDestroy(&t->plex));
    PetscCall(DMPlexCreate(PETSC_COMM_SELF, &t->plex));
    dm = t->plex;
    PetscCall(PetscObjectSetName((PetscObject)dm, "Voronoi dual"));
    PetscCall(PetscObjectSetOptionsPrefix((PetscObject)dm, "vor_"));
    PetscCall(DMSetDimension(dm, dim));
    PetscCall(DMPlexSetChart(dm, 0, npt));
    /* supports: the transpose of the cones, counted from the strata (soff[p + 1] = the size of p's) */
    PetscCall(PetscArrayzero(soff, npt + 1));
    for (PetscInt k = 0; k < dim; k++) {
      const PetscInt below = k + 1 < dim ? base[k + 1] : nc; /* the stratum the cones point into */
      for (PetscInt j = 0, off, m; j < s[k].n; j++) {
        m = StratumCone(&s[k], j, &off);
        PetscCall(DMPlexSetConeSize(dm, base[k] + j, m));
        for (PetscInt q = 0; q < m; q++) soff[below + s[k].cone[off + q] + 1]++;
      }
    }
    for (PetscInt p = 0; p < npt; p++) {
      if (soff[p + 1]) PetscCall(DMPlexSetSupportSize(dm, p, soff[p + 1]));
      soff[p + 1] += soff[p];
    }
    PetscCall(DMSetUp(dm)); /* allocates the cones and, their sizes set, the supports */
    PetscCall(DMPlexGetConeSection(dm, &cs));
    PetscCall(DMPlexGetCones(dm, &cones));
    PetscCall(DMPlexGetConeOrientations(dm, &ornt));
    PetscCall(PetscSectionGetStorageSize(cs, &nstored));
    PetscCheck(nstored == ncone, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The plex holds %" PetscInt_FMT " cone points, the strata %" PetscInt_FMT, nstored, ncone);
    /* the cones in chart order (a section's offsets are the running sums of its sizes in point order),
       each cone point's supports in increasing order, as DMPlexSymmetrize() gives them (every
       stratum's supports lie in the one stratum above it, visited in point order), and the signature */
    for (PetscInt c = 0; c < dim; c++) {
      const PetscInt k = ChartStratum(dim, c), below = k + 1 < dim ? base[k + 1] : nc;
      if (s[k].n) {
        PetscInt po;
        PetscCall(PetscSectionGetOffset(cs, base[k], &po));
        PetscCheck(po == coff, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Cone offset %" PetscInt_FMT " of point %" PetscInt_FMT ", not the running sum %" PetscInt_FMT, po, base[k], coff);
      }
      for (PetscInt j = 0, off; j < s[k].n; j++) {
        const PetscInt m = StratumCone(&s[k], j, &off);
        sig[o++]         = m;
        for (PetscInt q = 0; q < m; q++) {
          const PetscInt b = below + s[k].cone[off + q], r = s[k].ornt ? s[k].ornt[off + q] : 0;
          PetscAssert(r == 0 || r == -1, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Orientation %" PetscInt_FMT " of cone point %" PetscInt_FMT " of plex point %" PetscInt_FMT " is not 0 or -1", r, q, base[k] + j);
          cones[coff + q] = b;
          ornt[coff + q]  = r;
          sup[soff[b]++]  = base[k] + j;
          sig[o++]        = 2 * s[k].cone[off + q] + (r ? 1 : 0);
        }
        coff += m;
      }
    }
    for (PetscInt p = 0; p < npt; p++) { /* soff[p] is now the end of p's supports, the start of p + 1's */
      const PetscInt b = p ? soff[p - 1] : 0;
      if (soff[p] > b) PetscCall(DMPlexSetSupport(dm, p, sup + b));
    }
    /* the depth label, one stride per stratum (what DMPlexStratify() would find: the cells at depth dim,
       stratum k at dim - k, the vertices at 0) */
    PetscCall(DMCreateLabel(dm, "depth"));
    PetscCall(DMPlexGetDepthLabel(dm, &label));
    for (PetscInt d = 0; d <= dim; d++) {
      const PetscInt k = dim - d, p0 = d == 0 ? nc : (k == 0 ? 0 : base[k]), np = d == 0 ? nv : s[k].n;
      IS             is;
      if (!np) continue;
      PetscCall(ISCreateStride(PETSC_COMM_SELF, np, p0, 1, &is));
      PetscCall(DMLabelSetStratumIS(label, d, is));
      PetscCall(ISDestroy(&is));
    }
    PetscCall(DMCreateLabel(dm, "celltype")); /* first, so that no lazy computation runs (toolchain.md 3) */
    PetscCall(DMPlexGetCellTypeLabel(dm, &label));
    /* cell types in bulk: a counting sort of the points by type, one stratum IS per type */
    cnt[DM_POLYTOPE_POINT] = nv;
    for (PetscInt k = 0; k < dim; k++)
      for (PetscInt j = 0, off; j < s[k].n; j++) cnt[StratumPolytope(dim - k, StratumCone(&s[k], j, &off))]++;
    start[0] = 0;
    for (PetscInt y = 0; y < DM_NUM_POLYTOPES; y++) start[y + 1] = start[y] + cnt[y];
    for (PetscInt v = 0; v < nv; v++) ids[start[DM_POLYTOPE_POINT]++] = nc + v;
    for (PetscInt k = 0; k < dim; k++)
      for (PetscInt j = 0, off; j < s[k].n; j++) ids[start[StratumPolytope(dim - k, StratumCone(&s[k], j, &off))]++] = base[k] + j;
    for (PetscInt y = 0, at = 0; y < DM_NUM_POLYTOPES; at += cnt[y], y++) {
      IS is;
      if (!cnt[y]) continue;
      PetscCall(PetscSortInt(cnt[y], ids + at));
      PetscCall(ISCreateGeneral(PETSC_COMM_SELF, cnt[y], ids + at, PETSC_USE_POINTER, &is));
      PetscCall(DMLabelSetStratumIS(label, (PetscInt)y, is));
      PetscCall(ISDestroy(&is));
    }
    PetscCheck(o == nsig, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Plex signature of %" PetscInt_FMT " entries, expected %" PetscInt_FMT, o, nsig);
    t->ncone = nsig;
  }
  PetscCall(SVPHTessPlexSetCoordinates(t, dim, nc, nv, vx, reuse));
  PetscCall(PetscLogEventEnd(SVPH_VorPlex, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHTessBuild - tessellates the current generators (local particles + ghosts): cell volumes and
   centroids of the local particles, the face list (each shared face once, with its area vector
   used with both signs) and the DMPlex topology; sets the particle volumes

   Level: developer
@*/
PetscErrorCode SVPHTessBuild(SVPH svph)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_VorBuild, 0, 0, 0, 0));
  svph->tess.dim = svph->dim;
  PetscCall(VecDestroy(&svph->tess.cellgeom));
  PetscCall(VecDestroy(&svph->tess.facegeom));
#if !defined(SVPH_HAVE_CGAL)
  PetscCheck(svph->dim == 1, PetscObjectComm((PetscObject)svph), PETSC_ERR_SUP, "The %" PetscInt_FMT "D Voronoi tessellation needs CGAL: reconfigure with -DSVPH_WITH_CGAL=ON (package libcgal-dev)", svph->dim);
#endif
  switch (svph->dim) {
  case 1:
    PetscCall(SVPHTessBuild_1D(svph));
    break;
#if defined(SVPH_HAVE_CGAL)
  case 2:
    PetscCall(SVPHTessBuild_2D(svph));
    break;
  case 3:
    PetscCall(SVPHTessBuild_3D(svph));
    break;
#endif
  default:
    SETERRQ(PetscObjectComm((PetscObject)svph), PETSC_ERR_SUP, "No %" PetscInt_FMT "D Voronoi tessellation (1D, 2D and 3D)", svph->dim);
  }
  for (PetscInt c = 0; c < svph->tess.ncell; c++) svph->p->vol[c] = svph->tess.vol[c];
  PetscCall(PetscLogEventEnd(SVPH_VorBuild, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHTessGetPlex - the DMPlex of the current tessellation, built now if the last tessellation has not
   built it yet (2D and 3D build it on demand: the steps read only the face list)

   Output Parameter:
.  dm - the plex (owned by the solver, valid until the next tessellation)

   Level: developer

.seealso: `SVPHGetTessellation()`, `SVPHGetGeometry()`
@*/
PetscErrorCode SVPHTessGetPlex(SVPH svph, DM *dm)
{
  SVPHTess *t = &svph->tess;

  PetscFunctionBeginUser;
  if (t->plex_stale) {
    PetscCall(PetscLogEventBegin(SVPH_VorBuild, 0, 0, 0, 0));
    if (t->dim == 3) PetscCall(SVPHTessPlex_3D(svph));
    else PetscCall(SVPHTessPlex_2D(svph));
    PetscCall(PetscLogEventEnd(SVPH_VorBuild, 0, 0, 0, 0));
  }
  if (dm) *dm = t->plex;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHTessDestroy(SVPHTess *t)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree3(t->vol, t->cen, t->cellgen));
  PetscCall(PetscFree6(t->fa, t->fb, t->fA, t->fx, t->ftag, t->fpoint));
  PetscCall(VecDestroy(&t->cellgeom));
  PetscCall(VecDestroy(&t->facegeom));
  PetscCall(PetscFree(t->cone));
  PetscCall(PetscFree2(t->xgen, t->ggen));
  PetscCall(PetscFree2(t->treach, t->treach_id));
  PetscCall(PetscFree(t->r1));
  PetscCall(PetscFree(t->gmap2));
  PetscCall(PetscFree(t->wimg2));
  PetscCall(PetscFree(t->eb2));
  PetscCall(PetscFree(t->vx));
  PetscCall(PetscFree(t->cvoff));
  PetscCall(PetscFree(t->cvert));
#if defined(SVPH_HAVE_CGAL)
  if (t->vor) PetscCall(SVPHVoronoi2DDestroy(&t->vor));
  if (t->vor3) PetscCall(SVPHVoronoi3DDestroy(&t->vor3));
#endif
  PetscCall(PetscFree(t->oscratch));
  PetscCall(PetscFree(t->xvoid));
  PetscCall(PetscFree(t->vfint));
  PetscCall(PetscFree(t->vfreal));
  PetscCall(PetscFree(t->poly));
  PetscCall(PetscFree2(t->perm, t->key));
  PetscCall(PetscFree(t->iscratch));
  PetscCall(PetscFree(t->rscratch));
  PetscCall(DMDestroy(&t->plex));
  t->plex_stale = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetFaceTags - for each face of SVPHGetFaces(): the side of the clip polygon an open (clipped)
   face lies on, -1 for faces between two generators and in 1D

   Not Collective

   Output Parameter:
.  tag - the tags, owned by the solver, valid until the next tessellation

   Level: intermediate
@*/
PetscErrorCode SVPHGetFaceTags(SVPH svph, const PetscInt **tag)
{
  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  PetscCheck(svph->setupcalled, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() first");
  *tag = svph->tess.ftag;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetCellPolygons - the 2D Voronoi cells of the local particles as polygons

   Not Collective

   Output Parameters:
+  nvert - number of vertices
.  vx - vertex coordinates, 2 nvert
.  cvoff - offsets: the vertices of cell c are cvert[cvoff[c] .. cvoff[c+1]), counter-clockwise
-  cvert - vertex numbers

   Notes:
   The arrays are owned by the solver and valid until the next tessellation. The vertices are the
   DMPlex vertices of SVPHGetTessellation(), in the same order (plex point = number of cells + vertex).

   Level: intermediate
@*/
PetscErrorCode SVPHGetCellPolygons(SVPH svph, PetscInt *nvert, const PetscReal **vx, const PetscInt **cvoff, const PetscInt **cvert)
{
  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  PetscCheck(svph->setupcalled, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() first");
  PetscCheck(svph->dim == 2, PetscObjectComm((PetscObject)svph), PETSC_ERR_SUP, "Cell polygons exist in 2D (this run is %" PetscInt_FMT "D: SVPHGetCellPolyhedra() in 3D)", svph->dim);
  *nvert = svph->tess.nvert;
  *vx    = svph->tess.vx;
  *cvoff = svph->tess.cvoff;
  *cvert = svph->tess.cvert;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHTessCellPolyhedra - the local cells of the 3D dual as polyhedra, read back from its DMPlex
   (cells -> polygons -> edges -> vertices, SVPHTessPlexFromStrata(); through SVPHTessGetPlex())

   Not Collective

   Output Parameters:
+  cfoff - the polygons of cell c are k = cfoff[c] .. cfoff[c + 1])
.  fvoff - polygon k is the vertex loop fvert[fvoff[k] .. fvoff[k + 1])
-  fvert - vertex numbers of tess.vx (the plex vertex minus the first vertex point), every loop
           counter-clockwise seen from outside its cell

   Notes:
   Loop vertex j of a polygon is the start of edge j of its cone, the end if the edge runs backwards in it
   (orientation -1); the loop runs counter-clockwise seen from outside the polygon's first cell and
   backwards in the other one (orientation -1 in that cell's cone; tess3d.c), so that every loop is
   outward for its cell (right-hand rule) and a face shared by two local cells appears in both, once each
   way. The arrays are carved from tess.poly (kept across steps) and valid until the next tessellation or
   call.

   Level: developer

.seealso: `SVPHGetCellPolyhedra()`, `SVPHTessGetPlex()`
@*/
PetscErrorCode SVPHTessCellPolyhedra(SVPH svph, const PetscInt **cfoff, const PetscInt **fvoff, const PetscInt **fvert)
{
  SVPHTess      *t  = &svph->tess;
  const PetscInt nc = t->ncell;
  PetscInt       vStart, vEnd, nf = 0, nfv = 0, *co, *vo, *fv;
  DM             plex;

  PetscFunctionBeginUser;
  PetscCheck(svph->dim == 3, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Cell polyhedra need a 3D tessellation (dimension %" PetscInt_FMT ")", svph->dim);
  PetscCall(SVPHTessGetPlex(svph, &plex));
  PetscCheck(plex, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Cell polyhedra: the 3D tessellation has no DMPlex");
  PetscCall(DMPlexGetDepthStratum(plex, 0, &vStart, &vEnd));
  PetscCheck(vEnd - vStart == t->nvert, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Cell polyhedra: the plex has %" PetscInt_FMT " vertices, the tessellation %" PetscInt_FMT, vEnd - vStart, t->nvert);
  for (PetscInt c = 0; c < nc; c++) {
    const PetscInt *cone;
    PetscInt        n;
    PetscCall(DMPlexGetConeSize(plex, c, &n));
    PetscCall(DMPlexGetCone(plex, c, &cone));
    nf += n;
    for (PetscInt q = 0, m; q < n; q++) {
      PetscCall(DMPlexGetConeSize(plex, cone[q], &m));
      nfv += m;
    }
  }
  PetscCall(SVPHTessGrow((void **)&t->poly, &t->poly_alloc, nc + 1 + nf + 1 + nfv, sizeof(PetscInt)));
  co    = t->poly;
  vo    = co + nc + 1;
  fv    = vo + nf + 1;
  co[0] = 0;
  vo[0] = 0;
  for (PetscInt c = 0, k = 0; c < nc; c++) {
    const PetscInt *cone, *ornt;
    PetscInt        n;
    PetscCall(DMPlexGetConeSize(plex, c, &n));
    PetscCall(DMPlexGetCone(plex, c, &cone));
    PetscCall(DMPlexGetConeOrientation(plex, c, &ornt));
    for (PetscInt q = 0; q < n; q++, k++) {
      const PetscInt *ec, *eo;
      PetscInt        m;
      PetscCall(DMPlexGetConeSize(plex, cone[q], &m));
      PetscCall(DMPlexGetCone(plex, cone[q], &ec));
      PetscCall(DMPlexGetConeOrientation(plex, cone[q], &eo));
      for (PetscInt j = 0; j < m; j++) { /* the loop from its first vertex, backwards if the polygon is reversed here */
        const PetscInt  l = ornt[q] < 0 ? (m - j) % m : j;
        const PetscInt *vc;
        PetscCall(DMPlexGetCone(plex, ec[l], &vc));
        fv[vo[k] + j] = vc[eo[l] < 0 ? 1 : 0] - vStart;
        PetscCheck(fv[vo[k] + j] >= 0 && fv[vo[k] + j] < vEnd - vStart, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Cell %" PetscInt_FMT ": polygon %" PetscInt_FMT " has the point %" PetscInt_FMT ", not a vertex", c, cone[q], vc[eo[l] < 0 ? 1 : 0]);
      }
      vo[k + 1] = vo[k] + m;
    }
    co[c + 1] = k;
  }
  *cfoff = co;
  *fvoff = vo;
  *fvert = fv;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetCellPolyhedra - the 3D Voronoi cells of the local particles as polyhedra: per cell its faces, each
   a loop of vertices

   Not Collective

   Output Parameters:
+  nvert - number of vertices
.  vx - vertex coordinates, 3 nvert
.  cfoff - offsets of the cells' faces: the faces of cell c are k = cfoff[c] .. cfoff[c+1])
.  fvoff - offsets of the faces' vertices: face k is the loop fvert[fvoff[k] .. fvoff[k+1])
-  fvert - vertex numbers; every loop runs counter-clockwise seen from outside its cell (its area vector,
           by the right-hand rule, points outwards)

   Notes:
   The 3D analogue of SVPHGetCellPolygons(): a face shared by two local cells appears in both, once each
   way round; the faces are the polygons of the cell's cone in the DMPlex of SVPHGetTessellation(), in cone
   order, and the vertices are its vertices, in the same order (plex point = number of cells + vertex). The
   arrays are owned by the solver and valid until the next tessellation.

   Level: intermediate

.seealso: `SVPHGetCellPolygons()`, `SVPHGetTessellation()`, `SVPHGetFaces()`, `SVPHVoronoiViewVTU()`
@*/
PetscErrorCode SVPHGetCellPolyhedra(SVPH svph, PetscInt *nvert, const PetscReal **vx, const PetscInt **cfoff, const PetscInt **fvoff, const PetscInt **fvert)
{
  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  PetscCheck(svph->setupcalled, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() first");
  PetscCheck(svph->dim == 3, PetscObjectComm((PetscObject)svph), PETSC_ERR_SUP, "Cell polyhedra exist in 3D (this run is %" PetscInt_FMT "D: SVPHGetCellPolygons() in 2D)", svph->dim);
  PetscCall(SVPHTessCellPolyhedra(svph, cfoff, fvoff, fvert));
  *nvert = svph->tess.nvert;
  *vx    = svph->tess.vx;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetTessellationStats - counts of the current tessellation

   Not Collective

   Output Parameters:
+  nface - faces in the face list (each shared face once)
.  nopen - of which open (clipped to the domain boundary, no generator on the other side)
.  nmerged - Voronoi edges collapsed by the degeneracy rule (2D; 0 in 1D)
-  volume - sum of the local cell volumes

   Level: intermediate
@*/
PetscErrorCode SVPHGetTessellationStats(SVPH svph, PetscInt *nface, PetscInt *nopen, PetscInt *nmerged, PetscReal *volume)
{
  const SVPHTess *t = &svph->tess;
  PetscInt        no = 0;
  PetscReal       V  = 0.0;

  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  PetscCheck(svph->setupcalled, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() first");
  for (PetscInt f = 0; f < t->nface; f++) no += t->fb[f] < 0;
  for (PetscInt c = 0; c < t->ncell; c++) V += t->vol[c];
  if (nface) *nface = t->nface;
  if (nopen) *nopen = no;
  if (nmerged) *nmerged = t->nmerged;
  if (volume) *volume = V;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* A Vec of bs values per point of [pStart, pEnd) of the plex, laid out by a PetscSection on a clone
   of the plex (VecGetDM() gives it, DMGetLocalSection() the layout). */
static PetscErrorCode GeometryVec(DM plex, PetscInt pStart, PetscInt pEnd, PetscInt bs, const char name[], Vec *v)
{
  DM           dm;
  PetscSection s;

  PetscFunctionBeginUser;
  PetscCall(DMClone(plex, &dm));
  PetscCall(PetscSectionCreate(PETSC_COMM_SELF, &s));
  PetscCall(PetscSectionSetChart(s, pStart, pEnd));
  for (PetscInt p = pStart; p < pEnd; p++) PetscCall(PetscSectionSetDof(s, p, bs));
  PetscCall(PetscSectionSetUp(s));
  PetscCall(DMSetLocalSection(dm, s));
  PetscCall(PetscSectionDestroy(&s));
  PetscCall(DMCreateLocalVector(dm, v));
  PetscCall(VecSetBlockSize(*v, bs));
  PetscCall(PetscObjectSetName((PetscObject)*v, name));
  PetscCall(DMDestroy(&dm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetGeometry - the geometry of the current Voronoi dual as Vecs on the DMPlex

   Not Collective

   Output Parameters:
+  cellgeom - per plex cell (local particle) its volume and centroid: 1 + dim values
-  facegeom - per face of SVPHGetFaces() (a plex vertex in 1D, a plex edge in 2D, a polygon in 3D) its area vector
              and face point: 2 dim values; plex faces that are periodic copies (not in the face
              list) hold their own geometry too

   Notes:
   Each Vec is laid out by a PetscSection on a clone of the plex: VecGetDM() and
   DMGetLocalSection() give the point -> offset map. The solver keeps the geometry in its own arrays
   (the hot loops read those); the Vecs are built on the first call after a tessellation, owned by
   the solver and valid until the next tessellation: do not destroy them (take a reference to keep).

   Level: intermediate

.seealso: `SVPHGetTessellation()`, `SVPHGetFaces()`, `SVPHGetCellGeometry()`
@*/
PetscErrorCode SVPHGetGeometry(SVPH svph, Vec *cellgeom, Vec *facegeom)
{
  SVPHTess      *t = &svph->tess;
  const PetscInt dim = svph->dim;

  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  PetscCheck(svph->setupcalled, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() first");
  PetscCall(SVPHTessGetPlex(svph, NULL));
  PetscCheck(t->plex, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() first");
  if (!t->cellgeom) {
    PetscScalar *a;
    PetscCall(GeometryVec(t->plex, 0, t->ncell, 1 + dim, "cell geometry (volume, centroid)", &t->cellgeom));
    PetscCall(VecGetArrayWrite(t->cellgeom, &a));
    for (PetscInt c = 0; c < t->ncell; c++) {
      a[c * (1 + dim)] = t->vol[c];
      for (PetscInt d = 0; d < dim; d++) a[c * (1 + dim) + 1 + d] = t->cen[c * dim + d];
    }
    PetscCall(VecRestoreArrayWrite(t->cellgeom, &a));
  }
  if (!t->facegeom) {
    PetscInt     fStart, fEnd;
    PetscScalar *a;
    PetscCall(DMPlexGetHeightStratum(t->plex, 1, &fStart, &fEnd));
    PetscCall(GeometryVec(t->plex, fStart, fEnd, 2 * dim, "face geometry (area vector, face point)", &t->facegeom));
    PetscCall(VecGetArrayWrite(t->facegeom, &a));
    if (dim == 2) { /* every plex edge, periodic copies included, from its end points */
      PetscInt nc = t->ncell;
      for (PetscInt e = fStart; e < fEnd; e++) {
        const PetscInt *cone, *supp;
        PetscInt        ns;
        PetscReal       p0[2], p1[2], sg = 1.0;
        PetscCall(DMPlexGetCone(t->plex, e, &cone));
        PetscCall(DMPlexGetSupportSize(t->plex, e, &ns));
        PetscCall(DMPlexGetSupport(t->plex, e, &supp));
        for (PetscInt d = 0; d < 2; d++) {
          p0[d] = t->vx[2 * (cone[0] - nc) + d];
          p1[d] = t->vx[2 * (cone[1] - nc) + d];
        }
        if (ns >= 1) { /* oriented counter-clockwise for its first cell, as the face list is */
          const PetscInt *cc, *co;
          PetscInt        n;
          PetscCall(DMPlexGetConeSize(t->plex, supp[0], &n));
          PetscCall(DMPlexGetCone(t->plex, supp[0], &cc));
          PetscCall(DMPlexGetConeOrientation(t->plex, supp[0], &co));
          for (PetscInt k = 0; k < n; k++)
            if (cc[k] == e && co[k] < 0) sg = -1.0;
        }
        a[(e - fStart) * 4 + 0] = sg * (p1[1] - p0[1]);
        a[(e - fStart) * 4 + 1] = -sg * (p1[0] - p0[0]);
        a[(e - fStart) * 4 + 2] = 0.5 * (p0[0] + p1[0]);
        a[(e - fStart) * 4 + 3] = 0.5 * (p0[1] + p1[1]);
      }
    } else if (dim == 3) { /* every plex polygon, periodic copies included: the tessellator's geometry, oriented from its fa */
      for (PetscInt e = 0; e < fEnd - fStart; e++)
        for (PetscInt d = 0; d < 3; d++) {
          a[e * 6 + d]     = t->pfA[3 * e + d];
          a[e * 6 + 3 + d] = t->pfx[3 * e + d];
        }
    } else PetscCall(PetscArrayzero(a, 2 * dim * (fEnd - fStart)));
    for (PetscInt f = 0; f < t->nface; f++) { /* the face list's own numbers win (bit-identical) */
      const PetscInt o = (t->fpoint[f] - fStart) * 2 * dim;
      for (PetscInt d = 0; d < dim; d++) {
        a[o + d]       = t->fA[f * dim + d];
        a[o + dim + d] = t->fx[f * dim + d];
      }
    }
    PetscCall(VecRestoreArrayWrite(t->facegeom, &a));
  }
  if (cellgeom) *cellgeom = t->cellgeom;
  if (facegeom) *facegeom = t->facegeom;
  PetscFunctionReturn(PETSC_SUCCESS);
}
