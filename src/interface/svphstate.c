/* svphstate.c - one state update (method.md 3.4, 7.5): load the packed state, build and refresh the
   ghost images, tessellate, smoothing scales, EOS; the RHS of TS; the end-of-step density; the
   CFL vote (7.1); conservation totals and the domain check. */
#include <svph/private/svphimpl.h>
#include <math.h> /* isfinite() */

const char *const SVPHDensityUpdates[] = {"default", "facesum", "sphsum", "voronoisum", "voronoicell", "integrate", "SVPHDensityUpdate", "SVPH_DENSITY_", NULL};
const char *const SVPHOpenFaces[]      = {"free", "spheral", "SVPHOpenFace", "SVPH_OPEN_", NULL};

/* Scratch sized with the particle arrays: (2 dim + 4) reals per generator; the rates a, xdot, udot,
   rhodot, G, qmax per generator (locals, then the reaction slots of the ghosts, SVPHGhostsReduce()). */
static PetscErrorCode ScratchReserve(SVPH svph)
{
  const PetscInt n = svph->p->nlocal + svph->p->nghost, dim = svph->dim, need = n * (2 * dim + 4);
  PetscMPIInt    size;

  PetscFunctionBeginUser;
  if (n > svph->rates_alloc) { /* the rates of the last evaluation are kept: the next step's CFL vote reads them */
    const PetscInt na = n + n / 4 + 16, o = svph->rates_alloc;
    PetscReal     *a, *xdot, *udot, *rhodot, *G, *qmax;
    PetscCall(PetscCalloc6(na * dim, &a, na * dim, &xdot, na, &udot, na, &rhodot, na * dim * dim, &G, na, &qmax));
    if (o) {
      PetscCall(PetscArraycpy(a, svph->a, o * dim));
      PetscCall(PetscArraycpy(xdot, svph->xdot, o * dim));
      PetscCall(PetscArraycpy(udot, svph->udot, o));
      PetscCall(PetscArraycpy(rhodot, svph->rhodot, o));
      PetscCall(PetscArraycpy(G, svph->G, o * dim * dim));
      PetscCall(PetscArraycpy(qmax, svph->qmax, o));
    }
    PetscCall(PetscFree6(svph->a, svph->xdot, svph->udot, svph->rhodot, svph->G, svph->qmax));
    svph->a = a, svph->xdot = xdot, svph->udot = udot, svph->rhodot = rhodot, svph->G = G, svph->qmax = qmax;
    svph->rates_alloc = na;
  }
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)svph), &size));
  if (size > 1 && svph->method->needs_tess && svph->p->nlocal > svph->preach_alloc) { /* N ranks: the halo reach of each particle, kept */
    const PetscInt na = svph->p->nlocal + svph->p->nlocal / 4 + 16;
    PetscReal     *r;
    PetscCall(PetscMalloc1(na, &r));
    for (PetscInt i = 0; i < na; i++) r[i] = svph->ghost_reach;
    if (svph->preach_alloc) PetscCall(PetscArraycpy(r, svph->preach, svph->preach_alloc));
    PetscCall(PetscFree(svph->preach));
    svph->preach       = r;
    svph->preach_alloc = na;
  }
  {
    PetscBool wall;
    PetscCall(SVPHWallReachActive(svph, &wall));
    if (wall && svph->p->nlocal > svph->wreach_alloc) { /* one rank, 2D: the wall-image reach of each particle, kept */
      const PetscInt na = svph->p->nlocal + svph->p->nlocal / 4 + 16;
      PetscReal     *r;
      PetscCall(PetscMalloc1(na, &r));
      for (PetscInt i = 0; i < na; i++) r[i] = PETSC_MAX_REAL; /* the ghost reach, until the first check sets it */
      if (svph->wreach_alloc) PetscCall(PetscArraycpy(r, svph->wreach, svph->wreach_alloc));
      PetscCall(PetscFree(svph->wreach));
      svph->wreach       = r;
      svph->wreach_alloc = na;
    }
  }
  if (need > svph->work_alloc) {
    PetscCall(PetscFree(svph->work));
    PetscCall(PetscMalloc1(need, &svph->work));
    svph->work_alloc = need;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHStateReserve - sizes the rates and the scratch for the current local particles and ghosts (the
   rates of the particles already there are kept)

   Level: developer
@*/
PetscErrorCode SVPHStateReserve(SVPH svph)
{
  PetscFunctionBeginUser;
  PetscCall(ScratchReserve(svph));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Copy x, v, u, rho of the local particles from the packed state; non-finite values are fatal and named. */
PetscErrorCode SVPHStateLoad(SVPH svph, Vec X)
{
  SVPHParticles      p   = svph->p;
  const PetscInt     dim = svph->dim, bs = 2 * dim + 2;
  const PetscScalar *x;

  PetscFunctionBeginUser;
  PetscCall(SVPHParticlesOpen(p));
  PetscCall(VecGetArrayRead(X, &x));
  for (PetscInt i = 0; i < p->nlocal; i++) {
    for (PetscInt d = 0; d < dim; d++) {
      p->x[i * dim + d] = x[i * bs + d];
      p->v[i * dim + d] = x[i * bs + dim + d];
    }
    p->eps[i]   = x[i * bs + 2 * dim];
    p->rho[i] = x[i * bs + 2 * dim + 1];
  }
  PetscCall(VecRestoreArrayRead(X, &x));
  for (PetscInt i = 0; i < p->nlocal; i++) {
    /* isfinite() is inlined; PETSc's PetscIsInfOrNanReal() is a library call per value (3 % of a 1D step) */
    PetscBool ok = (PetscBool)(isfinite(p->eps[i]) && isfinite(p->rho[i]));
    for (PetscInt d = 0; d < dim; d++) ok = (PetscBool)(ok && isfinite(p->x[i * dim + d]) && isfinite(p->v[i * dim + d]));
    PetscCheck(ok, PETSC_COMM_SELF, PETSC_ERR_FP, "SVPH: non-finite state of particle %" PetscInt_FMT " (rank %d, x = %g): v = %g, u = %g, rho = %g at step %" PetscInt_FMT, p->id[i], PetscGlobalRank, (double)p->x[i * dim], (double)p->v[i * dim], (double)p->eps[i], (double)p->rho[i], svph->steps);
    PetscCheck(p->rho[i] > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SVPH: density %g <= 0 of particle %" PetscInt_FMT " (rank %d, x = %g) at step %" PetscInt_FMT, (double)p->rho[i], p->id[i], PetscGlobalRank, (double)p->x[i * dim], svph->steps);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* A ghost layer wider than this times the need of the state narrows to 1.25 times the need
   (SVPHStateUpdate(); the margin of a widening, so that a need that keeps growing widens it as before) */
#define GHOST_SHRINK 2.5

/* The ghost reach the current state needs on one rank, and on N ranks for a method that does not
   tessellate: kappa max h + 2 max cell size over all ranks (every kernel support and one Voronoi layer) */
static PetscErrorCode GhostReach(SVPH svph, PetscReal *reach)
{
  SVPHParticles p    = svph->p;
  PetscReal     m[2] = {0.0, 0.0}, g[2];

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < p->nlocal; i++) {
    m[0] = PetscMax(m[0], p->h[i]);
    m[1] = PetscMax(m[1], svph->dim == 1 ? p->vol[i] : PetscPowReal(p->vol[i], 1.0 / svph->dim));
  }
  PetscCall(MPIU_Allreduce(m, g, 2, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
  *reach = svph->kernel->kappa * g[0] + 2.0 * g[1];
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The largest distance of plex cell k's vertices from its generator (1D: the cell's length, an upper bound) */
static PetscReal CellReach(SVPH svph, PetscInt k)
{
  const SVPHTess  *t   = &svph->tess;
  const PetscInt   dim = svph->dim, i = t->cellgen[k];
  const PetscReal *xi  = &svph->p->x[i * dim];
  PetscReal        r2  = 0.0;
  if (dim == 1) return svph->p->vol[i]; /* the cell [a, b] holds its generator: r <= b - a */
  for (PetscInt c = t->cvoff[k]; c < t->cvoff[k + 1]; c++) { /* the vertex cycle */
    const PetscReal *w  = &t->vx[t->cvert[c] * dim];
    PetscReal        d2 = 0.0;
    for (PetscInt d = 0; d < dim; d++) d2 += PetscSqr(w[d] - xi[d]);
    r2 = PetscMax(r2, d2);
  }
  return PetscSqrtReal(r2);
}

/* N ranks, a tessellating method: the completeness test of every local cell (architecture.md 5).
   The disk about a vertex w of the cell of x_i through x_i holds no other generator (the Voronoi
   property), and lies within 2 r_i of x_i, r_i the largest vertex distance of the cell; a rank knows
   every generator within the reach R_i of its particle x_i (SVPHHaloBuild()), so R_i >= 2 r_i makes
   the cell exactly its one-rank cell. The first-pass cells of the void rule count too (they place the
   voids, SVPHTessBuild()), and a face point lies within r_i of x_i, so its kernel stencil needs
   kappa h_max + r_i. Every particle's reach becomes 1.25 times its need; if one fell short, *redo is
   set on every rank. */
static PetscErrorCode HaloReachCheck(SVPH svph, PetscBool *redo)
{
  SVPHParticles  p   = svph->p;
  SVPHTess      *t   = &svph->tess;
  const PetscInt dim = svph->dim, nl = p->nlocal;
  PetscReal      hmax = 0.0, hg, lr = 0.0;
  PetscBool      ok = PETSC_TRUE, gok;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < nl; i++) hmax = PetscMax(hmax, p->h[i]);
  PetscCall(MPIU_Allreduce(&hmax, &hg, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
  for (PetscInt k = 0; k < t->ncell; k++) {
    const PetscInt  i = t->cellgen[k];
    const PetscReal r = CellReach(svph, k);
    PetscReal       need = PetscMax(svph->kernel->kappa * hg + r, 2.0 * r);
    if (dim >= 2 && svph->voids) need = PetscMax(need, 2.0 * t->r1[i]);
    if (need > svph->preach[i]) ok = PETSC_FALSE;
    svph->preach[i] = 1.25 * need;
  }
  PetscCall(MPIU_Allreduce(&ok, &gok, 1, MPIU_BOOL, MPI_LAND, PetscObjectComm((PetscObject)svph)));
  *redo = (PetscBool)!gok;
  /* the boundary images of every rank reach as far as its farthest-reaching particle */
  for (PetscInt i = 0; i < nl; i++) lr = PetscMax(lr, svph->preach[i]);
  PetscCall(MPIU_Allreduce(&lr, &svph->ghost_reach, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHWallReachActive - whether each local particle is mirrored across a wall only as far as it needs
   (SVPHGhostsBuild() with svph->wreach), instead of within the ghost reach R of every particle

   Notes:
   On one rank with the 2D tessellation, which takes no wall image into the triangulation
   (docs/tessellation.md), a wall image of x_j is read by a face stencil only (method.md 4.1: every
   member j with |H_j (x_f - x_j)| < kappa, so within kappa h_j of a face point x_f, which lies in the
   domain, at least the distance d_j of x_j from the wall away from its image) and as the wall partner of
   x_j's own cell (which touches the wall only if d_j <= r_j, its largest vertex distance). So the image is
   needed only if d_j < max(kappa h_j, r_j); R is kappa max h + 2 max cell, which the hot centre of a Sedov
   blast stretches over most of the box. The void generators (which read the first pass's faces) and N
   ranks (the halo) keep R.

   Not Collective

   Level: developer
@*/
PetscErrorCode SVPHWallReachActive(SVPH svph, PetscBool *active)
{
  PetscMPIInt size;
  PetscBool   wall;

  PetscFunctionBeginUser;
  *active = PETSC_FALSE;
  if (!svph->wall_images_needed || svph->dim != 2 || !svph->method || !svph->method->needs_tess || svph->voids || !svph->domain) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)svph), &size));
  if (size > 1) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(SVPHDomainHasBoundary(svph->domain, SVPH_BC_WALL, &wall));
  *active = wall;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* SVPHWallReachActive(): every local particle has the wall images its support and its cell need (the
   rule of SVPHWallReachActive(), with the smoothing scales and cells of this update); *redo if one of
   them was not built. Each particle's reach becomes 1.25 max(kappa h_i, 2 r_i) for the next build. */
static PetscErrorCode WallReachCheck(SVPH svph, PetscBool *redo)
{
  SVPHParticles    p   = svph->p;
  SVPHTess        *t   = &svph->tess;
  const PetscInt   dim = svph->dim;
  const PetscReal *lo, *hi, kappa = svph->kernel->kappa;
  PetscBool        wall[SVPH_MAX_DIM][2];

  PetscFunctionBeginUser;
  *redo = PETSC_FALSE;
  PetscCall(SVPHDomainGetBox(svph->domain, &lo, &hi));
  PetscCall(SVPHDomainGetWalls(svph->domain, wall));
  PetscCheck(t->ncell == p->nlocal, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%" PetscInt_FMT " cells for %" PetscInt_FMT " local particles", t->ncell, p->nlocal);
  for (PetscInt k = 0; k < t->ncell; k++) {
    const PetscInt   i  = t->cellgen[k];
    const PetscReal *xi = &p->x[i * dim], built = PetscMin(svph->ghost_reach, svph->wreach[i]), r = CellReach(svph, k);
    const PetscReal  need = PetscMax(kappa * p->h[i], r);
    for (PetscInt d = 0; d < dim; d++) {
      const PetscReal dlo = xi[d] - lo[d], dhi = hi[d] - xi[d];
      if (wall[d][0] && dlo > 0.0 && dlo < need && !(dlo < built)) *redo = PETSC_TRUE;
      if (wall[d][1] && dhi > 0.0 && dhi < need && !(dhi < built)) *redo = PETSC_TRUE;
    }
    svph->wreach[i] = 1.25 * PetscMax(kappa * p->h[i], 2.0 * r);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The ghost list of a state update (SVPHGhostsBuild()). On N ranks, for a method that does not
   tessellate, the list is built with the reach R_b = (1 + s) R (s = -svph_halo_skin, R the ghost reach)
   and kept by the later updates while 2 max_i |x_i - x_i^b| <= R_b - R over all ranks (x^b the
   positions at the build): a pair of generators within R now was within R + 2 max |x - x^b| <= R_b at
   the build, so it is in the list (a Verlet skin). The list of one rank and of a tessellating method
   (whose per-particle reach follows the cells, HaloReachCheck()) is rebuilt at every update; a
   migration drops the list (ghost_built = 0, SVPHMigrateStep()). */
static PetscErrorCode GhostsUpdate(SVPH svph)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, nl = p->nlocal;
  PetscMPIInt    size;
  PetscReal      Rb;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)svph), &size));
  if (size == 1 || svph->method->needs_tess || svph->halo_skin == 0.0) {
    PetscCall(SVPHGhostsBuild(svph, svph->ghost_reach));
    svph->ghost_builds++;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (svph->ghost_built > 0.0) {
    PetscReal d2 = nl == svph->nbuilt ? 0.0 : PETSC_MAX_REAL, dmax;
    for (PetscInt i = 0; i < nl && d2 < PETSC_MAX_REAL; i++) {
      PetscReal r2 = 0.0;
      for (PetscInt d = 0; d < dim; d++) r2 += PetscSqr(p->x[i * dim + d] - svph->xbuilt[i * dim + d]);
      d2 = PetscMax(d2, r2);
    }
    d2 = d2 < PETSC_MAX_REAL ? PetscSqrtReal(d2) : d2;
    PetscCall(MPIU_Allreduce(&d2, &dmax, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
    if (2.0 * dmax <= svph->ghost_built - svph->ghost_reach) {
      PetscCall(SVPHParticlesOpen(p));
      svph->ghost_reuses++;
      PetscFunctionReturn(PETSC_SUCCESS);
    }
  }
  Rb = (1.0 + svph->halo_skin) * svph->ghost_reach;
  PetscCall(SVPHGhostsBuild(svph, Rb));
  if (nl * dim > svph->xbuilt_alloc) {
    PetscCall(PetscFree(svph->xbuilt));
    svph->xbuilt_alloc = nl * dim + nl / 4 + 16;
    PetscCall(PetscMalloc1(svph->xbuilt_alloc, &svph->xbuilt));
  }
  PetscCall(PetscArraycpy(svph->xbuilt, p->x, nl * dim));
  svph->nbuilt      = nl;
  svph->ghost_built = Rb;
  svph->ghost_builds++;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The void rule reads the smoothing tensors (SVPHTessBuild()): a state update that tessellates again
   (a wider ghost layer or halo) restores the tensors the first build read, so that the voids do not
   depend on how many builds an update took (on one rank or N). save: keep H and h of the locals. */
static PetscErrorCode SmoothingSave(SVPH svph, PetscBool save)
{
  SVPHParticles  p  = svph->p;
  const PetscInt dd = svph->dim * svph->dim, nl = p->nlocal;

  PetscFunctionBeginUser;
  if (save && nl * (dd + 1) > svph->hsave_alloc) {
    PetscCall(PetscFree(svph->hsave));
    svph->hsave_alloc = nl * (dd + 1) + nl / 4 + 16;
    PetscCall(PetscMalloc1(svph->hsave_alloc, &svph->hsave));
  }
  if (save) {
    PetscCall(PetscArraycpy(svph->hsave, p->H, nl * dd));
    PetscCall(PetscArraycpy(svph->hsave + nl * dd, p->h, nl));
  } else {
    PetscCall(PetscArraycpy(p->H, svph->hsave, nl * dd));
    PetscCall(PetscArraycpy(p->h, svph->hsave + nl * dd, nl));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* N ranks, before the first tessellation: a reach from the particle spacing dx = (m/rho)^{1/nu}, so
   that the first cells are not those of a rank alone (whose cells along its cut are huge and would
   set a reach spanning the domain): 1.25 (kappa n_h + 2) max dx, for every particle */
static PetscErrorCode GhostReachInitial(SVPH svph)
{
  SVPHParticles p = svph->p;
  PetscReal     dx = 0.0, g;
  PetscMPIInt   size;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)svph), &size));
  if (size == 1 || svph->ghost_reach > 0.0 || !svph->method->needs_tess) PetscFunctionReturn(PETSC_SUCCESS); /* SPH: the one-rank sequence of reaches (the ideal H recommits when it widens) */
  for (PetscInt i = 0; i < p->nlocal; i++) dx = PetscMax(dx, PetscPowReal(p->m[i] / p->rho[i], 1.0 / svph->dim));
  PetscCall(MPIU_Allreduce(&dx, &g, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
  svph->ghost_reach = 1.25 * (svph->kernel->kappa * svph->nperh + 2.0) * g;
  PetscCall(SVPHStateReserve(svph));
  for (PetscInt i = 0; i < p->nlocal; i++) svph->preach[i] = svph->ghost_reach;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode EOSUpdate(SVPH svph)
{
  SVPHParticles p = svph->p;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_EOS, 0, 0, 0, 0));
  for (PetscInt i = 0; i < p->nlocal; i++) svph->eos->ops.pressure(svph->eos, p->mat[i], p->rho[i], p->eps[i], &p->P[i], &p->cs[i]);
  if (svph->fcellpressure > 0.0) {
    PetscReal c;
    for (PetscInt i = 0; i < p->nlocal; i++) svph->eos->ops.pressure(svph->eos, p->mat[i], p->m[i] / p->vol[i], p->eps[i], &p->Pcell[i], &c);
  }
  PetscCall(PetscLogEventEnd(SVPH_EOS, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The neighbour bins cover the largest support of any generator. */
static PetscErrorCode NeighborsUpdate(SVPH svph)
{
  SVPHParticles  p = svph->p;
  const PetscInt n = p->nlocal + p->nghost;
  PetscReal      hmax = 0.0;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < n; i++) hmax = PetscMax(hmax, p->h[i]);
  if (n == 0) hmax = 1.0; /* a rank without particles or ghosts (N ranks): empty bins of any size */
  PetscCall(SVPHCellListBuild(&svph->cl, svph->dim, n, p->x, svph->kernel->kappa * hmax));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The derived quantities are now those of X as it is: remember X and its object state (PETSc counts
   every write access to a Vec), so that a rate evaluation at the same, unwritten X can skip the update. */
static PetscErrorCode StateRecord(SVPH svph, Vec X)
{
  PetscFunctionBeginUser;
  svph->state_X = X;
  PetscCall(PetscObjectStateGet((PetscObject)X, &svph->state_Xstate));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHStateCurrent - whether the derived quantities are those of X: the last state update (or end-of-step
   update) was on this vector and nothing has written to it since; always false with -svph_state_reuse 0

   Not Collective

   Level: developer

.seealso: `SVPHStateInvalidate()`, `SVPHEvaluateRates()`
@*/
PetscErrorCode SVPHStateCurrent(SVPH svph, Vec X, PetscBool *current)
{
  PetscObjectState st;

  PetscFunctionBeginUser;
  *current = PETSC_FALSE;
  if (!svph->state_reuse || X != svph->state_X) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscObjectStateGet((PetscObject)X, &st));
  *current = (PetscBool)(st == svph->state_Xstate);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHStateInvalidate - forgets which state the derived quantities belong to: the next rate evaluation
   runs the full state update. Called where the particles change outside the packed state (a migration,
   a checkpoint's reload, a chunk's restart of the swarm).

   Not Collective

   Level: developer

.seealso: `SVPHEvaluateRates()`, `SVPHStateUpdate()`
@*/
PetscErrorCode SVPHStateInvalidate(SVPH svph)
{
  PetscFunctionBeginUser;
  svph->state_X      = NULL;
  svph->state_Xstate = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHStateUpdate - makes every derived quantity consistent with the packed state X: ghost images,
   tessellation (if the method uses it), smoothing scales, EOS, neighbour bins (method.md 3.4, 7.5)

   Collective

   Level: developer
@*/
PetscErrorCode SVPHStateUpdate(SVPH svph, Vec X)
{
  PetscMPIInt     size;
  const PetscBool keepH = SVPHVoidsReadSmoothing(svph);
  PetscBool       wall;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_StateUpdate, 0, 0, 0, 0));
  PetscCall(SVPHStateLoad(svph, X));
  svph->hsave_restored = PETSC_FALSE; /* a restart's tensors (SVPHCheckpointRestore()) are in p->H now */
  PetscCall(GhostReachInitial(svph));
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)svph), &size));
  if (keepH) PetscCall(SmoothingSave(svph, PETSC_TRUE));
  PetscCall(SVPHWallReachActive(svph, &wall));
  for (PetscInt it = 0;; it++) {
    PetscReal need = 0.0;
    PetscBool redo, wredo = PETSC_FALSE;
    if (keepH && it > 0) PetscCall(SmoothingSave(svph, PETSC_FALSE)); /* a rebuild places the voids as the first build did */
    PetscCall(GhostsUpdate(svph));
    PetscCall(SVPHGhostsRefresh(svph));
    PetscCall(ScratchReserve(svph));
    if (svph->method->needs_tess) PetscCall(SVPHTessBuild(svph));
    PetscCall(svph->method->ops.smoothing(svph));
    if (size > 1 && svph->method->needs_tess) { /* the completeness test of every local cell */
      PetscCall(HaloReachCheck(svph, &redo));
      PetscCheck(!redo || it < 3, PetscObjectComm((PetscObject)svph), PETSC_ERR_PLIB, "The halo reach did not settle in %" PetscInt_FMT " rebuilds (reach %g)", it + 1, (double)svph->ghost_reach);
      if (!redo) break;
      continue;
    }
    if (wall) PetscCall(WallReachCheck(svph, &wredo));
    PetscCall(GhostReach(svph, &need));
    if ((need <= svph->ghost_reach && !wredo) || it == 3) {
      PetscCheck(need <= svph->ghost_reach, PetscObjectComm((PetscObject)svph), PETSC_ERR_PLIB, "Ghost reach did not settle (%g > %g)", (double)need, (double)svph->ghost_reach);
      PetscCheck(!wredo, PetscObjectComm((PetscObject)svph), PETSC_ERR_PLIB, "The wall images did not settle in %" PetscInt_FMT " builds", it + 1);
      /* the layer follows a need that fell well below it (for the next update): the first cells of a
         free surface, before its void generators exist, are cut by the far box and set a reach of the
         box's size, which would image every particle across every wall for the whole run */
      if (svph->ghost_reach > GHOST_SHRINK * need) svph->ghost_reach = 1.25 * need;
      break;
    }
    if (need > svph->ghost_reach) svph->ghost_reach = 1.25 * need; /* smoothing scales grew: widen the ghost layer and redo */
  }
  PetscCall(EOSUpdate(svph));
  PetscCall(SVPHGhostsRefresh(svph));
  PetscCall(NeighborsUpdate(svph));
  PetscCall(StateRecord(svph, X));
  PetscCall(PetscLogEventEnd(SVPH_StateUpdate, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHStateFinish - the end-of-step update: state update on the new positions, then the density sum
   (method.md 5.3, before the EOS: 7.5 step 6), smoothing scales and EOS again; writes rho into X

   Collective

   Level: developer
@*/
PetscErrorCode SVPHStateFinish(SVPH svph, Vec X)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, bs = 2 * dim + 2;

  PetscFunctionBeginUser;
  PetscCall(SVPHStateUpdate(svph, X));
  if (svph->method->ops.density && svph->density != SVPH_DENSITY_INTEGRATE) {
    PetscScalar *x;
    PetscCall(svph->method->ops.density(svph));
    PetscCall(VecGetArray(X, &x));
    for (PetscInt i = 0; i < p->nlocal; i++) x[i * bs + 2 * dim + 1] = p->rho[i];
    PetscCall(VecRestoreArray(X, &x));
    PetscCall(svph->method->ops.smoothing(svph));
    PetscCall(EOSUpdate(svph));
    PetscCall(SVPHGhostsRefresh(svph));
    PetscCall(NeighborsUpdate(svph));
    PetscCall(StateRecord(svph, X)); /* the density written into X is the one the derived quantities hold */
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHEvaluateRates - the right-hand side at state X: F = (dx/dt, dv/dt, du/dt (pdV), drho/dt) per particle;
   keeps the interactions (face forces) for the compatible energy update

   Notes:
   The state update (ghosts, tessellation, smoothing, EOS, bins) is skipped when the derived quantities
   already belong to X (-svph_state_reuse, SVPHStateCurrent()): the midpoint predictor asks for the rates
   at t^n on the state the end-of-step update of the previous step has just made consistent (method.md
   7.5 step 6), which would otherwise tessellate the same positions twice. The update is idempotent there
   (the ideal H does not commit outside the end-of-step update, method.md 8.3), so the skip changes no bit.

   Collective

   Input Parameters:
+  svph - the solver
.  t - time
.  X - packed state
-  tau - the increment the position rate will be applied over (centroidal relaxation cap)

   Output Parameter:
.  F - packed rates

   Level: developer
@*/
PetscErrorCode SVPHEvaluateRates(SVPH svph, PetscReal t, Vec X, PetscReal tau, Vec F)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, bs = 2 * dim + 2;
  PetscScalar   *f;
  PetscBool      current;

  PetscFunctionBeginUser;
  PetscCall(SVPHStateCurrent(svph, X, &current));
  if (current) svph->state_reuses++; /* e.g. the midpoint predictor's rates at t^n, on the end-of-step state */
  else PetscCall(SVPHStateUpdate(svph, X));
  PetscCall(svph->method->ops.rhs(svph, tau > 0 ? tau : 1.0));
  PetscCall(VecGetArrayWrite(F, &f));
  for (PetscInt i = 0; i < p->nlocal; i++) {
    for (PetscInt d = 0; d < dim; d++) {
      f[i * bs + d]       = svph->xdot[i * dim + d];
      f[i * bs + dim + d] = svph->a[i * dim + d];
    }
    f[i * bs + 2 * dim]     = svph->udot[i];
    f[i * bs + 2 * dim + 1] = svph->rhodot[i];
  }
  PetscCall(VecRestoreArrayWrite(F, &f));
  svph->rates_valid = PETSC_TRUE;
  (void)t;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHComputeTimeStep - the CFL vote dt = cfl * min_i (candidates of method.md 7.1), reduced over ranks;
   counts the candidate that set it (svph->dt_limited, the report's dt_limiters)

   Collective

   Level: developer
@*/
PetscErrorCode SVPHComputeTimeStep(SVPH svph, PetscReal *dt)
{
  struct {
    double v;
    int    k;
  } in, out;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Timestep, 0, 0, 0, 0));
  {
    PetscReal dl;
    PetscCall(svph->method->ops.timestep(svph, &dl));
    in.v = (double)dl;
    in.k = svph->dtlim.i >= 0 ? (int)svph->dtlim.which : SVPH_DT_NCAND;
  }
  /* the smallest vote and the candidate that set it (MINLOC: the smaller candidate index on a tie) */
  PetscCallMPI(MPIU_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MINLOC, PetscObjectComm((PetscObject)svph)));
  if (out.k >= 0 && out.k < SVPH_DT_NCAND) svph->dt_limited[out.k]++;
  *dt = svph->cfl * (PetscReal)out.v;
  PetscCall(PetscLogEventEnd(SVPH_Timestep, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHCheckTimeStep - stops a run whose time step dt at time t has collapsed below -svph_dt_min
   (default 1e-12 x the final time), naming the step, the time and the last domain error; the last
   step, cut to end on the final time, is not a collapse

   Collective

   Level: developer
@*/
PetscErrorCode SVPHCheckTimeStep(SVPH svph, PetscReal t, PetscReal dt)
{
  PetscReal tmax, dtmin = svph->dt_min;
  TSType    type;

  PetscFunctionBeginUser;
  PetscCall(TSGetMaxTime(svph->ts, &tmax));
  PetscCall(TSGetType(svph->ts, &type));
  if (dtmin == 0.0) dtmin = 1e-12 * PetscAbsReal(tmax);
  PetscCheck(dt >= dtmin || t + dt >= tmax - 1e-12 * PetscAbsReal(tmax), PetscObjectComm((PetscObject)svph), PETSC_ERR_NOT_CONVERGED, "TS %s: the time step collapsed to %g (< -svph_dt_min %g) at step %" PetscInt_FMT ", t = %g%s%s", type, (double)dt, (double)dtmin, svph->steps, (double)t, svph->domain_msg[0] ? "; last domain error: " : "", svph->domain_msg);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHTotals - total mass, momentum and energy sum m (v^2/2 + u) of the current particles

   Collective

   Level: intermediate
@*/
PetscErrorCode SVPHTotals(SVPH svph, PetscReal *M, PetscReal Pm[], PetscReal *E)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim;
  PetscReal      l[2 + SVPH_MAX_DIM] = {0}, g[2 + SVPH_MAX_DIM];

  PetscFunctionBeginUser;
  PetscCall(SVPHParticlesOpen(p));
  for (PetscInt i = 0; i < p->nlocal; i++) {
    l[0] += p->m[i];
    l[1] += p->m[i] * (0.5 * SVPHDot(dim, &p->v[i * dim], &p->v[i * dim]) + p->eps[i]);
    for (PetscInt d = 0; d < dim; d++) l[2 + d] += p->m[i] * p->v[i * dim + d];
  }
  PetscCall(MPIU_Allreduce(l, g, 2 + dim, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)svph)));
  *M = g[0];
  *E = g[1];
  for (PetscInt d = 0; d < dim; d++) Pm[d] = g[2 + d];
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHBoundaryTotals - the boundary work W_b and impulse I_b booked so far (wall and open faces, wall
   reflections), summed over the ranks (each rank books its own particles' faces)

   Collective

   Level: developer
@*/
PetscErrorCode SVPHBoundaryTotals(SVPH svph, PetscReal *Wb, PetscReal Ib[])
{
  PetscReal l[1 + SVPH_MAX_DIM], g[1 + SVPH_MAX_DIM];

  PetscFunctionBeginUser;
  l[0] = svph->Wb;
  for (PetscInt d = 0; d < svph->dim; d++) l[1 + d] = svph->Ib[d];
  PetscCall(MPIU_Allreduce(l, g, (PetscMPIInt)(1 + svph->dim), MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)svph)));
  *Wb = g[0];
  for (PetscInt d = 0; d < svph->dim; d++) Ib[d] = g[1 + d];
  PetscFunctionReturn(PETSC_SUCCESS);
}
