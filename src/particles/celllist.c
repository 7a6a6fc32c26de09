/* celllist.c - uniform-bin neighbour search over all generators (locals and ghosts), dimension as data.
   Bins follow the mean point density (never wider than the largest support); a query scans the bins
   its radius reaches, row by row, over bin-sorted copies of the coordinates. Scatter queries prune by
   each generator's own support kappa h_j (per bin and per candidate) and reuse the candidates of the
   previous query when the next point is near it. Every query returns exactly the generators meeting
   its criterion, in slot order (bins row-major, indices ascending within a bin). */
#include <svph/private/svphimpl.h>

/* Mean points per bin, per dimension. 0 keeps bins as wide as the largest support: in 1D a query then
   scans 2-3 short bins, finer bins measured no faster there, and the neighbour order (hence every
   sum) stays the one of the original cell list. 2D: 4 measured best of 1, 2, 3, 4, 6, 8. */
static const PetscReal CellListFill[SVPH_MAX_DIM] = {0.0, 4.0, 4.0};
/* relative slack of the support test: the kernel is zero beyond |H_j r| >= kappa, and the rounding of
   |H_j r| against |r| / h_j is a few ulps, so a candidate outside (1 + slack) kappa h_j has W_j = 0 */
#define CELLLIST_SLACK 1.0e-10
/* bin-index slack of the span arithmetic (bin indices are below 1e6, so their rounding is far smaller) */
#define CELLLIST_TOL 1.0e-8
/* A scatter query collects the candidates for a pad of this many mean spacings around its point;
   the queries that follow within the pad (consecutive faces are neighbours) only filter them.
   2 measured best of 0.5, 1, 1.5, 2, 3. */
#define CELLLIST_PAD 2.0

static PetscInt BinCoord(const SVPHCellList *cl, PetscInt d, PetscReal xd)
{
  PetscInt c = (PetscInt)((xd - cl->lo[d]) * cl->inv[d]);
  return PetscMin(PetscMax(c, 0), cl->nbin[d] - 1);
}

