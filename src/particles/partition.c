/* partition.c - who owns which particle on N ranks (architecture.md 5): ownership by space along a
   space-filling curve, the migration of particles to their owners after every step, and the
   rebalancing that keeps the ranks' particle counts within -svph_rebalance_threshold.

   A particle's key is its Morton key over the tessellation box (ties broken by the global id). The
   curve is cut by size + 1 splitters; rank r owns the keys in [split[r], split[r + 1]). The splitters
   are chosen once for equal counts (SVPHPartitionInitial()), and again whenever the counts drift
   apart (SVPHMigrateStep()). Particles move with DMSwarmMigrate_Basic() on an explicitly set rank
   field, so a particle may go to any rank (the neighbour-only migration drops far movers). */
#include <svph/private/svphimpl.h>

const char *const SVPHPartitionTypes[] = {"morton", "random", "SVPHPartitionType", "SVPH_PARTITION_", NULL};

/* a fixed scramble of the id (splitmix64): the random partition is the same on every run */
static uint64_t ScrambleId(PetscInt id)
{
  uint64_t z = (uint64_t)id + 0x9e3779b97f4a7c15ULL;
  z          = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z          = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

typedef struct {
  uint64_t key;
  PetscInt id, i;
} KeyItem;

static int KeyCompare(const void *a, const void *b)
{
  const KeyItem *x = (const KeyItem *)a, *y = (const KeyItem *)b;
  if (x->key != y->key) return x->key < y->key ? -1 : 1;
  return x->id < y->id ? -1 : (x->id > y->id ? 1 : 0);
}

static uint64_t ParticleKey(SVPH svph, PetscInt i, const PetscReal lo[], const PetscReal hi[])
{
  SVPHParticles p = svph->p;
  return svph->partition == SVPH_PARTITION_RANDOM ? ScrambleId(p->id[i]) : SVPHMortonKey(svph->dim, &p->x[i * svph->dim], lo, hi);
}

/* the rank owning key (the largest r with split[r] <= key; split[0] = 0) */
static PetscMPIInt Owner(const uint64_t split[], PetscMPIInt size, uint64_t key)
{
  PetscMPIInt lo = 0, hi = size; /* split[lo] <= key < split[hi] (split[size] is past every key) */
  while (hi - lo > 1) {
    const PetscMPIInt mid = lo + (hi - lo) / 2;
    if (split[mid] <= key) lo = mid;
    else hi = mid;
  }
  return lo;
}

/*@C
   SVPHPartitionInitial - keeps this rank's share of the particles a problem created on every rank:
   the particles are ordered by their Morton key over the tessellation box (ties by id) and cut into
   size contiguous ranges of equal counts (to one particle); rank r keeps range r, in key order, and
   the keys at the cuts become the splitters that SVPHMigrateStep() maintains

   Options Database Key:
.  -svph_partition <morton> - morton, or random: the key is a fixed scramble of the id, so every rank
   holds particles from everywhere (a test of every halo path; the answer must not change). A random
   layout is kept as it is: its particles never migrate.

   Collective

   Notes:
   Every rank holds the same particles here (the problems fill the whole scene), so the cut needs no
   communication; a check on the global count catches a problem that did not. On one rank nothing is
   done (the order of the particles is the problem's).

   Level: developer
@*/
PetscErrorCode SVPHPartitionInitial(SVPH svph)
{
  MPI_Comm         comm = PetscObjectComm((PetscObject)svph);
  SVPHParticles    p    = svph->p;
  const PetscInt   dim  = svph->dim;
  PetscMPIInt      size, rank;
  PetscInt         n, first, nkeep, nmin, nmax;
  KeyItem         *items;
  const PetscReal *blo, *bhi;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size == 1) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(SVPHParticlesOpen(p));
  n = p->nlocal;
  PetscCall(MPIU_Allreduce(&n, &nmin, 1, MPIU_INT, MPI_MIN, comm));
  PetscCall(MPIU_Allreduce(&n, &nmax, 1, MPIU_INT, MPI_MAX, comm));
  PetscCheck(nmin == nmax, comm, PETSC_ERR_PLIB, "Problem %s: the ranks hold %" PetscInt_FMT " to %" PetscInt_FMT " particles before the partition (each must hold the whole scene)", svph->problem->type, nmin, nmax);
  PetscCall(SVPHDomainGetTessellationBox(svph->domain, &blo, &bhi));
  PetscCall(PetscMalloc1(n, &items));
  for (PetscInt i = 0; i < n; i++) {
    items[i].key = ParticleKey(svph, i, blo, bhi);
    items[i].id  = p->id[i];
    items[i].i   = i;
  }
  qsort(items, (size_t)n, sizeof(KeyItem), KeyCompare);
  PetscCall(PetscFree(svph->split));
  PetscCall(PetscMalloc1(size + 1, &svph->split));
  svph->split[0]    = 0;
  svph->split[size] = UINT64_MAX;
  for (PetscMPIInt r = 1; r < size; r++) svph->split[r] = items[(n * r) / size].key;
  first = (n * rank) / size;
  nkeep = (n * (rank + 1)) / size - first;
  /* gather the kept particles, in key order, to the front of every field */
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    void          *a  = SVPHParticlesFieldArray(p, k);
    const PetscInt bs = SVPHFieldBlockSize(&SVPHFieldTable[k], dim);
    const size_t   es = SVPHFieldTable[k].type == PETSC_INT ? sizeof(PetscInt) : sizeof(PetscReal);
    char          *tmp;
    if (!a) continue;
    PetscCall(PetscMalloc1((size_t)nkeep * bs * es, &tmp));
    for (PetscInt j = 0; j < nkeep; j++) PetscCall(PetscMemcpy(tmp + (size_t)j * bs * es, (char *)a + (size_t)items[first + j].i * bs * es, (size_t)bs * es));
    PetscCall(PetscMemcpy(a, tmp, (size_t)nkeep * bs * es));
    PetscCall(PetscFree(tmp));
  }
  PetscCall(PetscFree(items));
  PetscCall(SVPHParticlesClose(p));
  PetscCall(DMSwarmSetLocalSizes(svph->swarm, nkeep, -1));
  p->nlocal = nkeep;
  p->nghost = 0;
  PetscCall(SVPHParticlesOpen(p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHHistoryRecordSize - reals per particle of the state a particle carries beyond the table's fields,
   on any number of ranks: the previous mid-step rates of TS svph (2 dim + 2), the last rates that the
   next CFL vote reads (acceleration dim, velocity gradient dim^2, largest viscous pressure 1), and the
   smoothing tensors the current voids were placed with (2D SVPH with -svph_voids: H and h, dim^2 + 1), and the
   method's own history (SVPHMethodOps history). A migration carries it in the "history" swarm field
   (SVPHHistorySize()), a checkpoint writes it (src/io/checkpoint.c).

   Not Collective

   Level: developer

.seealso: `SVPHHistoryPack()`, `SVPHHistoryUnpack()`
@*/
PetscErrorCode SVPHHistoryRecordSize(SVPH svph, PetscInt *n)
{
  const PetscInt dim = svph->dim;
  PetscInt       nm  = 0;

  PetscFunctionBeginUser;
  if (svph->method->ops.history) PetscCall(svph->method->ops.history(svph, PETSC_TRUE, 0, NULL, &nm));
  *n = (2 * dim + 2) + dim + dim * dim + 1 + (SVPHVoidsReadSmoothing(svph) ? dim * dim + 1 : 0) + nm;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHHistorySize - reals per particle of the "history" swarm field that a migration fills
   (SVPHHistoryRecordSize()); zero on one rank: no particle ever moves, the field is not registered

   Not Collective

   Level: developer
@*/
PetscErrorCode SVPHHistorySize(SVPH svph, PetscInt *n)
{
  PetscMPIInt size;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)svph), &size));
  *n = 0;
  if (size == 1) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(SVPHHistoryRecordSize(svph, n));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* the offsets of the parts of a history record */
