/* tess2d.c - the 2D Voronoi dual (method.md 3.1-3.3, 3.5; toolchain.md 3): the CGAL cells of
   src/tess/voronoi2d.cxx turned into the face list, our cell geometry and a DMPlex
   (cells -> edges -> vertices, built in bulk, cell types set by hand).

   Geometry, from the clipped polygons (never from PETSc's FVM routines, which fail on > 4-gons):
     V_c = 1/2 sum_k (p_k - x_c) x (p_{k+1} - x_c),
     centroid = x_c + sum_k (p_k + p_{k+1} - 2 x_c) w_k / (6 V_c),  w_k = (p_k - x_c) x (p_{k+1} - x_c),
   relative to the generator x_c for round-off; each edge's area vector S_f = (dy, -dx) of its
   end points p_tail -> p_head (counter-clockwise for cell a(f), so S_f points from a to b), computed
   once and used with both signs, and the face point is the edge midpoint (method.md 3.3).
   A periodic face appears twice (once per cell, against the other's image); the copy kept is the
   one whose cell has the smaller global id (method.md 3.5), as in 1D. */
#include <svph/private/svphimpl.h>

/* The plex (SVPHTessPlexFromStrata()): points [0, nc) cells, [nc, nc + nv) vertices, [nc + nv, nc + nv + ne)
   edges; an edge runs backwards (orientation -1) in the cell that is not its ea. */
static PetscErrorCode Plex2D(SVPH svph, const SVPHVoronoi2DCells *vc)
{
  SVPHTess       *t  = &svph->tess;
  const PetscInt  nc = vc->ncell;
  SVPHTessStratum s[2];

  PetscFunctionBeginUser;
  PetscCall(SVPHTessReserveOrientations(t, vc->cstart[nc]));
  for (PetscInt c = 0; c < nc; c++)
    for (PetscInt q = vc->cstart[vc->cslot[c]]; q < vc->cstart[vc->cslot[c] + 1]; q++) t->oscratch[q] = vc->ea[vc->cedge[q]] == c ? 0 : -1;
  s[0] = (SVPHTessStratum){.n = nc, .start = vc->cstart, .slot = vc->cslot, .cone = vc->cedge, .ornt = t->oscratch};
  s[1] = (SVPHTessStratum){.n = vc->nedge, .size = 2, .cone = vc->ev};
  PetscCall(SVPHTessPlexFromStrata(svph, 2, vc->nvert, vc->vx, s));
  PetscFunctionReturn(PETSC_SUCCESS);
}

typedef struct {
  PetscReal x[2], l;   /* the candidate and its spacing */
  PetscReal ida, idb;  /* its key: the id of the cell's particle, and of the particle across the face (-1 - side on the clip polygon) */
} VoidCandidate;

static int VoidCandidateCompare(const void *a, const void *b)
{
  const VoidCandidate *u = (const VoidCandidate *)a, *v = (const VoidCandidate *)b;
  if (u->ida != v->ida) return u->ida < v->ida ? -1 : 1;
  if (u->idb != v->idb) return u->idb < v->idb ? -1 : 1;
  /* one cell's two faces on the same clip side share the key: their positions order them, so the
     order does not depend on where the candidates came from (one rank or N, any particle order) */
  if (u->x[0] != v->x[0]) return u->x[0] < v->x[0] ? -1 : 1;
  return u->x[1] < v->x[1] ? -1 : (u->x[1] > v->x[1] ? 1 : 0);
}

