/* particles.c - the particle working set (local particles followed by ghost images) and the one
   ghost mechanism: wall mirrors and periodic translates as axis-aligned affine images of local
   particles (method.md 3.5, 12.1). MPI halo copies join the same ghost range. */
#include <svph/private/svphimpl.h>

const char *const SVPHBoundaryTypes[] = {"wall", "periodic", "open", "SVPHBoundaryType", "SVPH_BC_", NULL};

PetscErrorCode SVPHParticlesCreate(PetscInt dim, SVPHParticles *p)
{
  PetscFunctionBeginUser;
  PetscCall(PetscNew(p));
  (*p)->dim = dim;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode GrowReal(PetscReal **a, PetscInt nold, PetscInt nnew)
{
  PetscReal *b;

  PetscFunctionBeginUser;
  PetscCall(PetscCalloc1(nnew, &b));
  if (*a) PetscCall(PetscArraycpy(b, *a, nold));
  PetscCall(PetscFree(*a));
  *a = b;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode GrowInt(PetscInt **a, PetscInt nold, PetscInt nnew)
{
  PetscInt *b;

  PetscFunctionBeginUser;
  PetscCall(PetscCalloc1(nnew, &b));
  if (*a) PetscCall(PetscArraycpy(b, *a, nold));
  PetscCall(PetscFree(*a));
  *a = b;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Make room for n generators (locals + ghosts); keeps the contents, grows geometrically. */
PetscErrorCode SVPHParticlesReserve(SVPHParticles p, PetscInt n)
{
  const PetscInt dim = p->dim, o = p->nalloc;
  PetscInt       nn;

  PetscFunctionBeginUser;
  if (n <= p->nalloc) PetscFunctionReturn(PETSC_SUCCESS);
  nn = PetscMax(n, (3 * p->nalloc) / 2 + 16);
  PetscCall(GrowReal(&p->x, o * dim, nn * dim));
  PetscCall(GrowReal(&p->v, o * dim, nn * dim));
  PetscCall(GrowReal(&p->H, o * dim * dim, nn * dim * dim));
  PetscCall(GrowReal(&p->h, o, nn));
  PetscCall(GrowReal(&p->m, o, nn));
  PetscCall(GrowReal(&p->u, o, nn));
  PetscCall(GrowReal(&p->rho, o, nn));
  PetscCall(GrowReal(&p->P, o, nn));
  PetscCall(GrowReal(&p->cs, o, nn));
  PetscCall(GrowReal(&p->vol, o, nn));
  PetscCall(GrowReal(&p->Pcell, o, nn));
  PetscCall(GrowInt(&p->gid, o, nn));
  PetscCall(GrowInt(&p->mat, o, nn));
  PetscCall(GrowInt(&p->src, o, nn));
  PetscCall(GrowInt(&p->sgn, o * dim, nn * dim));
  PetscCall(GrowReal(&p->off, o * dim, nn * dim));
  {
    PetscBool *b;
    PetscCall(PetscCalloc1(nn, &b));
    if (p->periodic) PetscCall(PetscArraycpy(b, p->periodic, o));
    PetscCall(PetscFree(p->periodic));
    p->periodic = b;
  }
  p->nalloc = nn;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHParticlesDestroy(SVPHParticles *p)
{
  PetscFunctionBeginUser;
  if (!*p) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscFree((*p)->x));
  PetscCall(PetscFree((*p)->v));
  PetscCall(PetscFree((*p)->H));
  PetscCall(PetscFree((*p)->h));
  PetscCall(PetscFree((*p)->m));
  PetscCall(PetscFree((*p)->u));
  PetscCall(PetscFree((*p)->rho));
  PetscCall(PetscFree((*p)->P));
  PetscCall(PetscFree((*p)->cs));
  PetscCall(PetscFree((*p)->vol));
  PetscCall(PetscFree((*p)->Pcell));
  PetscCall(PetscFree((*p)->gid));
  PetscCall(PetscFree((*p)->mat));
  PetscCall(PetscFree((*p)->src));
  PetscCall(PetscFree((*p)->sgn));
  PetscCall(PetscFree((*p)->off));
  PetscCall(PetscFree((*p)->periodic));
  PetscCall(PetscFree(*p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* out = the image under ghost g's transform of the vector in[] of its source (v, a: reflected) */
void SVPHGhostVector(SVPHParticles p, PetscInt g, const PetscReal in[], PetscReal out[])
{
  const PetscInt k = g - p->nlocal;
  for (PetscInt d = 0; d < p->dim; d++) out[d] = p->sgn[k * p->dim + d] * in[d];
}

/* Append the image of generator j under x'_d = s x_d + o along axis d (composing j's own transform). */
static PetscErrorCode GhostAppend(SVPHParticles p, PetscInt j, PetscInt d, PetscInt s, PetscReal o, PetscBool periodic)
{
  const PetscInt dim = p->dim, g = p->nlocal + p->nghost, k = p->nghost;

  PetscFunctionBeginUser;
  PetscCall(SVPHParticlesReserve(p, g + 1));
  if (j < p->nlocal) {
    p->src[k] = j;
    for (PetscInt e = 0; e < dim; e++) {
      p->sgn[k * dim + e] = 1;
      p->off[k * dim + e] = 0.0;
    }
    p->periodic[k] = PETSC_TRUE;
  } else {
    const PetscInt kj = j - p->nlocal;
    p->src[k]         = p->src[kj];
    for (PetscInt e = 0; e < dim; e++) {
      p->sgn[k * dim + e] = p->sgn[kj * dim + e];
      p->off[k * dim + e] = p->off[kj * dim + e];
    }
    p->periodic[k] = p->periodic[kj];
  }
  p->sgn[k * dim + d] *= s;
  p->off[k * dim + d] = s * p->off[k * dim + d] + o;
  if (!periodic) p->periodic[k] = PETSC_FALSE;
  for (PetscInt e = 0; e < dim; e++) p->x[g * dim + e] = p->sgn[k * dim + e] * p->x[p->src[k] * dim + e] + p->off[k * dim + e];
  p->nghost++;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGhostsBuild - creates the boundary images of every local particle within the ghost reach of a
   wall or periodic side, axis by axis so that corners get images of images

   Notes:
   The reach (kappa * max h, with a margin, plus one cell) covers every kernel support and one layer
   of Voronoi neighbours. Fields are filled by SVPHGhostsRefresh(). A particle exactly on a wall gets
   no image there (it would coincide with itself): its cell is clipped by the wall instead.

   Level: developer
@*/
PetscErrorCode SVPHGhostsBuild(SVPH svph)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim;
  const PetscReal R  = svph->ghost_reach;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Ghosts, 0, 0, 0, 0));
  p->nghost = 0;
  for (PetscInt d = 0; d < dim; d++) {
    const PetscInt  n0 = p->nlocal + p->nghost;
    const PetscReal lo = svph->lo[d], hi = svph->hi[d], L = hi - lo;
    for (PetscInt j = 0; j < n0; j++) {
      const PetscReal xd = p->x[j * dim + d];
      if (svph->bc[d][0] == SVPH_BC_WALL && xd - lo < R && xd > lo) PetscCall(GhostAppend(p, j, d, -1, 2.0 * lo, PETSC_FALSE));
      if (svph->bc[d][1] == SVPH_BC_WALL && hi - xd < R && xd < hi) PetscCall(GhostAppend(p, j, d, -1, 2.0 * hi, PETSC_FALSE));
      if (svph->bc[d][0] == SVPH_BC_PERIODIC) {
        if (hi - xd < R) PetscCall(GhostAppend(p, j, d, 1, -L, PETSC_TRUE));
        if (xd - lo < R) PetscCall(GhostAppend(p, j, d, 1, L, PETSC_TRUE));
      }
    }
  }
  PetscCall(PetscLogEventEnd(SVPH_Ghosts, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGhostsRefresh - copies the fields of every ghost from its source: positions and vectors by the
   transform, H conjugated (s_d s_e H_de), scalars copied

   Level: developer
@*/
PetscErrorCode SVPHGhostsRefresh(SVPH svph)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, dd = dim * dim;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Ghosts, 0, 0, 0, 0));
  for (PetscInt k = 0; k < p->nghost; k++) {
    const PetscInt g = p->nlocal + k, i = p->src[k];
    const PetscInt *s = &p->sgn[k * dim];
    for (PetscInt d = 0; d < dim; d++) {
      p->x[g * dim + d] = s[d] * p->x[i * dim + d] + p->off[k * dim + d];
      p->v[g * dim + d] = s[d] * p->v[i * dim + d];
      for (PetscInt e = 0; e < dim; e++) p->H[g * dd + d * dim + e] = s[d] * s[e] * p->H[i * dd + d * dim + e];
    }
    p->h[g]     = p->h[i];
    p->m[g]     = p->m[i];
    p->u[g]     = p->u[i];
    p->rho[g]   = p->rho[i];
    p->P[g]     = p->P[i];
    p->cs[g]    = p->cs[i];
    p->vol[g]   = p->vol[i];
    p->Pcell[g] = p->Pcell[i];
    p->gid[g]   = p->gid[i];
    p->mat[g]   = p->mat[i];
  }
  PetscCall(PetscLogEventEnd(SVPH_Ghosts, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}
