/* particles.c - the one particle store: the field table, the DMSwarm that owns the fields (local
   particles followed by ghosts during the solve), and the one ghost mechanism: wall mirrors and
   periodic translates as axis-aligned affine images of local particles (method.md 3.5, 12.1). MPI
   halo copies join the same ghost range. */
#include <svph/private/svphimpl.h>
#include <stddef.h>

#define BOTH (SVPH_OUTPUT_PARTICLES | SVPH_OUTPUT_CELLS)
#define F(name, shape, type, ghost, out, ckpt, need, member, help) {name, shape, type, ghost, out, ckpt, need, offsetof(struct _p_SVPHParticles, member), help}
/* The particle fields, in the order of the CSV columns (id first). Every other list of fields is
   derived from this one. "ckpt" marks the fields a checkpoint holds (src/io/checkpoint.c): every field
   the first step after a restart reads before its state update recomputes it. P, cs and vol are derived,
   but the CFL vote of that step reads cs and vol (and the first VTU file of the restarted run P) from the
   end-of-step state: recomputing them at the restart would be bitwise only with the same ghosts and
   tessellation order. Pcell is recomputed by every state update before anything reads it. */
const SVPHFieldInfo SVPHFieldTable[] = {
  F("id", SVPH_FIELD_SCALAR, PETSC_INT, SVPH_GHOST_COPY, BOTH, PETSC_TRUE, SVPH_FIELD_ALWAYS, id, "global particle id"),
  F("x", SVPH_FIELD_VECTOR, PETSC_REAL, SVPH_GHOST_POINT, BOTH, PETSC_TRUE, SVPH_FIELD_ALWAYS, x, "position"),
  F("v", SVPH_FIELD_VECTOR, PETSC_REAL, SVPH_GHOST_VECTOR, BOTH, PETSC_TRUE, SVPH_FIELD_ALWAYS, v, "velocity"),
  F("rho", SVPH_FIELD_SCALAR, PETSC_REAL, SVPH_GHOST_COPY, BOTH, PETSC_TRUE, SVPH_FIELD_ALWAYS, rho, "mass density"),
  F("P", SVPH_FIELD_SCALAR, PETSC_REAL, SVPH_GHOST_COPY, BOTH, PETSC_TRUE, SVPH_FIELD_ALWAYS, P, "pressure"),
  F("eps", SVPH_FIELD_SCALAR, PETSC_REAL, SVPH_GHOST_COPY, BOTH, PETSC_TRUE, SVPH_FIELD_ALWAYS, eps, "specific thermal energy"),
  F("m", SVPH_FIELD_SCALAR, PETSC_REAL, SVPH_GHOST_COPY, BOTH, PETSC_TRUE, SVPH_FIELD_ALWAYS, m, "mass"),
  F("vol", SVPH_FIELD_SCALAR, PETSC_REAL, SVPH_GHOST_COPY, BOTH, PETSC_TRUE, SVPH_FIELD_ALWAYS, vol, "Voronoi cell volume"),
  F("h", SVPH_FIELD_SCALAR, PETSC_REAL, SVPH_GHOST_COPY, BOTH, PETSC_TRUE, SVPH_FIELD_ALWAYS, h, "largest principal smoothing scale"),
  F("H", SVPH_FIELD_TENSOR, PETSC_REAL, SVPH_GHOST_TENSOR, 0, PETSC_TRUE, SVPH_FIELD_ALWAYS, H, "smoothing tensor (row-major)"),
  F("cs", SVPH_FIELD_SCALAR, PETSC_REAL, SVPH_GHOST_COPY, 0, PETSC_TRUE, SVPH_FIELD_ALWAYS, cs, "sound speed"),
  F("mat", SVPH_FIELD_SCALAR, PETSC_INT, SVPH_GHOST_COPY, SVPH_OUTPUT_CELLS, PETSC_TRUE, SVPH_FIELD_ALWAYS, mat, "material id"),
  F("Pcell", SVPH_FIELD_SCALAR, PETSC_REAL, SVPH_GHOST_COPY, 0, PETSC_FALSE, SVPH_FIELD_CELLPRESSURE, Pcell, "pressure from the cell density m/V (-svph_fcellpressure)"),
};
#undef F
#undef BOTH
const PetscInt SVPHNumFields = (PetscInt)(sizeof(SVPHFieldTable) / sizeof(SVPHFieldTable[0]));

