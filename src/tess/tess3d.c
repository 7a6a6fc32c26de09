/* tess3d.c - the 3D Voronoi dual (method.md 3.1-3.3, 3.5; toolchain.md 3): the clipped CGAL polyhedra
   of src/tess/voronoi3d.cxx turned into the face list, the cell geometry and, on demand, a DMPlex
   (cells -> polygons -> edges -> vertices, built in bulk by SVPHTessPlexFromStrata(), cell types set by
   hand).

   The clip polyhedron is the domain's tessellation box as six half-spaces (SVPHDomainGetClipPlanes()):
   a wall side clips the cells at the wall (the faces against the wall images lie on it), and beyond a
   periodic side the box reaches one period, so that the periodic images (ghosts of
   SVPHGhostsBuild()) close the cells there unclipped. The geometry is the tessellator's, computed
   once per face in a canonical orientation (method.md 3.3):
     S_f = 1/2 sum_k (p_k - q) x (p_{k+1} - q) (q the mean of the face's vertices), x_f its area centroid,
     V_c = 1/3 sum_f S_f . (x_f - x_c), centroid x_c + sum_f V_f 3/4 (x_f - x_c) / V_c;
   S_f points from a(f) to b(f) and is used with both signs. A periodic face appears twice (once per
   cell, against the other's image); the copy kept is the one of the cell with the smaller global id
   (method.md 3.5), as in 1D and 2D. Only the generators within a checked reach of the locals are
   triangulated (GeneratorsWithin()); free surfaces are closed by the void generators of
   src/tess/voids.c in a second pass. */
#include <svph/private/svphimpl.h>

/* inv[k] = the local cell stored in slot k of vc (the inverse of vc->cslot): loops over the cells in slot
   order walk the tessellator's arrays in its spatially coherent order instead of jumping about them in
   particle order (the per-cell results do not depend on the order they are visited in) */
static void CellsOfSlots(const SVPHVoronoi3DCells *vc, PetscInt inv[])
{
  for (PetscInt c = 0; c < vc->ncell; c++) inv[vc->cslot[c]] = c;
}

