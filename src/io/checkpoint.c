/* checkpoint.c - checkpoint and restart (docs/checkpoint.md): everything the next step depends on,
   written to one HDF5 file per checkpoint through PETSc's HDF5 viewer (particle datasets in id order,
   the run's scalars as attributes), written atomically (PREFIX_NNNNNN.h5.tmp, then renamed by rank 0
   once every rank is done), and read back so that the restarted run continues bitwise on the same
   number of ranks (the recorded layout is restored) and to round-off on another (the particles are
   distributed by the partition). A file from another run (problem, dimension, method, options) is
   refused with what differs; a missing, truncated, corrupt or foreign file with an error naming it. */
#include <svph/private/svphimpl.h>
#include <petscviewerhdf5.h>
#include <signal.h>
#include <errno.h>
#include <string.h>
#include <ctype.h>
#include <unistd.h>
#include <stdio.h>

#define CKPT_FORMAT         "svph-checkpoint"
#define CKPT_FORMAT_VERSION 2 /* 2: the stall guard's dt_ref */
#define CKPT_NAME           64

/* The contents of a checkpoint, as written (rank 0 holds the arrays when writing) or as read (every
   rank holds them when restoring). Arrays in id order: one per checkpointed field of SVPHFieldTable
   (bs reals per particle; integers as reals, exact below 2^53), the rank and local index each particle
   had, its halo reach (N ranks), its wall-image reach (one rank, 2D SVPH; else 0) and its history record (SVPHHistoryPack()). */
struct _n_SVPHCheckpoint {
  char       file[PETSC_MAX_PATH_LEN];
  char       format[CKPT_NAME], version[CKPT_NAME], problem[CKPT_NAME], method[CKPT_NAME], kernel[CKPT_NAME], eos[CKPT_NAME], visc[CKPT_NAME], tstype[CKPT_NAME];
  PetscInt   format_version, dim, n, nranks, step, stride, have_prev, rates_valid, retries, migrations, migrated, rebalances, nvtu, ghost_builds, ghost_reuses;
  PetscReal  time, dt, ghost_reach, M0, E0, P0[SVPH_MAX_DIM], imbalance_max, ghost_built, dt_ref;
  char      *options, *prefix, *runstate, *vtu_prefix; /* prefix: the solver's options prefix (Python's Solver(prefix=)) */
  PetscReal *field[32];                  /* [n bs] per table field, NULL if not checkpointed */
  PetscReal *rank, *local, *reach, *hist; /* [n], [n], [n], [n stride] */
  PetscReal *xbuilt;                     /* [n dim]: N ranks, a kept ghost list: the positions it was built at (SVPHStateUpdate()) */
  PetscReal *rankdata;                   /* [nranks (dim + 3)]: Wb, Ib[dim], hclamp, nreflect of each rank */
  PetscReal *split;                      /* [2 (nranks + 1)]: the key splitters as (high, low) 32-bit halves */
  PetscReal *vtu_time, *vtu_step;        /* [nvtu]: the Voronoi VTU series written so far */
};
typedef struct _n_SVPHCheckpoint *SVPHCheckpoint;

static PetscInt RankDataSize(PetscInt dim)
{
  return dim + 3;
}

