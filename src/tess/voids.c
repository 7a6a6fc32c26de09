/* voids.c - void generators for free surfaces (method.md 3.2), in 2D and 3D: from the faces of the
   first-pass cells (given per dimension by the tessellation as SVPHTessCellFaces), the candidate points
   one smoothing spacing beyond every open or gapped face, gathered from every rank and thinned in the
   order of their keys, so that the same voids come out on any number of ranks and for any order of the
   particles. */
#include <svph/private/svphimpl.h>

typedef struct {
  PetscReal x[SVPH_MAX_DIM], l; /* the candidate and its spacing */
  PetscReal ida, idb;           /* its key: the id of the cell's particle, and of the particle across the face (-1 - side on the clip region) */
} VoidCandidate;

static int VoidCandidateCompare(const void *a, const void *b)
{
  const VoidCandidate *u = (const VoidCandidate *)a, *v = (const VoidCandidate *)b;
  if (u->ida != v->ida) return u->ida < v->ida ? -1 : 1;
  if (u->idb != v->idb) return u->idb < v->idb ? -1 : 1;
  /* one cell's two faces on the same clip side share the key: their positions order them, so the
     order does not depend on where the candidates came from (one rank or N, any particle order; the
     components beyond the dimension are 0) */
  for (PetscInt d = 0; d < SVPH_MAX_DIM; d++)
    if (u->x[d] != v->x[d]) return u->x[d] < v->x[d] ? -1 : 1;
  return 0;
}