typedef struct {
  PetscInt dprev, a, G, qmax, voidH, method;
} HistoryLayout;

static void HistoryLayoutGet(SVPH svph, HistoryLayout *l)
{
  const PetscInt dim = svph->dim;
  l->dprev           = 0;
  l->a               = l->dprev + 2 * dim + 2;
  l->G               = l->a + dim;
  l->qmax            = l->G + dim * dim;
  l->voidH           = l->qmax + 1;
  l->method          = l->voidH + (SVPHVoidsReadSmoothing(svph) ? dim * dim + 1 : 0);
}

/*@C
   SVPHHistoryPack - writes the history record (SVPHHistoryRecordSize()) of every local particle i into
   hist[i stride + ...]: the TS svph predictor rates (if set), the rates the next CFL vote reads, the
   method's history

   Not Collective

   Output Parameter:
.  have - whether the TS svph predictor rates were set (and packed)

   Level: developer

.seealso: `SVPHHistoryUnpack()`
@*/
PetscErrorCode SVPHHistoryPack(SVPH svph, PetscInt stride, PetscReal hist[], PetscBool *have)
{
  const PetscInt dim = svph->dim, dd = dim * dim, bs = 2 * dim + 2, nl = svph->p->nlocal;
  HistoryLayout  L;
  PetscInt       nrec, nm;
  Vec            D;

  PetscFunctionBeginUser;
  HistoryLayoutGet(svph, &L);
  PetscCall(SVPHHistoryRecordSize(svph, &nrec));
  PetscCheck(stride >= nrec, PETSC_COMM_SELF, PETSC_ERR_PLIB, "History stride %" PetscInt_FMT " < the record of %" PetscInt_FMT " reals", stride, nrec);
  PetscCall(TSSVPHGetPreviousRates(svph->ts, &D, have));
  if (*have) {
    const PetscScalar *d;
    PetscCall(VecGetArrayRead(D, &d));
    for (PetscInt i = 0; i < nl; i++) PetscCall(PetscArraycpy(&hist[i * stride + L.dprev], &d[i * bs], bs));
    PetscCall(VecRestoreArrayRead(D, &d));
  } else
    for (PetscInt i = 0; i < nl; i++) PetscCall(PetscArrayzero(&hist[i * stride + L.dprev], bs));
  for (PetscInt i = 0; i < nl; i++) {
    PetscCall(PetscArraycpy(&hist[i * stride + L.a], &svph->a[i * dim], dim));
    PetscCall(PetscArraycpy(&hist[i * stride + L.G], &svph->G[i * dd], dd));
    hist[i * stride + L.qmax] = svph->qmax[i];
  }
  if (SVPHVoidsReadSmoothing(svph)) /* the tensors the current voids were placed with (SVPHStateUpdate()) */
    for (PetscInt i = 0; i < nl; i++) {
      PetscCall(PetscArraycpy(&hist[i * stride + L.voidH], &svph->hsave[i * dd], dd));
      hist[i * stride + L.voidH + dd] = svph->hsave[nl * dd + i];
    }
  if (svph->method->ops.history) PetscCall(svph->method->ops.history(svph, PETSC_TRUE, stride, hist + L.method, &nm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHHistoryUnpack - the inverse of SVPHHistoryPack() for the current local particles: the rates of
   the CFL vote, the method's history and, if have, the TS svph predictor rates (the TS must be set up
   on the current layout; they are then marked set)

   Not Collective

   Level: developer

.seealso: `SVPHHistoryPack()`
@*/
PetscErrorCode SVPHHistoryUnpack(SVPH svph, PetscInt stride, const PetscReal hist[], PetscBool have)
{
  const PetscInt dim = svph->dim, dd = dim * dim, bs = 2 * dim + 2, nl = svph->p->nlocal;
  HistoryLayout  L;
  PetscInt       nrec, nm;

  PetscFunctionBeginUser;
  HistoryLayoutGet(svph, &L);
  PetscCall(SVPHHistoryRecordSize(svph, &nrec));
  PetscCheck(stride >= nrec, PETSC_COMM_SELF, PETSC_ERR_PLIB, "History stride %" PetscInt_FMT " < the record of %" PetscInt_FMT " reals", stride, nrec);
  PetscCall(SVPHStateReserve(svph));
  for (PetscInt i = 0; i < nl; i++) {
    PetscCall(PetscArraycpy(&svph->a[i * dim], &hist[i * stride + L.a], dim));
    PetscCall(PetscArraycpy(&svph->G[i * dd], &hist[i * stride + L.G], dd));
    svph->qmax[i] = hist[i * stride + L.qmax];
  }
  if (SVPHVoidsReadSmoothing(svph)) { /* kept for the first state update after a restart (SVPHCheckpointRestore()) */
    if (nl * (dd + 1) > svph->hsave_alloc) {
      PetscCall(PetscFree(svph->hsave));
      svph->hsave_alloc = nl * (dd + 1) + nl / 4 + 16;
      PetscCall(PetscMalloc1(svph->hsave_alloc, &svph->hsave));
    }
    for (PetscInt i = 0; i < nl; i++) {
      PetscCall(PetscArraycpy(&svph->hsave[i * dd], &hist[i * stride + L.voidH], dd));
      svph->hsave[nl * dd + i] = hist[i * stride + L.voidH + dd];
    }
    svph->hsave_restored = PETSC_TRUE;
  }
  if (svph->method->ops.history) PetscCall(svph->method->ops.history(svph, PETSC_FALSE, stride, (PetscReal *)hist + L.method, &nm));
  if (have) {
    Vec          D;
    PetscScalar *d;
    PetscBool    h2;
    PetscCall(TSSVPHGetPreviousRates(svph->ts, &D, &h2));
    if (D) {
      PetscCall(VecGetArrayWrite(D, &d));
      for (PetscInt i = 0; i < nl; i++) PetscCall(PetscArraycpy(&d[i * bs], &hist[i * stride + L.dprev], bs));
      PetscCall(VecRestoreArrayWrite(D, &d));
      PetscCall(TSSVPHSetPreviousRatesValid(svph->ts, PETSC_TRUE));
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Sends every local particle i to rank dest[i] (the store's fields, its history and its entries of the
   state vector X), then lays out a new state vector and sets the TS up on it. Collective. */
static PetscErrorCode Migrate(SVPH svph, const PetscInt dest[])
{
  SVPHParticles p = svph->p;
  PetscReal    *hist;
  PetscInt     *rk, nl = p->nlocal, nrec;
  Vec           X;
  PetscBool     have;

  PetscFunctionBeginUser;
  PetscCall(SVPHHistoryRecordSize(svph, &nrec));
  PetscCheck(svph->nhistory >= nrec, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The history field (%" PetscInt_FMT " reals) is not registered for a migration", svph->nhistory);
  /* pack the history of the local particles */
  PetscCall(DMSwarmGetField(svph->swarm, "history", NULL, NULL, (void **)&hist));
  PetscCall(SVPHHistoryPack(svph, svph->nhistory, hist, &have));
  PetscCall(DMSwarmRestoreField(svph->swarm, "history", NULL, NULL, (void **)&hist));
  /* move: the swarm holds exactly the local particles while it migrates */
  PetscCall(SVPHParticlesClose(p));
  PetscCall(SVPHHaloDestroy(p));
  PetscCall(DMSwarmGetField(svph->swarm, DMSwarmField_rank, NULL, NULL, (void **)&rk));
  for (PetscInt i = 0; i < nl; i++) rk[i] = dest[i];
  PetscCall(DMSwarmRestoreField(svph->swarm, DMSwarmField_rank, NULL, NULL, (void **)&rk));
  PetscCall(DMSwarmMigrate_Basic(svph->swarm, PETSC_TRUE));
  PetscCall(DMSwarmGetLocalSize(svph->swarm, &nl));
  p->nlocal = nl;
  p->nghost = 0; /* the ghost list is rebuilt by the next state update */
  svph->ghost_built = 0.0;
  p->nimage = 0;
  PetscCall(SVPHParticlesOpen(p));
  PetscCall(SVPHStateReserve(svph));
  /* the new state vector, and the TS on it */
  PetscCall(SVPHStateCreate(svph, &X));
  PetscCall(VecDestroy(&svph->X));
  svph->X = X;
  /* the reaches of the new order: the largest for all, until the next completeness test sets each */
  if (svph->preach)
    for (PetscInt i = 0; i < nl; i++) svph->preach[i] = svph->ghost_reach;
  if (svph->wreach)
    for (PetscInt i = 0; i < PetscMin(nl, svph->wreach_alloc); i++) svph->wreach[i] = PETSC_MAX_REAL;
  PetscCall(TSReset(svph->ts));
  PetscCall(TSSetSolution(svph->ts, X));
  PetscCall(TSSetUp(svph->ts));
  /* unpack the history */
  PetscCall(DMSwarmGetField(svph->swarm, "history", NULL, NULL, (void **)&hist));
  PetscCall(SVPHHistoryUnpack(svph, svph->nhistory, hist, have));
  PetscCall(DMSwarmRestoreField(svph->swarm, "history", NULL, NULL, (void **)&hist));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* New splitters for equal counts: for each cut r the smallest key s with #{keys < s} >= N r / size over
   all ranks, found by bisection on the key (keys < 2^62), all cuts at once: at most 64 reductions of size - 1
   counts, independent of where the particles are. */
static PetscErrorCode Splitters(SVPH svph, PetscInt n, uint64_t keys[])
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)svph);
  PetscMPIInt    size;
  PetscInt64     N, nl = n, *cnt, *gcnt;
  uint64_t      *lo, *hi;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(PetscSortInt64(n, (PetscInt64 *)keys)); /* Morton keys < 2^62 are non-negative int64 */
  PetscCallMPI(MPI_Allreduce(&nl, &N, 1, MPIU_INT64, MPI_SUM, comm));
  PetscCall(PetscMalloc4(size, &cnt, size, &gcnt, size, &lo, size, &hi));
  for (PetscMPIInt r = 1; r < size; r++) {
    lo[r] = 0;
    hi[r] = (uint64_t)1 << 62;
  }
  for (PetscInt it = 0; it < 64; it++) {
    PetscBool done = PETSC_TRUE;
    for (PetscMPIInt r = 1; r < size; r++) {
      const uint64_t mid = lo[r] + (hi[r] - lo[r]) / 2;
      PetscInt       a = 0, b = n; /* #{keys < mid} by bisection on the sorted keys */
      while (a < b) {
        const PetscInt c = a + (b - a) / 2;
        if (keys[c] < mid) a = c + 1;
        else b = c;
      }
      cnt[r - 1] = a;
      done       = (PetscBool)(done && lo[r] == hi[r]);
    }
    if (done) break;
    PetscCallMPI(MPI_Allreduce(cnt, gcnt, size - 1, MPIU_INT64, MPI_SUM, comm));
    for (PetscMPIInt r = 1; r < size; r++) {
      const uint64_t mid = lo[r] + (hi[r] - lo[r]) / 2;
      if (lo[r] == hi[r]) continue;
      if (gcnt[r - 1] >= (N * r) / size) hi[r] = mid;
      else lo[r] = mid + 1;
    }
  }
  for (PetscMPIInt r = 1; r < size; r++) svph->split[r] = lo[r];
  PetscCall(PetscFree4(cnt, gcnt, lo, hi));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHMigrateStep - after an accepted step (before the end-of-step update): once the particles that left
   their rank's key range are -svph_migrate_fraction of all, every one moves to its owner; if then the
   largest rank count exceeds the mean by more than -svph_rebalance_threshold, new splitters for equal
   counts are chosen and the particles move again. A migration that is due anyway repartitions with it
   when the counts after it would exceed the mean by a quarter of the threshold: its fixed cost (the
   state vector, the TS set-up, the ghost list) is paid once.

   Collective

   Input Parameters:
+  svph - the solver
-  X - the state after the step (replaced by a new vector when particles moved: use svph->X)

   Options Database Keys:
+  -svph_rebalance_threshold <0.1> - the imbalance max_r n_r / mean - 1 that triggers a repartition
-  -svph_migrate_fraction <0.005> - the particles off their rank's range (a fraction of all) that
   trigger a migration (0: every step that any particle left its range)

   Notes:
   A particle carries its fields, the TS svph predictor rates, the rates the next CFL vote reads and the
   method's history (SVPHHistorySize()), so that the run continues exactly as it would have on its old
   rank: the answer does not depend on where the particles are, to round-off. Costs two reductions of
   one number per step when nothing moves. Nothing is done on one rank, nor for the random layout.

   Level: developer
@*/
PetscErrorCode SVPHMigrateStep(SVPH svph, Vec X)
{
  MPI_Comm         comm = PetscObjectComm((PetscObject)svph);
  SVPHParticles    p    = svph->p;
  PetscMPIInt      size, rank;
  PetscInt         nl, nmove = 0, g, nmax, N;
  PetscInt        *dest;
  uint64_t        *keys;
  const PetscReal *blo, *bhi;
  PetscReal        imb;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size == 1 || svph->partition == SVPH_PARTITION_RANDOM) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(PetscLogEventBegin(SVPH_Migrate, 0, 0, 0, 0));
  PetscCall(SVPHStateInvalidate(svph)); /* the particles (and X) may change hands */
  PetscCall(VecGetSize(X, &N));
  N /= 2 * svph->dim + 2;
  PetscCall(SVPHStateLoad(svph, X)); /* the fields hold the state after the step */
  PetscCall(SVPHDomainGetTessellationBox(svph->domain, &blo, &bhi));
  for (PetscInt pass = 0; pass < 2; pass++) {
    nl = p->nlocal;
    PetscCall(PetscMalloc2(nl, &dest, nl, &keys));
    nmove = 0;
    for (PetscInt i = 0; i < nl; i++) {
      keys[i] = ParticleKey(svph, i, blo, bhi);
      dest[i] = Owner(svph->split, size, keys[i]);
      nmove += dest[i] != rank;
    }
    PetscCall(MPIU_Allreduce(&nmove, &g, 1, MPIU_INT, MPI_SUM, comm));
    /* a particle off its rank's range is still right (the halo follows the particles): the moves wait
       until they are worth their fixed cost, a fraction of the particles, or a repartition */
    if (g && (pass == 1 || g >= svph->migrate_fraction * N)) {
      if (pass == 0 && size > 1) { /* a migration that is due anyway also repartitions when the counts after it would be off by a quarter of the threshold */
        PetscInt *cnt, *gcnt, cmax = 0;
        PetscCall(PetscCalloc2(size, &cnt, size, &gcnt));
        for (PetscInt i = 0; i < nl; i++) cnt[dest[i]]++;
        PetscCall(MPIU_Allreduce(cnt, gcnt, size, MPIU_INT, MPI_SUM, comm));
        for (PetscMPIInt r = 0; r < size; r++) cmax = PetscMax(cmax, gcnt[r]);
        PetscCall(PetscFree2(cnt, gcnt));
        if ((PetscReal)cmax * size / (PetscReal)N - 1.0 > 0.25 * svph->rebalance_threshold) {
          PetscCall(Splitters(svph, nl, keys)); /* sorts keys: the owners are computed again below */
          nmove = 0;
          for (PetscInt i = 0; i < nl; i++) {
            dest[i] = Owner(svph->split, size, ParticleKey(svph, i, blo, bhi));
            nmove += dest[i] != rank;
          }
          PetscCall(MPIU_Allreduce(&nmove, &g, 1, MPIU_INT, MPI_SUM, comm));
          svph->rebalances++;
          PetscCall(PetscInfo(svph, "Step %" PetscInt_FMT ": counts after the migration off by %g > %g / 4, repartitioned with it\n", svph->steps, (double)((PetscReal)cmax * size / (PetscReal)N - 1.0), (double)svph->rebalance_threshold));
        }
      }
      PetscCall(Migrate(svph, dest));
      svph->migrations++;
      svph->migrated += g;
    }
    PetscCall(PetscFree2(dest, keys));
    nl = p->nlocal;
    PetscCall(MPIU_Allreduce(&nl, &nmax, 1, MPIU_INT, MPI_MAX, comm));
    imb = (PetscReal)nmax * size / (PetscReal)N - 1.0;
    if (pass == 1 || imb <= svph->rebalance_threshold) break;
    /* repartition: new splitters from the current keys, then the second pass moves the particles */
    PetscCall(PetscMalloc1(nl, &keys));
    for (PetscInt i = 0; i < nl; i++) keys[i] = ParticleKey(svph, i, blo, bhi);
    PetscCall(Splitters(svph, nl, keys));
    PetscCall(PetscFree(keys));
    svph->rebalances++;
    PetscCall(PetscInfo(svph, "Step %" PetscInt_FMT ": imbalance %g > %g, repartitioned\n", svph->steps, (double)imb, (double)svph->rebalance_threshold));
  }
  svph->imbalance_max = PetscMax(svph->imbalance_max, imb);
  PetscCall(PetscLogEventEnd(SVPH_Migrate, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}
