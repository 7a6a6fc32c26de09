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

/*
   SVPHTessPlex_2D - the plex of the last 2D tessellation (SVPHTessPlexFromStrata()), from the cells it left
   with the tessellator (tess.vc2): points [0, nc) cells, [nc, nc + nv) vertices, [nc + nv, nc + nv + ne)
   edges; an edge runs backwards (orientation -1) in the cell that is not its ea. Called by SVPHTessGetPlex()
   when the plex is stale: no step reads the plex (the hot loops use the face list), so a run that never
   asks for it never builds it.
*/
PetscErrorCode SVPHTessPlex_2D(SVPH svph)
{
  SVPHTess                 *t  = &svph->tess;
  const SVPHVoronoi2DCells *vc = &t->vc2;
  const PetscInt            nc = vc->ncell;
  SVPHTessStratum           s[2];

  PetscFunctionBeginUser;
  PetscCall(SVPHTessReserveOrientations(t, vc->cstart[nc]));
  for (PetscInt c = 0; c < nc; c++)
    for (PetscInt q = vc->cstart[vc->cslot[c]]; q < vc->cstart[vc->cslot[c] + 1]; q++) t->oscratch[q] = vc->ea[vc->cedge[q]] == c ? 0 : -1;
  s[0] = (SVPHTessStratum){.n = nc, .start = vc->cstart, .slot = vc->cslot, .cone = vc->cedge, .ornt = t->oscratch};
  s[1] = (SVPHTessStratum){.n = vc->nedge, .size = 2, .cone = vc->ev};
  PetscCall(SVPHTessPlexFromStrata(svph, 2, vc->nvert, vc->vx, s));
  t->plex_stale = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The generators of the 2D tessellation, into t->xgen / t->ggen (t->ngen2 of them, t->gmap2[k] the particle
   of generator k): the locals and every ghost without a reflection (periodic images, halo copies). A
   mirror image x_j' of x_j across a wall shapes no local cell: every point y of the domain lies on x_j's
   side of the wall, so |y - x_j'| >= |y - x_j|, and y is nearer x_i than x_j' wherever it is nearer x_i
   than x_j; an image with two reflections is the mirror of an image across the other (perpendicular)
   wall, and a translated image the mirror of a periodic image, so the same holds (the 3D rule of
   GeneratorsWithin(), src/tess/tess3d.c). The clipping at the wall closes the cells instead, and
   WallPartners2D() gives each edge on a wall the partner the face list expects: the particle's own mirror
   across it. Leaving the images out changes no cell, only how the vertices on a wall are computed (a clip
   point instead of the circumcentre of a co-circular quadruple of two points and their mirrors: round-off).
   With walls most ghosts are images (Sedov 50 x 50: up to 9341 of 11 841 generators), so CGAL and the cell
   loops see a fraction of the points. Also fills t->wimg2, the own mirror of each local across each wall.
   Of the generators outside the domain box (periodic images) only those less than R beyond it are taken: one
   that far lies at least R from every local generator x_i, so at least R - r_i from every point of a cell whose
   vertices lie within r_i of x_i (the cells beyond a periodic side are not clipped), and it cuts no cell with
   2 r_i < R (SVPHTessBuild_2D() checks that, and takes every image if a cell outgrew R / 2).
   *nleft counts the generators left out by R. */
static PetscErrorCode Generators2D(SVPH svph, PetscReal R, PetscInt *nleft)
{
  SVPHParticles  p  = svph->p;
  SVPHTess      *t  = &svph->tess;
  const PetscInt nl = p->nlocal, n = nl + p->nghost;
  const PetscReal *lo, *hi;
  PetscInt        k = nl;

  PetscFunctionBeginUser;
  *nleft = 0;
  PetscCall(SVPHTessReserveGenerators(t, 2, n, 0));
  PetscCall(SVPHTessGrow((void **)&t->gmap2, &t->gmap2_alloc, n, sizeof(PetscInt)));
  PetscCall(SVPHTessGrow((void **)&t->wimg2, &t->wimg2_alloc, 4 * nl, sizeof(PetscInt)));
  PetscCall(SVPHDomainGetBox(svph->domain, &lo, &hi));
  PetscCall(PetscArraycpy(t->xgen, p->x, 2 * nl));
  PetscCall(PetscArraycpy(t->ggen, p->id, nl));
  for (PetscInt i = 0; i < nl; i++) t->gmap2[i] = i;
  for (PetscInt q = 0; q < 4 * nl; q++) t->wimg2[q] = -1;
  for (PetscInt g = nl; g < n; g++) {
    const PetscInt *sg = &p->sgn[2 * (g - nl)];
    if (sg[0] > 0 && sg[1] > 0) { /* no reflection: a generator, if within R of the box */
      const PetscReal *xg = &p->x[2 * g];
      const PetscReal  out = PetscMax(PetscMax(lo[0] - xg[0], xg[0] - hi[0]), PetscMax(lo[1] - xg[1], xg[1] - hi[1]));
      if (!(out < R)) {
        (*nleft)++;
        continue;
      }
      t->xgen[2 * k]     = p->x[2 * g];
      t->xgen[2 * k + 1] = p->x[2 * g + 1];
      t->ggen[k]         = p->id[g];
      t->gmap2[k++]      = g;
    } else if (g - nl < p->nimage && (sg[0] > 0) != (sg[1] > 0)) { /* a local's mirror across one wall */
      const PetscInt   d = sg[0] < 0 ? 0 : 1, o = 1 - d;
      const PetscReal *off = &p->off[2 * (g - nl)];
      if (off[o] == 0.0 && (off[d] == 2.0 * lo[d] || off[d] == 2.0 * hi[d])) t->wimg2[4 * p->src[g - nl] + 2 * d + (off[d] == 2.0 * hi[d])] = g;
    }
  }
  t->ngen2 = k;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The largest distance of a cell vertex from its generator x[2 c], over the local cells of vc */
static PetscReal LargestCellReach2D(const SVPHVoronoi2DCells *vc, const PetscReal x[])
{
  PetscReal r2 = 0.0;
  for (PetscInt c = 0; c < vc->ncell; c++) {
    const PetscInt   k = vc->cslot[c];
    const PetscReal *xc = &x[2 * c];
    for (PetscInt q = vc->cstart[k]; q < vc->cstart[k + 1]; q++)
      for (PetscInt end = 0; end < 2; end++) {
        const PetscReal *w = &vc->vx[2 * vc->ev[2 * vc->cedge[q] + end]];
        r2 = PetscMax(r2, PetscSqr(w[0] - xc[0]) + PetscSqr(w[1] - xc[1]));
      }
  }
  return PetscSqrtReal(r2);
}

/* The cells' partners in particle numbering, into t->eb2 (vc->eb then points there): generator k of the
   build is particle t->gmap2[k], void v (generator ngen2 + v) is n + v as before, and an edge on a clip side
   that is a wall gets its cell's own mirror across that wall (t->wimg2), where the ghosts hold one: the
   partner it had when the images were triangulated (a cell reaches a wall only within its ghost reach). */
static PetscErrorCode WallPartners2D(SVPH svph, SVPHVoronoi2DCells *vc, PetscInt nclip, const SVPHDomainSide *side)
{
  SVPHParticles    p = svph->p;
  SVPHTess        *t = &svph->tess;
  const PetscInt   nl = p->nlocal, n = nl + p->nghost, ng = t->ngen2;
  const PetscReal *lo, *hi;
  PetscBool        iswall[2][2];

  PetscFunctionBeginUser;
  PetscCall(SVPHDomainGetBox(svph->domain, &lo, &hi));
  PetscCall(SVPHDomainGetWalls(svph->domain, iswall));
  PetscCall(SVPHTessGrow((void **)&t->eb2, &t->eb2_alloc, vc->nedge, sizeof(PetscInt)));
  for (PetscInt e = 0; e < vc->nedge; e++) {
    const PetscInt b = vc->eb[e];
    if (b >= 0) t->eb2[e] = b < ng ? t->gmap2[b] : n + (b - ng);
    else { /* on clip side s: a wall if the side lies on x_d = lo_d (w = 2 d) or hi_d (w = 2 d + 1) of a wall */
      const PetscInt   s = -1 - b;
      const PetscReal *a = side[s].a, *ev = side[s].e;
      PetscInt         w = -1;
      PetscCheck(s < nclip, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Edge %" PetscInt_FMT " on clip side %" PetscInt_FMT " of %" PetscInt_FMT, e, s, nclip);
      for (PetscInt d = 0; d < 2 && w < 0; d++) {
        if (ev[d] != 0.0) continue;
        if (a[d] == lo[d] && iswall[d][0]) w = 2 * d;
        else if (a[d] == hi[d] && iswall[d][1]) w = 2 * d + 1;
      }
      t->eb2[e] = w >= 0 && t->wimg2[4 * vc->ea[e] + w] >= 0 ? t->wimg2[4 * vc->ea[e] + w] : b;
    }
  }
  vc->eb = t->eb2;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The void generators of the first-pass cells vc of the n generators (SVPHTessVoidGenerators(), method.md
   3.2), from the edges of the local cells (their midpoints as face points). The second pass takes
   t->xgen = the ngen2 generators of the first (Generators2D()), then the voids, with the ids t->ggen. */
static PetscErrorCode VoidGenerators2D(SVPH svph, const SVPHVoronoi2DCells *vc, PetscInt nclip, PetscReal tol)
{
  SVPHParticles     p = svph->p;
  SVPHTess         *t = &svph->tess;
  const PetscInt    nl = p->nlocal, m = vc->cstart[nl];
  PetscInt         *start, *nbr, *vstart, *vert;
  PetscReal        *xf;
  PetscMPIInt       size;
  SVPHTessCellFaces cf;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)svph), &size));
  PetscCall(SVPHTessReserveCellFaces(t, nl, m, (PetscBool)(size > 1), 2 * m, 2, &start, &nbr, &vstart, &vert, &xf)); /* the vertex lists: N ranks only */
  for (PetscInt c = 0, q = 0; c < nl; c++) { /* the edges of cell c, counter-clockwise */
    const PetscInt k = vc->cslot[c];
    for (PetscInt qe = vc->cstart[k]; qe < vc->cstart[k + 1]; qe++, q++) {
      const PetscInt   e = vc->cedge[qe];
      const PetscReal *p0 = &vc->vx[2 * vc->ev[2 * e]], *p1 = &vc->vx[2 * vc->ev[2 * e + 1]];
      nbr[q]        = vc->ea[e] == c ? vc->eb[e] : vc->ea[e];
      xf[2 * q]     = 0.5 * (p0[0] + p1[0]); /* the edge midpoint */
      xf[2 * q + 1] = 0.5 * (p0[1] + p1[1]);
      if (size > 1) {
        vert[2 * q]     = vc->ev[2 * e];
        vert[2 * q + 1] = vc->ev[2 * e + 1];
        vstart[q + 1]   = 2 * (q + 1);
      }
    }
    start[c + 1] = q;
  }
  cf = (SVPHTessCellFaces){.nclip = nclip, .start = start, .nbr = nbr, .vstart = vstart, .vert = vert, .xf = xf, .vx = vc->vx};
  PetscCall(SVPHTessVoidGenerators(svph, &cf, tol));
  if (!t->nvoid) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(SVPHTessReserveGenerators(t, 2, t->ngen2 + t->nvoid, t->ngen2));
  PetscCall(PetscArraycpy(t->xgen + 2 * t->ngen2, t->xvoid, 2 * t->nvoid));
  for (PetscInt v = 0; v < t->nvoid; v++) t->ggen[t->ngen2 + v] = t->void_id0 + v;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHTessBuild_2D - the clipped 2D Voronoi cells of the local particles (CGAL), their faces,
   volumes, centroids and the DMPlex dual

   Notes:
   The clip polygon is the domain's (SVPHDomainGetClipPolygon(): the problem's polygon or the tessellation box). Every local
   particle must lie inside it; the error names the particle otherwise.
   With -svph_voids a second pass adds void generators about one spacing beyond every
   open or gapped face (method.md 3.2, SVPHTessVoidGenerators()); their cells are dropped and the faces of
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
  if (nl) {
    /* the periodic images within R = 3 max_i h_i / n_h of the box (about four cell radii of the largest cell);
       all of them if a cell outgrew R / 2 (its largest vertex distance r_i: an image left out could cut it) */
    PetscReal R = 0.0;
    for (PetscInt i = 0; i < nl; i++) R = PetscMax(R, p->h[i]);
    R *= 3.0 / svph->nperh;
    for (PetscInt it = 0;; it++) {
      PetscInt  nleft;
      PetscReal r;
      PetscCall(Generators2D(svph, it ? PETSC_MAX_REAL : R, &nleft));
      PetscCall(SVPHVoronoi2DCompute(t->vor, t->ngen2, nl, t->xgen, t->ggen, svph->domain, tol, &vc));
      if (!nleft) break;
      r = LargestCellReach2D(&vc, p->x);
      if (2.0 * r < R) break;
      PetscCall(PetscInfo(svph, "2D tessellation: a cell reaches %g, beyond half the image depth %g: every periodic image\n", (double)r, (double)R));
    }
    PetscCall(WallPartners2D(svph, &vc, nclip, side));
  }
  else { /* a rank without particles (N ranks): no cells, but it takes part in the gathering of the voids */
    static const PetscInt zero = 0;
    PetscInt              nleft;
    PetscCall(Generators2D(svph, PETSC_MAX_REAL, &nleft));
    PetscCall(PetscMemzero(&vc, sizeof(vc)));
    vc.cstart = &zero;
  }
  t->nvoid = 0;
  if (svph->voids) {
    PetscCall(VoidGenerators2D(svph, &vc, nclip, tol));
    if (t->nvoid && nl) { /* insert the voids only */
      PetscCall(SVPHVoronoi2DComputeAppend(t->vor, t->ngen2 + t->nvoid, nl, t->ngen2, t->xgen, t->ggen, svph->domain, tol, &vc));
      PetscCall(WallPartners2D(svph, &vc, nclip, side));
    }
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
  t->vc2        = vc; /* the plex on demand (SVPHTessGetPlex()) */
  t->plex_stale = PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}
