/* halo.c - the MPI halo and the initial partition (architecture.md 5).

   The halo is the second half of the one ghost mechanism: the generators another rank needs from this
   one (its particles within the ghost reach R of the other rank's particles, and their wall/periodic
   images within that reach) become ghosts there, behind its own boundary images. Their fields are
   refreshed through a PetscSF whose roots are the local particles (SVPHGhostsScatter()); the reactions
   a rank computes for them go back through the same star forest (SVPHGhostsReduce()). Each interaction
   with another rank's particle is computed once, on the rank of the smaller global id (the rule of the
   periodic images on one rank), so mass, momentum and energy are conserved on any number of ranks.

   The partition and the migration of particles between ranks are in partition.c. */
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