/* Void generators (method.md 3.2) from the first-pass cells vc of the n generators: for every face of a
   local cell c that reaches the clip polygon, or that spans a gap (|H_c r| > 2 and |H_o r| > 2 for
   r = x_c - x_o), a candidate one smoothing spacing out towards the face point,
   x_v = x_c + H_c^{-1} e / n_h, e = (x_f - x_c)/|x_f - x_c|. A candidate must lie strictly inside the
   clip polygon (this replaces Spheral's convex-hull test: outside the domain a void has no use) and
   no closer than half that spacing to a generator of c's faces. Of the candidates of every rank
   (gathered: they lie on the free surfaces only), taken in the order of their keys (the ids of the
   face's two particles), one is kept unless it lies closer than half its spacing to a void kept
   before: the same voids on any number of ranks and for any order of the particles. The kept
   points follow the n generators in t->xgen, with the ids n_max + 1 + k in the key order. */
static PetscErrorCode VoidGenerators(SVPH svph, const SVPHVoronoi2DCells *vc, PetscInt nclip, const SVPHDomainSide side[], PetscReal tol)
{
  SVPHParticles  p    = svph->p;
  SVPHTess      *t    = &svph->tess;
  MPI_Comm       comm = PetscObjectComm((PetscObject)svph);
  const PetscInt nl = p->nlocal, n = p->nlocal + p->nghost;
  const PetscReal tau = 2.0;
  PetscInt       nv = 0, nc = 0, nca = 0, gmax = 0, ncall;
  PetscMPIInt    size;
  VoidCandidate *cand = NULL, *all = NULL;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size > 1) { /* the first-pass cells set the voids: their vertices count in the halo reach (svphstate.c) */
    if (nl > t->r1_alloc) {
      PetscCall(PetscFree(t->r1));
      t->r1_alloc = nl + nl / 4 + 16;
      PetscCall(PetscMalloc1(t->r1_alloc, &t->r1));
    }
    for (PetscInt c = 0; c < nl; c++) {
      const PetscInt k = vc->cslot[c];
      PetscReal      r2 = 0.0;
      for (PetscInt q = vc->cstart[k]; q < vc->cstart[k + 1]; q++)
        for (PetscInt s = 0; s < 2; s++) {
          const PetscReal *w = &vc->vx[2 * vc->ev[2 * vc->cedge[q] + s]];
          r2                 = PetscMax(r2, PetscSqr(w[0] - p->x[2 * c]) + PetscSqr(w[1] - p->x[2 * c + 1]));
        }
      t->r1[c] = PetscSqrtReal(r2);
    }
  }
  for (PetscInt c = 0; c < nl; c++) {
    const PetscInt   k = vc->cslot[c];
    const PetscReal *xc = &p->x[2 * c], *Hc = &p->H[4 * c];
    for (PetscInt q = vc->cstart[k]; q < vc->cstart[k + 1]; q++) {
      const PetscInt   e = vc->cedge[q], o = vc->ea[e] == c ? vc->eb[e] : vc->ea[e];
      const PetscReal *p0 = &vc->vx[2 * vc->ev[2 * e]], *p1 = &vc->vx[2 * vc->ev[2 * e + 1]];
      PetscReal        ef[2], en, Hi[4], xv[2], l;
      PetscBool        ok = PETSC_TRUE;
      if (o >= 0) {
        const PetscReal r[2] = {xc[0] - p->x[2 * o], xc[1] - p->x[2 * o + 1]};
        PetscReal       eta[2];
        SVPHMatVec(2, Hc, r, eta);
        if (!(SVPHDot(2, eta, eta) > tau * tau)) continue;
        SVPHMatVec(2, &p->H[4 * o], r, eta);
        if (!(SVPHDot(2, eta, eta) > tau * tau)) continue;
      }
      ef[0] = 0.5 * (p0[0] + p1[0]) - xc[0];
      ef[1] = 0.5 * (p0[1] + p1[1]) - xc[1];
      en    = PetscSqrtReal(SVPHDot(2, ef, ef));
      if (!(en > 0.0) || !SVPHSmallInverse(2, Hc, Hi)) continue;
      ef[0] /= en;
      ef[1] /= en;
      SVPHMatVec(2, Hi, ef, xv);
      l = PetscSqrtReal(SVPHDot(2, xv, xv)) / svph->nperh;
      xv[0] = xc[0] + xv[0] / svph->nperh;
      xv[1] = xc[1] + xv[1] / svph->nperh;
      for (PetscInt sd = 0; sd < nclip && ok; sd++)
        if (!(SVPHDomainSideDistance(&side[sd], xv) > tol)) ok = PETSC_FALSE; /* strictly inside, by more than tol */
      for (PetscInt qq = vc->cstart[k]; qq < vc->cstart[k + 1] && ok; qq++) {
        const PetscInt ee = vc->cedge[qq], oo = vc->ea[ee] == c ? vc->eb[ee] : vc->ea[ee];
        if (oo >= 0 && PetscSqr(xv[0] - p->x[2 * oo]) + PetscSqr(xv[1] - p->x[2 * oo + 1]) < 0.25 * l * l) ok = PETSC_FALSE;
      }
      if (!ok) continue;
      if (nc == nca) {
        VoidCandidate *g;
        nca = 2 * nca + 64;
        PetscCall(PetscMalloc1(nca, &g));
        if (nc) PetscCall(PetscArraycpy(g, cand, nc));
        PetscCall(PetscFree(cand));
        cand = g;
      }
      cand[nc].x[0] = xv[0];
      cand[nc].x[1] = xv[1];
      cand[nc].l    = l;
      cand[nc].ida  = (PetscReal)p->id[c];
      cand[nc].idb  = o >= 0 && o < n ? (PetscReal)p->id[o] : (PetscReal)(o < 0 ? o : -1 - nclip);
      nc++;
    }
  }
  /* every rank's candidates, in key order */
  if (size > 1) {
    PetscMPIInt lc = (PetscMPIInt)(5 * nc), *cnts, *offs; /* a candidate is 5 reals */
    PetscCall(PetscMalloc2(size, &cnts, size + 1, &offs));
    PetscCallMPI(MPI_Allgather(&lc, 1, MPI_INT, cnts, 1, MPI_INT, comm));
    offs[0] = 0;
    for (PetscMPIInt r = 0; r < size; r++) offs[r + 1] = offs[r] + cnts[r];
    ncall = offs[size] / 5;
    PetscCall(PetscMalloc1(ncall + 1, &all));
    PetscCallMPI(MPI_Allgatherv(cand, lc, MPIU_REAL, all, cnts, offs, MPIU_REAL, comm));
    PetscCall(PetscFree2(cnts, offs));
    PetscCall(PetscFree(cand));
  } else {
    ncall = nc;
    all   = cand;
  }
  if (ncall > 1) qsort(all, (size_t)ncall, sizeof(VoidCandidate), VoidCandidateCompare);
  for (PetscInt k = 0; k < ncall; k++) {
    PetscBool ok = PETSC_TRUE;
    for (PetscInt v = 0; v < nv && ok; v++)
      if (PetscSqr(all[k].x[0] - t->xgen[2 * (n + v)]) + PetscSqr(all[k].x[1] - t->xgen[2 * (n + v) + 1]) < 0.25 * all[k].l * all[k].l) ok = PETSC_FALSE;
    if (!ok) continue;
    if (2 * (n + nv + 1) > t->gen_alloc) { /* grow, keeping the voids found so far */
      PetscReal *x;
      PetscInt  *g;
      PetscInt   cap = 2 * (n + nv + 1) + n / 4 + 64;
      PetscCall(PetscMalloc2(cap, &x, cap / 2, &g));
      if (t->xgen) PetscCall(PetscArraycpy(x + 2 * n, t->xgen + 2 * n, 2 * nv));
      PetscCall(PetscFree2(t->xgen, t->ggen));
      t->xgen      = x;
      t->ggen      = g;
      t->gen_alloc = cap;
    }
    t->xgen[2 * (n + nv)]     = all[k].x[0];
    t->xgen[2 * (n + nv) + 1] = all[k].x[1];
    nv++;
  }
  PetscCall(PetscFree(all));
  t->nvoid = nv;
  if (!nv) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscArraycpy(t->xgen, p->x, 2 * n));
  PetscCall(PetscArraycpy(t->ggen, p->id, n));
  for (PetscInt i = 0; i < n; i++) gmax = PetscMax(gmax, p->id[i]);
  if (size > 1) {
    PetscInt g;
    PetscCall(MPIU_Allreduce(&gmax, &g, 1, MPIU_INT, MPI_MAX, comm));
    gmax = g;
  }
  for (PetscInt v = 0; v < nv; v++) t->ggen[n + v] = gmax + 1 + v;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHTessBuild_2D - the clipped 2D Voronoi cells of the local particles (CGAL), their faces,
   volumes, centroids and the DMPlex dual

   Notes:
   The clip polygon is the domain's (SVPHDomainGetClipPolygon(): the problem's polygon or the tessellation box). Every local
   particle must lie inside it; the error names the particle otherwise.
   With -svph_voids a second pass adds void generators about one spacing beyond every
   open or gapped face (method.md 3.2, VoidGenerators()); their cells are dropped and the faces of
   real cells on them become open faces (b = -1, tag nclip), so that a free surface closes about
   half a spacing outside the outermost particles instead of reaching the clip polygon. Closed
   domains (walls, periodic) have no candidates and pay for one pass only.

   Level: developer
