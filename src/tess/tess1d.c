/* tess1d.c - the 1D Voronoi dual: sorted generators, faces at midpoints (method.md 3.6).
   Open ends (no ghost beyond the outermost particle) are closed by the void rule of method.md 3.2
   in its 1D form: the void generator is the mirror of the inner neighbour, so the end particle
   sits at the middle of its cell; the face is clipped to the tessellation box. An interior gap much
   wider than the spacings beyond it (a vacuum opening, -svph_void_gap_ratio) is closed from both sides:
   two open faces instead of the shared midpoint face, each cell closed half the spacing of its void
   generator out, by default continuing the spacings' growth (-svph_void_closure; docs/stiff.md). */
#include <svph/private/svphimpl.h>

PETSC_EXTERN PetscErrorCode SVPHTessPlexFromCones(SVPH, PetscInt, PetscInt, PetscInt, PetscInt, const PetscInt[], const PetscReal[]);

/* Face nf of the 1D dual: generator a, across it b (-1 open, -2 a periodic translate kept by the
   partner), outward sign of a's area (-1 left, +1 right), at xf; vx[nf] = xf; returns nf + 1 */
static inline PetscInt FaceAppend(SVPHTess *t, PetscReal vx[], PetscInt nf, PetscInt a, PetscInt b, PetscReal sign, PetscReal xf)
{
  t->fa[nf] = a;
  t->fb[nf] = b;
  t->fA[nf] = sign;
  t->fx[nf] = xf;
  vx[nf]    = xf;
  return nf + 1;
}

/* How far beyond a particle facing a void its cell closes, given its inner spacing d1 and the spacing d2 beyond
   that (0: none): half the spacing of its void generator. mirror: the void generator mirrors the inner
   neighbour (d1 / 2); extrapolate: it continues the spacing growth of the last two, d1 q with q = d1/d2 limited
   to [1, tau] (the tail of a rarefaction into vacuum, where the spacings grow outward; q <= tau: the
   extrapolated spacing is no gap itself; q = 1 with the gap rule off, tau = 0) (docs/stiff.md) */
static inline PetscReal VoidClosure(SVPHVoidClosure mode, PetscReal tau, PetscReal d1, PetscReal d2)
{
  PetscReal q = 1.0;
  if (mode == SVPH_VOID_CLOSURE_EXTRAPOLATE && d2 > 0.0 && tau > 1.0) q = PetscMin(PetscMax(d1 / d2, 1.0), tau);
  return 0.5 * q * d1;
}

/* The closure distance beyond the sorted generator k facing a void on side s (-1 left, +1 right): its inner
   neighbours are k - s and k - 2 s. interior: an interior void (its pair separates by the gap rule); else an open
   end, a free surface, which closes as a void does when it expands (the end particle separates from its inner
   neighbour) and half the inner spacing out otherwise (a gas at rest or in uniform motion: the open ends as they
   were). On N ranks a vacuum opening between two ranks' particles (no image across it) is such an end. */
static PetscReal VoidClosureAt(SVPH svph, const PetscInt perm[], PetscInt n, PetscInt k, PetscInt s, PetscBool interior)
{
  const SVPHParticles p = svph->p;
  const PetscInt      i = perm[k], j = perm[k - s], j2 = (k - 2 * s >= 0 && k - 2 * s < n) ? perm[k - 2 * s] : -1;
  const PetscReal     d1 = PetscAbsReal(p->x[i] - p->x[j]), d2 = j2 >= 0 ? PetscAbsReal(p->x[j] - p->x[j2]) : 0.0;
  if (!interior && !(s * (p->v[i] - p->v[j]) > 0.0)) return 0.5 * d1;
  if (interior && p->id[perm[k + s]] == p->id[i]) return 0.5 * d1; /* the gap to its own wall image: no vacuum, the mirror closure */
  return VoidClosure(svph->void_closure, svph->void_gap_ratio, d1, d2);
}