/*
   SVPHTessPlex_3D - the plex of the last 3D tessellation (SVPHTessPlexFromStrata()), from the polyhedra it
   left with the tessellator (tess.vc3): cells [0, nc), vertices [nc, nc + nv), edges [nc + nv, nc + nv + ne),
   polygons after them (plex point of polygon f: nc + nv + ne + f). A polygon runs backwards (orientation -1)
   in the cell that is not its fa; an edge runs backwards in a polygon whose loop walks it from ev[2e + 1].
   Called by SVPHTessGetPlex() when the plex is stale: no step reads the plex (the hot loops use the face
   list), so a run that never asks for it never builds it.
*/
PetscErrorCode SVPHTessPlex_3D(SVPH svph)
{
  SVPHTess                 *t  = &svph->tess;
  const SVPHVoronoi3DCells *vc = &t->vc3;
  const PetscInt            nc = vc->ncell, ncf = vc->cstart[nc], nfv = vc->fstart[vc->nface];
  PetscInt                 *oc, *of, *inv;
  SVPHTessStratum           s[3];

  PetscFunctionBeginUser;
  PetscCall(SVPHTessReserveOrientations(t, ncf + nfv));
  PetscCall(SVPHTessReserveScratch(t, nc, 0));
  oc  = t->oscratch;
  of  = t->oscratch + ncf;
  inv = t->iscratch;
  CellsOfSlots(vc, inv);
  for (PetscInt k = 0; k < nc; k++)
    for (PetscInt q = vc->cstart[k]; q < vc->cstart[k + 1]; q++) oc[q] = vc->fa[vc->cface[q]] == inv[k] ? 0 : -1;
  for (PetscInt q = 0; q < nfv; q++) of[q] = vc->ev[2 * vc->fedge[q]] == vc->fvert[q] ? 0 : -1;
  s[0] = (SVPHTessStratum){.n = nc, .start = vc->cstart, .slot = vc->cslot, .cone = vc->cface, .ornt = oc};
  s[1] = (SVPHTessStratum){.n = vc->nface, .start = vc->fstart, .cone = vc->fedge, .ornt = of};
  s[2] = (SVPHTessStratum){.n = vc->nedge, .size = 2, .cone = vc->ev};
  PetscCall(SVPHTessPlexFromStrata(svph, 3, vc->nvert, vc->vx, s));
  t->plex_stale = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The generator reach R_i of local i: its own from the last build (2.2 r_i, r_i the largest vertex
   distance of its first-pass cell: twice the cell's reach with a margin for the motion of a stage), or,
   for a particle the last build did not see (the first build, a migration, a restart), alpha l_i with
   l_i = h_i / n_h (about V_i^{1/3}) and alpha = 2.2 max_k r_k / l_k of the last build; 0 while that is
   unknown (every generator then). */
static inline PetscReal GeneratorReach(SVPH svph, PetscInt i)
{
  const SVPHTess *t = &svph->tess;
  if (i < t->treach_n && t->treach_id[i] == svph->p->id[i]) return t->treach[i];
  return t->talpha * svph->p->h[i] / svph->nperh;
}

/* The vertices of every local cell of vc (each once, in the order of its faces' loops), and with exact
   (not NULL) whether every cell is exact for the reach it was built with (2 r_i <= R_i, GeneratorsWithin()) and the
   reach of the next build: R_i = 2.2 r_i per local, alpha = 2.2 max_i r_i / l_i for the others (r_i the
   largest distance of a vertex of cell i from its generator, l_i = h_i / n_h), in one pass over the
   faces' loops. The halo's completeness test reads the vertex lists (svphstate.c), so do the tensor
   H update and the VTU output. Gathered in slot order (CellsOfSlots(): the tessellator's spatially
   coherent order) into a staging area (the vertex bound of slot k from cstart), then copied out in
   particle order. lists PETSC_FALSE: the reach only (the first pass of a build with voids). */
static PetscErrorCode CellVertices3D(SVPH svph, const SVPHVoronoi3DCells *vc, PetscBool lists, PetscBool *exact)
{
  SVPHTess      *t  = &svph->tess;
  const PetscInt nc = vc->ncell;
  PetscInt       ncv = 0, *inv, *mark, *soff, *sv;
  const PetscBool reach = (PetscBool)(exact != NULL);
  PetscReal      ratio = 0.0;

  PetscFunctionBeginUser;
  if (reach && nc > t->treach_alloc) {
    PetscCall(PetscFree2(t->treach, t->treach_id));
    t->treach_alloc = nc + nc / 4 + 16;
    PetscCall(PetscMalloc2(t->treach_alloc, &t->treach, t->treach_alloc, &t->treach_id));
    t->treach_n = 0;
  }
  if (reach) *exact = PETSC_TRUE;
  for (PetscInt q = 0; q < vc->cstart[nc]; q++) ncv += vc->fstart[vc->cface[q] + 1] - vc->fstart[vc->cface[q]]; /* a bound: every loop vertex of every face of every cell */
  if (lists) PetscCall(SVPHTessReserveVertices(t, nc, vc->nvert, ncv));
  PetscCall(SVPHTessReserveScratch(t, nc + vc->nvert + nc + 1 + ncv, 0));
  inv  = t->iscratch;
  mark = inv + nc;
  soff = mark + vc->nvert;
  sv   = soff + nc + 1;
  CellsOfSlots(vc, inv);
  for (PetscInt v = 0; v < vc->nvert; v++) mark[v] = -1;
  soff[0] = 0;
  for (PetscInt k = 0, m = 0; k < nc; k++) {
    const PetscInt   c = inv[k];
    const PetscReal *x = &svph->p->x[3 * c];
    PetscReal        r2 = 0.0;
    for (PetscInt q = vc->cstart[k]; q < vc->cstart[k + 1]; q++) {
      const PetscInt f = vc->cface[q];
      for (PetscInt l = vc->fstart[f]; l < vc->fstart[f + 1]; l++) {
        const PetscInt   v = vc->fvert[l];
        const PetscReal *w = &vc->vx[3 * v];
        if (mark[v] == k) continue;
        mark[v] = k;
        sv[m++] = v;
        r2      = PetscMax(r2, PetscSqr(w[0] - x[0]) + PetscSqr(w[1] - x[1]) + PetscSqr(w[2] - x[2]));
      }
    }
    soff[k + 1] = m;
    if (reach) {
      const PetscReal R = GeneratorReach(svph, c), r = PetscSqrtReal(r2);
      if (R > 0.0 && !(2.0 * r <= R)) *exact = PETSC_FALSE;
      ratio        = PetscMax(ratio, r * svph->nperh / svph->p->h[c]);
      t->treach[c] = 2.2 * r; /* twice the cell's reach, with a margin for the motion of one stage */
    }
  }
  if (reach) {
    for (PetscInt c = 0; c < nc; c++) t->treach_id[c] = svph->p->id[c];
    t->treach_n = nc;
    t->talpha   = 2.2 * ratio;
    PetscCall(PetscInfo(NULL, "3D tessellation: %" PetscInt_FMT " generators, cells exact %d, largest r/l %g\n", t->ntgen, (int)*exact, (double)ratio));
  }
  if (!lists) PetscFunctionReturn(PETSC_SUCCESS);
  t->cvoff[0] = 0;
  for (PetscInt c = 0; c < nc; c++) {
    const PetscInt k = vc->cslot[c], m = soff[k + 1] - soff[k];
    PetscCall(PetscArraycpy(&t->cvert[t->cvoff[c]], &sv[soff[k]], m));
    t->cvoff[c + 1] = t->cvoff[c] + m;
  }
  PetscCall(PetscArraycpy(t->vx, vc->vx, 3 * vc->nvert));
  t->nvert = vc->nvert;
  t->nedge = vc->nedge;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Which cells a ghost of this rank's images can shape (GeneratorsWithin()): IMAGE_ANY every local cell
   (periodic images, halo copies), IMAGE_OWN only its source's (the mirror of a local across one wall),
   IMAGE_NONE none (every other image with a reflection) */
enum { IMAGE_ANY, IMAGE_OWN, IMAGE_NONE };

static PetscInt ImageKind(SVPHParticles p, PetscInt k)
{
  PetscInt nm = 0, nt = 0;
  if (k >= p->nimage || p->periodic[k]) return IMAGE_ANY;
  for (PetscInt e = 0; e < p->dim; e++) {
    if (p->sgn[k * p->dim + e] < 0) nm++;
    else if (p->off[k * p->dim + e] != 0.0) nt++;
  }
  return nm == 1 && nt == 0 ? IMAGE_OWN : IMAGE_NONE;
}

/* The generators that can shape a local cell: the locals and the ghosts within R_i of some local x_i
   (all of them if some R_i is unknown), into t->xgen / t->ggen, with t->perm[k] the particle of
   generator k (generators in particle order). A cell whose vertices lie within r_i of its generator is
   exact if 2 r_i <= R_i: a generator g left out lies farther than R_i >= 2 r_i from x_i, so for every
   point y of the cell |y - g| > 2 r_i - r_i >= |y - x_i| and g cuts nothing (and leaving generators out
   only grows a cell, so the test on the cell computed without them is sound).
   Of the wall images only the mirror of x_i across one wall counts for cell i (its face on the wall):
   a point y of the domain lies on the side of the wall of x_j, so |y - x_j'| >= |y - x_j| for the
   mirror x_j' of x_j, and y is nearer x_i than x_j' wherever it is nearer x_i than x_j (in reach if x_j'
   is); an image with a second reflection or a translation is the mirror of another image (of x_i
   across the other wall, or of its periodic image) across a wall, so the same holds. Leaving them out
   changes no cell, only which co-spherical tetrahedra the wall vertices are computed from (round-off);
   the wall images are most of the generators of a scene with walls, and all of their tetrahedra are
   co-spherical (a point, its neighbour and their mirrors), which CGAL resolves in exact arithmetic.
   The search uses the solver's neighbour bins, rebuilt here over the generators (NeighborsUpdate()
   rebuilds them after the tessellation). */
static PetscErrorCode GeneratorsWithin(SVPH svph, PetscInt *ng)
{
  SVPHParticles  p  = svph->p;
  SVPHTess      *t  = &svph->tess;
  const PetscInt nl = p->nlocal, n = p->nlocal + p->nghost;
  PetscInt      *mark, *kind, k = 0;
  PetscReal      Rmax = 0.0;
  PetscBool      all  = PETSC_FALSE;

  PetscFunctionBeginUser;
  PetscCall(SVPHTessReserveGenerators(t, 3, n, 0));
  PetscCall(SVPHTessReserveScratch(t, 2 * n, 0));
  mark = t->iscratch;
  kind = t->iscratch + n;
  for (PetscInt i = nl; i < n; i++) kind[i] = ImageKind(p, i - nl);
  for (PetscInt i = 0; i < nl && !all; i++) {
    const PetscReal R = GeneratorReach(svph, i);
    if (R > 0.0) Rmax = PetscMax(Rmax, R);
    else all = PETSC_TRUE;
  }
  for (PetscInt i = 0; i < n; i++) mark[i] = i < nl || (all && kind[i] != IMAGE_NONE);
  if (!all && n > nl) {
    PetscCall(SVPHCellListBuild(&svph->cl, 3, n, p->x, Rmax));
    for (PetscInt i = 0; i < nl; i++) {
      PetscInt m, *idx;
      PetscCall(SVPHNeighbors(svph, &p->x[3 * i], GeneratorReach(svph, i), &m, &idx));
      for (PetscInt q = 0; q < m; q++) {
        const PetscInt g = idx[q];
        if (g < nl || kind[g] == IMAGE_ANY || (kind[g] == IMAGE_OWN && p->src[g - nl] == i)) mark[g] = 1;
      }
    }
  }
  for (PetscInt i = 0; i < n; i++) {
    if (!mark[i]) continue;
    for (PetscInt d = 0; d < 3; d++) t->xgen[3 * k + d] = p->x[3 * i + d];
    t->ggen[k] = p->id[i];
    t->perm[k] = i;
    k++;
  }
  *ng = k;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The void generators of the first-pass cells vc (SVPHTessVoidGenerators(), method.md 3.2), from the
   polygons of the local cells (their area centroids as face points). The voids follow the generators in
   t->xgen (their particle numbers t->perm: n + k, beyond every particle and ghost). */
static PetscErrorCode VoidGenerators3D(SVPH svph, const SVPHVoronoi3DCells *vc, PetscInt nplane, PetscReal tol)
{
  SVPHTess         *t  = &svph->tess;
  const PetscInt    nl = svph->p->nlocal, n = nl + svph->p->nghost, ng = t->ntgen, m = vc->cstart[nl];
  PetscInt         *start, *nbr, *vstart, *vert, nv, nfv = 0;
  PetscReal        *xf;
  PetscMPIInt       size;
  SVPHTessCellFaces cf;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)svph), &size));
  for (PetscInt q = 0; q < m && size > 1; q++) nfv += vc->fstart[vc->cface[q] + 1] - vc->fstart[vc->cface[q]];
  PetscCall(SVPHTessReserveCellFaces(t, nl, m, (PetscBool)(size > 1), nfv, 3, &start, &nbr, &vstart, &vert, &xf)); /* the vertex lists: N ranks only */
  for (PetscInt c = 0, q = 0; c < nl; c++) { /* the polygons of cell c, their loops */
    const PetscInt k = vc->cslot[c];
    for (PetscInt qf = vc->cstart[k]; qf < vc->cstart[k + 1]; qf++, q++) {
      const PetscInt f = vc->cface[qf], o = vc->fa[f] == c ? vc->fb[f] : vc->fa[f];
      nbr[q] = o >= 0 ? t->perm[o] : o;
      for (PetscInt d = 0; d < 3; d++) xf[3 * q + d] = vc->fx[3 * f + d]; /* the area centroid */
      if (!vstart) continue;
      vstart[q + 1] = vstart[q] + vc->fstart[f + 1] - vc->fstart[f];
      for (PetscInt l = vc->fstart[f]; l < vc->fstart[f + 1]; l++) vert[vstart[q] + l - vc->fstart[f]] = vc->fvert[l];
    }
    start[c + 1] = q;
  }
  cf = (SVPHTessCellFaces){.nclip = nplane, .start = start, .nbr = nbr, .vstart = vstart, .vert = vert, .xf = xf, .vx = vc->vx};
  PetscCall(SVPHTessVoidGenerators(svph, &cf, tol));
  nv = t->nvoid;
  if (!nv) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(SVPHTessReserveGenerators(t, 3, ng + nv, ng)); /* grow, keeping the generators */
  if (ng + nv > t->perm_alloc) {
    PetscInt  *pm;
    PetscReal *key;
    PetscCall(PetscMalloc2(2 * (ng + nv), &pm, 2 * (ng + nv), &key));
    PetscCall(PetscArraycpy(pm, t->perm, ng));
    PetscCall(PetscFree2(t->perm, t->key));
    t->perm       = pm;
    t->key        = key;
    t->perm_alloc = 2 * (ng + nv);
  }
  for (PetscInt v = 0; v < nv; v++) {
    for (PetscInt d = 0; d < 3; d++) t->xgen[3 * (ng + v) + d] = t->xvoid[3 * v + d];
    t->ggen[ng + v] = t->void_id0 + v;
    t->perm[ng + v] = n + v;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHTessBuild_3D - the clipped 3D Voronoi cells of the local particles (CGAL), their faces,
   volumes and centroids (the DMPlex dual on demand: SVPHTessPlex_3D())

   Notes:
   The generators are the local particles and their ghosts (wall images, periodic images, halo copies);
   the clip polyhedron is the tessellation box (SVPHDomainGetClipPlanes()), the on-the-plane band the
   domain's tolerance. Every local particle must lie inside it; the tessellator's error names the
   particle otherwise. A face between a local particle and a ghost has b = the ghost (a wall image: the
   hydro books its force as a boundary term; a periodic image: the reaction goes to its source), a face
   on a clip plane s (no generator beyond it) b = -1 and tag s. With -svph_voids a second pass adds
   the void generators of free surfaces (method.md 3.2, SVPHTessVoidGenerators()) beyond every open or
   gapped face; their cells are dropped and the faces of real cells on them become open faces (b = -1,
   tag nplane).

   Level: developer

.seealso: `SVPHTessBuild()`, `SVPHTessBuild_2D()`, `SVPHTessPlex_3D()`, `SVPHDomainGetClipPlanes()`
@*/
PetscErrorCode SVPHTessBuild_3D(SVPH svph)
{
  SVPHVoronoi3DCells vc;
  SVPHParticles      p = svph->p;
  SVPHTess          *t = &svph->tess;
  const PetscInt     nl = p->nlocal, n = nl + p->nghost;
  PetscInt           nplane;
  const PetscReal   *plane;
  PetscReal          tol;

  PetscFunctionBeginUser;
  PetscCall(SVPHDomainGetClipPlanes(svph->domain, &nplane, &plane));
  PetscCall(SVPHDomainGetTolerance(svph->domain, &tol));
  PetscCheck(nplane >= 4, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The 3D tessellation needs the domain's clip planes (got %" PetscInt_FMT ")", nplane);
  PetscCall(SVPHTessReserveCells(t, nl, n));
#if defined(SVPH_HAVE_CGAL)
  if (!t->vor3) PetscCall(SVPHVoronoi3DCreate(&t->vor3));
  PetscCall(SVPHVoronoi3DSetAppendable(t->vor3, svph->voids));
  if (nl) { /* the generators within reach (alpha of the last build); all of them if a cell outgrew it */
    for (PetscInt it = 0;; it++) {
      PetscBool exact = PETSC_TRUE;
      PetscCall(GeneratorsWithin(svph, &t->ntgen));
      PetscCall(SVPHVoronoi3DCompute(t->vor3, t->ntgen, nl, t->xgen, t->ggen, nplane, plane, tol, &vc));
      PetscCall(CellVertices3D(svph, &vc, (PetscBool)!svph->voids, &exact)); /* without voids these cells are the final ones */
      if (exact) break;
      if (it) { /* outgrown twice (cannot happen: a cell computed from more generators is no larger): every generator */
        t->talpha   = 0.0;
        t->treach_n = 0;
      }
    }
  } else { /* a rank without particles (N ranks): no cells, but it takes part in the gathering of the voids */
    static const PetscInt zero = 0;
    PetscCall(PetscMemzero(&vc, sizeof(vc)));
    vc.cstart = &zero;
    vc.fstart = &zero;
  }
  t->nvoid = 0;
  if (svph->voids) { /* the second pass with the void generators */
    PetscCall(VoidGenerators3D(svph, &vc, nplane, tol));
    if (t->nvoid && nl) PetscCall(SVPHVoronoi3DComputeAppend(t->vor3, t->ntgen + t->nvoid, nl, t->ntgen, t->xgen, t->ggen, nplane, plane, tol, &vc)); /* insert the voids only */
  }
#else
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "The 3D tessellation needs CGAL");
#endif
  t->nmerged = vc.nmerged;
  t->pfA     = vc.fA;
  t->pfx     = vc.fx;
  PetscCall(SVPHTessReserveFaces(t, vc.nface));
  /* faces: every face of the tessellator once, periodic copies once */
  t->nface = 0;
  for (PetscInt f = 0; f < vc.nface; f++) {
    const PetscInt a = vc.fa[f], b = vc.fb[f] >= 0 ? t->perm[vc.fb[f]] : vc.fb[f], k = t->nface;
    if (b >= nl && b < n && p->periodic[b - nl] && !SVPHTessPeriodicKeep(p, a, b)) continue;
    t->fa[k]     = a;
    t->fb[k]     = b >= 0 && b < n ? b : -1;
    t->ftag[k]   = b >= n ? nplane : (b >= 0 ? -1 : -1 - b); /* a face on a void cell: tag nplane */
    t->fpoint[k] = nl + vc.nvert + vc.nedge + f; /* the plex polygon */
    for (PetscInt d = 0; d < 3; d++) {
      t->fA[3 * k + d] = vc.fA[3 * f + d];
      t->fx[3 * k + d] = vc.fx[3 * f + d];
    }
    t->nface++;
  }
  /* cells, in particle order */
  for (PetscInt c = 0; c < nl; c++) {
    const PetscReal *xc = &p->x[3 * c];
    PetscCheck(vc.vol[c] > 0.0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Particle %" PetscInt_FMT " at (%.17g, %.17g, %.17g) has a Voronoi cell of volume %g", p->id[c], (double)xc[0], (double)xc[1], (double)xc[2], (double)vc.vol[c]);
    t->vol[c] = vc.vol[c];
    for (PetscInt d = 0; d < 3; d++) t->cen[3 * c + d] = vc.cen[3 * c + d];
    t->cellgen[c] = c;
  }
  if (svph->voids || !nl) PetscCall(CellVertices3D(svph, &vc, PETSC_TRUE, NULL));
  t->vc3        = vc; /* the plex on demand (SVPHTessGetPlex()) */
  t->plex_stale = PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}