@*/
PetscErrorCode SVPHTessBuild_2D(SVPH svph)
{
  SVPHParticles      p  = svph->p;
  SVPHTess          *t  = &svph->tess;
  const PetscInt     nl = p->nlocal, n = p->nlocal + p->nghost;
  const SVPHDomainSide *side;
  PetscInt              nclip;
  PetscReal             tol;
  SVPHVoronoi2DCells    vc;

  PetscFunctionBeginUser;
  PetscCall(SVPHDomainGetClipSides(svph->domain, &nclip, NULL, &side));
  PetscCall(SVPHDomainGetTolerance(svph->domain, &tol));
  for (PetscInt i = 0; i < nl; i++) { /* locals inside the clip polygon */
    const PetscReal *x = &p->x[2 * i];
    PetscBool        inside;
    PetscInt         s;
    PetscReal        dist;
    PetscCall(SVPHDomainLocate(svph->domain, SVPH_REGION_TESSELLATION, x, tol, &inside, &s, &dist));
    PetscCheck(inside, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle %" PetscInt_FMT " at (%.17g, %.17g) lies outside the domain, %g beyond side %" PetscInt_FMT " [(%g, %g) -> (%g, %g)] of the clip polygon", p->id[i], (double)x[0], (double)x[1], (double)dist, s, (double)side[s].a[0], (double)side[s].a[1], (double)side[(s + 1) % nclip].a[0], (double)side[(s + 1) % nclip].a[1]);
  }
#if defined(SVPH_HAVE_CGAL)
  if (!t->vor) PetscCall(SVPHVoronoi2DCreate(&t->vor));
  if (nl) PetscCall(SVPHVoronoi2DCompute(t->vor, n, nl, p->x, p->id, svph->domain, tol, &vc));
  else { /* a rank without particles (N ranks): no cells, but it takes part in the gathering of the voids */
    static const PetscInt zero = 0;
    PetscCall(PetscMemzero(&vc, sizeof(vc)));
    vc.cstart = &zero;
  }
  t->nvoid = 0;
  if (svph->voids) {
    PetscCall(VoidGenerators(svph, &vc, nclip, side, tol));
    if (t->nvoid && nl) PetscCall(SVPHVoronoi2DComputeAppend(t->vor, n + t->nvoid, nl, n, t->xgen, t->ggen, svph->domain, tol, &vc)); /* insert the voids only */
  }
#else
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "The 2D tessellation needs CGAL");
#endif
  t->nmerged = vc.nmerged;
  PetscCall(SVPHTessReserveCells(t, nl, n));
  PetscCall(SVPHTessReserveFaces(t, vc.nedge));
  PetscCall(SVPHTessReserveVertices(t, nl, vc.nvert, vc.cstart[nl]));
  t->nvert = vc.nvert;
  t->nedge = vc.nedge;
  PetscCall(PetscArraycpy(t->vx, vc.vx, 2 * vc.nvert));
  /* faces */
  t->nface = 0;
  for (PetscInt e = 0; e < vc.nedge; e++) {
    const PetscInt   a = vc.ea[e], b = vc.eb[e], f = t->nface;
    const PetscReal *p0 = &vc.vx[2 * vc.ev[2 * e]], *p1 = &vc.vx[2 * vc.ev[2 * e + 1]];
    if (b >= nl && b < n && p->periodic[b - nl] && !SVPHTessPeriodicKeep(p, a, b)) continue;
    t->fa[f]           = a;
    t->fb[f]           = b >= 0 && b < n ? b : -1;
    t->ftag[f]         = b >= n ? nclip : (b >= 0 ? -1 : -1 - b); /* a face on a void cell: tag nclip */
    t->fpoint[f]       = nl + vc.nvert + e; /* the plex edge */
    t->fA[2 * f]       = p1[1] - p0[1];
    t->fA[2 * f + 1]   = -(p1[0] - p0[0]);
    t->fx[2 * f]       = 0.5 * (p0[0] + p1[0]);
    t->fx[2 * f + 1]   = 0.5 * (p0[1] + p1[1]);
    t->nface++;
  }
  /* cells: vertex cycles (in particle order), volume and centroid, visited in the tessellator's
     spatially coherent order */
  t->cvoff[0] = 0;
  for (PetscInt c = 0; c < nl; c++) t->cvoff[c + 1] = t->cvoff[c] + vc.cstart[vc.cslot[c] + 1] - vc.cstart[vc.cslot[c]];
  PetscCall(SVPHTessReserveScratch(t, nl, 0));
  for (PetscInt c = 0; c < nl; c++) t->iscratch[vc.cslot[c]] = c;
  for (PetscInt k = 0; k < nl; k++) {
    const PetscInt   c = t->iscratch[k], k0 = vc.cstart[k], o = t->cvoff[c], m = t->cvoff[c + 1] - o;
    const PetscReal *xc = &p->x[2 * c];
    PetscReal        A = 0.0, C[2] = {0.0, 0.0};
    for (PetscInt q = 0; q < m; q++) {
      const PetscInt e = vc.cedge[k0 + q];
      t->cvert[o + q]  = vc.ea[e] == c ? vc.ev[2 * e] : vc.ev[2 * e + 1];
    }
    for (PetscInt q = o; q < o + m; q++) {
      const PetscInt   qn = q + 1 < o + m ? q + 1 : o;
      const PetscReal *u = &vc.vx[2 * t->cvert[q]], *w = &vc.vx[2 * t->cvert[qn]];
      const PetscReal  ux = u[0] - xc[0], uy = u[1] - xc[1], wx = w[0] - xc[0], wy = w[1] - xc[1], cr = ux * wy - uy * wx;
      A += cr;
      C[0] += (ux + wx) * cr;
      C[1] += (uy + wy) * cr;
    }
    PetscCheck(A > 0.0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Particle %" PetscInt_FMT " at (%.17g, %.17g) has a Voronoi cell of area %g", p->id[c], (double)xc[0], (double)xc[1], (double)(0.5 * A));
    t->vol[c]         = 0.5 * A;
    t->cen[2 * c]     = xc[0] + C[0] / (3.0 * A);
    t->cen[2 * c + 1] = xc[1] + C[1] / (3.0 * A);
    t->cellgen[c]     = c;
  }
  PetscCall(Plex2D(svph, &vc));
  PetscFunctionReturn(PETSC_SUCCESS);
}
