/* halo.c - the MPI halo and the initial partition (architecture.md 5).

   The halo is the second half of the one ghost mechanism: the generators another rank needs from this
   one (its particles within the ghost reach R of the other rank's particles, and their wall/periodic
   images within that reach) become ghosts there, behind its own boundary images. Their fields are
   refreshed through a PetscSF whose roots are the local particles (SVPHGhostsScatter()); the reactions
   a rank computes for them go back through the same star forest (SVPHGhostsReduce()). Each interaction
   with another rank's particle is computed once, on the rank of the smaller global id (the rule of the
   periodic images on one rank), so mass, momentum and energy are conserved on any number of ranks.

   The partition: particles are ordered by a Morton key over the domain box and split into contiguous
   key ranges of equal particle counts. */
#include <svph/private/svphimpl.h>

/* The domain data the image rule needs, read once per build */
typedef struct {
  PetscInt         dim;
  const PetscReal *lo, *hi;
  SVPHBoundaryType bc[SVPH_MAX_DIM][2];
} ImageRule;

static PetscErrorCode ImageRuleGet(SVPH svph, ImageRule *r)
{
  PetscFunctionBeginUser;
  r->dim = svph->dim;
  PetscCall(SVPHDomainGetBox(svph->domain, &r->lo, &r->hi));
  for (PetscInt d = 0; d < svph->dim; d++)
    for (PetscInt s = 0; s < 2; s++) PetscCall(SVPHDomainGetBoundary(svph->domain, d, s, &r->bc[d][s]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Per-axis image choices of a generator (the rule of SVPHGhostsBuild()): 0 none, 1 the mirror at the
   low wall, 2 at the high wall, 3 the translate +L (near the low side of a periodic axis), 4 the
   translate -L (near the high side). */
static PetscInt AxisChoices(const ImageRule *r, PetscInt d, PetscReal xd, PetscReal R, PetscInt c[])
{
  const PetscReal lo = r->lo[d], hi = r->hi[d];
  PetscInt        n  = 0;
  c[n++]             = 0;
  if (r->bc[d][0] == SVPH_BC_WALL && xd - lo < R && xd > lo) c[n++] = 1;
  if (r->bc[d][1] == SVPH_BC_WALL && hi - xd < R && xd < hi) c[n++] = 2;
  if (r->bc[d][0] == SVPH_BC_PERIODIC) {
    if (hi - xd < R) c[n++] = 4;
    if (xd - lo < R) c[n++] = 3;
  }
  return n;
}

/* the transform x'_d = s_d x_d + o_d of per-axis choices code = sum_d choice_d 5^d */
static void ChoiceTransform(const ImageRule *r, PetscInt code, PetscInt s[], PetscReal o[], PetscBool *translate)
{
  *translate = PETSC_TRUE;
  for (PetscInt d = 0; d < r->dim; d++, code /= 5) {
    const PetscInt  c = code % 5;
    const PetscReal L = r->hi[d] - r->lo[d];
    s[d]              = c == 1 || c == 2 ? -1 : 1;
    o[d]              = c == 1 ? 2.0 * r->lo[d] : c == 2 ? 2.0 * r->hi[d] : c == 3 ? L : c == 4 ? -L : 0.0;
    if (c == 1 || c == 2) *translate = PETSC_FALSE;
  }
}

/*@C
   SVPHHaloBuild - appends to the ghost list (after the boundary images) the generators of other ranks
   within the ghost reach of this rank's particles, and builds the star forest that refreshes them

   Collective

   Notes:
   Every rank publishes the bounding box of its particles; a particle (or one of its images) is sent to
   every rank whose box, widened by the ghost reach R, contains it. R (kappa max h plus two cell sizes,
   SVPHStateUpdate()) covers the kernel supports and the Voronoi neighbours, as the boundary images do.
   The ghosts from a rank follow that rank's order; the transform of each (identity, a mirror or a
   translate per axis) is applied on arrival. On one rank this does nothing.

   Level: developer
@*/
PetscErrorCode SVPHHaloBuild(SVPH svph)
{
  SVPHParticles   p    = svph->p;
  MPI_Comm        comm = PetscObjectComm((PetscObject)svph);
  const PetscInt  dim = svph->dim, nl = p->nlocal;
  const PetscReal R   = svph->ghost_reach;
  PetscMPIInt     size, rank, nto = 0, nfrom = 0, *toranks = NULL, *fromranks = NULL, tag;
  PetscReal      *box, lbox[2 * SVPH_MAX_DIM];
  PetscInt       *cnt, *start, *send, nsend = 0, *fromcnt = NULL, *tocnt = NULL, nrecv = 0, *recv;
  PetscSFNode    *iremote;
  MPI_Request    *req;
  ImageRule       rule;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(SVPHHaloDestroy(p));
  if (size == 1) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(ImageRuleGet(svph, &rule));
  PetscCall(PetscLogEventBegin(SVPH_Halo, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  /* every rank's box as (min_d, -max_d): an empty rank's (+inf, +inf) contains nothing */
  for (PetscInt d = 0; d < dim; d++) {
    lbox[d]       = PETSC_MAX_REAL;
    lbox[dim + d] = PETSC_MAX_REAL;
  }
  for (PetscInt i = 0; i < nl; i++)
    for (PetscInt d = 0; d < dim; d++) {
      lbox[d]       = PetscMin(lbox[d], p->x[i * dim + d]);
      lbox[dim + d] = PetscMin(lbox[dim + d], -p->x[i * dim + d]);
    }
  PetscCall(PetscMalloc3(2 * dim * size, &box, size, &cnt, size + 1, &start));
  PetscCallMPI(MPI_Allgather(lbox, (PetscMPIInt)(2 * dim), MPIU_REAL, box, (PetscMPIInt)(2 * dim), MPIU_REAL, comm));
  /* the sends: (destination, local index, transform code), counted first, then filled per destination */
  for (PetscInt pass = 0; pass < 2; pass++) {
    PetscCall(PetscArrayzero(cnt, size));
    for (PetscInt i = 0; i < nl; i++) {
      const PetscReal *xi = &p->x[i * dim];
      PetscInt         ch[SVPH_MAX_DIM][5], nch[SVPH_MAX_DIM], ncomb = 1;
      for (PetscInt d = 0; d < dim; d++) {
        nch[d] = AxisChoices(&rule, d, xi[d], R, ch[d]);
        ncomb *= nch[d];
      }
      for (PetscInt c = 0; c < ncomb; c++) {
        PetscInt  code = 0, pw = 1, rest = c, s[SVPH_MAX_DIM];
        PetscReal y[SVPH_MAX_DIM], o[SVPH_MAX_DIM];
        PetscBool tr;
        for (PetscInt d = 0; d < dim; d++, pw *= 5) {
          code += ch[d][rest % nch[d]] * pw;
          rest /= nch[d];
        }
        ChoiceTransform(&rule, code, s, o, &tr);
        for (PetscInt d = 0; d < dim; d++) y[d] = s[d] * xi[d] + o[d];
        for (PetscMPIInt q = 0; q < size; q++) {
          const PetscReal *bq = &box[2 * dim * q];
          PetscBool        in = (PetscBool)(q != rank);
          for (PetscInt d = 0; d < dim && in; d++) in = (PetscBool)(y[d] >= bq[d] - R && -y[d] >= bq[dim + d] - R);
          if (!in) continue;
          if (pass == 1) {
            const PetscInt at = start[q] + cnt[q];
            send[2 * at]      = i;
            send[2 * at + 1]  = code;
          }
          cnt[q]++;
        }
      }
    }
    if (pass == 0) {
      start[0] = 0;
      for (PetscMPIInt q = 0; q < size; q++) start[q + 1] = start[q] + cnt[q];
      nsend = start[size];
      PetscCall(PetscMalloc1(2 * nsend + 1, &send));
    }
  }
  /* who sends to whom, and how many */
  for (PetscMPIInt q = 0; q < size; q++) nto += cnt[q] > 0;
  PetscCall(PetscMalloc2(nto, &toranks, nto, &tocnt));
  nto = 0;
  for (PetscMPIInt q = 0; q < size; q++)
    if (cnt[q]) {
      toranks[nto] = q;
      tocnt[nto++] = cnt[q];
    }
  PetscCall(PetscCommBuildTwoSided(comm, 1, MPIU_INT, nto, toranks, tocnt, &nfrom, &fromranks, &fromcnt));
  /* the ghosts from each rank, in rank order */
  {
    PetscInt *perm, *off;
    PetscCall(PetscMalloc2(nfrom, &perm, nfrom + 1, &off));
    for (PetscMPIInt k = 0; k < nfrom; k++) perm[k] = k;
    {
      PetscInt *keys;
      PetscCall(PetscMalloc1(nfrom, &keys));
      for (PetscMPIInt k = 0; k < nfrom; k++) keys[k] = fromranks[k];
      PetscCall(PetscSortIntWithArray(nfrom, keys, perm));
      PetscCall(PetscFree(keys));
    }
    off[0] = 0;
    for (PetscMPIInt k = 0; k < nfrom; k++) off[k + 1] = off[k] + fromcnt[perm[k]];
    nrecv = off[nfrom];
    PetscCall(PetscMalloc2(2 * nrecv + 1, &recv, nfrom + nto, &req));
    PetscCall(PetscCommGetNewTag(comm, &tag));
    for (PetscMPIInt k = 0; k < nfrom; k++) PetscCallMPI(MPI_Irecv(&recv[2 * off[k]], (PetscMPIInt)(2 * fromcnt[perm[k]]), MPIU_INT, fromranks[perm[k]], tag, comm, &req[k]));
    for (PetscMPIInt k = 0; k < nto; k++) PetscCallMPI(MPI_Isend(&send[2 * start[toranks[k]]], (PetscMPIInt)(2 * tocnt[k]), MPIU_INT, toranks[k], tag, comm, &req[nfrom + k]));
    PetscCallMPI(MPI_Waitall((PetscMPIInt)(nfrom + nto), req, MPI_STATUSES_IGNORE));
    /* metadata of the new ghosts [nghost, nghost + nrecv) and their roots */
    PetscCall(SVPHGhostsReserve(p, p->nghost + nrecv, p->nghost));
    PetscCall(PetscMalloc1(nrecv, &iremote));
    for (PetscMPIInt k = 0; k < nfrom; k++)
      for (PetscInt e = off[k]; e < off[k + 1]; e++) {
        const PetscInt g = p->nghost + e;
        PetscBool      tr;
        ChoiceTransform(&rule, recv[2 * e + 1], &p->sgn[g * dim], &p->off[g * dim], &tr);
        p->src[g]         = -1;
        p->periodic[g]    = tr;
        p->remote[g]      = PETSC_TRUE;
        iremote[e].rank   = fromranks[perm[k]];
        iremote[e].index  = recv[2 * e];
      }
    PetscCall(PetscFree2(perm, off));
  }
  p->nghost += nrecv;
  PetscCall(PetscSFCreate(comm, &p->halo));
  PetscCall(PetscSFSetGraph(p->halo, nl, nrecv, NULL, PETSC_OWN_POINTER, iremote, PETSC_OWN_POINTER));
  PetscCall(PetscSFSetUp(p->halo));
  PetscCall(PetscFree2(recv, req));
  PetscCall(PetscFree(fromranks));
  PetscCall(PetscFree(fromcnt));
  PetscCall(PetscFree2(toranks, tocnt));
  PetscCall(PetscFree(send));
  PetscCall(PetscFree3(box, cnt, start));
  PetscCall(PetscLogEventEnd(SVPH_Halo, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHHaloDestroy - drops the halo star forest (the ghost list is rebuilt with each state update)

   Level: developer
@*/
PetscErrorCode SVPHHaloDestroy(SVPHParticles p)
{
  PetscFunctionBeginUser;
  PetscCall(PetscSFDestroy(&p->halo));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Morton key of x in the box [lo, hi]: 2^(62/dim) cells per axis, bits interleaved */
static uint64_t MortonKey(PetscInt dim, const PetscReal x[], const PetscReal lo[], const PetscReal hi[])
{
  const PetscInt bits = 62 / dim;
  uint64_t       c[SVPH_MAX_DIM], key = 0;
  for (PetscInt d = 0; d < dim; d++) {
    const PetscReal L = hi[d] - lo[d];
    PetscReal       f = L > 0 ? (x[d] - lo[d]) / L : 0.0;
    f                 = PetscMin(PetscMax(f, 0.0), 1.0 - PETSC_MACHINE_EPSILON);
    c[d]              = (uint64_t)(f * (PetscReal)((uint64_t)1 << bits));
  }
  for (PetscInt b = bits - 1; b >= 0; b--)
    for (PetscInt d = 0; d < dim; d++) key = (key << 1) | ((c[d] >> b) & 1);
  return key;
}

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

/*@C
   SVPHPartitionInitial - keeps this rank's share of the particles a problem created on every rank:
   the particles are ordered by their Morton key over the tessellation box (ties by id) and cut into
   size contiguous ranges of equal counts (to one particle); rank r keeps range r, in key order

   Options Database Key:
.  -svph_partition <morton> - morton, or random: the key is a fixed scramble of the id, so every rank
   holds particles from everywhere (a test of every halo path; the answer must not change)

   Collective

   Notes:
   Every rank holds the same particles here (the problems fill the whole scene), so the cut needs no
   communication; a check on the global count catches a problem that did not. On one rank nothing is
   done (the order of the particles is the problem's).

   Level: developer
@*/
PetscErrorCode SVPHPartitionInitial(SVPH svph)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)svph);
  SVPHParticles  p    = svph->p;
  const PetscInt dim  = svph->dim;
  PetscMPIInt    size, rank;
  PetscInt       n, first, nkeep, nmin, nmax;
  KeyItem       *items;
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
    items[i].key = svph->partition == SVPH_PARTITION_RANDOM ? ScrambleId(p->id[i]) : MortonKey(dim, &p->x[i * dim], blo, bhi);
    items[i].id  = p->id[i];
    items[i].i   = i;
  }
  qsort(items, (size_t)n, sizeof(KeyItem), KeyCompare);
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