/*@C
   SVPHCellListBuild - bins the n points x[] (all generators, locals then ghosts)

   Input Parameters:
+  cl - the cell list (reused: its arrays only grow)
.  dim - dimension
.  n - number of points
.  x - coordinates [n*dim]
-  size - the largest search radius (kappa max_j h_j): the bound of scatter queries

   Notes:
   Bins hold CellListFill[dim-1] points on average (1D: as wide as size) and are at most size wide.
   Within a bin the points keep their index order, so every query returns its neighbours in a fixed
   order (bins in row-major order, indices ascending in a bin). The support data of scatter queries
   is derived from the smoothing scales at the first scatter query after a build.

   Level: developer
@*/
PetscErrorCode SVPHCellListBuild(SVPHCellList *cl, PetscInt dim, PetscInt n, const PetscReal x[], PetscReal size)
{
  PetscReal lo[SVPH_MAX_DIM], hi[SVPH_MAX_DIM], w = size, vol = 1.0;
  PetscInt  ntot = 1, nd = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Neighbors, 0, 0, 0, 0));
  PetscCheck(size > 0.0 && PetscIsNormalReal(size), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Neighbour search radius %g must be positive and finite (check the smoothing scales)", (double)size);
  cl->dim = dim;
  for (PetscInt d = 0; d < dim; d++) {
    lo[d] = PETSC_MAX_REAL;
    hi[d] = PETSC_MIN_REAL;
  }
  for (PetscInt i = 0; i < n; i++)
    for (PetscInt d = 0; d < dim; d++) {
      lo[d] = PetscMin(lo[d], x[i * dim + d]);
      hi[d] = PetscMax(hi[d], x[i * dim + d]);
    }
  for (PetscInt d = 0; d < dim; d++)
    if (hi[d] > lo[d]) {
      vol *= hi[d] - lo[d];
      nd++;
    }
  if (CellListFill[dim - 1] > 0.0 && nd > 0 && n > 0) w = PetscMin(size, PetscPowReal(CellListFill[dim - 1] * vol / n, 1.0 / nd));
  for (PetscInt d = 0; d < dim; d++) {
    PetscReal ext = hi[d] - lo[d];
    PetscInt  nb  = (PetscInt)PetscMin(ext / w, 1.0e6) + 1;
    /* keep the bin count bounded by the point count so sparse sets do not allocate huge grids */
    while (dim > 1 && nb > 2 * n + 2) nb /= 2;
    cl->nbin[d] = nb;
    cl->lo[d]   = lo[d];
    cl->inv[d]  = nb / (ext > 0 ? ext * (1.0 + 1e-12) : 1.0);
    if (ext <= 0) cl->inv[d] = 0.0;
    cl->w[d]   = cl->inv[d] > 0 ? 1.0 / cl->inv[d] : 0.0;
    cl->tol[d] = CELLLIST_TOL * cl->w[d] + 4.0 * PETSC_MACHINE_EPSILON * (PetscAbsReal(lo[d]) + PetscAbsReal(hi[d]));
    ntot *= nb;
  }
  cl->size         = size;
  cl->ntot         = ntot;
  cl->n            = n;
  cl->spacing      = nd > 0 && n > 0 ? PetscPowReal(vol / n, 1.0 / nd) : size;
  cl->have_support = PETSC_FALSE;
  cl->cvalid       = PETSC_FALSE;
  cl->have_order   = PETSC_FALSE;
  if (ntot + 1 > cl->nalloc_bins) {
    PetscCall(PetscFree3(cl->start, cl->fill, cl->s1bin));
    PetscCall(PetscMalloc3(ntot + 1, &cl->start, ntot, &cl->fill, ntot, &cl->s1bin));
    cl->nalloc_bins = ntot + 1;
  }
  if (n > cl->nalloc_pts) {
    PetscCall(PetscFree5(cl->idx, cl->bin, cl->xs, cl->s1, cl->s2));
    PetscCall(PetscMalloc5(n, &cl->idx, n, &cl->bin, n * dim, &cl->xs, n, &cl->s1, n, &cl->s2));
    cl->nalloc_pts = n;
  }
  if (cl->nbin[0] > cl->nalloc_gap) {
    PetscCall(PetscFree(cl->gap));
    PetscCall(PetscMalloc1(cl->nbin[0], &cl->gap));
    cl->nalloc_gap = cl->nbin[0];
  }
  PetscCall(PetscArrayzero(cl->start, ntot + 1));
  for (PetscInt i = 0; i < n; i++) {
    PetscInt b = 0;
    for (PetscInt d = dim - 1; d >= 0; d--) b = b * cl->nbin[d] + BinCoord(cl, d, x[i * dim + d]);
    cl->bin[i] = b;
    cl->start[b + 1]++;
  }
  for (PetscInt b = 0; b < ntot; b++) cl->start[b + 1] += cl->start[b];
  PetscCall(PetscArraycpy(cl->fill, cl->start, ntot));
  for (PetscInt i = 0; i < n; i++) {
    const PetscInt k = cl->fill[cl->bin[i]]++;
    cl->idx[k]       = i;
    for (PetscInt d = 0; d < dim; d++) cl->xs[k * dim + d] = x[i * dim + d];
  }
  PetscCall(PetscLogEventEnd(SVPH_Neighbors, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHCellListDestroy(SVPHCellList *cl)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree3(cl->start, cl->fill, cl->s1bin));
  PetscCall(PetscFree5(cl->idx, cl->bin, cl->xs, cl->s1, cl->s2));
  PetscCall(PetscFree(cl->gap));
  PetscCall(PetscFree(cl->cand));
  PetscCall(PetscFree(cl->order));
  PetscCall(PetscFree(cl->boff));
  PetscCall(PetscFree(cl->bidx));
  cl->nalloc_bins = cl->nalloc_pts = cl->nalloc_gap = cl->cand_alloc = cl->order_alloc = cl->boff_alloc = cl->bidx_alloc = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The supports s1 = min(size, (1 + slack) kappa h_j) (squared: s2) in slot order and their maximum
   per bin, from the current smoothing scales (the state update rebuilds the bins after every change of h). */
static PetscErrorCode CellListSupport(SVPHCellList *cl, const PetscReal h[], PetscReal kappa)
{
  const PetscReal size2 = cl->size * cl->size;

  PetscFunctionBeginUser;
  cl->s1max = 0.0;
  for (PetscInt b = 0; b < cl->ntot; b++) {
    PetscReal m = 0.0;
    for (PetscInt k = cl->start[b]; k < cl->start[b + 1]; k++) {
      const PetscReal s = kappa * h[cl->idx[k]];
      cl->s2[k]         = PetscMin(size2, s * s * (1.0 + CELLLIST_SLACK));
      cl->s1[k]         = PetscSqrtReal(cl->s2[k]);
      m                 = PetscMax(m, cl->s1[k]);
    }
    cl->s1bin[b] = m;
    cl->s1max    = PetscMax(cl->s1max, m);
  }
  cl->have_support = PETSC_TRUE;
  cl->cvalid       = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* distance from xd to bin c along d, less the rounding slack (0 inside) */
static inline PetscReal BinGap(const SVPHCellList *cl, PetscInt d, PetscInt c, PetscReal xd)
{
  const PetscReal blo = cl->lo[d] + c * cl->w[d], g = PetscMax(blo - xd, xd - (blo + cl->w[d]));
  return PetscMax(g - cl->tol[d], 0.0);
}

/* bins [*c0, *c1] along d that meet [xd - r, xd + r]; PETSC_FALSE if none */
static inline PetscBool BinSpan(const SVPHCellList *cl, PetscInt d, PetscReal xd, PetscReal r, PetscInt *c0, PetscInt *c1)
{
  const PetscReal nb = (PetscReal)cl->nbin[d];
  PetscReal       a  = PetscFloorReal((xd - r - cl->lo[d]) * cl->inv[d] - CELLLIST_TOL), b = PetscFloorReal((xd + r - cl->lo[d]) * cl->inv[d] + CELLLIST_TOL);
  if (cl->inv[d] == 0.0) a = b = 0.0;
  if (!(b >= 0.0 && a < nb)) return PETSC_FALSE;
  *c0 = (PetscInt)PetscMax(a, 0.0);
  *c1 = (PetscInt)PetscMin(b, nb - 1.0);
  return PETSC_TRUE;
}

static PetscErrorCode GrowInt(PetscInt **a, PetscInt *nalloc, PetscInt keep, PetscInt need)
{
  PetscFunctionBeginUser;
  if (need > *nalloc) {
    const PetscInt na = PetscMax(2 * *nalloc, need + 64);
    PetscInt      *b;
    PetscCall(PetscMalloc1(na, &b));
    if (keep) PetscCall(PetscArraycpy(b, *a, keep));
    PetscCall(PetscFree(*a));
    *a      = b;
    *nalloc = na;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static inline PetscReal Dist2(PetscInt dim, const PetscReal a[], const PetscReal b[])
{
  PetscReal d2 = 0.0;
  for (PetscInt d = 0; d < dim; d++) d2 += (a[d] - b[d]) * (a[d] - b[d]);
  return d2;
}

/* The inner loops, called with a literal dim through CELLLIST_DIM so that the compiler unrolls them;
   out[] must hold one more entry than the loop can keep (the store is unconditional). */
#define CELLLIST_DIM(dim, F, ...) ((dim) == 1 ? F(1, __VA_ARGS__) : (dim) == 2 ? F(2, __VA_ARGS__) : F(3, __VA_ARGS__))

/* slots k0 <= k < k1 with |xq - x_k|^2 < rg2 */
static inline PetscInt KeepGather(PetscInt dim, const PetscReal xs[], const PetscReal xq[], PetscReal rg2, PetscInt k0, PetscInt k1, PetscInt out[], PetscInt cnt)
{
  for (PetscInt k = k0; k < k1; k++) {
    out[cnt] = k;
    cnt += Dist2(dim, xq, &xs[k * dim]) < rg2;
  }
  return cnt;
}

/* slots k0 <= k < k1 with |xq - x_k| < max(rg, s1_k) + pad, up to the slack */
static inline PetscInt KeepScatter(PetscInt dim, const PetscReal xs[], const PetscReal s1[], const PetscReal xq[], PetscReal rg, PetscReal pad, PetscInt k0, PetscInt k1, PetscInt out[], PetscInt cnt)
{
  for (PetscInt k = k0; k < k1; k++) {
    const PetscReal t = PetscMax(rg, s1[k]) + pad;
    out[cnt]          = k;
    cnt += Dist2(dim, xq, &xs[k * dim]) < t * t * (1.0 + CELLLIST_SLACK);
  }
  return cnt;
}

/* the points of the candidate slots cand[] with |xq - x_k|^2 < max(rg2, s2_k), in candidate order */
static inline PetscInt KeepRefine(PetscInt dim, const PetscReal xs[], const PetscReal s2[], const PetscInt idx[], const PetscInt cand[], PetscInt ncand, const PetscReal xq[], PetscReal rg2, PetscInt out[])
{
  PetscInt cnt = 0;
  for (PetscInt c = 0; c < ncand; c++) {
    const PetscInt k = cand[c];
    out[cnt]         = idx[k];
    cnt += Dist2(dim, xq, &xs[k * dim]) < PetscMax(rg2, s2[k]);
  }
  return cnt;
}

/* The slots k, ascending, of every point with |xq - x_k|^2 < rg^2 (gather, pad 0), or with
   |xq - x_k| < max(rg, s1_k) + pad (scatter, up to a relative slack), into cl->cand. Rows (bins along
   d >= 1) and the bins along d = 0 are visited in order, each only if its gap is below the bound. */
static PetscErrorCode Scan(SVPHCellList *cl, const PetscReal xq[], PetscReal rg, PetscReal pad, PetscBool scatter)
{
  const PetscInt   dim = cl->dim;
  const PetscReal  rg2 = rg * rg, R = scatter ? (PetscMax(rg, cl->s1max) + pad) * (1.0 + CELLLIST_SLACK) : rg, R2 = R * R;
  const PetscReal *xs  = cl->xs;
  PetscInt         lo[SVPH_MAX_DIM], hi[SVPH_MAX_DIM], c[SVPH_MAX_DIM], cnt = 0;

  PetscFunctionBeginUser;
  cl->ncand = 0;
  for (PetscInt d = 0; d < dim; d++) {
    if (!BinSpan(cl, d, xq[d], R, &lo[d], &hi[d])) PetscFunctionReturn(PETSC_SUCCESS);
    c[d] = lo[d];
  }
  for (PetscInt c0 = lo[0]; c0 <= hi[0]; c0++) {
    const PetscReal g = BinGap(cl, 0, c0, xq[0]);
    cl->gap[c0 - lo[0]] = g * g;
  }
  for (;;) {
    PetscReal g2 = 0.0;
    PetscInt  row = 0, a0, a1;
    for (PetscInt d = dim - 1; d >= 1; d--) {
      const PetscReal g = BinGap(cl, d, c[d], xq[d]);
      g2 += g * g;
      row = row * cl->nbin[d] + c[d];
    }
    row *= cl->nbin[0];
    if (g2 < R2 && BinSpan(cl, 0, xq[0], PetscSqrtReal(R2 - g2), &a0, &a1)) {
      a0 = PetscMax(a0, lo[0]);
      a1 = PetscMin(a1, hi[0]);
      PetscCall(GrowInt(&cl->cand, &cl->cand_alloc, cnt, cnt + cl->start[row + a1 + 1] - cl->start[row + a0] + 1));
      if (!scatter) cnt = CELLLIST_DIM(dim, KeepGather, xs, xq, rg2, cl->start[row + a0], cl->start[row + a1 + 1], cl->cand, cnt);
      else
        for (PetscInt c0 = a0; c0 <= a1; c0++) {
          const PetscInt  b = row + c0;
          const PetscReal t = PetscMax(rg, cl->s1bin[b]) + pad;
          if (g2 + cl->gap[c0 - lo[0]] < t * t * (1.0 + CELLLIST_SLACK)) cnt = CELLLIST_DIM(dim, KeepScatter, xs, cl->s1, xq, rg, pad, cl->start[b], cl->start[b + 1], cl->cand, cnt);
        }
    }
    {
      PetscInt d = 1;
      while (d < dim && ++c[d] > hi[d]) {
        c[d] = lo[d];
        d++;
      }
      if (d >= dim) break;
    }
  }
  cl->ncand = cnt;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Gather query at xq into out[at ..] (grown as needed); returns the count */
static PetscErrorCode QueryGather(SVPHCellList *cl, const PetscReal xq[], PetscReal r, PetscInt **out, PetscInt *nalloc, PetscInt at, PetscInt *n)
{
  PetscFunctionBeginUser;
  PetscCall(Scan(cl, xq, r, 0.0, PETSC_FALSE));
  cl->cvalid = PETSC_FALSE; /* cand now holds this gather list */
  PetscCall(GrowInt(out, nalloc, at, at + cl->ncand));
  for (PetscInt c = 0; c < cl->ncand; c++) (*out)[at + c] = cl->idx[cl->cand[c]];
  *n = cl->ncand;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Scatter query at xq with gather radius r into out[at ..] (grown as needed); returns the count */
static PetscErrorCode QueryScatter(SVPHCellList *cl, const PetscReal xq[], PetscReal r, PetscInt **out, PetscInt *nalloc, PetscInt at, PetscInt *n)
{
  const PetscInt  dim = cl->dim;
  const PetscReal rg2 = PetscMin(cl->size * cl->size, r * r * (1.0 + CELLLIST_SLACK));

  PetscFunctionBeginUser;
  /* the candidates of the last anchor serve every query within its pad that needs no larger gather radius */
  if (!(cl->cvalid && rg2 <= cl->crg2 && Dist2(dim, xq, cl->cx) <= cl->cpad * cl->cpad * (1.0 - CELLLIST_SLACK))) {
    cl->cpad = CELLLIST_PAD * cl->spacing;
    cl->crg2 = rg2;
    for (PetscInt d = 0; d < dim; d++) cl->cx[d] = xq[d];
    PetscCall(Scan(cl, xq, PetscSqrtReal(rg2), cl->cpad, PETSC_TRUE));
    cl->cvalid = PETSC_TRUE;
  }
  PetscCall(GrowInt(out, nalloc, at, at + cl->ncand + 1));
  *n = CELLLIST_DIM(dim, KeepRefine, cl->xs, cl->s2, cl->idx, cl->cand, cl->ncand, xq, rg2, *out + at);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHNeighbors - gather search: all generators within distance r of the point xq

   Input Parameters:
+  svph - the solver (its cell list is current)
.  xq - the query point
-  r - the radius (any: the query scans as many bins as r needs)

   Output Parameters:
+  n - number found
-  idx - their indices (a buffer owned by svph, valid until the next call), in slot order

   Level: developer

.seealso: `SVPHNeighborsScatter()`, `SVPHNeighborsBatch()`, `SVPHCellListBuild()`
@*/
PetscErrorCode SVPHNeighbors(SVPH svph, const PetscReal xq[], PetscReal r, PetscInt *n, PetscInt **idx)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Neighbors, 0, 0, 0, 0));
  PetscCall(QueryGather(&svph->cl, xq, r, &svph->nbr, &svph->nbr_alloc, 0, n));
  *idx = svph->nbr;
  PetscCall(PetscLogEventEnd(SVPH_Neighbors, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHNeighborsScatter - scatter (or gather-scatter) search: the generators j whose own support
   reaches xq, |xq - x_j| < kappa h_j, or that lie within the gather radius r of xq

   Input Parameters:
+  svph - the solver (its cell list and smoothing scales are current)
.  xq - the query point
-  r - gather radius (0: pure scatter, as for W_j(x_f) at a face; kappa h_i for an SPH pair)

   Output Parameters:
+  n - number found
-  idx - their indices (a buffer owned by svph, valid until the next call), in slot order

   Notes:
   The result is every generator within the cell-list radius (kappa max h) of xq for which W_j(xq)
   or (r > 0) W_i can be nonzero, with a relative slack of 1e-10: callers keep their exact kernel
   test and get the same neighbours, in the same relative order, as from SVPHNeighbors() at the full
   cell-list radius. The support is kappa h_j (H_j = I/h_j, as the smoothing scales are set).

   Level: developer

.seealso: `SVPHNeighbors()`, `SVPHNeighborsBatch()`, `SVPHCellListBuild()`
@*/
PetscErrorCode SVPHNeighborsScatter(SVPH svph, const PetscReal xq[], PetscReal r, PetscInt *n, PetscInt **idx)
{
  SVPHCellList *cl = &svph->cl;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Neighbors, 0, 0, 0, 0));
  if (!cl->have_support) PetscCall(CellListSupport(cl, svph->p->h, svph->kernel->kappa));
  PetscCall(QueryScatter(cl, xq, r, &svph->nbr, &svph->nbr_alloc, 0, n));
  *idx = svph->nbr;
  PetscCall(PetscLogEventEnd(SVPH_Neighbors, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHNeighborsBatch - the searches of SVPHNeighbors() (gather) or SVPHNeighborsScatter() for nq
   points at once, as lists in compressed rows

   Input Parameters:
+  svph - the solver
.  nq - number of query points
.  xq - the points [nq*dim]
.  r - their gather radii [nq] (NULL: all 0, for scatter)
-  scatter - scatter (PETSC_TRUE) or gather search

   Output Parameters:
+  off - [nq+1] offsets: the neighbours of point q are idx[off[q] .. off[q+1])
-  idx - the neighbours, each list in slot order (both buffers owned by the cell list, valid until the
         next batch or cell-list build)

   Notes:
   One log event for the whole batch: a face loop pays the event once per batch, not once per face.

   Level: developer

.seealso: `SVPHNeighbors()`, `SVPHNeighborsScatter()`
@*/
PetscErrorCode SVPHNeighborsBatch(SVPH svph, PetscInt nq, const PetscReal xq[], const PetscReal r[], PetscBool scatter, const PetscInt **off, const PetscInt **idx)
{
  SVPHCellList  *cl  = &svph->cl;
  const PetscInt dim = cl->dim;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Neighbors, 0, 0, 0, 0));
  PetscCheck(scatter || r, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "A gather search needs its radii");
  if (scatter && !cl->have_support) PetscCall(CellListSupport(cl, svph->p->h, svph->kernel->kappa));
  PetscCall(GrowInt(&cl->boff, &cl->boff_alloc, 0, nq + 1));
  cl->boff[0] = 0;
  for (PetscInt q = 0; q < nq; q++) {
    PetscInt m = 0;
    if (scatter) PetscCall(QueryScatter(cl, &xq[q * dim], r ? r[q] : 0.0, &cl->bidx, &cl->bidx_alloc, cl->boff[q], &m));
    else PetscCall(QueryGather(cl, &xq[q * dim], r[q], &cl->bidx, &cl->bidx_alloc, cl->boff[q], &m));
    cl->boff[q + 1] = cl->boff[q] + m;
  }
  *off = cl->boff;
  *idx = cl->bidx;
  PetscCall(PetscLogEventEnd(SVPH_Neighbors, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHNeighborsLocalOrder - the local particles in slot order (along the bin rows), for loops whose
   queries should follow one another in space

   Output Parameter:
.  order - the nlocal local indices (owned by the cell list, valid until the next build)

   Notes:
   In 1D the locals are ordered by position, and so is this list: it is then the index order.

   Level: developer
@*/
PetscErrorCode SVPHNeighborsLocalOrder(SVPH svph, const PetscInt **order)
{
  SVPHCellList  *cl = &svph->cl;
  const PetscInt nl = svph->p->nlocal;

  PetscFunctionBeginUser;
  if (!cl->have_order) {
    PetscInt m = 0;
    PetscCall(GrowInt(&cl->order, &cl->order_alloc, 0, nl));
    for (PetscInt k = 0; k < cl->n; k++)
      if (cl->idx[k] < nl) cl->order[m++] = cl->idx[k];
    PetscCheck(m == nl, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "The cell list holds %" PetscInt_FMT " of the %" PetscInt_FMT " local particles", m, nl);
    cl->have_order = PETSC_TRUE;
  }
  *order = cl->order;
  PetscFunctionReturn(PETSC_SUCCESS);
}