static PetscErrorCode CheckpointFree(SVPHCheckpoint *ck)
{
  PetscFunctionBeginUser;
  if (!*ck) PetscFunctionReturn(PETSC_SUCCESS);
  for (PetscInt k = 0; k < 32; k++) PetscCall(PetscFree((*ck)->field[k]));
  PetscCall(PetscFree((*ck)->rank));
  PetscCall(PetscFree((*ck)->local));
  PetscCall(PetscFree((*ck)->reach));
  PetscCall(PetscFree((*ck)->hist));
  PetscCall(PetscFree((*ck)->xbuilt));
  PetscCall(PetscFree((*ck)->rankdata));
  PetscCall(PetscFree((*ck)->split));
  PetscCall(PetscFree((*ck)->vtu_time));
  PetscCall(PetscFree((*ck)->vtu_step));
  PetscCall(PetscFree((*ck)->options));
  PetscCall(PetscFree((*ck)->prefix));
  PetscCall(PetscFree((*ck)->runstate));
  PetscCall(PetscFree((*ck)->vtu_prefix));
  PetscCall(PetscFree(*ck));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ checksum (FNV-1a, 64 bit) */
/* HDF5 checks no raw data: a checksum over every value read back catches a corrupt file */
static void Hash(uint64_t *h, const void *data, size_t len)
{
  const unsigned char *b = (const unsigned char *)data;
  for (size_t i = 0; i < len; i++) {
    *h ^= b[i];
    *h *= 0x100000001b3ULL;
  }
}

static void HashString(uint64_t *h, const char *s)
{
  Hash(h, s ? s : "", s ? strlen(s) + 1 : 1);
}

/* the checksum of everything a checkpoint holds, in a fixed order */
static void Checksum(SVPHCheckpoint ck, PetscInt nfield, const PetscInt fbs[], char out[32])
{
  uint64_t       h = 0xcbf29ce484222325ULL;
  const PetscInt n = ck->n, nr = ck->nranks;
  PetscInt64     iv[] = {ck->format_version, ck->dim, ck->n, ck->nranks, ck->step, ck->stride, ck->have_prev, ck->rates_valid, ck->retries, ck->migrations, ck->migrated, ck->rebalances, ck->nvtu, ck->ghost_builds, ck->ghost_reuses};
  PetscReal      rv[] = {ck->time, ck->dt, ck->ghost_reach, ck->M0, ck->E0, ck->P0[0], ck->P0[1], ck->P0[2], ck->imbalance_max, ck->ghost_built, ck->dt_ref};

  HashString(&h, ck->format);
  HashString(&h, ck->version);
  HashString(&h, ck->problem);
  HashString(&h, ck->method);
  HashString(&h, ck->kernel);
  HashString(&h, ck->eos);
  HashString(&h, ck->visc);
  HashString(&h, ck->tstype);
  HashString(&h, ck->options);
  HashString(&h, ck->prefix);
  HashString(&h, ck->runstate);
  HashString(&h, ck->vtu_prefix);
  Hash(&h, iv, sizeof(iv));
  Hash(&h, rv, sizeof(rv));
  for (PetscInt k = 0; k < nfield; k++)
    if (ck->field[k]) Hash(&h, ck->field[k], sizeof(PetscReal) * (size_t)(n * fbs[k]));
  Hash(&h, ck->rank, sizeof(PetscReal) * (size_t)n);
  Hash(&h, ck->local, sizeof(PetscReal) * (size_t)n);
  Hash(&h, ck->reach, sizeof(PetscReal) * (size_t)n);
  if (ck->stride) Hash(&h, ck->hist, sizeof(PetscReal) * (size_t)(n * ck->stride));
  if (ck->ghost_built > 0.0) Hash(&h, ck->xbuilt, sizeof(PetscReal) * (size_t)(n * ck->dim));
  Hash(&h, ck->rankdata, sizeof(PetscReal) * (size_t)(nr * RankDataSize(ck->dim)));
  Hash(&h, ck->split, sizeof(PetscReal) * (size_t)(2 * (nr + 1)));
  if (ck->nvtu) {
    Hash(&h, ck->vtu_time, sizeof(PetscReal) * (size_t)ck->nvtu);
    Hash(&h, ck->vtu_step, sizeof(PetscReal) * (size_t)ck->nvtu);
  }
  snprintf(out, 32, "%016llx", (unsigned long long)h);
}

/* the block size of each table field in dimension dim (0: not checkpointed or not registered) */
static void FieldSizes(SVPH svph, PetscInt dim, PetscInt fbs[])
{
  for (PetscInt k = 0; k < SVPHNumFields; k++) fbs[k] = SVPHFieldTable[k].checkpoint && svph->p->registered[k] ? SVPHFieldBlockSize(&SVPHFieldTable[k], dim) : 0;
}

/* ------------------------------------------------------------------ options */
/*@C
   SVPHCheckpointSetFromOptions - the checkpoint and restart options (called by SVPHSetFromOptions())

   Options Database Keys:
+  -svph_checkpoint PREFIX - write checkpoints PREFIX_NNNNNN.h5 (NNNNNN the step): every K steps, at the
   end of the run, and when the run is stopped by SIGINT or SIGTERM (after the step in progress)
.  -svph_checkpoint_interval <0> - K, steps between checkpoints (0: only at the end and on a signal)
-  -svph_restart FILE.h5 - continue the run of a checkpoint (the options file and command line still set
   the outputs and the final time; the physics and numerics options must be those of the checkpoint)

   Level: intermediate

.seealso: `SVPHCheckpointWrite()`, `SVPHSolve()`
@*/
PetscErrorCode SVPHCheckpointSetFromOptions(SVPH svph, PetscOptionItems *PetscOptionsObject)
{
  PetscBool set;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsString("-svph_checkpoint", "Write checkpoints PREFIX_NNNNNN.h5 (step NNNNNN): every -svph_checkpoint_interval steps, at the end, and on SIGINT/SIGTERM", "SVPHCheckpointWrite", svph->ckpt_prefix, svph->ckpt_prefix, sizeof(svph->ckpt_prefix), &set));
  PetscCheck(!set || svph->ckpt_prefix[0], PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONG, "-svph_checkpoint needs a file PREFIX");
  PetscCall(PetscOptionsInt("-svph_checkpoint_interval", "Steps between checkpoints (0: only at the end of the run and on a signal)", "SVPHCheckpointWrite", svph->ckpt_interval, &svph->ckpt_interval, NULL));
  PetscCheck(svph->ckpt_interval >= 0, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "-svph_checkpoint_interval %" PetscInt_FMT " must be >= 0", svph->ckpt_interval);
  PetscCall(PetscOptionsString("-svph_restart", "Continue the run of this checkpoint file (written by -svph_checkpoint)", "SVPHCheckpointRestore", svph->restart_file, svph->restart_file, sizeof(svph->restart_file), &set));
  PetscCheck(!set || svph->restart_file[0], PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONG, "-svph_restart needs a checkpoint FILE.h5");
  /* the options this run was set from (a checkpoint records them; a restart compares them): taken now,
     since a caller may remove its options from the database after the set-up (Python's Solver) */
  PetscCall(PetscFree(svph->ckpt_options));
  PetscCall(PetscOptionsGetAll(((PetscObject)svph)->options, &svph->ckpt_options));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ writing */
static PetscErrorCode WriteArray(PetscViewer viewer, MPI_Comm comm, const char group[], const char name[], PetscInt nloc, PetscInt bs, const PetscReal a[])
{
  Vec          v;
  PetscScalar *w;

  PetscFunctionBeginUser;
  PetscCall(VecCreate(comm, &v));
  PetscCall(VecSetSizes(v, nloc * bs, PETSC_DETERMINE));
  PetscCall(VecSetBlockSize(v, bs));
  PetscCall(VecSetType(v, VECMPI));
  PetscCall(VecGetArrayWrite(v, &w));
  for (PetscInt i = 0; i < nloc * bs; i++) w[i] = a[i];
  PetscCall(VecRestoreArrayWrite(v, &w));
  PetscCall(PetscObjectSetName((PetscObject)v, name));
  PetscCall(PetscViewerHDF5PushGroup(viewer, group));
  PetscCall(VecView(v, viewer));
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  PetscCall(VecDestroy(&v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* this run's scalars, on every rank */
static PetscErrorCode HeaderFromSolver(SVPH svph, SVPHCheckpoint ck)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)svph);
  PetscMPIInt size;
  TSType      tstype;
  Vec         D;
  PetscBool   have;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(TSGetType(svph->ts, &tstype));
  PetscCall(PetscStrncpy(ck->format, CKPT_FORMAT, sizeof(ck->format)));
  PetscCall(PetscStrncpy(ck->version, SVPH_VERSION_STRING, sizeof(ck->version)));
  PetscCall(PetscStrncpy(ck->problem, svph->problem->type, sizeof(ck->problem)));
  PetscCall(PetscStrncpy(ck->method, svph->method->type, sizeof(ck->method)));
  PetscCall(PetscStrncpy(ck->kernel, svph->kernel->type, sizeof(ck->kernel)));
  PetscCall(PetscStrncpy(ck->eos, svph->eos->type, sizeof(ck->eos)));
  PetscCall(PetscStrncpy(ck->visc, svph->visc->type, sizeof(ck->visc)));
  PetscCall(PetscStrncpy(ck->tstype, tstype, sizeof(ck->tstype)));
  ck->format_version = CKPT_FORMAT_VERSION;
  ck->dim            = svph->dim;
  ck->nranks         = size;
  ck->step           = svph->steps;
  PetscCall(SVPHHistoryRecordSize(svph, &ck->stride));
  PetscCall(TSSVPHGetPreviousRates(svph->ts, &D, &have));
  ck->have_prev   = have;
  ck->rates_valid = svph->rates_valid;
  ck->retries     = svph->retries;
  ck->migrations  = svph->migrations;
  ck->migrated    = svph->migrated;
  ck->rebalances  = svph->rebalances;
  PetscCall(TSGetTime(svph->ts, &ck->time));
  PetscCall(TSGetTimeStep(svph->ts, &ck->dt));
  ck->ghost_reach = svph->ghost_reach;
  ck->M0          = svph->M0;
  ck->E0          = svph->E0;
  for (PetscInt d = 0; d < SVPH_MAX_DIM; d++) ck->P0[d] = d < svph->dim ? svph->P0[d] : 0.0;
  ck->imbalance_max = svph->imbalance_max;
  ck->dt_ref        = svph->dt_ref; /* the stall guard's reference: the run's first step */
  ck->ghost_built   = svph->ghost_built;
  ck->ghost_builds  = svph->ghost_builds;
  ck->ghost_reuses  = svph->ghost_reuses;
  {
    const char *pre;
    PetscCall(PetscStrallocpy(svph->ckpt_options ? svph->ckpt_options : "", &ck->options));
    PetscCall(PetscObjectGetOptionsPrefix((PetscObject)svph, &pre));
    PetscCall(PetscStrallocpy(pre ? pre : "", &ck->prefix));
  }
  {
    char buf[2048] = "";
    if (svph->problem->ops.runstate) PetscCall(svph->problem->ops.runstate(svph->problem, PETSC_TRUE, buf, sizeof(buf)));
    PetscCall(PetscStrallocpy(buf, &ck->runstate));
  }
  PetscCall(PetscStrallocpy(svph->vtu_prefix, &ck->vtu_prefix));
  ck->nvtu = svph->vtu_prefix[0] ? svph->vtu_nwritten : 0;
  PetscCall(PetscMalloc1(ck->nvtu + 1, &ck->vtu_time));
  PetscCall(PetscMalloc1(ck->nvtu + 1, &ck->vtu_step));
  for (PetscInt k = 0; k < ck->nvtu; k++) {
    ck->vtu_time[k] = svph->vtu_time[k];
    ck->vtu_step[k] = (PetscReal)svph->vtu_step[k];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHCheckpointWrite - writes a checkpoint of the current state (the end of step svph->steps) to file,
   atomically: into file.tmp, renamed to file by rank 0 once every rank is done

   Collective

   Input Parameters:
+  svph - the solver, between two steps (after SVPHSetUp())
-  file - the checkpoint file name (FILE.h5)

   Notes:
   Layout (docs/checkpoint.md): /particles/<field> for every field of SVPHFieldTable marked checkpoint,
   in id order ([n] or [n, bs]), /particles/rank and /particles/local (where each particle was),
   /particles/reach (its halo reach on N ranks, its wall-image reach on one rank), /particles/history (the TS svph predictor rates, the
   rates of the next CFL vote, the method's history: SVPHHistoryPack()); /svph/ranks (each rank's booked
   boundary work and impulse, h-bound and wall-reflection counts), /svph/split (the partition's
   splitters), /svph/vtu_time and /svph/vtu_step (the VTU series); the scalars as attributes of /svph:
   format, format_version, svph_version, problem, method, kernel, eos, viscosity, ts_type, dim,
   n_particles, n_ranks, step, time, dt, the conservation baselines, the options used, and a checksum of
   all of it. Rank 0 holds the particle table while it writes (as -svph_particles_view does).

   Level: intermediate

.seealso: `SVPHCheckpointSetFromOptions()`
@*/
PetscErrorCode SVPHCheckpointWrite(SVPH svph, const char file[])
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)svph);
  SVPHParticles  p;
  SVPHCheckpoint ck;
  PetscMPIInt    size, rank;
  PetscInt       dim, nl, ncol = 0, ntot, fbs[32], col[32], crank, clocal, creach, cbuilt, chist, K;
  PetscReal     *rows, *all, *hist = NULL, rd[SVPH_MAX_DIM + 3];
  PetscViewer    viewer;
  char           tmp[PETSC_MAX_PATH_LEN + 8], sum[32];
  int            err = 0;
  PetscBool      have;

  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  PetscCheck(svph->setupcalled, comm, PETSC_ERR_ARG_WRONGSTATE, "SVPHCheckpointWrite(): call SVPHSetUp() first");
  PetscCall(PetscLogEventBegin(SVPH_Checkpoint, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  p   = svph->p;
  dim = svph->dim;
  PetscCall(SVPHParticlesOpen(p));
  nl = p->nlocal;
  PetscCall(PetscNew(&ck));
  PetscCall(HeaderFromSolver(svph, ck));
  /* the local rows: the checkpointed fields (the id first), rank, local index, reach, history */
  FieldSizes(svph, dim, fbs);
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    col[k] = ncol;
    ncol += fbs[k];
  }
  crank  = ncol++;
  clocal = ncol++;
  creach = ncol++;
  cbuilt = ncol;
  ncol += ck->ghost_built > 0.0 ? dim : 0;
  chist = ncol;
  ncol += ck->stride;
  if (ck->stride) {
    PetscCall(PetscMalloc1(nl * ck->stride + 1, &hist));
    PetscCall(SVPHHistoryPack(svph, ck->stride, hist, &have));
  }
  PetscCall(PetscMalloc1(nl * ncol + 1, &rows));
  for (PetscInt i = 0; i < nl; i++) {
    PetscReal *r = &rows[i * ncol];
    for (PetscInt k = 0; k < SVPHNumFields; k++) {
      const void *a = SVPHParticlesFieldArray(p, k);
      for (PetscInt c = 0; c < fbs[k]; c++) r[col[k] + c] = SVPHFieldTable[k].type == PETSC_INT ? (PetscReal)((const PetscInt *)a)[i * fbs[k] + c] : ((const PetscReal *)a)[i * fbs[k] + c];
    }
    r[crank]  = rank;
    r[clocal] = i;
    r[creach] = svph->preach ? svph->preach[i] : svph->wreach ? svph->wreach[i] : 0.0; /* the halo reach (N ranks) or the wall-image reach (one rank) */
    if (ck->ghost_built > 0.0) {
      PetscCheck(svph->nbuilt == nl, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The kept ghost list was built for %" PetscInt_FMT " particles, the rank has %" PetscInt_FMT, svph->nbuilt, nl);
      for (PetscInt d = 0; d < dim; d++) r[cbuilt + d] = svph->xbuilt[i * dim + d];
    }
    for (PetscInt c = 0; c < ck->stride; c++) r[chist + c] = hist[i * ck->stride + c];
  }
  PetscCall(PetscFree(hist));
  PetscCall(SVPHGatherRowsById(svph, nl, ncol, rows, &ntot, &all));
  PetscCall(PetscFree(rows));
  PetscCall(MPIU_Allreduce(&nl, &ck->n, 1, MPIU_INT, MPI_SUM, comm));
  /* the columns of the gathered table (rank 0; empty elsewhere) */
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    if (!fbs[k]) continue;
    PetscCall(PetscMalloc1(ntot * fbs[k] + 1, &ck->field[k]));
    for (PetscInt i = 0; i < ntot; i++)
      for (PetscInt c = 0; c < fbs[k]; c++) ck->field[k][i * fbs[k] + c] = all[i * ncol + col[k] + c];
  }
  PetscCall(PetscMalloc1(ntot + 1, &ck->rank));
  PetscCall(PetscMalloc1(ntot + 1, &ck->local));
  PetscCall(PetscMalloc1(ntot + 1, &ck->reach));
  PetscCall(PetscMalloc1(ntot * ck->stride + 1, &ck->hist));
  {
    const PetscInt nb = ck->ghost_built > 0.0 ? ntot * dim + 1 : 1; /* PetscMalloc1() casts its count unparenthesised */
    PetscCall(PetscMalloc1(nb, &ck->xbuilt));
  }
  for (PetscInt i = 0; i < ntot; i++) {
    ck->rank[i]  = all[i * ncol + crank];
    ck->local[i] = all[i * ncol + clocal];
    ck->reach[i] = all[i * ncol + creach];
    if (ck->ghost_built > 0.0)
      for (PetscInt d = 0; d < dim; d++) ck->xbuilt[i * dim + d] = all[i * ncol + cbuilt + d];
    for (PetscInt c = 0; c < ck->stride; c++) ck->hist[i * ck->stride + c] = all[i * ncol + chist + c];
  }
  PetscCall(PetscFree(all));
  /* each rank's booked boundary terms and counts, the splitters */
  K     = RankDataSize(dim);
  rd[0] = svph->Wb;
  for (PetscInt d = 0; d < dim; d++) rd[1 + d] = svph->Ib[d];
  rd[1 + dim] = (PetscReal)svph->hclamp;
  rd[2 + dim] = (PetscReal)svph->nreflect;
  PetscCall(PetscMalloc1(size * K, &ck->rankdata));
  PetscCall(PetscMalloc1(2 * (size + 1), &ck->split));
  PetscCallMPI(MPI_Gather(rd, (PetscMPIInt)K, MPIU_REAL, ck->rankdata, (PetscMPIInt)K, MPIU_REAL, 0, comm));
  for (PetscMPIInt r = 0; r <= size; r++) {
    const uint64_t s = svph->split ? svph->split[r] : (r == size ? UINT64_MAX : 0);
    ck->split[2 * r]     = (PetscReal)(s >> 32);
    ck->split[2 * r + 1] = (PetscReal)(s & 0xffffffffULL);
  }
  if (rank == 0) Checksum(ck, SVPHNumFields, fbs, sum);
  PetscCallMPI(MPI_Bcast(sum, sizeof(sum), MPI_CHAR, 0, comm));

  /* the file: every rank writes its part (all on rank 0) of each dataset collectively */
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", file));
  if (rank == 0) { /* a clear error naming the file (HDF5's would not); the previous checkpoints are untouched */
    FILE *fp = fopen(tmp, "w");
    if (!fp) err = errno;
    else fclose(fp);
  }
  PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(!err, comm, PETSC_ERR_FILE_OPEN, "Cannot write the checkpoint %s: %s", tmp, strerror(err));
  PetscCall(PetscViewerHDF5Open(comm, tmp, FILE_MODE_WRITE, &viewer));
  for (PetscInt k = 0; k < SVPHNumFields; k++)
    if (fbs[k]) PetscCall(WriteArray(viewer, comm, "/particles", SVPHFieldTable[k].name, ntot, fbs[k], ck->field[k]));
  PetscCall(WriteArray(viewer, comm, "/particles", "rank", ntot, 1, ck->rank));
  PetscCall(WriteArray(viewer, comm, "/particles", "local", ntot, 1, ck->local));
  PetscCall(WriteArray(viewer, comm, "/particles", "reach", ntot, 1, ck->reach));
  if (ck->stride) PetscCall(WriteArray(viewer, comm, "/particles", "history", ntot, ck->stride, ck->hist));
  if (ck->ghost_built > 0.0) PetscCall(WriteArray(viewer, comm, "/particles", "xbuilt", ntot, dim, ck->xbuilt));
  PetscCall(WriteArray(viewer, comm, "/svph", "ranks", rank == 0 ? size : 0, K, ck->rankdata));
  PetscCall(WriteArray(viewer, comm, "/svph", "split", rank == 0 ? size + 1 : 0, 2, ck->split));
  if (ck->nvtu) {
    PetscCall(WriteArray(viewer, comm, "/svph", "vtu_time", rank == 0 ? ck->nvtu : 0, 1, ck->vtu_time));
    PetscCall(WriteArray(viewer, comm, "/svph", "vtu_step", rank == 0 ? ck->nvtu : 0, 1, ck->vtu_step));
  }
  {
    const char *sn[]  = {"format", "svph_version", "problem", "method", "kernel", "eos", "viscosity", "ts_type", "options", "options_prefix", "problem_state", "vtu_prefix", "checksum"};
    const char *sv[]  = {ck->format, ck->version, ck->problem, ck->method, ck->kernel, ck->eos, ck->visc, ck->tstype, ck->options, ck->prefix, ck->runstate, ck->vtu_prefix, sum};
    const char *in[]  = {"format_version", "dim", "n_particles", "n_ranks", "step", "history_stride", "have_previous_rates", "rates_valid", "domain_retries", "migrations", "migrated_particles", "rebalances", "vtu_files", "ghost_builds", "ghost_reuses"};
    PetscInt    iv[]  = {ck->format_version, ck->dim, ck->n, ck->nranks, ck->step, ck->stride, ck->have_prev, ck->rates_valid, ck->retries, ck->migrations, ck->migrated, ck->rebalances, ck->nvtu, ck->ghost_builds, ck->ghost_reuses};
    const char *rn[]  = {"time", "dt", "ghost_reach", "mass0", "energy0", "momentum0_x", "momentum0_y", "momentum0_z", "imbalance_max", "ghost_built", "dt_ref"};
    PetscReal   rv[]  = {ck->time, ck->dt, ck->ghost_reach, ck->M0, ck->E0, ck->P0[0], ck->P0[1], ck->P0[2], ck->imbalance_max, ck->ghost_built, ck->dt_ref};
    for (size_t k = 0; k < sizeof(sn) / sizeof(sn[0]); k++) PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/svph", sn[k], PETSC_STRING, sv[k][0] ? sv[k] : " "));
    for (size_t k = 0; k < sizeof(in) / sizeof(in[0]); k++) PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/svph", in[k], PETSC_INT, &iv[k]));
    for (size_t k = 0; k < sizeof(rn) / sizeof(rn[0]); k++) PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/svph", rn[k], PETSC_REAL, &rv[k]));
  }
  PetscCall(PetscViewerDestroy(&viewer)); /* closes the file on every rank */
  PetscCallMPI(MPI_Barrier(comm));
  if (rank == 0 && rename(tmp, file)) err = errno;
  PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(!err, comm, PETSC_ERR_FILE_WRITE, "Cannot rename the checkpoint %s to %s: %s", tmp, file, strerror(err));
  PetscCall(CheckpointFree(&ck));
  PetscCall(PetscInfo(svph, "Checkpoint %s written at step %" PetscInt_FMT "\n", file, svph->steps));
  PetscCall(PetscLogEventEnd(SVPH_Checkpoint, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* the file name of the checkpoint of step k */
static PetscErrorCode CheckpointName(SVPH svph, PetscInt k, char name[], size_t len)
{
  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(name, len, "%s_%06" PetscInt_FMT ".h5", svph->ckpt_prefix, k));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* a JSON string for a file name (quotes and backslashes escaped) */
static void JSONString(const char *s, char *out, size_t len)
{
  size_t j = 0;
  if (len < 3) return;
  out[j++] = '"';
  for (; *s && j + 3 < len; s++) {
    if (*s == '"' || *s == '\\') out[j++] = '\\';
    out[j++] = *s;
  }
  out[j++] = '"';
  out[j]   = 0;
}

/* writes the checkpoint of the current step (once per step) and books it for the report */
static PetscErrorCode CheckpointStep(SVPH svph)
{
  char   name[PETSC_MAX_PATH_LEN + 16], js[2 * PETSC_MAX_PATH_LEN + 40], *list;
  size_t l0 = 0, l1;

  PetscFunctionBeginUser;
  if (svph->ckpt_step == svph->steps) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(CheckpointName(svph, svph->steps, name, sizeof(name)));
  PetscCall(SVPHCheckpointWrite(svph, name));
  svph->ckpt_step = svph->steps;
  JSONString(name, js, sizeof(js));
  if (svph->ckpt_list) PetscCall(PetscStrlen(svph->ckpt_list, &l0));
  PetscCall(PetscStrlen(js, &l1));
  PetscCall(PetscMalloc1(l0 + l1 + 3, &list));
  PetscCall(PetscSNPrintf(list, l0 + l1 + 3, "%s%s%s", svph->ckpt_list ? svph->ckpt_list : "", l0 ? ", " : "", js));
  PetscCall(PetscFree(svph->ckpt_list));
  svph->ckpt_list = list;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ signals */
static volatile sig_atomic_t SVPHSignal = 0;
static struct sigaction      SVPHOldInt, SVPHOldTerm;
static PetscBool             SVPHSignalsPushed = PETSC_FALSE;

/* the first SIGINT/SIGTERM asks for a checkpoint at the end of the step in progress; a second one
   takes the default action (the run ends at once) */
static void SignalHandler(int sig)
{
  if (SVPHSignal) {
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  SVPHSignal = sig;
}

/*@C
   SVPHCheckpointSignals - with -svph_checkpoint, installs (push PETSC_TRUE) or removes the SIGINT and
   SIGTERM handlers around the time loop (the checkpoint directory was checked before the set-up,
   SVPHOptionsCheckNames())

   Collective

   Level: developer
@*/
PetscErrorCode SVPHCheckpointSignals(SVPH svph, PetscBool push)
{
  PetscFunctionBeginUser;
  if (!svph->ckpt_prefix[0]) PetscFunctionReturn(PETSC_SUCCESS);
  if (push && !SVPHSignalsPushed) {
    struct sigaction sa;

    memset(&sa, 0, sizeof(sa));
    sa.sa_handler = SignalHandler;
    sigemptyset(&sa.sa_mask);
    SVPHSignal = 0;
    PetscCheck(!sigaction(SIGINT, &sa, &SVPHOldInt) && !sigaction(SIGTERM, &sa, &SVPHOldTerm), PETSC_COMM_SELF, PETSC_ERR_SYS, "Cannot install the SIGINT/SIGTERM handlers of -svph_checkpoint: %s", strerror(errno));
    SVPHSignalsPushed = PETSC_TRUE;
  } else if (!push && SVPHSignalsPushed) {
    sigaction(SIGINT, &SVPHOldInt, NULL);
    sigaction(SIGTERM, &SVPHOldTerm, NULL);
    SVPHSignalsPushed = PETSC_FALSE;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHCheckpointPostStep - the end of a step (TS post-step): with -svph_checkpoint, writes the
   checkpoint every -svph_checkpoint_interval steps, and stops the run after writing one if a rank caught
   SIGINT or SIGTERM (one reduction of one number per step; nothing without -svph_checkpoint)

   Collective

   Level: developer
@*/
PetscErrorCode SVPHCheckpointPostStep(SVPH svph)
{
  int               sig = (int)SVPHSignal, gsig;
  TSConvergedReason reason;

  PetscFunctionBeginUser;
  if (!svph->ckpt_prefix[0]) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCallMPI(MPI_Allreduce(&sig, &gsig, 1, MPI_INT, MPI_MAX, PetscObjectComm((PetscObject)svph)));
  if ((svph->ckpt_interval > 0 && svph->steps % svph->ckpt_interval == 0) || gsig) PetscCall(CheckpointStep(svph));
  if (!gsig) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(TSGetConvergedReason(svph->ts, &reason));
  if (reason != TS_CONVERGED_ITERATING) { /* the run ends with this step anyway: it finishes normally */
    PetscCall(PetscInfo(svph, "Signal %d at the last step %" PetscInt_FMT ": the run finishes\n", gsig, svph->steps));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  svph->interrupted = gsig;
  PetscCall(TSSetConvergedReason(svph->ts, TS_CONVERGED_USER));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHCheckpointFinal - after the time loop: the final checkpoint (with -svph_checkpoint), or, if a
   signal stopped the run, the error that says where and which checkpoint to restart from

   Collective

   Level: developer
@*/
PetscErrorCode SVPHCheckpointFinal(SVPH svph)
{
  char      name[PETSC_MAX_PATH_LEN + 16];
  PetscReal t;

  PetscFunctionBeginUser;
  if (!svph->ckpt_prefix[0]) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(CheckpointStep(svph)); /* the last completed step (already written if the interval or a signal fell on it) */
  if (!svph->interrupted) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(CheckpointName(svph, svph->steps, name, sizeof(name)));
  PetscCall(TSGetTime(svph->ts, &t));
  SETERRQ(PetscObjectComm((PetscObject)svph), PETSC_ERR_SIG, "SVPH: stopped by signal %d (%s) after step %" PetscInt_FMT " at t = %.10g; its checkpoint %s is written: continue with -svph_restart %s", svph->interrupted, svph->interrupted == SIGINT ? "SIGINT" : (svph->interrupted == SIGTERM ? "SIGTERM" : "signal"), svph->steps, (double)t, name, name);
}

/* ------------------------------------------------------------------ reading */
typedef struct {
  char      msg[1024];
  PetscBool set;
} Capture;

/* the error handler while a checkpoint is read: keeps the first message, prints nothing (the caller
   raises one error naming the file on every rank) */
static PetscErrorCode CaptureHandler(MPI_Comm comm, int line, const char *fun, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  Capture *c = (Capture *)ctx;
  if (p == PETSC_ERROR_INITIAL && !c->set) {
    snprintf(c->msg, sizeof(c->msg), "%s", mess ? mess : "");
    c->set = PETSC_TRUE;
  }
  (void)comm, (void)line, (void)fun, (void)file;
  return n;
}

static PetscErrorCode ReadArray(PetscViewer viewer, const char file[], const char group[], const char name[], PetscInt n, PetscInt bs, PetscReal **a)
{
  Vec                v;
  PetscInt           N;
  const PetscScalar *r;
  char               path[256];
  PetscBool          has;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/%s", group, name));
  PetscCall(PetscViewerHDF5HasDataset(viewer, path, &has));
  PetscCheck(has, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "Checkpoint %s has no dataset %s: not a complete svph checkpoint", file, path);
  PetscCall(VecCreate(PETSC_COMM_SELF, &v));
  PetscCall(VecSetType(v, VECSEQ));
  PetscCall(PetscObjectSetName((PetscObject)v, name));
  PetscCall(PetscViewerHDF5PushGroup(viewer, group));
  PetscCall(VecLoad(v, viewer));
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  PetscCall(VecGetSize(v, &N));
  PetscCheck(N == n * bs, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "Checkpoint %s: dataset %s holds %" PetscInt_FMT " values, expected %" PetscInt_FMT " x %" PetscInt_FMT, file, path, N, n, bs);
  PetscCall(PetscMalloc1(n * bs + 1, a));
  PetscCall(VecGetArrayRead(v, &r));
  for (PetscInt i = 0; i < n * bs; i++) (*a)[i] = r[i];
  PetscCall(VecRestoreArrayRead(v, &r));
  PetscCall(VecDestroy(&v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode ReadString(PetscViewer viewer, const char file[], const char name[], char *out, size_t len, char **alloc)
{
  PetscBool has;
  char     *s = NULL;

  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5HasAttribute(viewer, "/svph", name, &has));
  PetscCheck(has, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "Checkpoint %s has no attribute /svph/%s: not a complete svph checkpoint", file, name);
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/svph", name, PETSC_STRING, NULL, &s));
  if (s && s[0] == ' ' && !s[1]) s[0] = 0; /* an empty string is written as one blank */
  if (out) PetscCall(PetscStrncpy(out, s, len));
  if (alloc) PetscCall(PetscStrallocpy(s, alloc));
  PetscCall(PetscFree(s));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode ReadScalar(PetscViewer viewer, const char file[], const char name[], PetscDataType type, void *v)
{
  PetscBool has;

  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5HasAttribute(viewer, "/svph", name, &has));
  PetscCheck(has, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "Checkpoint %s has no attribute /svph/%s: not a complete svph checkpoint", file, name);
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/svph", name, type, NULL, v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* reads and checks the whole file on this rank; fbs[] are this run's checkpointed fields */
static PetscErrorCode ReadInner(const char file[], const PetscInt fbs_run[], SVPHCheckpoint ck)
{
  PetscViewer viewer;
  PetscBool   has;
  htri_t      ish5;
  char        sum[32], want[32];
  PetscInt    fbs[32] = {0}, n;

  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(ck->file, file, sizeof(ck->file)));
  PetscCheck(!access(file, R_OK), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Checkpoint %s (-svph_restart) cannot be read: %s", file, strerror(errno));
#if H5_VERSION_GE(1, 12, 0)
  ish5 = H5Fis_accessible(file, H5P_DEFAULT);
#else
  ish5 = H5Fis_hdf5(file);
#endif
  PetscCheck(ish5 > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "Checkpoint %s (-svph_restart) is not an HDF5 file", file);
  PetscCall(PetscViewerHDF5Open(PETSC_COMM_SELF, file, FILE_MODE_READ, &viewer));
  PetscCall(PetscViewerHDF5HasAttribute(viewer, "/svph", "format", &has));
  PetscCheck(has, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s (-svph_restart) is an HDF5 file but not an svph checkpoint (no attribute /svph/format)", file);
  PetscCall(ReadString(viewer, file, "format", ck->format, sizeof(ck->format), NULL));
  PetscCheck(!strcmp(ck->format, CKPT_FORMAT), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s (-svph_restart) is not an svph checkpoint: /svph/format is \"%s\", not \"%s\"", file, ck->format, CKPT_FORMAT);
  PetscCall(ReadScalar(viewer, file, "format_version", PETSC_INT, &ck->format_version));
  PetscCheck(ck->format_version == CKPT_FORMAT_VERSION, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "Checkpoint %s has format version %" PetscInt_FMT "; this svph (%s) reads version %d", file, ck->format_version, SVPH_VERSION_STRING, CKPT_FORMAT_VERSION);
  {
    const char *sn[] = {"svph_version", "problem", "method", "kernel", "eos", "viscosity", "ts_type"};
    char       *sv[] = {ck->version, ck->problem, ck->method, ck->kernel, ck->eos, ck->visc, ck->tstype};
    const char *in[] = {"dim", "n_particles", "n_ranks", "step", "history_stride", "have_previous_rates", "rates_valid", "domain_retries", "migrations", "migrated_particles", "rebalances", "vtu_files", "ghost_builds", "ghost_reuses"};
    PetscInt   *iv[] = {&ck->dim, &ck->n, &ck->nranks, &ck->step, &ck->stride, &ck->have_prev, &ck->rates_valid, &ck->retries, &ck->migrations, &ck->migrated, &ck->rebalances, &ck->nvtu, &ck->ghost_builds, &ck->ghost_reuses};
    const char *rn[] = {"time", "dt", "ghost_reach", "mass0", "energy0", "momentum0_x", "momentum0_y", "momentum0_z", "imbalance_max", "ghost_built", "dt_ref"};
    PetscReal  *rv[] = {&ck->time, &ck->dt, &ck->ghost_reach, &ck->M0, &ck->E0, &ck->P0[0], &ck->P0[1], &ck->P0[2], &ck->imbalance_max, &ck->ghost_built, &ck->dt_ref};
    for (size_t k = 0; k < sizeof(sn) / sizeof(sn[0]); k++) PetscCall(ReadString(viewer, file, sn[k], sv[k], CKPT_NAME, NULL));
    for (size_t k = 0; k < sizeof(in) / sizeof(in[0]); k++) PetscCall(ReadScalar(viewer, file, in[k], PETSC_INT, iv[k]));
    for (size_t k = 0; k < sizeof(rn) / sizeof(rn[0]); k++) PetscCall(ReadScalar(viewer, file, rn[k], PETSC_REAL, rv[k]));
    PetscCall(ReadString(viewer, file, "options", NULL, 0, &ck->options));
    PetscCall(ReadString(viewer, file, "options_prefix", NULL, 0, &ck->prefix));
    PetscCall(ReadString(viewer, file, "problem_state", NULL, 0, &ck->runstate));
    PetscCall(ReadString(viewer, file, "vtu_prefix", NULL, 0, &ck->vtu_prefix));
    PetscCall(ReadString(viewer, file, "checksum", sum, sizeof(sum), NULL));
  }
  n = ck->n;
  PetscCheck(ck->dim >= 1 && ck->dim <= SVPH_MAX_DIM && n >= 1 && ck->nranks >= 1 && ck->step >= 0 && ck->stride >= 0 && ck->nvtu >= 0 && PetscIsNormalReal(ck->dt) && !PetscIsInfOrNanReal(ck->time), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "Checkpoint %s is corrupt: dimension %" PetscInt_FMT ", %" PetscInt_FMT " particles, %" PetscInt_FMT " ranks, step %" PetscInt_FMT ", t = %g, dt = %g", file, ck->dim, n, ck->nranks, ck->step, (double)ck->time, (double)ck->dt);
  /* the datasets: this run's checkpointed fields in the file's dimension (the dimension itself is
     compared by the caller, which names both) */
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    if (!fbs_run[k]) continue;
    fbs[k] = SVPHFieldBlockSize(&SVPHFieldTable[k], ck->dim);
    PetscCall(ReadArray(viewer, file, "/particles", SVPHFieldTable[k].name, n, fbs[k], &ck->field[k]));
  }
  PetscCall(ReadArray(viewer, file, "/particles", "rank", n, 1, &ck->rank));
  PetscCall(ReadArray(viewer, file, "/particles", "local", n, 1, &ck->local));
  PetscCall(ReadArray(viewer, file, "/particles", "reach", n, 1, &ck->reach));
  if (ck->stride) PetscCall(ReadArray(viewer, file, "/particles", "history", n, ck->stride, &ck->hist));
  if (ck->ghost_built > 0.0) PetscCall(ReadArray(viewer, file, "/particles", "xbuilt", n, ck->dim, &ck->xbuilt));
  PetscCall(ReadArray(viewer, file, "/svph", "ranks", ck->nranks, RankDataSize(ck->dim), &ck->rankdata));
  PetscCall(ReadArray(viewer, file, "/svph", "split", ck->nranks + 1, 2, &ck->split));
  if (ck->nvtu) {
    PetscCall(ReadArray(viewer, file, "/svph", "vtu_time", ck->nvtu, 1, &ck->vtu_time));
    PetscCall(ReadArray(viewer, file, "/svph", "vtu_step", ck->nvtu, 1, &ck->vtu_step));
  }
  PetscCall(PetscViewerDestroy(&viewer));
  Checksum(ck, SVPHNumFields, fbs, want);
  PetscCheck(!strcmp(sum, want), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "Checkpoint %s is corrupt: its checksum %s does not match its contents (%s)", file, sum, want);
  /* the layout: ids strictly increasing, each rank's local indices a permutation */
  {
    PetscInt *cnt, *seen, *first;
    PetscCheck(ck->field[0], PETSC_COMM_SELF, PETSC_ERR_PLIB, "The id is not a checkpointed field");
    for (PetscInt i = 1; i < n; i++) PetscCheck(ck->field[0][i] > ck->field[0][i - 1], PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "Checkpoint %s is corrupt: the particle ids are not increasing at row %" PetscInt_FMT, file, i);
    PetscCall(PetscCalloc3(ck->nranks, &cnt, n, &seen, ck->nranks + 1, &first));
    for (PetscInt i = 0; i < n; i++) {
      const PetscInt r = (PetscInt)ck->rank[i];
      PetscCheck(r >= 0 && r < ck->nranks && (PetscReal)r == ck->rank[i], PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "Checkpoint %s is corrupt: particle %g on rank %g of %" PetscInt_FMT, file, (double)ck->field[0][i], (double)ck->rank[i], ck->nranks);
      cnt[r]++;
    }
    for (PetscInt r = 0; r < ck->nranks; r++) first[r + 1] = first[r] + cnt[r];
    for (PetscInt i = 0; i < n; i++) {
      const PetscInt r = (PetscInt)ck->rank[i], l = (PetscInt)ck->local[i];
      PetscCheck(l >= 0 && l < cnt[r] && (PetscReal)l == ck->local[i] && !seen[first[r] + l], PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "Checkpoint %s is corrupt: particle %g has local index %g on rank %" PetscInt_FMT " (%" PetscInt_FMT " particles)", file, (double)ck->field[0][i], (double)ck->local[i], r, cnt[r]);
      seen[first[r] + l] = 1;
    }
    PetscCall(PetscFree3(cnt, seen, first));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* reads the checkpoint on every rank; if any rank fails, every rank raises the error of the lowest
   failing one, naming the file (never a hang, never PETSc's traceback of the HDF5 internals) */
static PetscErrorCode CheckpointRead(SVPH svph, const char file[], SVPHCheckpoint *ck)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)svph);
  Capture        cap  = {{0}, PETSC_FALSE};
  PetscErrorCode ierr;
  PetscMPIInt    rank, size, bad, gbad;
  H5E_auto2_t    efunc;
  void          *edata;
  PetscInt       fbs[32];
  int            code;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  FieldSizes(svph, svph->dim, fbs);
  PetscCall(PetscNew(ck));
  H5Eget_auto2(H5E_DEFAULT, &efunc, &edata);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* no HDF5 error stack on stderr: the message below says it */
  PetscCall(PetscPushErrorHandler(CaptureHandler, &cap));
  ierr = ReadInner(file, fbs, *ck);
  PetscCall(PetscPopErrorHandler());
  H5Eset_auto2(H5E_DEFAULT, efunc, edata);
  bad = ierr ? rank : size;
  PetscCallMPI(MPI_Allreduce(&bad, &gbad, 1, MPI_INT, MPI_MIN, comm));
  if (gbad == size) PetscFunctionReturn(PETSC_SUCCESS);
  code = (int)ierr;
  PetscCallMPI(MPI_Bcast(cap.msg, sizeof(cap.msg), MPI_CHAR, gbad, comm));
  PetscCallMPI(MPI_Bcast(&code, 1, MPI_INT, gbad, comm));
  PetscCall(CheckpointFree(ck));
  if (!strncmp(cap.msg, "Checkpoint ", 11) || strstr(cap.msg, "(-svph_restart)")) SETERRQ(comm, (PetscErrorCode)code, "%s", cap.msg);
  SETERRQ(comm, PETSC_ERR_FILE_READ, "Checkpoint %s (-svph_restart) cannot be read: truncated or corrupt file? (%s)", file, cap.msg);
}

/* ------------------------------------------------------------------ compatibility */
/* Options that may differ between the checkpoint's run and the restart: outputs, the final time, how
   the particles are laid out on the ranks (another rank count is restored to round-off), diagnostics.
   Every other -svph_ and -ts_ option must have the checkpoint's value. */
static const char *const FreeOptions[] = {"ts_max_time", "ts_max_steps", "ts_monitor", "ts_view", "ts_adapt_monitor", "svph_report_json", "svph_particles_view", "svph_voronoi_vtu", "svph_checkpoint", "svph_restart", "svph_view", "svph_partition", "svph_rebalance_threshold", "svph_migrate_fraction", "svph_halo_skin", "svph_triplepoint_snapshot_time", "svph_triplepoint_front_band", "svph_triplepoint_shock_ratio", NULL};

typedef struct {
  PetscInt n;
  char   **name, **value; /* without the leading dash; value "" for a flag */
} OptionList;

static PetscBool OptionChecked(const char *name)
{
  if (!name || (strncmp(name, "svph_", 5) && strncmp(name, "ts_", 3))) return PETSC_FALSE;
  for (PetscInt k = 0; FreeOptions[k]; k++)
    if (!strncmp(name, FreeOptions[k], strlen(FreeOptions[k]))) return PETSC_FALSE;
  return PETSC_TRUE;
}

/* the -svph_ and -ts_ options (after the solver's options prefix) of a PetscOptionsGetAll() string
   that must match (a name starts with a dash followed by a letter; the next word, if not a name, is its
   value) */
static PetscErrorCode OptionListParse(const char *s, const char *prefix, OptionList *L)
{
  size_t lp;
  char  *buf, *tok, *save = NULL;
  size_t len;

  PetscFunctionBeginUser;
  L->n = 0;
  PetscCall(PetscStrlen(s, &len));
  PetscCall(PetscMalloc2(len / 2 + 2, &L->name, len / 2 + 2, &L->value));
  PetscCall(PetscStrlen(prefix, &lp));
  PetscCall(PetscStrallocpy(s ? s : "", &buf));
  for (tok = strtok_r(buf, " \t\n", &save); tok;) {
    char *next = strtok_r(NULL, " \t\n", &save);
    if (tok[0] == '-' && (isalpha((unsigned char)tok[1]) || tok[1] == '_')) {
      const char *val = (next && !(next[0] == '-' && (isalpha((unsigned char)next[1]) || next[1] == '_'))) ? next : NULL;
      const char *name = lp ? (!strncmp(tok + 1, prefix, lp) ? tok + 1 + lp : NULL) : tok + 1;
      if (OptionChecked(name)) {
        PetscCall(PetscStrallocpy(name, &L->name[L->n]));
        PetscCall(PetscStrallocpy(val ? val : "", &L->value[L->n]));
        L->n++;
      }
      if (val) next = strtok_r(NULL, " \t\n", &save);
    }
    tok = next;
  }
  PetscCall(PetscFree(buf));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode OptionListDestroy(OptionList *L)
{
  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < L->n; k++) {
    PetscCall(PetscFree(L->name[k]));
    PetscCall(PetscFree(L->value[k]));
  }
  PetscCall(PetscFree2(L->name, L->value));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* equal as numbers (1 and 1.0), as booleans (true, 1, yes, on), or as text (case-insensitive) */
static PetscBool OptionValuesEqual(const char *a, const char *b)
{
  const char *const yes[] = {"", "1", "true", "yes", "on"}, *const no[] = {"0", "false", "no", "off"};
  char             *ea, *eb;
  double            x = strtod(a, &ea), y = strtod(b, &eb);
  int               ta = -1, tb = -1;

  if (a[0] && b[0] && !*ea && !*eb) return (PetscBool)(x == y);
  for (size_t k = 0; k < 5; k++) {
    if (!strcasecmp(a, yes[k])) ta = 1;
    if (!strcasecmp(b, yes[k])) tb = 1;
  }
  for (size_t k = 0; k < 4; k++) {
    if (!strcasecmp(a, no[k])) ta = 0;
    if (!strcasecmp(b, no[k])) tb = 0;
  }
  if (ta >= 0 && tb >= 0) return (PetscBool)(ta == tb);
  return (PetscBool)!strcasecmp(a, b);
}

static const char *OptionFind(const OptionList *L, const char *name)
{
  for (PetscInt k = L->n - 1; k >= 0; k--) /* the last one given wins, as in PETSc */
    if (!strcmp(L->name[k], name)) return L->value[k];
  return NULL;
}

/* what differs between the options of the checkpoint's run and this one (empty: nothing) */
static PetscErrorCode OptionsCompare(SVPH svph, const char *ckpt, const char *ckpt_prefix, char *diff, size_t len)
{
  const char *pre;
  OptionList  A, B;
  size_t      l = 0;
  PetscInt    ndiff = 0;
  OptionList *lists[2] = {&A, &B};

  PetscFunctionBeginUser;
  diff[0] = 0;
  PetscCall(PetscObjectGetOptionsPrefix((PetscObject)svph, &pre));
  PetscCall(OptionListParse(ckpt, ckpt_prefix, &A));
  PetscCall(OptionListParse(svph->ckpt_options ? svph->ckpt_options : "", pre ? pre : "", &B));
  for (PetscInt s = 0; s < 2; s++) {
    const OptionList *L = lists[s];
    for (PetscInt k = 0; k < L->n; k++) {
      const char *a = OptionFind(&A, L->name[k]), *b = OptionFind(&B, L->name[k]);
      if (s == 1 && a) continue; /* compared in the first pass */
      if (a && b && OptionValuesEqual(a, b)) continue;
      if (OptionFind(L, L->name[k]) != L->value[k]) continue; /* an earlier, overridden entry */
      if (ndiff++ < 6) {
        PetscCall(PetscSNPrintf(diff + l, len - l, "%s-%s %s%s%s in the checkpoint's run, %s%s%s in this run", l ? "; " : "", L->name[k], a ? "\"" : "", a ? a : "not given", a ? "\"" : "", b ? "\"" : "", b ? b : "not given", b ? "\"" : ""));
        PetscCall(PetscStrlen(diff, &l));
      }
    }
  }
  if (ndiff > 6) PetscCall(PetscSNPrintf(diff + l, len - l, "; and %" PetscInt_FMT " more", ndiff - 6));
  PetscCall(OptionListDestroy(&A));
  PetscCall(OptionListDestroy(&B));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* the checkpoint belongs to this run: problem, dimension, families, particles, options */
static PetscErrorCode CheckCompatible(SVPH svph, SVPHCheckpoint ck, PetscInt nscene)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)svph);
  TSType      tstype;
  const char *what[]  = {"problem (-svph_problem_type)", "method (-svph_method_type)", "kernel (-svph_kernel_type)", "EOS (-svph_eos_type)", "viscosity (-svph_visc_type)", "TS type (-ts_type)"};
  const char *theirs[] = {ck->problem, ck->method, ck->kernel, ck->eos, ck->visc, ck->tstype};
  const char *ours[6];
  char        diff[2048];
  PetscInt    stride;

  PetscFunctionBeginUser;
  PetscCall(TSGetType(svph->ts, &tstype));
  ours[0] = svph->problem->type, ours[1] = svph->method->type, ours[2] = svph->kernel->type, ours[3] = svph->eos->type, ours[4] = svph->visc->type, ours[5] = tstype;
  for (PetscInt k = 0; k < 6; k++) PetscCheck(!strcmp(theirs[k], ours[k]), comm, PETSC_ERR_ARG_INCOMP, "Checkpoint %s was written by a run of another %s: %s in the checkpoint, %s in this run", ck->file, what[k], theirs[k], ours[k]);
  PetscCheck(ck->dim == svph->dim, comm, PETSC_ERR_ARG_INCOMP, "Checkpoint %s was written by a run in dimension %" PetscInt_FMT "; this run is in dimension %" PetscInt_FMT, ck->file, ck->dim, svph->dim);
  PetscCheck(ck->n == nscene, comm, PETSC_ERR_ARG_INCOMP, "Checkpoint %s holds %" PetscInt_FMT " particles; the scene of this run has %" PetscInt_FMT " (-svph_problem_n and the problem's resolution options)", ck->file, ck->n, nscene);
  PetscCall(OptionsCompare(svph, ck->options, ck->prefix, diff, sizeof(diff)));
  PetscCheck(!diff[0], comm, PETSC_ERR_ARG_INCOMP, "Checkpoint %s was written with other options than this run: %s (only outputs, the final time and the layout on the ranks may change at a restart; an option given in one run only counts as a difference, even at its default value)", ck->file, diff);
  PetscCall(SVPHHistoryRecordSize(svph, &stride));
  PetscCheck(ck->stride == stride, comm, PETSC_ERR_ARG_INCOMP, "Checkpoint %s carries %" PetscInt_FMT " history reals per particle; this run needs %" PetscInt_FMT, ck->file, ck->stride, stride);
  if (strcmp(ck->version, SVPH_VERSION_STRING)) PetscCall(PetscInfo(svph, "Checkpoint %s was written by svph %s, this is %s\n", ck->file, ck->version, SVPH_VERSION_STRING));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ restoring */
/*@C
   SVPHCheckpointLoadScene - SVPHSetUp() with -svph_restart, in place of SVPHPartitionInitial(): reads the
   checkpoint (every rank the whole file), checks that it belongs to this run, and replaces the
   problem's scene (which every rank holds whole) by its particles: on the rank count it was written on,
   each rank keeps the particles it had, in their order, and the splitters; on another rank count the
   particles are cut by SVPHPartitionInitial()

   Collective

   Level: developer

.seealso: `SVPHCheckpointRestore()`
@*/
PetscErrorCode SVPHCheckpointLoadScene(SVPH svph)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)svph);
  SVPHParticles  p    = svph->p;
  SVPHCheckpoint ck;
  PetscMPIInt    size, rank;
  PetscInt       n, nkeep = 0, *keep, fbs[32];
  PetscBool      same;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Checkpoint, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(CheckpointRead(svph, svph->restart_file, &svph->restart));
  ck = svph->restart;
  PetscCall(SVPHParticlesOpen(p));
  PetscCall(CheckCompatible(svph, ck, p->nlocal));
  n    = ck->n;
  same = (PetscBool)(ck->nranks == size);
  PetscCall(PetscMalloc1(n, &keep));
  if (same) { /* the recorded layout: this rank's particles at their local index */
    for (PetscInt i = 0; i < n; i++)
      if ((PetscMPIInt)ck->rank[i] == rank) nkeep++;
    for (PetscInt i = 0; i < n; i++)
      if ((PetscMPIInt)ck->rank[i] == rank) keep[(PetscInt)ck->local[i]] = i;
  } else {
    nkeep = n;
    for (PetscInt i = 0; i < n; i++) keep[i] = i;
  }
  FieldSizes(svph, svph->dim, fbs);
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    void *a = SVPHParticlesFieldArray(p, k);
    if (!fbs[k]) continue;
    for (PetscInt j = 0; j < nkeep; j++)
      for (PetscInt c = 0; c < fbs[k]; c++) {
        const PetscReal v = ck->field[k][keep[j] * fbs[k] + c];
        if (SVPHFieldTable[k].type == PETSC_INT) ((PetscInt *)a)[j * fbs[k] + c] = (PetscInt)v;
        else ((PetscReal *)a)[j * fbs[k] + c] = v;
      }
  }
  PetscCall(PetscFree(keep));
  PetscCall(SVPHParticlesClose(p));
  PetscCall(DMSwarmSetLocalSizes(svph->swarm, nkeep, -1));
  p->nlocal = nkeep;
  p->nghost = 0;
  PetscCall(SVPHParticlesOpen(p));
  if (same && size > 1) {
    PetscCall(PetscFree(svph->split));
    PetscCall(PetscMalloc1(size + 1, &svph->split));
    for (PetscMPIInt r = 0; r <= size; r++) svph->split[r] = ((uint64_t)ck->split[2 * r] << 32) | (uint64_t)ck->split[2 * r + 1];
  } else if (!same) PetscCall(SVPHPartitionInitial(svph));
  PetscCall(SVPHEOSCheckMaterials(svph->eos, p->nlocal, p->mat, p->id));
  PetscCall(PetscLogEventEnd(SVPH_Checkpoint, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* N ranks, a kept ghost list (SVPHStateUpdate(): a Verlet skin for the methods that do not tessellate):
   the list of the uninterrupted run, rebuilt from the positions and the reach it was built with (the build
   is a function of those and the layout), so that the next state update keeps or rebuilds it as that run did */
static PetscErrorCode GhostListRestore(SVPH svph, SVPHCheckpoint ck, const PetscInt row[])
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, nl = p->nlocal;
  PetscReal     *xnow;

  PetscFunctionBeginUser;
  if (nl * dim > svph->xbuilt_alloc) {
    PetscCall(PetscFree(svph->xbuilt));
    svph->xbuilt_alloc = nl * dim + nl / 4 + 16;
    PetscCall(PetscMalloc1(svph->xbuilt_alloc, &svph->xbuilt));
  }
  for (PetscInt i = 0; i < nl; i++)
    for (PetscInt d = 0; d < dim; d++) svph->xbuilt[i * dim + d] = ck->xbuilt[row[i] * dim + d];
  svph->nbuilt      = nl;
  svph->ghost_built = ck->ghost_built;
  PetscCall(PetscMalloc1(nl * dim + 1, &xnow));
  PetscCall(PetscArraycpy(xnow, p->x, nl * dim));
  PetscCall(PetscArraycpy(p->x, svph->xbuilt, nl * dim));
  PetscCall(SVPHGhostsBuild(svph, svph->ghost_built));
  PetscCall(PetscArraycpy(p->x, xnow, nl * dim)); /* the build may have moved the arrays: p->x is current */
  PetscCall(PetscFree(xnow));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscInt FindId(const PetscReal ids[], PetscInt n, PetscInt id)
{
  PetscInt lo = 0, hi = n - 1;
  while (lo <= hi) {
    const PetscInt mid = lo + (hi - lo) / 2;
    if (ids[mid] == (PetscReal)id) return mid;
    if (ids[mid] < (PetscReal)id) lo = mid + 1;
    else hi = mid - 1;
  }
  return -1;
}

/*@C
   SVPHCheckpointRestore - the end of SVPHSetUp() with -svph_restart: overwrites what the set-up computed
   with the checkpoint's state (every checkpointed field, the packed state, the history, the halo reaches,
   the ghost reach, the conservation baselines and booked boundary terms, the counters, the problem's run
   state, the VTU series, the TS time, step and step size) and frees the checkpoint

   Collective

   Notes:
   On the rank count the checkpoint was written on each rank also gets its own booked boundary work and
   impulse and its counts (their sums over the ranks are then bitwise those of the uninterrupted run);
   on another rank count rank 0 gets the totals.

   Level: developer
@*/
PetscErrorCode SVPHCheckpointRestore(SVPH svph)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)svph);
  SVPHCheckpoint ck   = svph->restart;
  SVPHParticles  p    = svph->p;
  const PetscInt dim  = svph->dim, K = RankDataSize(dim);
  PetscMPIInt    size, rank;
  PetscInt       nl, *row, fbs[32];
  PetscReal     *hist = NULL;
  PetscBool      same;

  PetscFunctionBeginUser;
  PetscCheck(ck, comm, PETSC_ERR_PLIB, "No checkpoint to restore");
  PetscCall(PetscLogEventBegin(SVPH_Checkpoint, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  same = (PetscBool)(ck->nranks == size);
  PetscCall(SVPHParticlesOpen(p));
  nl = p->nlocal;
  PetscCall(PetscMalloc1(nl + 1, &row));
  for (PetscInt i = 0; i < nl; i++) {
    row[i] = FindId(ck->field[0], ck->n, p->id[i]);
    PetscCheck(row[i] >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Particle %" PetscInt_FMT " is not in checkpoint %s", p->id[i], ck->file);
  }
  /* the fields, as they were at the end of the step (the set-up recomputed the derived ones) */
  FieldSizes(svph, dim, fbs);
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    void *a = SVPHParticlesFieldArray(p, k);
    if (!fbs[k] || SVPHFieldTable[k].type == PETSC_INT) continue;
    for (PetscInt i = 0; i < nl; i++)
      for (PetscInt c = 0; c < fbs[k]; c++) ((PetscReal *)a)[i * fbs[k] + c] = ck->field[k][row[i] * fbs[k] + c];
  }
  PetscCall(SVPHStatePack(svph, svph->X));
  PetscCall(SVPHStateInvalidate(svph));
  /* the scalars: the reaches first (the ideal H commit is in step with the ghost reach) */
  if (same) {
    svph->ghost_reach = ck->ghost_reach;
    if (svph->preach)
      for (PetscInt i = 0; i < nl; i++) svph->preach[i] = ck->reach[row[i]];
    PetscCall(SVPHStateReserve(svph));
    if (svph->wreach) /* the wall images of the next update are those the uninterrupted run builds (SVPHWallReachActive()) */
      for (PetscInt i = 0; i < nl; i++) svph->wreach[i] = ck->reach[row[i]] > 0.0 ? ck->reach[row[i]] : PETSC_MAX_REAL;
  }
  svph->M0 = ck->M0;
  svph->E0 = ck->E0;
  for (PetscInt d = 0; d < dim; d++) svph->P0[d] = ck->P0[d];
  {
    const PetscReal *rd = &ck->rankdata[(same ? rank : 0) * K];
    PetscReal        tot[SVPH_MAX_DIM + 3] = {0};
    if (!same) /* another rank count: rank 0 books the totals */
      for (PetscInt r = 0; r < ck->nranks; r++)
        for (PetscInt c = 0; c < K; c++) tot[c] += ck->rankdata[r * K + c];
    if (!same) rd = tot;
    if (same || rank == 0) {
      svph->Wb = rd[0];
      for (PetscInt d = 0; d < dim; d++) svph->Ib[d] = rd[1 + d];
      svph->hclamp   = (PetscInt)rd[1 + dim];
      svph->nreflect = (PetscInt)rd[2 + dim];
    } else {
      svph->Wb = 0.0;
      for (PetscInt d = 0; d < dim; d++) svph->Ib[d] = 0.0;
      svph->hclamp = svph->nreflect = 0;
    }
  }
  svph->steps         = ck->step;
  svph->retries       = ck->retries;
  svph->migrations    = ck->migrations;
  svph->migrated      = ck->migrated;
  svph->rebalances    = ck->rebalances;
  svph->imbalance_max = ck->imbalance_max;
  svph->dt_ref        = ck->dt_ref;
  svph->rates_valid   = (PetscBool)ck->rates_valid;
  svph->restart_step  = ck->step;
  svph->ghost_builds  = ck->ghost_builds;
  svph->ghost_reuses  = ck->ghost_reuses;
  if (same && ck->ghost_built > 0.0) PetscCall(GhostListRestore(svph, ck, row));
  /* the history: the rates of the next CFL vote, the method's history, the TS svph predictor rates */
  if (ck->stride) {
    PetscCall(PetscMalloc1(nl * ck->stride + 1, &hist));
    for (PetscInt i = 0; i < nl; i++) PetscCall(PetscArraycpy(&hist[i * ck->stride], &ck->hist[row[i] * ck->stride], ck->stride));
    PetscCall(SVPHHistoryUnpack(svph, ck->stride, hist, (PetscBool)ck->have_prev));
    PetscCall(PetscFree(hist));
  }
  PetscCall(PetscFree(row));
  PetscCall(TSSetTime(svph->ts, ck->time));
  PetscCall(TSSetStepNumber(svph->ts, ck->step));
  PetscCall(TSSetTimeStep(svph->ts, ck->dt));
  if (svph->problem->ops.runstate) PetscCall(svph->problem->ops.runstate(svph->problem, PETSC_FALSE, ck->runstate, strlen(ck->runstate) + 1));
  if (svph->vtu_prefix[0] && !strcmp(svph->vtu_prefix, ck->vtu_prefix) && ck->nvtu) { /* the series goes on in the same files */
    PetscCall(PetscFree2(svph->vtu_time, svph->vtu_step));
    PetscCall(PetscMalloc2(ck->nvtu + 16, &svph->vtu_time, ck->nvtu + 16, &svph->vtu_step));
    svph->vtu_alloc    = ck->nvtu + 16;
    svph->vtu_nwritten = ck->nvtu;
    for (PetscInt k = 0; k < ck->nvtu; k++) {
      svph->vtu_time[k] = ck->vtu_time[k];
      svph->vtu_step[k] = (PetscInt)ck->vtu_step[k];
    }
  }
  if (svph->hsave_restored) {
    /* 2D SVPH with voids: the state the step left behind is the end-of-step update, whose voids were placed
       with the tensors it started from (checkpointed with the history); redo that update here, so that the
       next rates are evaluated on the same cells as in the uninterrupted run (SVPHEvaluateRates() reuses it).
       A re-derivation, not a step: the counters stay the checkpoint's. */
    const PetscInt dd = dim * dim, nlr = svph->p->nlocal;
    const PetscInt keep[3] = {svph->hclamp, svph->ghost_builds, svph->ghost_reuses};
    for (PetscInt i = 0; i < nlr; i++) {
      PetscCall(PetscArraycpy(&svph->p->H[i * dd], &svph->hsave[i * dd], dd));
      svph->p->h[i] = svph->hsave[nlr * dd + i];
    }
    PetscCall(SVPHStateUpdate(svph, svph->X));
    svph->hclamp       = keep[0];
    svph->ghost_builds = keep[1];
    svph->ghost_reuses = keep[2];
  }
  PetscCall(PetscInfo(svph, "Restarted from %s: step %" PetscInt_FMT ", t = %g, written on %" PetscInt_FMT " ranks\n", ck->file, ck->step, (double)ck->time, ck->nranks));
  PetscCall(CheckpointFree(&svph->restart));
  PetscCall(PetscLogEventEnd(SVPH_Checkpoint, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHCheckpointReport - the report's checkpoint members: "restarted_from" (the file, or null),
   "restart_step" (or null) and "checkpoints" (the files this run wrote)

   Not Collective

   Level: developer
@*/
PetscErrorCode SVPHCheckpointReport(SVPH svph, char *buf, size_t len)
{
  char from[2 * PETSC_MAX_PATH_LEN + 4] = "null", step[32] = "null";

  PetscFunctionBeginUser;
  if (svph->restart_file[0]) {
    JSONString(svph->restart_file, from, sizeof(from));
    PetscCall(PetscSNPrintf(step, sizeof(step), "%" PetscInt_FMT, svph->restart_step));
  }
  PetscCall(PetscSNPrintf(buf, len, "\"restarted_from\": %s, \"restart_step\": %s, \"checkpoints\": [%s]", from, step, svph->ckpt_list ? svph->ckpt_list : ""));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHCheckpointDestroy(SVPH svph)
{
  PetscFunctionBeginUser;
  PetscCall(CheckpointFree(&svph->restart));
  PetscCall(PetscFree(svph->ckpt_list));
  PetscCall(PetscFree(svph->ckpt_options));
  PetscFunctionReturn(PETSC_SUCCESS);
}
