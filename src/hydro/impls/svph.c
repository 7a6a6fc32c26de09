/* svph.c - faceted SVPH (Owen 2013; method.md 3-5): face pressure P_f = N_f sum_j V_j (1 + B_f.r_fj) W_fj P_j
   from the particles whose support covers the face point (eq. 4.3-4.4), face force
   F_af = -(P_f I + Q_f) A_f (5.1), cell velocity gradient G_i = (1/V_i) sum_f v_f (x) S_if (5.2),
   face-summed Voronoi density (5.3), XSVPH and centroidal motion (5.6), mesh ideal H (2.5). */
#include <svph/private/smoothingimpl.h>

/* relative round-off margin of the opening switch (-svph_visc_opening): far above the round-off of the
   velocities that N ranks accumulate differently, far below any physical separation speed */
#define SVPH_OPENING_ROUNDOFF 1e-10

/* faces per batched stencil search (one log event per batch; 64 and up measured alike) */
#define SVPH_FACE_BATCH 64

/* The face stencils (members j and weights psi_j = V_j W_j(x_f)) of the last density sum, kept for the
   rates evaluated next at the same state (the first evaluation of the following step: the same generators,
   smoothing scales, volumes and faces), which copy them instead of searching and weighing again. The
   inputs of the stencils as recorded (positions, H, h, V of every generator; face points and particles)
   are kept with them and compared bit for bit before any reuse, so a reused stencil is the one the
   search would give. */
typedef struct {
  PetscBool  on;         /* -svph_stencil_cache */
  PetscBool  valid;
  PetscInt   n, nface;   /* generators (locals + ghosts) and faces of the recording */
  PetscInt  *off, *j;    /* the stencil of face f: j[off[f] .. off[f + 1]) */
  PetscReal *w;          /* its psi_j */
  PetscBool *empty;      /* the face had no support: the two-particle stencil (counted again when reused) */
  PetscReal *state;      /* x, H, h, vol of the generators, then the face points */
  PetscInt  *fab;        /* fa, fb of the faces */
  PetscReal  reach;      /* -svph_stencil_reach of the recording */
  PetscInt   off_alloc, j_alloc, state_alloc, fab_alloc;
} StencilCache;

typedef struct {
  PetscReal      *sumA, *sumAQ, *sumAdv; /* per local cell: sum A_f, sum A_f Q_f (dim x dim), sum A_f (v_f - v_i) */
  PetscReal      *w;                     /* stencil weights buffer */
  PetscInt       *j;                     /* stencil members buffer */
  PetscReal      *hdiag;                 /* tensor viscosity: per generator the diagonal of H^-1 (h where H is singular) */
  PetscInt        nalloc, walloc, halloc;
  PetscInt        f0, f1;                /* faces [f0, f1) of the current batched search, with */
  const PetscInt *boff, *bidx;           /* their candidate lists (SVPHNeighborsBatch) */
  StencilCache    cache;                 /* the density sum's stencils */
} Method_SVPH;

