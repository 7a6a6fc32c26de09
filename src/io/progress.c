/* progress.c - the one-line progress display of a long run (-svph_progress) */
#include <unistd.h>
#include <svph/private/svphimpl.h>

static PetscBool progress_pending = PETSC_FALSE; /* a line was drawn and not ended yet */

/* seconds as h:mm:ss, m:ss or s */
static void FormatSeconds(double s, char buf[], size_t len)
{
  if (!(s >= 0.0) || s > 1e8) {
    PetscSNPrintf(buf, len, "?");
    return;
  }
  {
    const long t = (long)(s + 0.5), h = t / 3600, m = (t / 60) % 60, r = t % 60;
    if (h) PetscSNPrintf(buf, len, "%ld:%02ld:%02ld", h, m, r);
    else if (m) PetscSNPrintf(buf, len, "%ld:%02ld", m, r);
    else PetscSNPrintf(buf, len, "%lds", r);
  }
}

/*@C
   SVPHProgress - draws (rank 0, stderr) the line t / t_final, step, dt, particle-steps/s and the
   time left, at most twice a second; ended by SVPHProgressEnd()

   Not Collective (it reads only rank 0's own numbers: no reduction, nothing a benchmark can see)

   Input Parameters:
+  svph - the solver
-  stage - 0 at the start of the solve, 1 after a step, 2 at the end

   Options Database Key:
.  -svph_progress <bool> - on by default when stderr is a terminal (off when it is redirected, as in CI)

   Level: developer
@*/
PetscErrorCode SVPHProgress(SVPH svph, PetscInt stage)
{
  PetscMPIInt    rank;
  PetscLogDouble now;
  PetscReal      t, tmax, dt;

  PetscFunctionBeginUser;
  if (!svph->progress) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)svph), &rank));
  if (rank) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscTime(&now));
  PetscCall(TSGetTime(svph->ts, &t));
  if (stage == 0) {
    svph->progress_wall0 = now;
    svph->progress_last  = now;
    svph->progress_t0    = t;
    svph->progress_step0 = svph->steps;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (stage == 1 && now - svph->progress_last < 0.5) PetscFunctionReturn(PETSC_SUCCESS);
  svph->progress_last = now;
  PetscCall(TSGetMaxTime(svph->ts, &tmax));
  if (svph->started) tmax = svph->t_end; /* the run's end, not the end of a chunk (SVPHSolveTo()) */
  PetscCall(TSGetTimeStep(svph->ts, &dt));
  {
    const double el = now - svph->progress_wall0, done = t - svph->progress_t0, left = tmax - t;
    const double rate = el > 0.0 ? (double)svph->n_global * (double)(svph->steps - svph->progress_step0) / el : 0.0;
    char         eta[32], tot[32];
    FormatSeconds(done > 0.0 ? el * left / done : -1.0, eta, sizeof(eta));
    FormatSeconds(el, tot, sizeof(tot));
    fprintf(stderr, "\r  t %-11.5g / %-9.4g step %-8" PetscInt_FMT " dt %-10.3g %9.3g particle-steps/s   %s %-9s", (double)t, (double)tmax, svph->steps, (double)dt, rate, stage == 2 ? "in" : "left", stage == 2 ? tot : eta);
    if (stage == 2) fprintf(stderr, "\n");
    fflush(stderr);
    progress_pending = (PetscBool)(stage != 2);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHProgressInterrupt - ends a progress line that is still open (before an error message)

   Not Collective

   Level: developer
@*/
void SVPHProgressInterrupt(void)
{
  if (progress_pending) {
    fprintf(stderr, "\n");
    fflush(stderr);
    progress_pending = PETSC_FALSE;
  }
}

/* the default of -svph_progress: stderr is a terminal (on rank 0) */
PetscBool SVPHProgressDefault(void)
{
  return (PetscBool)isatty(fileno(stderr));
}