/* entries per particle of a field in dimension dim */
PetscInt SVPHFieldBlockSize(const SVPHFieldInfo *f, PetscInt dim)
{
  return f->shape == SVPH_FIELD_SCALAR ? 1 : (f->shape == SVPH_FIELD_VECTOR ? dim : dim * dim);
}

/*@C
   SVPHParticlesFindField - the table index of a field by its name

   Not Collective

   Level: developer
@*/
PetscErrorCode SVPHParticlesFindField(const char name[], PetscInt *k)
{
  PetscFunctionBeginUser;
  for (*k = 0; *k < SVPHNumFields; (*k)++) {
    PetscBool eq;
    PetscCall(PetscStrcmp(name, SVPHFieldTable[*k].name, &eq));
    if (eq) PetscFunctionReturn(PETSC_SUCCESS);
  }
  {
    char   list[256] = "";
    size_t len       = 0;
    for (PetscInt j = 0; j < SVPHNumFields; j++) {
      PetscCall(PetscSNPrintf(list + len, sizeof(list) - len, "%s%s", j ? ", " : "", SVPHFieldTable[j].name));
      PetscCall(PetscStrlen(list, &len));
    }
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown particle field \"%s\" (the fields: %s)", name, list);
  }
}

/* the working pointer slot of field k */
static inline void **FieldSlot(SVPHParticles p, PetscInt k)
{
  return (void **)((char *)p + SVPHFieldTable[k].offset);
}

/* The array of field k (NULL if this run did not register it); valid while the store is open. */
void *SVPHParticlesFieldArray(SVPHParticles p, PetscInt k)
{
  return *FieldSlot(p, k);
}