static PetscErrorCode Reserve(Method_SVPH *s, PetscInt nl, PetscInt dim, PetscInt nw)
{
  PetscFunctionBeginUser;
  if (nl > s->nalloc) {
    PetscCall(PetscFree3(s->sumA, s->sumAQ, s->sumAdv));
    PetscCall(PetscMalloc3(2 * nl, &s->sumA, 2 * nl * dim * dim, &s->sumAQ, 2 * nl * dim, &s->sumAdv));
    s->nalloc = 2 * nl;
  }
  if (nw > s->walloc) {
    PetscCall(PetscFree2(s->w, s->j));
    PetscCall(PetscMalloc2(2 * nw, &s->w, 2 * nw, &s->j));
    s->walloc = 2 * nw;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* psi_j = V_j W_j(x_f) of the candidates c[], keeping (in order) those with W_j > 0 in j[], w[]; called
   with a literal dim so that the kernel evaluation is unrolled (the arithmetic is the same). hcap > 0
   (-svph_stencil_reach): a member whose h_j exceeds hcap is weighted with H_j h_j/hcap, its kernel shrunk
   to the largest principal scale hcap (the same shape), so that it reaches no farther than hcap kappa. */
static inline PetscInt StencilWeights(PetscInt dim, const struct _n_SVPHKernel *kernel, SVPHParticles p, const PetscReal xf[], PetscInt nc, const PetscInt c[], PetscInt j[], PetscReal w[], PetscReal hcap)
{
  PetscInt m = 0;
  for (PetscInt k = 0; k < nc; k++) {
    const PetscInt jk = c[k];
    PetscReal      r[SVPH_MAX_DIM], W;
    for (PetscInt d = 0; d < dim; d++) r[d] = xf[d] - p->x[jk * dim + d];
    if (hcap > 0.0 && p->h[jk] > hcap) {
      PetscReal Hc[SVPH_MAX_DIM * SVPH_MAX_DIM];
      for (PetscInt d = 0; d < dim * dim; d++) Hc[d] = p->H[jk * dim * dim + d] * (p->h[jk] / hcap);
      W = SVPHKernelAt(kernel, dim, Hc, r, NULL);
    } else W = SVPHKernelAt(kernel, dim, &p->H[jk * dim * dim], r, NULL);
    if (W > 0.0) {
      j[m]   = jk;
      w[m++] = p->vol[jk] * W;
    }
  }
  return m;
}

/* Start of a face loop: no batched search yet (the tessellation and the cell list may be new). */
static void FaceStencilReset(Method_SVPH *s)
{
  s->f0 = s->f1 = 0;
}

/* The stencil J_f = { j : |H_j (x_f - x_j)| < kappa } of face f and its weights psi_j = V_j W_j(x_f)
   (buffers of the method, valid until the next call). The candidates, every j whose support kappa h_j
   reaches x_f (a superset of J_f, in the cell-list order), are searched for SVPH_FACE_BATCH faces at a
   time; W_j > 0 decides. The face loop visits f in increasing order after FaceStencilReset(). */
static PetscErrorCode FaceStencil(SVPH svph, Method_SVPH *s, PetscInt f, PetscInt *n, PetscInt **idx)
{
  SVPHParticles    p   = svph->p;
  const SVPHTess  *t   = &svph->tess;
  const PetscInt   dim = svph->dim;
  const PetscReal *xf  = &t->fx[f * dim];
  PetscInt         nc;
  const PetscInt  *c;
  PetscReal        hcap = 0.0;

  PetscFunctionBeginUser;
  if (f < s->f0 || f >= s->f1) {
    s->f0 = f;
    s->f1 = PetscMin(f + SVPH_FACE_BATCH, t->nface);
    PetscCall(SVPHNeighborsBatch(svph, s->f1 - s->f0, xf, NULL, PETSC_TRUE, &s->boff, &s->bidx));
  }
  c  = &s->bidx[s->boff[f - s->f0]];
  nc = s->boff[f - s->f0 + 1] - s->boff[f - s->f0];
  PetscCall(Reserve(s, 0, dim, nc));
  if (svph->stencil_reach > 0.0) { /* no member reaches farther than c times the larger h of the face's two particles */
    const PetscInt a = t->fa[f], o = t->fb[f] >= 0 ? t->fb[f] : a;
    hcap = svph->stencil_reach * PetscMax(p->h[a], p->h[o]);
  }
  if (dim == 1) *n = StencilWeights(1, svph->kernel, p, xf, nc, c, s->j, s->w, hcap);
  else if (dim == 2) *n = StencilWeights(2, svph->kernel, p, xf, nc, c, s->j, s->w, hcap);
  else *n = StencilWeights(3, svph->kernel, p, xf, nc, c, s->j, s->w, hcap);
  if (*n == 0) { /* no support reaches the face (h bounded by -svph_hmax below the cell size): its two particles, by volume */
    const PetscInt a = t->fa[f], o = t->fb[f] >= 0 ? t->fb[f] : a;
    PetscCall(Reserve(s, 0, dim, 2));
    s->j[0] = a;
    s->w[0] = p->vol[a];
    s->j[1] = o;
    s->w[1] = p->vol[o];
    *n      = 2;
    svph->nempty++;
  }
  *idx = s->j;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The stencil inputs of the current state, in the order StencilCache.state holds them: x, H, h, vol of
   the n generators, then the face points (into st, if not NULL; the count in *nst) */
static PetscErrorCode StencilInputs(SVPH svph, PetscReal *st, PetscInt *nst)
{
  SVPHParticles   p   = svph->p;
  const SVPHTess *t   = &svph->tess;
  const PetscInt  dim = svph->dim, n = p->nlocal + p->nghost;

  PetscFunctionBeginUser;
  *nst = n * (dim + dim * dim + 2) + t->nface * dim;
  if (st) {
    PetscCall(PetscArraycpy(st, p->x, n * dim));
    st += n * dim;
    PetscCall(PetscArraycpy(st, p->H, n * dim * dim));
    st += n * dim * dim;
    PetscCall(PetscArraycpy(st, p->h, n));
    st += n;
    PetscCall(PetscArraycpy(st, p->vol, n));
    st += n;
    PetscCall(PetscArraycpy(st, t->fx, t->nface * dim));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Does the cache hold the stencils of the current state (every input bit-equal)? */
static PetscErrorCode StencilCacheMatch(SVPH svph, const StencilCache *c, PetscBool *match)
{
  SVPHParticles    p   = svph->p;
  const SVPHTess  *t   = &svph->tess;
  const PetscInt   dim = svph->dim, n = p->nlocal + p->nghost;
  const PetscReal *st  = c->state;
  PetscBool        eq  = PETSC_FALSE;

  PetscFunctionBeginUser;
  *match = PETSC_FALSE;
  if (!c->valid || c->n != n || c->nface != t->nface || c->reach != svph->stencil_reach) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscArraycmp(st, p->x, n * dim, &eq)); /* positions first: they differ at every other evaluation */
  if (!eq) PetscFunctionReturn(PETSC_SUCCESS);
  st += n * dim;
  PetscCall(PetscArraycmp(st, p->H, n * dim * dim, &eq));
  if (!eq) PetscFunctionReturn(PETSC_SUCCESS);
  st += n * dim * dim;
  PetscCall(PetscArraycmp(st, p->h, n, &eq));
  if (!eq) PetscFunctionReturn(PETSC_SUCCESS);
  st += n;
  PetscCall(PetscArraycmp(st, p->vol, n, &eq));
  if (!eq) PetscFunctionReturn(PETSC_SUCCESS);
  st += n;
  PetscCall(PetscArraycmp(st, t->fx, t->nface * dim, &eq));
  if (!eq) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscArraycmp(c->fab, t->fa, t->nface, &eq));
  if (!eq) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscArraycmp(c->fab + t->nface, t->fb, t->nface, &eq));
  *match = eq;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Start recording the stencils of the current state */
static PetscErrorCode StencilCacheBegin(SVPH svph, StencilCache *c)
{
  const SVPHTess *t = &svph->tess;
  PetscInt        nst;

  PetscFunctionBeginUser;
  c->valid = PETSC_FALSE;
  PetscCall(StencilInputs(svph, NULL, &nst));
  if (nst > c->state_alloc) {
    PetscCall(PetscFree(c->state));
    c->state_alloc = nst + nst / 4;
    PetscCall(PetscMalloc1(c->state_alloc, &c->state));
  }
  if (t->nface + 1 > c->off_alloc) {
    PetscCall(PetscFree2(c->off, c->empty));
    c->off_alloc = t->nface + t->nface / 4 + 1;
    PetscCall(PetscMalloc2(c->off_alloc, &c->off, c->off_alloc, &c->empty));
  }
  if (2 * t->nface > c->fab_alloc) {
    PetscCall(PetscFree(c->fab));
    c->fab_alloc = 2 * t->nface + t->nface / 2;
    PetscCall(PetscMalloc1(c->fab_alloc, &c->fab));
  }
  PetscCall(StencilInputs(svph, c->state, &nst));
  PetscCall(PetscArraycpy(c->fab, t->fa, t->nface));
  PetscCall(PetscArraycpy(c->fab + t->nface, t->fb, t->nface));
  c->n      = svph->p->nlocal + svph->p->nghost;
  c->nface  = t->nface;
  c->reach  = svph->stencil_reach;
  c->off[0] = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Record the stencil of face f (the faces in increasing order from 0) */
static PetscErrorCode StencilCacheAdd(StencilCache *c, PetscInt f, PetscInt n, const PetscInt idx[], const PetscReal w[], PetscBool empty)
{
  const PetscInt o = c->off[f];

  PetscFunctionBeginUser;
  if (o + n > c->j_alloc) {
    const PetscInt na = PetscMax(2 * c->j_alloc, o + n + 1024);
    PetscInt      *j;
    PetscReal     *ww;
    PetscCall(PetscMalloc2(na, &j, na, &ww));
    PetscCall(PetscArraycpy(j, c->j, o));
    PetscCall(PetscArraycpy(ww, c->w, o));
    PetscCall(PetscFree2(c->j, c->w));
    c->j       = j;
    c->w       = ww;
    c->j_alloc = na;
  }
  PetscCall(PetscArraycpy(c->j + o, idx, n));
  PetscCall(PetscArraycpy(c->w + o, w, n));
  c->off[f + 1] = o + n;
  c->empty[f]   = empty;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The recorded stencil of face f, as FaceStencil() gives it (the weights copied to the method's buffer) */
static PetscErrorCode StencilCacheGet(SVPH svph, Method_SVPH *s, PetscInt f, PetscInt *n, PetscInt **idx)
{
  const StencilCache *c = &s->cache;

  PetscFunctionBeginUser;
  *n = c->off[f + 1] - c->off[f];
  PetscCall(Reserve(s, 0, svph->dim, *n));
  PetscCall(PetscArraycpy(s->w, c->w + c->off[f], *n));
  *idx = c->j + c->off[f];
  if (c->empty[f]) svph->nempty++;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Normalised (and optionally linearly corrected) weights, in place: w_j <- N_f (1 + B_f.r_fj) psi_j (method.md 4.4) */
static PetscErrorCode FaceWeights(SVPH svph, PetscInt f, PetscInt n, const PetscInt idx[], PetscReal w[])
{
  const PetscReal *xf = &svph->tess.fx[f * svph->dim];
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim;
  PetscReal      M0 = 0.0, M1[SVPH_MAX_DIM] = {0}, M2[SVPH_MAX_DIM * SVPH_MAX_DIM] = {0}, B[SVPH_MAX_DIM] = {0}, N;

  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < n; k++) M0 += w[k];
  if (!(M0 > 0.0)) {
    const PetscInt a = svph->tess.fa[f], b = svph->tess.fb[f], gb = b < 0 ? -1 : p->id[b];
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "Face at x = (%g, %g, %g) between particle %" PetscInt_FMT " (h %g) and %s %" PetscInt_FMT " (h %g) has an empty kernel stencil (smoothing scales too small?)", (double)xf[0], dim > 1 ? (double)xf[1] : 0.0, dim > 2 ? (double)xf[2] : 0.0, p->id[a], (double)p->h[a], b >= p->nlocal ? "the image of particle" : "particle", gb, b >= 0 ? (double)p->h[b] : 0.0);
  }
  if (svph->linear_consistent) {
    for (PetscInt k = 0; k < n; k++) {
      const PetscInt j = idx[k];
      PetscReal      r[SVPH_MAX_DIM];
      for (PetscInt d = 0; d < dim; d++) r[d] = xf[d] - p->x[j * dim + d];
      for (PetscInt d = 0; d < dim; d++) {
        M1[d] += w[k] * r[d];
        for (PetscInt e = 0; e < dim; e++) M2[d * dim + e] += w[k] * r[d] * r[e];
      }
    }
    /* relative degeneracy test (method.md 4.4 recommends it over Spheral's absolute 1e-30) */
    {
      PetscReal inv[SVPH_MAX_DIM * SVPH_MAX_DIM];
      if (SVPHSmallInverse(dim, M2, inv)) {
        SVPHMatVec(dim, inv, M1, B);
        for (PetscInt d = 0; d < dim; d++) B[d] = -B[d];
      }
    }
    for (PetscInt k = 0; k < n; k++) {
      const PetscInt j = idx[k];
      PetscReal      r[SVPH_MAX_DIM];
      for (PetscInt d = 0; d < dim; d++) r[d] = xf[d] - p->x[j * dim + d];
      w[k] *= 1.0 + SVPHDot(dim, B, r);
    }
  }
  /* corrected normalisation N_f = 1/sum (1 + B.r) psi restores the partition of unity; Spheral used 1/M0 */
  if (svph->rk_corrected) {
    N = 0.0;
    for (PetscInt k = 0; k < n; k++) N += w[k];
    N = 1.0 / N;
  } else N = 1.0 / M0;
  for (PetscInt k = 0; k < n; k++) w[k] *= N;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* One side K (gamma g, rho, P, c) of the Riemann pressure function at p (Toro 4.6-4.8), f_K(p) and p f_K'(p):
   a shock if p > P_K (also for a cold side, P_K = 0: f = sqrt(A p)), else a rarefaction */
static inline void ContactSide(PetscReal g, PetscReal rho, PetscReal P, PetscReal c, PetscReal p, PetscReal *f, PetscReal *pdf)
{
  if (p > P) {
    const PetscReal A = 2.0 / ((g + 1.0) * rho), B = (g - 1.0) / (g + 1.0) * P, r = PetscSqrtReal(A / (p + B));
    *f   = (p - P) * r;
    *pdf = p * r * (1.0 - 0.5 * (p - P) / (p + B));
  } else {
    const PetscReal z = 0.5 * (g - 1.0) / g, t = PetscPowReal(p / P, z);
    *f   = 2.0 * c / (g - 1.0) * (t - 1.0);
    *pdf = c / g * t;
  }
}

/* The static-contact pressure of a face: the pressure p* at which the states of its two particles, brought
   into contact at rest (the Riemann problem without the velocity jump, whose dissipation the viscosity
   supplies), balance: f_a(p*) + f_b(p*) = 0, between min and max of P_a, P_b. Newton in log p, safeguarded
   by bisection. gamma_K = rho_K c_K^2/P_K (a cold side takes the other's). */
static PetscReal StaticContactPressure(PetscReal rhoa, PetscReal Pa, PetscReal ca, PetscReal rhob, PetscReal Pb, PetscReal cb)
{
  const PetscReal Pmin = PetscMin(Pa, Pb), Pmax = PetscMax(Pa, Pb);
  PetscReal       ga = Pa > 0.0 ? rhoa * ca * ca / Pa : 0.0, gb = Pb > 0.0 ? rhob * cb * cb / Pb : 0.0, lo, hi, s;
  if (!(Pmax > 0.0)) return 0.0;
  if (!(ga > 1.0)) ga = gb;
  if (!(gb > 1.0)) gb = ga;
  lo = PetscLogReal(PetscMax(Pmin, 1e-300 * Pmax));
  hi = PetscLogReal(Pmax);
  s  = 0.5 * (lo + hi);
  for (PetscInt it = 0; it < 100 && hi - lo > 1e-12; it++) {
    const PetscReal p = PetscExpReal(s);
    PetscReal       fa, da, fb, db, F, sn;
    ContactSide(ga, rhoa, Pa, ca, p, &fa, &da);
    ContactSide(gb, rhob, Pb, cb, p, &fb, &db);
    F = fa + fb;
    if (F > 0.0) hi = s;
    else lo = s;
    sn = s - F / (da + db);
    if (!(sn > lo && sn < hi)) sn = 0.5 * (lo + hi); /* bisection when Newton leaves the bracket */
    if (PetscAbsReal(sn - s) < 1e-12) return PetscExpReal(sn);
    s = sn;
  }
  return PetscExpReal(s);
}

/* Derivatives at the current state on the current tessellation (method.md 5, "derivative evaluation, in order") */
static PetscErrorCode SVPHMethodRHS_SVPH(SVPH svph, PetscReal tau)
{
  Method_SVPH     *s   = (Method_SVPH *)svph->method->data;
  SVPHParticles    p   = svph->p;
  const SVPHTess  *t   = &svph->tess;
  const PetscInt   dim = svph->dim, nl = p->nlocal, dd = dim * dim;
  SVPHInteractions *ia = &svph->ia;
  const PetscBool  visc = svph->visc->active;
  PetscBool        replay;

  PetscFunctionBeginUser;
  PetscCall(Reserve(s, nl + p->nghost, dim, 0));
  PetscCall(StencilCacheMatch(svph, &s->cache, &replay)); /* the density sum just weighed these faces */
  PetscCall(SVPHInteractionsReserve(ia, dim, t->nface));
  PetscCall(PetscArrayzero(svph->G, nl * dd));
  PetscCall(PetscArrayzero(s->sumA, nl));
  PetscCall(PetscArrayzero(s->sumAQ, nl * dd));
  PetscCall(PetscArrayzero(s->sumAdv, nl * dim));
  SVPHReactionsZero(p, dd, svph->G);
  SVPHReactionsZero(p, 1, s->sumA);
  SVPHReactionsZero(p, dd, s->sumAQ);
  SVPHReactionsZero(p, dim, s->sumAdv);
  ia->n = 0;
  FaceStencilReset(s);
  if (visc && svph->visc->ops.facetensor) { /* the H^-1 of h_f (below), once per generator rather than twice per face */
    const PetscInt ng = nl + p->nghost;
    if (ng * dim > s->halloc) {
      PetscCall(PetscFree(s->hdiag));
      s->halloc = 2 * ng * dim;
      PetscCall(PetscMalloc1(s->halloc, &s->hdiag));
    }
    for (PetscInt i = 0; i < ng; i++) {
      PetscReal Hi[SVPH_MAX_DIM * SVPH_MAX_DIM];
      PetscBool ok = SVPHSmallInverse(dim, &p->H[i * dd], Hi);
      for (PetscInt d = 0; d < dim; d++) s->hdiag[i * dim + d] = ok ? Hi[d * dim + d] : p->h[i];
    }
  }
  /* the face viscosity is timed inside SVPH_FacePressure (an event per face cost real time); SVPH_Viscosity
     is logged once (zero length) per evaluation that computes it, so its count still says it ran */
  if (visc) {
    PetscCall(PetscLogEventBegin(SVPH_Viscosity, 0, 0, 0, 0));
    PetscCall(PetscLogEventEnd(SVPH_Viscosity, 0, 0, 0, 0));
  }
  PetscCall(PetscLogEventBegin(SVPH_FacePressure, 0, 0, 0, 0));
  for (PetscInt f = 0; f < t->nface; f++) {
    const PetscInt   a = t->fa[f], b = t->fb[f], o = b >= 0 ? b : a, q = SVPHPartner(p, b);
    const PetscReal *A = &t->fA[f * dim], *xf = &t->fx[f * dim];
    const PetscBool  open = (PetscBool)(b < 0);
    PetscReal        vf[SVPH_MAX_DIM], Pf, qf = 0.0, Q[SVPH_MAX_DIM * SVPH_MAX_DIM], QA[SVPH_MAX_DIM] = {0}, Amag = PetscSqrtReal(SVPHDot(dim, A, A));
    PetscBool        tensor = PETSC_FALSE;
    for (PetscInt d = 0; d < dim; d++) vf[d] = 0.5 * (p->v[a * dim + d] + p->v[o * dim + d]);
    if (open && svph->open_face == SVPH_OPEN_FREE) Pf = svph->p_ext;
    else {
      PetscInt n, *idx;
      if (replay) PetscCall(StencilCacheGet(svph, s, f, &n, &idx));
      else PetscCall(FaceStencil(svph, s, f, &n, &idx));
      PetscCall(FaceWeights(svph, f, n, idx, s->w));
      Pf = 0.0;
      for (PetscInt k = 0; k < n; k++) Pf += s->w[k] * p->P[idx[k]];
      if (svph->fcellpressure > 0.0) Pf = (1.0 - svph->fcellpressure) * Pf + svph->fcellpressure * 0.5 * (p->Pcell[a] + p->Pcell[o]);
      if (svph->face_pressure_bound) Pf = PetscMin(PetscMax(Pf, PetscMin(p->P[a], p->P[o])), PetscMax(p->P[a], p->P[o]));
      if (svph->contact_ratio > 0.0 && !open) {
        /* contact limiter: P_f within a factor r of the static-contact pressure P_s of the face's two particles;
           P_s lies in [min, max] of their pressures, so [max/r, r min] (if not empty) is inside the bounds: P_s
           is only needed for a value outside it (a pressure jump at the face, or one leaking in from the stencil) */
        const PetscReal r = svph->contact_ratio, Plo = PetscMin(p->P[a], p->P[o]), Phi = PetscMax(p->P[a], p->P[o]);
        if (!(Pf >= Phi / r && Pf <= r * Plo)) {
          const PetscReal Ps = StaticContactPressure(p->rho[a], p->P[a], p->cs[a], p->rho[o], p->P[o], p->cs[o]);
          Pf                 = PetscMin(PetscMax(Pf, Ps / r), Ps * r);
        }
      }
      if (visc) {
        const PetscReal cf      = 0.5 * (p->cs[a] + p->cs[o]);
        PetscBool       opening = PETSC_FALSE;
        if (svph->visc_opening >= 0.0 && !open) {
          /* a face whose two particles separate faster than eps c_f carries no viscous stress (the stencil can
             see compression there; the work of that stress would cool the separating pair), so its viscosity
             is not computed. The threshold has a round-off margin: on a face that symmetry holds at
             (v_b - v_a).n = 0 (the diagonal of a lattice) the computed value is round-off whose sign depends on
             the order of the sums (the rank count), and with eps = 0 the switch would turn q_f on and off with it */
          PetscReal dvA = 0.0, vA = 0.0;
          for (PetscInt d = 0; d < dim; d++) {
            dvA += (p->v[o * dim + d] - p->v[a * dim + d]) * A[d];
            vA += (PetscAbsReal(p->v[o * dim + d]) + PetscAbsReal(p->v[a * dim + d])) * PetscAbsReal(A[d]);
          }
          opening = (PetscBool)(dvA > svph->visc_opening * cf * Amag + SVPH_OPENING_ROUNDOFF * (cf * Amag + vA));
        }
        if (!opening) {
          SVPHFaceState fs;
          fs.dim    = dim;
          fs.kernel = svph->kernel;
          fs.xf     = xf;
          fs.vf     = vf;
          fs.xa     = &p->x[a * dim];
          fs.va     = &p->v[a * dim];
          fs.xb     = open ? NULL : &p->x[b * dim];
          fs.vb     = open ? NULL : &p->v[b * dim];
          fs.rhof   = 0.5 * (p->rho[a] + p->rho[o]);
          fs.cf     = cf;
          if (svph->visc->ops.facetensor) {
            /* h_f = tr((H_a^-1 + H_o^-1)/2)/nu (method.md 6.3 step 1) */
            fs.hf = 0.0;
            for (PetscInt d = 0; d < dim; d++) fs.hf += 0.5 * (s->hdiag[a * dim + d] + s->hdiag[o * dim + d]) / dim;
            svph->visc->ops.facetensor(svph->visc, &fs, p, n, idx, Q);
            SVPHMatVec(dim, Q, A, QA);
            tensor = PETSC_TRUE;
          } else {
            fs.hf = 0.5 * (p->h[a] + p->h[o]);
            qf    = svph->visc->ops.face(svph->visc, &fs, p, n, idx, s->w);
          }
        }
      }
    }
    /* the face force on a; b (or its periodic source) gets -F (5.1) */
    ia->a[ia->n] = a;
    ia->b[ia->n] = b;
    for (PetscInt d = 0; d < dim; d++) ia->F[ia->n * dim + d] = -(Pf + qf) * A[d] - QA[d];
    ia->n++;
    /* cell sums for G (5.2), the area-averaged Q (5.4a) and XSVPH (5.6) */
    for (PetscInt d = 0; d < dim; d++)
      for (PetscInt e = 0; e < dim; e++) svph->G[a * dd + d * dim + e] += vf[d] * A[e];
    s->sumA[a] += Amag;
    if (tensor)
      for (PetscInt d = 0; d < dd; d++) s->sumAQ[a * dd + d] += Amag * Q[d];
    else
      for (PetscInt d = 0; d < dim; d++) s->sumAQ[a * dd + d * dim + d] += Amag * qf;
    for (PetscInt d = 0; d < dim; d++) s->sumAdv[a * dim + d] += Amag * (vf[d] - p->v[a * dim + d]);
    if (q >= 0) {
      for (PetscInt d = 0; d < dim; d++)
        for (PetscInt e = 0; e < dim; e++) svph->G[q * dd + d * dim + e] -= vf[d] * A[e];
      s->sumA[q] += Amag;
      if (tensor)
        for (PetscInt d = 0; d < dd; d++) s->sumAQ[q * dd + d] += Amag * Q[d];
      else
        for (PetscInt d = 0; d < dim; d++) s->sumAQ[q * dd + d * dim + d] += Amag * qf;
      for (PetscInt d = 0; d < dim; d++) s->sumAdv[q * dim + d] += Amag * (vf[d] - p->v[q * dim + d]);
    }
  }
  PetscCall(PetscLogEventEnd(SVPH_FacePressure, 0, 0, 0, 0));
  PetscCall(SVPHGhostsReduce(p, dd, MPI_SUM, svph->G)); /* the partners' halves of faces computed on other ranks */
  PetscCall(SVPHGhostsReduce(p, 1, MPI_SUM, s->sumA));
  PetscCall(SVPHGhostsReduce(p, dd, MPI_SUM, s->sumAQ));
  PetscCall(SVPHGhostsReduce(p, dim, MPI_SUM, s->sumAdv));
  PetscCall(PetscLogEventBegin(SVPH_Force, 0, 0, 0, 0));
  PetscCall(SVPHAccelerationsFromInteractions(svph));
  for (PetscInt i = 0; i < nl; i++) {
    PetscReal divv = 0.0, trq = 0.0, qm = 0.0, *xd = &svph->xdot[i * dim];
    /* Qbar_i = sum_f A_f Q_f / sum_f A_f: tr(Qbar)/nu in the pdV rate, its largest diagonal entry for dt (5.4a, 6.2) */
    if (s->sumA[i] > 0)
      for (PetscInt d = 0; d < dim; d++) {
        const PetscReal qdd = s->sumAQ[i * dd + d * dim + d] / s->sumA[i];
        trq += qdd;
        qm = PetscMax(qm, PetscAbsReal(qdd));
      }
    trq /= dim;
    for (PetscInt d = 0; d < dd; d++) svph->G[i * dd + d] /= p->vol[i];
    for (PetscInt d = 0; d < dim; d++) divv += svph->G[i * dd + d * dim + d];
    svph->rhodot[i] = -p->rho[i] * divv;
    svph->udot[i]   = -(p->P[i] + trq) * divv / p->rho[i];
    svph->qmax[i]   = qm;
    for (PetscInt d = 0; d < dim; d++) xd[d] = p->v[i * dim + d] + (svph->xsvph && s->sumA[i] > 0 ? s->sumAdv[i * dim + d] / s->sumA[i] : 0.0);
    if (svph->fcentroidal > 0.0) {
      /* relax towards the centroid, capped at the Lagrangian speed, over the increment tau (5.6) */
      PetscReal dx[SVPH_MAX_DIM], dn, vn;
      for (PetscInt d = 0; d < dim; d++) dx[d] = svph->fcentroidal * (t->cen[i * dim + d] - p->x[i * dim + d]);
      dn = PetscSqrtReal(SVPHDot(dim, dx, dx));
      vn = PetscSqrtReal(SVPHDot(dim, xd, xd));
      for (PetscInt d = 0; d < dim; d++) xd[d] = (1.0 - svph->fcentroidal) * xd[d] + (dn > 0 ? dx[d] / tau * PetscMin(1.0, vn * tau / dn) : 0.0);
    }
  }
  PetscCall(PetscLogFlops(30.0 * t->nface));
  PetscCall(PetscLogEventEnd(SVPH_Force, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Mesh ideal H (method.md 2.5): scalar variant h_i = clamp(n_h V_i^{1/nu}, h_min, h_max), H = I/h; with
   -svph_svph_hupdate tensor (2D, 3D) the ASPH variant H^{-1} = 2 n_h Psi^{1/2} from the cell's vertex second
   moment about its centroid, with p->h the largest eigenvalue of H^{-1} (the face-stencil search radius
   kappa h then covers the ellipse |H(x - x_i)| < kappa) */
static PetscErrorCode SVPHMethodSmoothing_SVPH(SVPH svph)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Smoothing, 0, 0, 0, 0));
  if (svph->svph_htensor && dim > 1) {
    for (PetscInt i = 0; i < p->nlocal; i++) PetscCall(SVPHMeshIdealHTensor(svph, i, &p->H[i * dim * dim], &p->h[i]));
  } else {
    for (PetscInt i = 0; i < p->nlocal; i++) {
      PetscReal h = svph->nperh * (dim == 1 ? p->vol[i] : PetscPowReal(p->vol[i], 1.0 / dim));
      if (h < svph->hmin || h > svph->hmax) {
        h = PetscMin(PetscMax(h, svph->hmin), svph->hmax);
        svph->hclamp++;
      }
      p->h[i] = h;
      for (PetscInt d = 0; d < dim * dim; d++) p->H[i * dim * dim + d] = 0.0;
      for (PetscInt d = 0; d < dim; d++) p->H[i * dim * dim + d * dim + d] = 1.0 / h;
    }
  }
  PetscCall(PetscLogEventEnd(SVPH_Smoothing, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* End-of-step density (method.md 5.3): face sum rho_i = sum_f g_if M_f / sum_f g_if V_f with
   g_if = A_f |x_f - x_i| and per-material face sums M_f = sum m_j W_fj, V_f = sum V_j W_fj; or m/V */
static PetscErrorCode SVPHMethodDensity_SVPH(SVPH svph)
{
  Method_SVPH    *s   = (Method_SVPH *)svph->method->data;
  SVPHParticles   p   = svph->p;
  const SVPHTess *t   = &svph->tess;
  const PetscInt  dim = svph->dim, nl = p->nlocal;
  PetscReal      *num = svph->work, *den = svph->work + nl + p->nghost; /* locals, then reaction slots */

  PetscFunctionBeginUser;
  if (svph->density == SVPH_DENSITY_INTEGRATE) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscLogEventBegin(SVPH_Density, 0, 0, 0, 0));
  if (svph->density == SVPH_DENSITY_VORONOICELL) {
    for (PetscInt i = 0; i < nl; i++) p->rho[i] = p->m[i] / p->vol[i];
  } else {
    PetscCall(PetscArrayzero(num, nl));
    PetscCall(PetscArrayzero(den, nl));
    SVPHReactionsZero(p, 1, num);
    SVPHReactionsZero(p, 1, den);
    FaceStencilReset(s);
    if (s->cache.on) PetscCall(StencilCacheBegin(svph, &s->cache));
    for (PetscInt f = 0; f < t->nface; f++) {
      const PetscInt   a = t->fa[f], q = SVPHPartner(p, t->fb[f]);
      const PetscReal *A = &t->fA[f * dim], *xf = &t->fx[f * dim], Amag = PetscSqrtReal(SVPHDot(dim, A, A));
      PetscInt         n, *idx, side[2] = {a, q};
      PetscReal        Mf = 0.0, Vf = 0.0;
      const PetscInt   nempty = svph->nempty;
      PetscCall(FaceStencil(svph, s, f, &n, &idx));
      if (s->cache.on) PetscCall(StencilCacheAdd(&s->cache, f, n, idx, s->w, (PetscBool)(svph->nempty > nempty)));
      for (PetscInt sd = 0; sd < 2; sd++) {
        const PetscInt i = side[sd];
        PetscReal      g, r[SVPH_MAX_DIM];
        if (i < 0) continue;
        if (sd == 0 || p->mat[i] != p->mat[a]) { /* the partner of the same material has the same sums */
          Mf = Vf = 0.0;
          for (PetscInt k = 0; k < n; k++) {
            const PetscInt j = idx[k];
            if (p->mat[j] != p->mat[i]) continue;
            Mf += s->w[k] * p->m[j] / p->vol[j]; /* w = V_j W_fj */
            Vf += s->w[k];
          }
        }
        /* the distance from the particle (for a periodic partner: from its image across the face) */
        for (PetscInt d = 0; d < dim; d++) r[d] = xf[d] - (sd == 0 || t->fb[f] < nl ? p->x[i * dim + d] : p->x[t->fb[f] * dim + d]);
        g = Amag * PetscSqrtReal(SVPHDot(dim, r, r));
        num[i] += g * Mf;
        den[i] += g * Vf;
      }
    }
    s->cache.valid = s->cache.on;
    PetscCall(SVPHGhostsReduce(p, 1, MPI_SUM, num));
    PetscCall(SVPHGhostsReduce(p, 1, MPI_SUM, den));
    for (PetscInt i = 0; i < nl; i++) {
      PetscCheck(den[i] > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "Voronoi density sum of particle %" PetscInt_FMT " at x = %g has no weight", p->id[i], (double)p->x[i * dim]);
      p->rho[i] = num[i] / den[i];
    }
  }
  PetscCall(PetscLogEventEnd(SVPH_Density, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

const char *const SVPHDtLengths[]        = {"spheral", "volume", "face", "inradius", "h", "signal", "SVPHDtLength", "SVPH_DT_LENGTH_", NULL};
const char *const SVPHDtLengthFormulas[] = {"V^{1/nu}/2", "V^{1/nu}", "2 min_f d_f", "2 nu V / sum_f |A_f|", "min(h, n_h 2 min_f d_f)", "2 min_f d_f, and the face signal candidate"};

/* The face measures of the time-step length scales (docs/timestep.md), per generator over the faces of
   its cell: dmin = min_f d_f, d_f = |(x_f - x_i).n_f| the distance from the generator to the plane of face
   f (on a Voronoi face r_ab / 2); S = sum_f |A_f|; sig (if not NULL) = min_f 2 r_ab / v_f with the signal
   speed v_f = c_a + c_b - min(0, (v_b - v_a).n_f) (n_f from a to b). A face without a generator beyond it
   (clipped or open) takes the mirror image of a: r_ab = 2 d_f, c_b = c_a, (v_b - v_a).n_f = -2 v_a.n_f.
   Each face is stored once: both of its particles take it (remote ones through the halo reduction). */
static PetscErrorCode DtFaceMeasures(SVPH svph, PetscReal dmin[], PetscReal S[], PetscReal sig[])
{
  SVPHParticles   p   = svph->p;
  const SVPHTess *t   = &svph->tess;
  const PetscInt  dim = svph->dim, n = p->nlocal + p->nghost;
  const PetscReal tiny = 1.17549435e-38; /* FLT_MIN, as the candidates (method.md 7.1) */

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < n; i++) {
    dmin[i] = PETSC_MAX_REAL;
    S[i]    = 0.0;
    if (sig) sig[i] = PETSC_MAX_REAL;
  }
  for (PetscInt f = 0; f < t->nface; f++) {
    const PetscInt   a = t->fa[f], b = t->fb[f], q = SVPHPartner(p, b);
    const PetscReal *A = &t->fA[f * dim], *xf = &t->fx[f * dim], *xa = &p->x[a * dim], Amag = PetscSqrtReal(SVPHDot(dim, A, A));
    PetscReal        da = 0.0, db = 0.0, r2 = 0.0, w = 0.0, ts;
    if (!(Amag > 0.0)) continue; /* a collapsed edge has no plane */
    for (PetscInt d = 0; d < dim; d++) da += (xf[d] - xa[d]) * A[d] / Amag;
    da = PetscAbsReal(da);
    dmin[a] = PetscMin(dmin[a], da);
    S[a] += Amag;
    if (b >= 0) { /* the generator beyond the face: local, ghost, image or halo copy */
      const PetscReal *xb = &p->x[b * dim], *va = &p->v[a * dim], *vb = &p->v[b * dim];
      for (PetscInt d = 0; d < dim; d++) {
        db += (xf[d] - xb[d]) * A[d] / Amag;
        r2 += (xb[d] - xa[d]) * (xb[d] - xa[d]);
        w += (vb[d] - va[d]) * A[d] / Amag;
      }
      ts = 2.0 * PetscSqrtReal(r2) / (p->cs[a] + p->cs[b] - PetscMin(0.0, w) + tiny);
    } else {
      for (PetscInt d = 0; d < dim; d++) w += p->v[a * dim + d] * A[d] / Amag;
      ts = 2.0 * da / (p->cs[a] + PetscMax(0.0, w) + tiny);
    }
    if (sig) sig[a] = PetscMin(sig[a], ts);
    if (q >= 0) {
      dmin[q] = PetscMin(dmin[q], PetscAbsReal(db));
      S[q] += Amag;
      if (sig) sig[q] = PetscMin(sig[q], ts);
    }
  }
  PetscCall(SVPHGhostsReduce(p, 1, MPI_MIN, dmin));
  PetscCall(SVPHGhostsReduce(p, 1, MPI_SUM, S));
  if (sig) PetscCall(SVPHGhostsReduce(p, 1, MPI_MIN, sig));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*
   SVPHMethodTimestep_SVPH - the CFL candidates of method.md 7.1 with the length scale l_i of
   -svph_dt_length (docs/timestep.md): spheral l = V^{1/nu}/2 ([S13] SVPHFacetedHydroBase::dt, method.md
   7.1); volume l = V^{1/nu}; face l = 2 min_f d_f (twice the distance from the generator to its nearest
   face plane: the cell's narrowest width about its generator); inradius l = 2 nu V / sum_f |A_f| (twice
   the inradius of a cell with an inscribed sphere); h l = min(h_i, n_h 2 min_f d_f); signal: l of face
   and the face signal candidate min_f 2 r_ab / (c_a + c_b - min(0, (v_b - v_a).n_f)) (DtFaceMeasures()).
   On a square lattice every l but spheral (dx/2) and h (n_h dx) is dx. The particle with the smallest
   candidate is kept in svph->dtlim (the stall guard names it).
*/
static PetscErrorCode SVPHMethodTimestep_SVPH(SVPH svph, PetscReal *dt)
{
  SVPHParticles      p   = svph->p;
  const PetscInt     dim = svph->dim, dd = dim * dim, n = p->nlocal + p->nghost;
  const SVPHDtLength kind = svph->dt_length;
  SVPHDtLimiter     *lim = &svph->dtlim;
  PetscReal          m   = PETSC_MAX_REAL, *dmin = NULL, *S = NULL, *sig = NULL;

  PetscFunctionBeginUser;
  if (kind != SVPH_DT_LENGTH_SPHERAL && kind != SVPH_DT_LENGTH_VOLUME) { /* the face measures, in the scratch (3 n reals) */
    dmin = svph->work;
    S    = svph->work + n;
    if (kind == SVPH_DT_LENGTH_SIGNAL) sig = svph->work + 2 * n;
    PetscCall(DtFaceMeasures(svph, dmin, S, sig));
  }
  lim->i = -1;
  for (PetscInt i = 0; i < p->nlocal; i++) {
    PetscReal l;
    switch (kind) {
    case SVPH_DT_LENGTH_SPHERAL:
      l = 0.5 * (dim == 1 ? p->vol[i] : PetscPowReal(p->vol[i], 1.0 / dim));
      break;
    case SVPH_DT_LENGTH_VOLUME:
      l = dim == 1 ? p->vol[i] : PetscPowReal(p->vol[i], 1.0 / dim);
      break;
    case SVPH_DT_LENGTH_INRADIUS:
      l = 2.0 * dim * p->vol[i] / S[i];
      break;
    case SVPH_DT_LENGTH_H:
      l = PetscMin(p->h[i], svph->nperh * 2.0 * dmin[i]);
      break;
    default: /* face, signal */
      l = 2.0 * dmin[i];
    }
    PetscCheck(l > 0.0 && l < PETSC_MAX_REAL, PETSC_COMM_SELF, PETSC_ERR_PLIB, "-svph_dt_length %s: particle %" PetscInt_FMT " has the length scale %g (V = %g)", SVPHDtLengths[kind], p->id[i], (double)l, (double)p->vol[i]);
    m = SVPHDtVote(dim, i, l, p->cs[i], svph->qmax[i], p->rho[i], &svph->G[i * dd], &svph->a[i * dim], sig ? sig[i] : PETSC_MAX_REAL, m, lim);
  }
  *dt = m;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHMethodView_SVPH(SVPHMethod m, SVPH svph, PetscViewer viewer)
{
  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Method: svph (faceted), density %s, XSVPH %s, linear RK correction %s (%s normalisation), fcentroidal %g, fcellpressure %g, face-pressure bound %s, stencil reach %g, open faces %s (P_ext %g), void generators %s\n", SVPHDensityUpdates[svph->density], PetscBools[svph->xsvph], PetscBools[svph->linear_consistent], svph->rk_corrected ? "corrected" : "Spheral", (double)svph->fcentroidal, (double)svph->fcellpressure, PetscBools[svph->face_pressure_bound], (double)svph->stencil_reach, SVPHOpenFaces[svph->open_face], (double)svph->p_ext, PetscBools[svph->voids]));
  PetscCall(PetscViewerASCIIPrintf(viewer, "  mesh ideal H: %s (method.md 2.5)%s\n", svph->svph_htensor ? "tensor, vertex second moment about the cell centroid" : "scalar, n_h V^{1/nu}", svph->svph_htensor && svph->dim == 1 ? ", the scalar one in 1D" : ""));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHMethodSetFromOptions_SVPH(SVPHMethod m, SVPH svph, PetscOptionItems *PetscOptionsObject)
{
  PetscFunctionBeginUser;
  PetscCheck(svph->density == SVPH_DENSITY_FACESUM || svph->density == SVPH_DENSITY_VORONOICELL || svph->density == SVPH_DENSITY_INTEGRATE, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_density_update %s is not available for -svph_method_type svph (use facesum, voronoicell or integrate)", SVPHDensityUpdates[svph->density]);
  {
    const char *const hupdates[] = {"scalar", "tensor", "SVPHMeshHUpdate", "SVPH_MESH_H_", NULL};
    PetscEnum         hu         = (PetscEnum)svph->svph_htensor;
    PetscOptionsHeadBegin(PetscOptionsObject, "SVPH mesh ideal H");
    PetscCall(PetscOptionsEnum("-svph_svph_hupdate", "Mesh ideal H (method.md 2.5): scalar (n_h V^{1/nu}) or tensor (ASPH variant: H^{-1} = 2 n_h Psi^{1/2} from the cell's vertices)", "SVPHMETHODSVPH", hupdates, hu, &hu, NULL));
    PetscOptionsHeadEnd();
    svph->svph_htensor = (PetscBool)(hu == 1);
  }
  PetscOptionsHeadBegin(PetscOptionsObject, "SVPH time step");
  PetscCall(PetscOptionsEnum("-svph_dt_length", "Length scale l of the time-step candidates (docs/timestep.md): spheral (V^{1/nu}/2, method.md 7.1), volume (V^{1/nu}), face (twice the distance from the generator to its nearest face), inradius (2 nu V / sum_f |A_f|), h (min(h, n_h face)) or signal (face, and the per-face signal speed c_a + c_b - min(0, (v_b - v_a).n))", "SVPHMETHODSVPH", SVPHDtLengths, (PetscEnum)svph->dt_length, (PetscEnum *)&svph->dt_length, NULL));
  m->cheap_predictor = (PetscBool)(svph->dt_length == SVPH_DT_LENGTH_SPHERAL); /* docs/timestep.md: the cheap predictor is stable at Courant <= 0.3 only, Spheral's l */
  PetscOptionsHeadEnd();
  {
    Method_SVPH *s = (Method_SVPH *)m->data;
    PetscOptionsHeadBegin(PetscOptionsObject, "SVPH face stencils");
    PetscCall(PetscOptionsBool("-svph_stencil_cache", "Keep the face stencils of the density sum (members and weights, 12 bytes per member: ~1 kB per particle in 2D) for the rate evaluation that follows at the same state, which then copies them instead of searching and weighing again (docs/performance-2d.md); false saves the memory", "SVPHMETHODSVPH", s->cache.on, &s->cache.on, NULL));
    PetscOptionsHeadEnd();
    if (!s->cache.on) s->cache.valid = PETSC_FALSE;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHMethodDestroy_SVPH(SVPHMethod m)
{
  Method_SVPH *s = (Method_SVPH *)m->data;

  PetscFunctionBeginUser;
  PetscCall(PetscFree3(s->sumA, s->sumAQ, s->sumAdv));
  PetscCall(PetscFree2(s->w, s->j));
  PetscCall(PetscFree(s->hdiag));
  PetscCall(PetscFree2(s->cache.off, s->cache.empty));
  PetscCall(PetscFree2(s->cache.j, s->cache.w));
  PetscCall(PetscFree(s->cache.state));
  PetscCall(PetscFree(s->cache.fab));
  PetscCall(PetscFree(m->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHMETHODSVPH - faceted Smoothed Voronoi Particle Hydrodynamics (Owen 2013)

   Options Database Keys:
+  -svph_density_update <facesum> - facesum, voronoicell or integrate (method.md 5.3)
.  -svph_xsvph - move with the area-averaged face velocity (5.6)
.  -svph_linear_consistent - linear reproducing-kernel correction of the face sums (4.4)
.  -svph_rk_normalization <corrected> - corrected (partition of unity) or spheral (1/M0)
.  -svph_fcentroidal <0> - centroidal relaxation fraction (5.6)
.  -svph_fcellpressure <0> - cell-pressure blend (5.5)
.  -svph_open_face <free> - free (P_f = P_ext, no Q) or spheral (interpolated P_f) on open faces (11.1)
.  -svph_voids <false> - 2D: close free surfaces with void generators (3.2)
.  -svph_face_pressure_bound <false> - bound P_f by the pressures of the face's two particles
.  -svph_contact_limiter <2> - keep P_f within a factor r of the static-contact pressure P_s of the face's two
   particles (f_a(P_s) + f_b(P_s) = 0, Toro 4.6-4.8, the two states at rest; docs/stiff.md); 0: off
.  -svph_stencil_reach <0> - a face-stencil member reaches no farther than c kappa max(h_a, h_b) of the face's
   two particles (its kernel shrunk to that scale; 0: off, the scatter stencil of 4.1; docs/stiff.md 3.9)
.  -svph_stencil_cache <true> - keep the density sum's face stencils for the next rate evaluation at a bit-equal state
   (it copies them instead of searching and weighing: with the state reuse every rate evaluation follows the
   density sum of its state, so the stencils are searched once per state instead of twice; ~1 kB more per
   particle in 2D; the results are bit-identical either way)
.  -svph_visc_opening <0.1> - no viscous stress on a face whose two particles separate, (v_b - v_a).n > eps c_f
   (0 is SPH's pair rule: 10-18 % lower L1 on the 2D lattice Noh, Sedov and blast scenes, whose files set it; 0.1 keeps
   the shear flows, Gresho and Kelvin-Helmholtz, which lose 56-73 % in L1(v) and 38 % of the mode with 0; docs/stiff.md 3.3)
.  -svph_svph_hupdate <scalar> - mesh ideal H (2.5): scalar h = n_h V^{1/nu}, or tensor (ASPH variant, 2D and 3D;
   1D: the scalar one): Psi_i = (1/N_v) sum_p (x_p - c_i)(x_p - c_i)^T over the cell's vertices about its
   centroid c_i, H^{-1} = 2 n_h Psi^{1/2} (h = n_h dx on a square cell), eigenvalues of H^{-1} limited to
   [max(h_min, hminratio min(h_max, lambda_max)), h_max]; p->h = the largest, so the face stencils stay supersets
.  -svph_hminratio <0.1> - smallest ratio of the principal smoothing scales (tensor)
-  -svph_dt_length <volume> - length scale of the time-step candidates (SVPHMethodTimestep_SVPH(), docs/timestep.md):
   spheral, volume, face, inradius, h or signal; TS svph's default predictor is the cheap one with spheral (Spheral's
   pairing) and the midpoint one with the others (the cheap predictor breaks planar Noh at Courant 0.35)

   Level: beginner
M*/
PetscErrorCode SVPHMethodCreate_SVPH(SVPHMethod m)
{
  Method_SVPH *s;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&s));
  m->data               = s;
  s->cache.on           = PETSC_TRUE; /* docs/performance-2d.md: -19 % per step in 2D for ~1 kB per particle */
  m->needs_tess         = PETSC_TRUE;
  m->cheap_predictor    = PETSC_TRUE;
  m->faces              = PETSC_TRUE;
  m->ops.rhs            = SVPHMethodRHS_SVPH;
  m->ops.smoothing      = SVPHMethodSmoothing_SVPH;
  m->ops.density        = SVPHMethodDensity_SVPH;
  m->ops.timestep       = SVPHMethodTimestep_SVPH;
  m->ops.view           = SVPHMethodView_SVPH;
  m->ops.setfromoptions = SVPHMethodSetFromOptions_SVPH;
  m->ops.destroy        = SVPHMethodDestroy_SVPH;
  PetscFunctionReturn(PETSC_SUCCESS);
}