PetscErrorCode SVPHTessBuild_1D(SVPH svph)
{
  SVPHParticles  p  = svph->p;
  SVPHTess      *t  = &svph->tess;
  const PetscInt nl = p->nlocal, n = p->nlocal + p->nghost;
  PetscInt      *perm, *fL, *fR, *gap, nf = 0, c = 0;
  PetscReal     *key, *vx, tol;
  const PetscReal *blo, *bhi;

  PetscFunctionBeginUser;
  PetscCheck(nl >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "Nothing to tessellate: no local particles");
  PetscCall(SVPHTessReserveCells(t, nl, n));
  PetscCall(SVPHTessReserveFaces(t, PetscMax(n, 2 * nl) + 1)); /* interior voids: up to two faces per cell */
  perm = t->perm;
  key  = t->key;
  for (PetscInt i = 0; i < n; i++) {
    perm[i] = i;
    key[i]  = p->x[i];
  }
  PetscCall(SVPHDomainGetTessellationBox(svph->domain, &blo, &bhi));
  PetscCall(SVPHDomainGetTolerance(svph->domain, &tol)); /* 0 in 1D: the cells end exactly at the box */
  for (PetscInt i = 0; i < nl; i++) {
    PetscBool inside;
    PetscCall(SVPHDomainLocate(svph->domain, SVPH_REGION_TESSELLATION, &p->x[i], tol, &inside, NULL, NULL));
    PetscCheck(inside, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle %" PetscInt_FMT " at x = %.17g lies outside the tessellation box [%g, %g]", p->id[i], (double)p->x[i], (double)blo[0], (double)bhi[0]);
  }
  t->nvoid = 0; /* 1D: the open faces of interior voids (the ends' are not counted) */
  PetscCall(PetscSortRealWithPermutation(n, key, perm));
  for (PetscInt k = 0; k + 1 < n; k++) {
    const PetscInt i = perm[k], j = perm[k + 1];
    PetscCheck(p->x[j] > p->x[i], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "Duplicate generator positions: particle %" PetscInt_FMT " and particle %" PetscInt_FMT " (global ids%s) both at x = %.17g", p->id[i], p->id[j], (i >= nl || j >= nl) ? ", one of them a boundary image" : "", (double)p->x[i]);
  }
  /* cones: 2 faces per local cell, in sorted order; gap[k]: a void between sorted generators k and k+1 */
  PetscCall(SVPHTessReserveScratch(t, 4 * nl + n, PetscMax(n, 2 * nl) + 1));
  fL  = t->iscratch;
  fR  = t->iscratch + nl;
  gap = t->iscratch + 4 * nl; /* the cones use [2 nl, 4 nl) */
  vx  = t->rscratch;
  {
    /* interior voids (method.md 3.2, the 1D gap rule): separating neighbours k, k+1 whose gap exceeds
       -svph_void_gap_ratio times the two spacings beyond each of them (a vacuum opening between them) get
       open faces, each closing its cell as -svph_void_closure says (VoidClosure()); a
       contact between a dense and a light side is no gap (the light side's own spacing is the larger) */
    for (PetscInt k = 0; k < n; k++) gap[k] = 0;
    if (svph->void_gap_ratio > 0.0)
      for (PetscInt k = 1; k + 2 < n; k++) {
        /* the two spacings beyond each side: an alternating (paired) spacing is no gap */
        PetscReal       d = 0.0;
        const PetscReal g = p->x[perm[k + 1]] - p->x[perm[k]];
        for (PetscInt m = PetscMax(k - 2, 0); m < k; m++) d = PetscMax(d, p->x[perm[m + 1]] - p->x[perm[m]]);
        for (PetscInt m = k + 1; m < PetscMin(k + 3, n - 1); m++) d = PetscMax(d, p->x[perm[m + 1]] - p->x[perm[m]]);
        if (g > svph->void_gap_ratio * d && p->v[perm[k + 1]] > p->v[perm[k]]) gap[k] = 1; /* and the pair separates */
      }
  }
  for (PetscInt k = 0; k < n; k++) {
    const PetscInt i = perm[k];
    if (i >= nl) continue;
    {
      PetscReal xl, xr;
      PetscInt  b = -1; /* the generator across the right face (-1: open) */
      /* left face */
      if (k == 0) {
        xl = k + 1 < n ? p->x[i] - VoidClosureAt(svph, perm, n, k, -1, PETSC_FALSE) : blo[0];
        xl    = PetscMax(xl, blo[0]);
        fL[c] = nf;
        nf    = FaceAppend(t, vx, nf, i, -1, -1.0, xl);
      } else if (gap[k - 1]) { /* a void on the left: open, closed as -svph_void_closure says */
        xl    = p->x[i] - VoidClosureAt(svph, perm, n, k, -1, PETSC_TRUE);
        fL[c] = nf;
        nf    = FaceAppend(t, vx, nf, i, -1, -1.0, xl);
        t->nvoid++;
      } else {
        const PetscInt j = perm[k - 1];
        xl               = 0.5 * (p->x[j] + p->x[i]);
        if (j < nl) fL[c] = nf - 1; /* shared with the right face of j, emitted already */
        else {
          PetscBool keep = PETSC_TRUE;
          if (p->periodic[j - nl]) keep = (PetscBool)(p->id[i] < p->id[j]);
          fL[c] = nf;
          nf    = FaceAppend(t, vx, nf, i, keep ? j : -2, -1.0, xl);
        }
      }
      /* right face */
      if (k < n - 1 && gap[k]) { /* a void on the right: open, closed as -svph_void_closure says */
        xr = p->x[i] + VoidClosureAt(svph, perm, n, k, 1, PETSC_TRUE);
        t->nvoid++;
      } else if (k == n - 1) {
        xr = k > 0 ? p->x[i] + VoidClosureAt(svph, perm, n, k, 1, PETSC_FALSE) : bhi[0];
        xr = PetscMin(xr, bhi[0]);
      } else {
        const PetscInt j = perm[k + 1];
        xr               = 0.5 * (p->x[i] + p->x[j]);
        if (j >= nl && p->periodic[j - nl] && !(p->id[i] < p->id[j])) b = -2; /* the translate is kept by the periodic partner */
        else b = j;
      }
      fR[c] = nf;
      nf    = FaceAppend(t, vx, nf, i, b, 1.0, xr);
      PetscCheck(xr > xl, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "Particle %" PetscInt_FMT " at x = %.17g has an empty cell [%.17g, %.17g] (outside the tessellation box?)", p->id[i], (double)p->x[i], (double)xl, (double)xr);
      t->vol[i]     = xr - xl;
      t->cen[i]     = 0.5 * (xl + xr);
      t->cellgen[c] = i;
      c++;
    }
  }
  /* drop the periodic duplicates (fb == -2) from the face list, keeping vertex numbering for the plex */
  {
    PetscInt *cone = t->iscratch + 2 * nl;
    for (PetscInt k = 0; k < nl; k++) {
      cone[2 * k]     = fL[k];
      cone[2 * k + 1] = fR[k];
    }
    PetscCall(SVPHTessPlexFromCones(svph, 1, nl, nf, 2, cone, vx));
  }
  t->nface = 0;
  for (PetscInt f = 0; f < nf; f++) {
    if (t->fb[f] == -2) continue;
    t->fa[t->nface] = t->fa[f];
    t->fb[t->nface] = t->fb[f];
    t->fA[t->nface] = t->fA[f];
    t->fx[t->nface] = t->fx[f];
    t->ftag[t->nface]   = -1;
    t->fpoint[t->nface] = nl + f; /* the plex vertex of this face */
    t->nface++;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}