/* Strictly inside the clip region (the 2D polygon's sides, the 3D planes), by more than tol */
static PetscErrorCode ClipInside(SVPHDomain dom, PetscInt dim, const PetscReal x[], PetscReal tol, PetscBool *ok)
{
  PetscFunctionBeginUser;
  *ok = PETSC_TRUE;
  if (dim == 2) {
    const SVPHDomainSide *side;
    PetscInt              nclip;
    PetscCall(SVPHDomainGetClipSides(dom, &nclip, NULL, &side));
    for (PetscInt s = 0; s < nclip && *ok; s++)
      if (!(SVPHDomainSideDistance(&side[s], x) > tol)) *ok = PETSC_FALSE;
  } else {
    const PetscReal *pl;
    PetscInt         np;
    PetscCall(SVPHDomainGetClipPlanes(dom, &np, &pl));
    for (PetscInt s = 0; s < np && *ok; s++)
      if (!(pl[4 * s + 3] - SVPHDot(dim, &pl[4 * s], x) > tol)) *ok = PETSC_FALSE;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*
   SVPHTessVoidGenerators - the void generators of the first-pass cells cf of the n generators (method.md 3.2)

   For every face of a local cell c that reaches the clip region (nbr < 0), or that spans a gap
   (|H_c r| > 2 and |H_o r| > 2 for r = x_c - x_o), a candidate one smoothing spacing out towards the face
   point, x_v = x_c + H_c^{-1} e / n_h, e = (x_f - x_c)/|x_f - x_c|. A candidate must lie strictly inside
   the clip region (this replaces Spheral's convex-hull test: outside the domain a void has no use) and
   no closer than half that spacing to a generator of c's faces. Of the candidates of every rank
   (gathered: they lie on the free surfaces only), taken in the order of their keys (the ids of the
   face's two particles), one is kept unless it lies closer than half its spacing to a void kept
   before. The kept points are t->xvoid[dim nvoid], their ids t->void_id0 + k (n_max + 1 + k) in the key
   order. On N ranks, t->r1[c] is the largest vertex distance of the first-pass cell c.
*/
PetscErrorCode SVPHTessVoidGenerators(SVPH svph, const SVPHTessCellFaces *cf, PetscReal tol)
{
  SVPHParticles   p    = svph->p;
  SVPHTess       *t    = &svph->tess;
  MPI_Comm        comm = PetscObjectComm((PetscObject)svph);
  const PetscInt  dim = svph->dim, nl = p->nlocal, n = p->nlocal + p->nghost, dd = dim * dim, nclip = cf->nclip;
  const PetscReal tau = 2.0;
  PetscInt        nv = 0, nc = 0, nca = 0, ncall;
  PetscMPIInt     size;
  VoidCandidate  *cand = NULL, *all = NULL;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size > 1) { /* the first-pass cells set the voids: their largest vertex distances count in the halo reach (svphstate.c) */
    PetscCall(SVPHTessGrow((void **)&t->r1, &t->r1_alloc, nl, sizeof(PetscReal)));
    for (PetscInt c = 0; c < nl; c++) {
      PetscReal r2 = 0.0;
      for (PetscInt q = cf->start[c]; q < cf->start[c + 1]; q++)
        for (PetscInt k = cf->vstart[q]; k < cf->vstart[q + 1]; k++) {
          PetscReal d2 = 0.0;
          for (PetscInt d = 0; d < dim; d++) d2 += PetscSqr(cf->vx[dim * cf->vert[k] + d] - p->x[dim * c + d]);
          r2 = PetscMax(r2, d2);
        }
      t->r1[c] = PetscSqrtReal(r2);
    }
  }
  for (PetscInt c = 0; c < nl; c++) {
    const PetscReal *xc = &p->x[dim * c], *Hc = &p->H[dd * c];
    for (PetscInt q = cf->start[c]; q < cf->start[c + 1]; q++) {
      const PetscInt   o  = cf->nbr[q];
      const PetscReal *xf = &cf->xf[dim * q];
      PetscReal        ef[SVPH_MAX_DIM], en, Hi[SVPH_MAX_DIM * SVPH_MAX_DIM], xv[SVPH_MAX_DIM] = {0}, l;
      PetscBool        ok;
      if (o >= 0) {
        PetscReal r[SVPH_MAX_DIM], eta[SVPH_MAX_DIM];
        for (PetscInt d = 0; d < dim; d++) r[d] = xc[d] - p->x[dim * o + d];
        SVPHMatVec(dim, Hc, r, eta);
        if (!(SVPHDot(dim, eta, eta) > tau * tau)) continue;
        SVPHMatVec(dim, &p->H[dd * o], r, eta);
        if (!(SVPHDot(dim, eta, eta) > tau * tau)) continue;
      }
      for (PetscInt d = 0; d < dim; d++) ef[d] = xf[d] - xc[d];
      en = PetscSqrtReal(SVPHDot(dim, ef, ef));
      if (!(en > 0.0) || !SVPHSmallInverse(dim, Hc, Hi)) continue;
      for (PetscInt d = 0; d < dim; d++) ef[d] /= en;
      SVPHMatVec(dim, Hi, ef, xv);
      l = PetscSqrtReal(SVPHDot(dim, xv, xv)) / svph->nperh;
      for (PetscInt d = 0; d < dim; d++) xv[d] = xc[d] + xv[d] / svph->nperh;
      PetscCall(ClipInside(svph->domain, dim, xv, tol, &ok));
      for (PetscInt qq = cf->start[c]; qq < cf->start[c + 1] && ok; qq++) {
        const PetscInt oo = cf->nbr[qq];
        PetscReal      d2 = 0.0;
        if (oo < 0) continue;
        for (PetscInt d = 0; d < dim; d++) d2 += PetscSqr(xv[d] - p->x[dim * oo + d]);
        if (d2 < 0.25 * l * l) ok = PETSC_FALSE;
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
      for (PetscInt d = 0; d < SVPH_MAX_DIM; d++) cand[nc].x[d] = xv[d];
      cand[nc].l   = l;
      cand[nc].ida = (PetscReal)p->id[c];
      cand[nc].idb = o >= 0 && o < n ? (PetscReal)p->id[o] : (PetscReal)(o < 0 ? o : -1 - nclip);
      nc++;
    }
  }
  /* every rank's candidates, in key order */
  if (size > 1) {
    const PetscMPIInt rpc = (PetscMPIInt)(sizeof(VoidCandidate) / sizeof(PetscReal));
    PetscMPIInt       lc  = (PetscMPIInt)(rpc * nc), *cnts, *offs;
    PetscCall(PetscMalloc2(size, &cnts, size + 1, &offs));
    PetscCallMPI(MPI_Allgather(&lc, 1, MPI_INT, cnts, 1, MPI_INT, comm));
    offs[0] = 0;
    for (PetscMPIInt r = 0; r < size; r++) offs[r + 1] = offs[r] + cnts[r];
    ncall = offs[size] / rpc;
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
    for (PetscInt v = 0; v < nv && ok; v++) {
      PetscReal d2 = 0.0;
      for (PetscInt d = 0; d < dim; d++) d2 += PetscSqr(all[k].x[d] - t->xvoid[dim * v + d]);
      if (d2 < 0.25 * all[k].l * all[k].l) ok = PETSC_FALSE;
    }
    if (!ok) continue;
    if (dim * (nv + 1) > t->xvoid_alloc) { /* grow, keeping the voids found so far */
      PetscReal *x;
      t->xvoid_alloc = 2 * dim * (nv + 1) + 64;
      PetscCall(PetscMalloc1(t->xvoid_alloc, &x));
      if (nv) PetscCall(PetscArraycpy(x, t->xvoid, dim * nv));
      PetscCall(PetscFree(t->xvoid));
      t->xvoid = x;
    }
    for (PetscInt d = 0; d < dim; d++) t->xvoid[dim * nv + d] = all[k].x[d];
    nv++;
  }
  PetscCall(PetscFree(all));
  t->nvoid = nv;
  if (nv) { /* their ids: n_max + 1 + k */
    PetscInt gmax = 0;
    for (PetscInt i = 0; i < n; i++) gmax = PetscMax(gmax, p->id[i]);
    if (size > 1) {
      PetscInt g;
      PetscCall(MPIU_Allreduce(&gmax, &g, 1, MPIU_INT, MPI_MAX, comm));
      gmax = g;
    }
    t->void_id0 = gmax + 1;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}