/*@C
   SVPHParticlesRegister - registers the fields of SVPHFieldTable on a DMSwarm (between
   DMSwarmInitializeFieldRegister() and DMSwarmFinalizeFieldRegister(), which it calls)

   Input Parameters:
+  swarm - a DMSwarm of type basic
.  dim - the dimension
.  need - need[SVPH_FIELD_...]: which optional groups this run uses (need[SVPH_FIELD_ALWAYS] is ignored)
-  nhistory - reals per particle of the "history" field (0: none): the state outside the table that a
   particle carries when it moves to another rank (SVPHMigrate()); not a table field, never output

   Level: developer
@*/
PetscErrorCode SVPHParticlesRegister(DM swarm, PetscInt dim, const PetscBool need[], PetscInt nhistory)
{
  PetscFunctionBeginUser;
  PetscCall(DMSwarmInitializeFieldRegister(swarm));
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    const SVPHFieldInfo *f = &SVPHFieldTable[k];
    if (f->need != SVPH_FIELD_ALWAYS && !need[f->need]) continue;
    PetscCall(DMSwarmRegisterPetscDatatypeField(swarm, f->name, SVPHFieldBlockSize(f, dim), f->type));
  }
  if (nhistory > 0) PetscCall(DMSwarmRegisterPetscDatatypeField(swarm, "history", nhistory, PETSC_REAL));
  PetscCall(DMSwarmFinalizeFieldRegister(swarm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHParticlesCreate - the store on a swarm whose fields SVPHParticlesRegister() registered (with
   the same need[]) and whose local particles a problem filled; opens it

   Level: developer
@*/
PetscErrorCode SVPHParticlesCreate(DM swarm, PetscInt dim, const PetscBool need[], SVPHParticles *p)
{
  PetscFunctionBeginUser;
  PetscCheck(SVPHNumFields <= 32, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Raise the size of SVPHParticles.registered");
  PetscCall(PetscNew(p));
  (*p)->dim     = dim;
  (*p)->swarm   = swarm;
  (*p)->unit[0] = (*p)->unit[1] = MPI_DATATYPE_NULL;
  PetscCall(PetscObjectReference((PetscObject)swarm));
  for (PetscInt k = 0; k < SVPHNumFields; k++) (*p)->registered[k] = (PetscBool)(SVPHFieldTable[k].need == SVPH_FIELD_ALWAYS || need[SVPHFieldTable[k].need]);
  PetscCall(DMSwarmGetLocalSize(swarm, &(*p)->nlocal));
  PetscCall(SVPHParticlesOpen(*p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode GhostsRefreshStore(SVPHParticles);

/* take / give back every registered field */
static PetscErrorCode FieldsGet(SVPHParticles p)
{
  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    if (p->registered[k]) PetscCall(DMSwarmGetField(p->swarm, SVPHFieldTable[k].name, NULL, NULL, FieldSlot(p, k)));
    else *FieldSlot(p, k) = NULL;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FieldsRestore(SVPHParticles p)
{
  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < SVPHNumFields; k++)
    if (p->registered[k]) PetscCall(DMSwarmRestoreField(p->swarm, SVPHFieldTable[k].name, NULL, NULL, FieldSlot(p, k)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHParticlesOpen - takes every registered field of the swarm (DMSwarmGetField) into the working
   pointers; the ghosts of the current list, dropped by SVPHParticlesClose(), are restored from their
   sources. A no-op if the store is open.

   Level: developer
@*/
PetscErrorCode SVPHParticlesOpen(SVPHParticles p)
{
  PetscFunctionBeginUser;
  if (p->open) PetscFunctionReturn(PETSC_SUCCESS);
  if (p->nghost) PetscCall(DMSwarmSetLocalSizes(p->swarm, p->nlocal + p->nghost, (p->nlocal + p->nghost) / 4 + 16));
  PetscCall(FieldsGet(p));
  p->open = PETSC_TRUE;
  if (p->nghost) PetscCall(GhostsRefreshStore(p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHParticlesClose - gives the fields back to the swarm (DMSwarmRestoreField) and drops the ghost
   slots, so that the swarm holds exactly the local particles (the ghost list is kept, and
   SVPHParticlesOpen() restores the ghosts); a no-op if the store is closed

   Level: developer
@*/
PetscErrorCode SVPHParticlesClose(SVPHParticles p)
{
  PetscFunctionBeginUser;
  if (!p || !p->open) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(FieldsRestore(p));
  p->open = PETSC_FALSE;
  if (p->nghost) PetscCall(DMSwarmSetLocalSizes(p->swarm, p->nlocal, -1));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Ghost metadata for n ghosts (keeps the first nkeep). */
PetscErrorCode SVPHGhostsReserve(SVPHParticles p, PetscInt n, PetscInt nkeep)
{
  const PetscInt dim = p->dim;
  PetscInt      *src, *sgn;
  PetscReal     *off, *gx;
  PetscBool     *per, *rem;

  PetscFunctionBeginUser;
  if (n <= p->ghost_alloc) PetscFunctionReturn(PETSC_SUCCESS);
  n = PetscMax(n, 2 * p->ghost_alloc + 16);
  PetscCall(PetscMalloc6(n, &src, n * dim, &sgn, n * dim, &off, n, &per, n, &rem, n * dim, &gx));
  if (nkeep) {
    PetscCall(PetscArraycpy(src, p->src, nkeep));
    PetscCall(PetscArraycpy(sgn, p->sgn, nkeep * dim));
    PetscCall(PetscArraycpy(off, p->off, nkeep * dim));
    PetscCall(PetscArraycpy(per, p->periodic, nkeep));
    PetscCall(PetscArraycpy(rem, p->remote, nkeep));
    PetscCall(PetscArraycpy(gx, p->gx, nkeep * dim));
  }
  PetscCall(PetscFree6(p->src, p->sgn, p->off, p->periodic, p->remote, p->gx));
  p->src = src, p->sgn = sgn, p->off = off, p->periodic = per, p->remote = rem, p->gx = gx;
  p->ghost_alloc = n;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHParticlesSetGhostCount - sizes the swarm for the local particles and ng ghosts behind them
   (the field arrays may move: the store is reopened); nothing is done when ng is unchanged

   Level: developer
@*/
PetscErrorCode SVPHParticlesSetGhostCount(SVPHParticles p, PetscInt ng)
{
  PetscFunctionBeginUser;
  if (!p->open) {
    p->nghost = 0; /* the list is being replaced: nothing to restore */
    PetscCall(SVPHParticlesOpen(p));
  }
  if (ng == p->nghost) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(FieldsRestore(p));
  /* a buffer of a quarter of the new size: a ghost count that varies a little never reallocates */
  PetscCall(DMSwarmSetLocalSizes(p->swarm, p->nlocal + ng, (p->nlocal + ng) / 4 + 16));
  p->nghost = ng;
  PetscCall(FieldsGet(p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHParticlesDestroy(SVPHParticles *p)
{
  PetscFunctionBeginUser;
  if (!*p) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(SVPHParticlesClose(*p));
  PetscCall(DMDestroy(&(*p)->swarm));
  PetscCall(SVPHHaloDestroy(*p));
  PetscCall(PetscFree6((*p)->src, (*p)->sgn, (*p)->off, (*p)->periodic, (*p)->remote, (*p)->gx));
  PetscCall(PetscFree(*p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Append (to the metadata) the image of generator j under x'_d = s x_d + o along axis d, composing
   j's own transform if j is a ghost. */
static PetscErrorCode GhostAppend(SVPHParticles p, PetscInt j, PetscInt d, PetscInt s, PetscReal o, PetscBool periodic)
{
  const PetscInt dim = p->dim, k = p->nghost;

  PetscFunctionBeginUser;
  PetscCall(SVPHGhostsReserve(p, k + 1, k));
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
  p->remote[k] = PETSC_FALSE;
  for (PetscInt e = 0; e < dim; e++) p->gx[k * dim + e] = p->sgn[k * dim + e] * p->x[p->src[k] * dim + e] + p->off[k * dim + e];
  p->nghost++;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGhostsBuild - creates the boundary images of every local particle within the reach R of a
   wall or periodic side, axis by axis so that corners get images of images, then the halo (other ranks'
   particles within R, SVPHHaloBuild()), and sizes the swarm for them

   Input Parameters:
+  svph - the solver
-  R - the reach: the ghost reach, or more (the skin of SVPHStateUpdate() on N ranks)

   Notes:
   The ghost reach (kappa * max h, with a margin, plus one cell) covers every kernel support and one layer
   of Voronoi neighbours. Fields are filled by SVPHGhostsRefresh(). A particle exactly on a wall gets
   no image there (it would coincide with itself): its cell is clipped by the wall instead. Where
   SVPHWallReachActive() holds, a local particle i (and its periodic images) is mirrored across a wall only
   within min(R, svph->wreach[i]) of it (the need of its own support and cell, SVPHStateUpdate()).

   Level: developer
@*/
PetscErrorCode SVPHGhostsBuild(SVPH svph, PetscReal R)
{
  SVPHParticles   p   = svph->p;
  const PetscInt  dim = svph->dim, nl = p->nlocal;
  const PetscReal *blo, *bhi, *wr = NULL;
  PetscInt        ng;
  PetscBool       wall;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Ghosts, 0, 0, 0, 0));
  PetscCall(SVPHWallReachActive(svph, &wall));
  if (wall) wr = svph->wreach;
  PetscCall(SVPHParticlesOpen(p));
  PetscCall(SVPHDomainGetBox(svph->domain, &blo, &bhi));
  ng        = p->nghost; /* the swarm's current ghost slots; the list is rebuilt in the metadata */
  p->nghost = 0;
  for (PetscInt d = 0; d < dim; d++) {
    const PetscInt   n0 = nl + p->nghost;
    const PetscReal  lo = blo[d], hi = bhi[d], L = hi - lo;
    SVPHBoundaryType bc0, bc1;
    PetscCall(SVPHDomainGetBoundary(svph->domain, d, 0, &bc0));
    PetscCall(SVPHDomainGetBoundary(svph->domain, d, 1, &bc1));
    for (PetscInt j = 0; j < n0; j++) {
      const PetscReal xd = j < nl ? p->x[j * dim + d] : p->gx[(j - nl) * dim + d];
      const PetscReal Rw = wr ? PetscMin(R, wr[j < nl ? j : p->src[j - nl]]) : R; /* the reach of its wall images */
      if (bc0 == SVPH_BC_WALL && xd - lo < Rw && xd > lo) PetscCall(GhostAppend(p, j, d, -1, 2.0 * lo, PETSC_FALSE));
      if (bc1 == SVPH_BC_WALL && hi - xd < Rw && xd < hi) PetscCall(GhostAppend(p, j, d, -1, 2.0 * hi, PETSC_FALSE));
      if (bc0 == SVPH_BC_PERIODIC) {
        if (hi - xd < R) PetscCall(GhostAppend(p, j, d, 1, -L, PETSC_TRUE));
        if (xd - lo < R) PetscCall(GhostAppend(p, j, d, 1, L, PETSC_TRUE));
      }
    }
  }
  p->nimage = p->nghost;
  PetscCall(SVPHHaloBuild(svph, R)); /* other ranks' particles and images within reach (none on one rank) */
  {
    const PetscInt nnew = p->nghost;
    p->nghost           = ng;
    PetscCall(SVPHParticlesSetGhostCount(p, nnew));
  }
  PetscCall(PetscLogEventEnd(SVPH_Ghosts, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* apply the rule of a ghost's transform (sgn s, offset o) in place to its bs entries y[] */
static inline void GhostTransform(PetscInt dim, const PetscInt s[], const PetscReal o[], SVPHGhostRule rule, PetscReal y[])
{
  switch (rule) {
  case SVPH_GHOST_COPY:
    break;
  case SVPH_GHOST_POINT:
    for (PetscInt d = 0; d < dim; d++) y[d] = s[d] * y[d] + o[d];
    break;
  case SVPH_GHOST_VECTOR:
    for (PetscInt d = 0; d < dim; d++) y[d] = s[d] * y[d];
    break;
  case SVPH_GHOST_TENSOR:
    for (PetscInt d = 0; d < dim; d++)
      for (PetscInt e = 0; e < dim; e++) y[d * dim + e] = s[d] * s[e] * y[d * dim + e];
    break;
  }
}

/* the MPI type of bs reals for the halo (bs = 1, dim or dim x dim) */
static PetscErrorCode HaloUnit(SVPHParticles p, PetscInt bs, MPI_Datatype *unit)
{
  PetscFunctionBeginUser;
  if (bs == 1) {
    *unit = MPIU_REAL;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  {
    const PetscInt k = bs == p->dim ? 0 : 1;
    PetscCheck(bs == p->dim || bs == p->dim * p->dim, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Halo block size %" PetscInt_FMT " is not 1, dim or dim x dim", bs);
    if (p->unit[k] == MPI_DATATYPE_NULL) {
      PetscCallMPI(MPI_Type_contiguous((PetscMPIInt)bs, MPIU_REAL, &p->unit[k]));
      PetscCallMPI(MPI_Type_commit(&p->unit[k]));
    }
    *unit = p->unit[k];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGhostsScatter - fills the ghost entries of an array laid out like a field (bs entries per
   generator, locals then ghosts) from their sources, transformed by the rule: boundary images from
   their local sources, halo copies from their owners through the star forest

   Collective when there is a halo (N ranks); local on one rank

   Level: developer
@*/
PetscErrorCode SVPHGhostsScatter(SVPHParticles p, PetscInt bs, SVPHGhostRule rule, PetscReal a[])
{
  const PetscInt dim = p->dim, nl = p->nlocal;

  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < p->nimage; k++) {
    const PetscInt g = nl + k, i = p->src[k];
    for (PetscInt c = 0; c < bs; c++) a[g * bs + c] = a[i * bs + c];
    GhostTransform(dim, &p->sgn[k * dim], &p->off[k * dim], rule, &a[g * bs]);
  }
  if (p->halo) {
    MPI_Datatype unit;
    PetscReal   *leaf = a + (nl + p->nimage) * bs;
    PetscCall(PetscLogEventBegin(SVPH_HaloExchange, 0, 0, 0, 0));
    PetscCall(HaloUnit(p, bs, &unit));
    PetscCall(PetscSFBcastBegin(p->halo, unit, a, leaf, MPI_REPLACE));
    PetscCall(PetscSFBcastEnd(p->halo, unit, a, leaf, MPI_REPLACE));
    if (rule != SVPH_GHOST_COPY)
      for (PetscInt k = p->nimage; k < p->nghost; k++) GhostTransform(dim, &p->sgn[k * dim], &p->off[k * dim], rule, &a[(nl + k) * bs]);
    PetscCall(PetscLogEventEnd(SVPH_HaloExchange, 0, 0, 0, 0));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGhostsScatterInt - SVPHGhostsScatter() for an integer array of one entry per generator (copied)

   Level: developer
@*/
PetscErrorCode SVPHGhostsScatterInt(SVPHParticles p, PetscInt a[])
{
  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < p->nimage; k++) a[p->nlocal + k] = a[p->src[k]];
  if (p->halo) {
    PetscInt *leaf = a + p->nlocal + p->nimage;
    PetscCall(PetscLogEventBegin(SVPH_HaloExchange, 0, 0, 0, 0));
    PetscCall(PetscSFBcastBegin(p->halo, MPIU_INT, a, leaf, MPI_REPLACE));
    PetscCall(PetscSFBcastEnd(p->halo, MPIU_INT, a, leaf, MPI_REPLACE));
    PetscCall(PetscLogEventEnd(SVPH_HaloExchange, 0, 0, 0, 0));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGhostsReduce - adds (op MPI_SUM) or maxes (MPI_MAX) the reaction slots of the halo ghosts of an
   array laid out like a field (bs entries per generator) into their owners' entries. The reactions a
   rank computed for another rank's particles (SVPHPartner() >= nlocal) reach that particle this way;
   no-op on one rank. The reaction slots are vectors in the frame of the particle: halo reactions
   only come from copies and translates (a wall image takes no reaction), which need no transform.

   Collective

   Level: developer
@*/
PetscErrorCode SVPHGhostsReduce(SVPHParticles p, PetscInt bs, MPI_Op op, PetscReal a[])
{
  PetscFunctionBeginUser;
  if (p->halo) {
    MPI_Datatype unit;
    PetscReal   *leaf = a + (p->nlocal + p->nimage) * bs;
    PetscCall(PetscLogEventBegin(SVPH_HaloExchange, 0, 0, 0, 0));
    PetscCall(HaloUnit(p, bs, &unit));
    PetscCheck(op == MPI_SUM || bs == 1, PETSC_COMM_SELF, PETSC_ERR_SUP, "SVPHGhostsReduce: MPI_MAX is for one entry per generator (block size %" PetscInt_FMT ")", bs);
    PetscCall(PetscSFReduceBegin(p->halo, unit, leaf, a, op));
    PetscCall(PetscSFReduceEnd(p->halo, unit, leaf, a, op));
    PetscCall(PetscLogEventEnd(SVPH_HaloExchange, 0, 0, 0, 0));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGhostsRefresh - copies every field of every ghost from its source, as the field table says:
   positions and vectors by the transform, H conjugated (s_d s_e H_de), scalars copied

   Level: developer
@*/
PetscErrorCode SVPHGhostsRefresh(SVPH svph)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Ghosts, 0, 0, 0, 0));
  PetscCall(SVPHParticlesOpen(svph->p));
  PetscCall(GhostsRefreshStore(svph->p));
  PetscCall(PetscLogEventEnd(SVPH_Ghosts, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode GhostsRefreshStore(SVPHParticles p)
{
  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    const SVPHFieldInfo *f = &SVPHFieldTable[k];
    void                *a = SVPHParticlesFieldArray(p, k);
    if (!a) continue;
    if (f->type == PETSC_INT) PetscCall(SVPHGhostsScatterInt(p, (PetscInt *)a));
    else PetscCall(SVPHGhostsScatter(p, SVPHFieldBlockSize(f, p->dim), f->ghost, (PetscReal *)a));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetFieldInfo - the k-th particle field of the field table: its name, its shape (0 scalar,
   1 vector, 2 tensor) and whether it holds integers; k runs over [0, SVPHGetNumFields())

   Not Collective

   Level: intermediate

.seealso: `SVPHGetParticleField()`, `SVPHGetParticleIntField()`
@*/
PetscErrorCode SVPHGetFieldInfo(PetscInt k, const char **name, PetscInt *shape, PetscBool *isint)
{
  PetscFunctionBeginUser;
  PetscCheck(k >= 0 && k < SVPHNumFields, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Field %" PetscInt_FMT " is not in [0, %" PetscInt_FMT ")", k, SVPHNumFields);
  if (name) *name = SVPHFieldTable[k].name;
  if (shape) *shape = (PetscInt)SVPHFieldTable[k].shape;
  if (isint) *isint = (PetscBool)(SVPHFieldTable[k].type == PETSC_INT);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetNumFields - the number of particle fields in the field table

   Not Collective

   Level: intermediate
@*/
PetscErrorCode SVPHGetNumFields(PetscInt *n)
{
  PetscFunctionBeginUser;
  *n = SVPHNumFields;
  PetscFunctionReturn(PETSC_SUCCESS);
}
