/* stall.c - the stall guard: a run whose time step collapses, or whose rate of progress would take
   it past a bound of steps, stops with an error that names the particle limiting the step (id, rank,
   position), the time-step candidate that limits it (method.md 7.1), and the particle's state,
   instead of creeping on as an apparent hang. */
#include <svph/private/smoothingimpl.h>

const char *const SVPHDtCandidateNames[] = {"sound speed", "viscosity", "divergence", "acceleration", "face signal"};

#define SVPH_STALL_WINDOW 128 /* steps over which the rate of progress is measured (svph->stall_t) */

/* The particle of the last CFL vote: keep its state as it was at the vote */
static void LimiterSnapshot(SVPH svph)
{
  SVPHParticles  p   = svph->p;
  SVPHDtLimiter *lim = &svph->dtlim;
  const PetscInt dim = svph->dim, i = lim->i;

  if (i < 0 || i >= p->nlocal) {
    lim->i = -1;
    return;
  }
  lim->id = p->id[i];
  for (PetscInt d = 0; d < SVPH_MAX_DIM; d++) lim->x[d] = lim->v[d] = 0.0;
  for (PetscInt d = 0; d < dim; d++) {
    lim->x[d] = p->x[i * dim + d];
    lim->v[d] = p->v[i * dim + d];
  }
  lim->rho = p->rho[i];
  lim->P   = p->P[i];
  lim->eps = p->eps[i];
  lim->cs  = p->cs[i];
  lim->h   = p->h[i];
  lim->V   = p->vol[i];
}

static PetscErrorCode Vec3String(PetscInt dim, const PetscReal x[], char buf[], size_t len)
{
  PetscFunctionBeginUser;
  if (dim == 1) PetscCall(PetscSNPrintf(buf, len, "%.6g", (double)x[0]));
  else if (dim == 2) PetscCall(PetscSNPrintf(buf, len, "(%.6g, %.6g)", (double)x[0], (double)x[1]));
  else PetscCall(PetscSNPrintf(buf, len, "(%.6g, %.6g, %.6g)", (double)x[0], (double)x[1], (double)x[2]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDtLengthDescribe - the time-step length scale of the run's method as a short string: for svph the
   -svph_dt_length type and its formula ("face: 2 min_f d_f"), for sph "h", for asph the smallest
   principal smoothing scale (docs/timestep.md)

   Not Collective

   Level: developer
@*/
PetscErrorCode SVPHDtLengthDescribe(SVPH svph, char buf[], size_t len)
{
  PetscBool svphm, asph;

  PetscFunctionBeginUser;
  PetscCall(PetscStrcmp(svph->method->type, SVPHMETHODSVPH, &svphm));
  PetscCall(PetscStrcmp(svph->method->type, SVPHMETHODASPH, &asph));
  if (svphm) PetscCall(PetscSNPrintf(buf, len, "%s: %s", SVPHDtLengths[svph->dt_length], SVPHDtLengthFormulas[svph->dt_length]));
  else if (asph && svph->dim > 1) PetscCall(PetscSNPrintf(buf, len, "h: 1/lambda_max(H)"));
  else PetscCall(PetscSNPrintf(buf, len, "h: the smoothing scale"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDomainMessage - the last domain error (the particle and why its state was rejected) of the
   lowest rank that has one, prefixed by that rank, the same string on every rank; empty if none

   Collective

   Output Parameters:
+  buf - the message
-  id - (optional) the particle it names, the same on every rank; -1 if none

   Level: developer
@*/
PetscErrorCode SVPHDomainMessage(SVPH svph, char buf[], size_t len, PetscInt *id)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)svph);
  PetscMPIInt rank, size, who, mine;
  char        msg[sizeof(svph->domain_msg)];
  PetscInt    pid = svph->domain_id;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  mine = svph->domain_msg[0] ? rank : size;
  PetscCallMPI(MPIU_Allreduce(&mine, &who, 1, MPI_INT, MPI_MIN, comm));
  buf[0] = 0;
  if (id) *id = -1;
  if (who == size) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscStrncpy(msg, svph->domain_msg, sizeof(msg)));
  PetscCallMPI(MPI_Bcast(msg, (PetscMPIInt)sizeof(msg), MPI_CHAR, who, comm));
  PetscCallMPI(MPI_Bcast(&pid, 1, MPIU_INT, who, comm));
  if (id) *id = pid;
  PetscCall(PetscSNPrintf(buf, len, "rank %d: %s", who, msg));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The limiting particle of the whole run (MINLOC of its candidate over the ranks), described by the
   rank that holds it; the same string on every rank */
static PetscErrorCode LimiterMessage(SVPH svph, char buf[], size_t len, PetscInt *id)
{
  MPI_Comm             comm = PetscObjectComm((PetscObject)svph);
  const SVPHDtLimiter *lim  = &svph->dtlim;
  const PetscInt       dim  = svph->dim;
  PetscMPIInt          rank;
  struct {
    double      v;
    PetscMPIInt r;
  } in, out;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  in.v = lim->i >= 0 ? (double)lim->cand[lim->which] : PETSC_MAX_REAL;
  in.r = rank;
  PetscCallMPI(MPIU_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MINLOC, comm));
  buf[0] = 0;
  if (rank == out.r) {
    if (lim->i < 0) PetscCall(PetscSNPrintf(buf, len, "no particle voted (no CFL vote yet)"));
    else {
      char        x[96], v[96], sig[96] = "", scale[160];
      const char *method = svph->method->type;
      PetscCall(Vec3String(dim, lim->x, x, sizeof(x)));
      PetscCall(Vec3String(dim, lim->v, v, sizeof(v)));
      if (lim->cand[SVPH_DT_SIGNAL] < PETSC_MAX_REAL) PetscCall(PetscSNPrintf(sig, sizeof(sig), ", face signal min_f 2 r_ab/v_sig = %g", (double)lim->cand[SVPH_DT_SIGNAL]));
      PetscCall(SVPHDtLengthDescribe(svph, scale, sizeof(scale)));
      PetscCall(PetscSNPrintf(buf, len,
                              "the step is limited by particle %" PetscInt_FMT " (rank %d) at x = %s: its %s candidate %g (x cfl %g); its candidates: sound speed l/c = %g, viscosity l/sqrt(q_max/rho) = %g, divergence 1/|div v| = %g, acceleration sqrt(l/|a|) = %g%s, with cell size l = %g (%s %s), c = %g, q_max = %g, div v = %g, |a| = %g; its state: rho = %g, P = %g, eps = %g, v = %s, h = %g, V = %g",
                              lim->id, rank, x, SVPHDtCandidateNames[lim->which], (double)lim->cand[lim->which], (double)svph->cfl, (double)lim->cand[SVPH_DT_SOUND], (double)lim->cand[SVPH_DT_VISCOSITY], (double)lim->cand[SVPH_DT_DIVERGENCE], (double)lim->cand[SVPH_DT_ACCELERATION], sig, (double)lim->l, method, scale, (double)lim->cs, (double)lim->qmax, (double)lim->divv, (double)lim->anorm, (double)lim->rho, (double)lim->P, (double)lim->eps, v, (double)lim->h, (double)lim->V));
    }
  }
  PetscCallMPI(MPI_Bcast(buf, (PetscMPIInt)len, MPI_CHAR, out.r, comm));
  *id = lim->i >= 0 ? lim->id : -1;
  PetscCallMPI(MPI_Bcast(id, 1, MPIU_INT, out.r, comm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHStallCheck - the stall guard: stops a run whose step dt at time t fell more than
   -svph_dt_stall_factor (1e4) below the run's first step, or whose rate of progress over the last 128
   steps projects more than -svph_stall_steps (1e7) steps to the final time

   Collective

   Input Parameters:
+  svph - the solver
.  vote - PETSC_TRUE for the CFL vote of a new step (before it is taken: the limiting particle's state
          is kept and the progress is measured), PETSC_FALSE for the step a TS accepted
.  t - the time at the start of the step
.  dt - the step (the vote after the growth limit and the final-time cut; or the accepted step)
-  retries - the step's domain-error retries (each halved dt), 0 for the vote

   Notes:
   The error names the particle with the smallest time-step candidate (id, rank, position), that
   candidate (sound speed, viscosity, divergence, acceleration or face signal, method.md 7.1 and
   docs/timestep.md), the other candidates, the cell size and its length scale (SVPHDtLengthDescribe()),
   the particle's state (rho, P, eps, v, h, V), and the step's domain retries with
   the last domain error. Every rank raises the same error. The last step, cut to end on the final
   time, is no collapse. A factor or step bound of 0 switches that test off.

   Level: developer

.seealso: `SVPHCheckTimeStep()`
@*/
PetscErrorCode SVPHStallCheck(SVPH svph, PetscBool vote, PetscReal t, PetscReal dt, PetscInt retries)
{
  PetscReal tmax, projected = 0.0, rate = 0.0;
  PetscBool last, collapse, slow = PETSC_FALSE;
  char      why[512], who[2048], dom[1024];
  PetscInt  k = svph->steps % SVPH_STALL_WINDOW;

  PetscFunctionBeginUser;
  PetscCall(TSGetMaxTime(svph->ts, &tmax));
  last = (PetscBool)(t + dt >= tmax - 1e-12 * PetscAbsReal(tmax));
  if (vote) {
    LimiterSnapshot(svph);
    if (svph->dt_ref == 0.0) svph->dt_ref = dt;
    if (svph->stall_steps > 0.0 && svph->steps >= SVPH_STALL_WINDOW && t > svph->stall_t[k]) {
      rate      = (t - svph->stall_t[k]) / SVPH_STALL_WINDOW; /* mean step of the last 128 */
      projected = ((svph->started ? svph->t_end : tmax) - t) / rate; /* to the run's end, not a chunk's (SVPHSolveTo()) */
      slow      = (PetscBool)(svph->steps + projected > svph->stall_steps);
    }
    svph->stall_t[k] = t;
  }
  collapse = (PetscBool)(!last && svph->dt_stall_factor > 0.0 && svph->dt_ref > 0.0 && dt * svph->dt_stall_factor < svph->dt_ref);
  if (!collapse && !slow) PetscFunctionReturn(PETSC_SUCCESS); /* the same on every rank: dt, t and the steps are */
  if (collapse)
    PetscCall(PetscSNPrintf(why, sizeof(why), "the time step fell to %g at step %" PetscInt_FMT ", t = %g, %g times below the run's first step %g (-svph_dt_stall_factor %g)", (double)dt, svph->steps, (double)t, (double)(svph->dt_ref / dt), (double)svph->dt_ref, (double)svph->dt_stall_factor));
  else
    PetscCall(PetscSNPrintf(why, sizeof(why), "the run crawls at step %" PetscInt_FMT ", t = %g: the last %d steps averaged dt = %g, which needs %g more steps to the final time %g (-svph_stall_steps %g)", svph->steps, (double)t, SVPH_STALL_WINDOW, (double)rate, (double)projected, (double)tmax, (double)svph->stall_steps));
  PetscCall(LimiterMessage(svph, who, sizeof(who), &svph->fail_id)); /* DivergedError's particle (the Python layer) */
  PetscCall(SVPHDomainMessage(svph, dom, sizeof(dom), NULL));
  SETERRQ(PetscObjectComm((PetscObject)svph), PETSC_ERR_NOT_CONVERGED, "SVPH stall guard: %s; %s; domain retries: %" PetscInt_FMT " in this step (each halves dt), %" PetscInt_FMT " in the run%s%s", why, who, retries, svph->retries, dom[0] ? "; last domain error: " : "", dom);
}
