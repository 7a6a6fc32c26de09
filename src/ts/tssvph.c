/* tssvph.c - the compatible predictor-corrector of method.md 7.5, registered as the TS type "svph":
   a midpoint RK2 whose predictor reuses the previous step's mid-step rates ("cheap" RK2, 7.2),
   followed by the compatible energy update on the mid-step faces (5.4, 7.3). */
#include <svph/private/svphimpl.h>
#include <petsc/private/tsimpl.h>

typedef enum { TSSVPH_PREDICTOR_DEFAULT, TSSVPH_PREDICTOR_CHEAP, TSSVPH_PREDICTOR_MIDPOINT } TSSVPHPredictor;
static const char *const TSSVPHPredictors[] = {"default", "cheap", "midpoint", "TSSVPHPredictor", "TSSVPH_PREDICTOR_", NULL};

typedef struct {
  Vec             Xn, Xs, Dprev, Dstar;
  PetscBool       have_prev;
  PetscInt        retries;
  PetscInt        max_rejections; /* -ts_svph_max_rejections: rejected attempts of one step before the run stops */
  TSSVPHPredictor predictor;
  PetscBool       positive;       /* -ts_svph_positive_predictor: the predictor's u through the exponential tail */
} TS_SVPH;

/* The predictor's specific energy u* = u^n (1 + x), x = (dt/2) udot / u^n, where it would keep more than half of
   u^n; below, the exponential tail u* = u^n (1 + x0) exp((x - x0) / (1 + x0)) with x0 = -1/2, which has the same
   value and slope at x0 and stays positive (docs/stiff.md 3.10). The predictor only feeds the mid-step rates;
   the end-of-step u is the compatible update's. Returns the number of particles on the tail. */
static PetscInt PositivePredictor(PetscInt n, PetscInt bs, PetscInt iu, PetscReal hdt, const PetscScalar Xn[], const PetscScalar D[], PetscScalar Xs[])
{
  const PetscReal x0 = -0.5;
  PetscInt        m  = 0;
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal un = PetscRealPart(Xn[i * bs + iu]), du = hdt * PetscRealPart(D[i * bs + iu]);
    if (un > 0.0 && du < x0 * un) {
      Xs[i * bs + iu] = un * (1.0 + x0) * PetscExpReal((du / un - x0) / (1.0 + x0));
      m++;
    }
  }
  return m;
}

static PetscErrorCode TSStep_SVPH(TS ts)
{
  TS_SVPH  *s = (TS_SVPH *)ts->data;
  SVPH      svph;
  Vec       X = ts->vec_sol;
  PetscReal t = ts->ptime, dt = ts->time_step;
  PetscBool accept = PETSC_FALSE;
  PetscInt  attempt, nretry = 0;

  PetscFunctionBeginUser;
  PetscCall(TSGetApplicationContext(ts, &svph));
  PetscCheck(svph && ((PetscObject)svph)->classid == SVPH_CLASSID, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_WRONGSTATE, "TS type svph needs an SVPH solver as its application context");
  if (s->predictor == TSSVPH_PREDICTOR_DEFAULT) s->predictor = svph->method->cheap_predictor ? TSSVPH_PREDICTOR_CHEAP : TSSVPH_PREDICTOR_MIDPOINT;
  if (!s->have_prev || s->predictor == TSSVPH_PREDICTOR_MIDPOINT) { /* rates at t^n: first step, or the midpoint predictor */
    PetscCall(TSComputeRHSFunction(ts, t, X, s->Dprev));
    s->have_prev = PETSC_TRUE;
  }
  PetscCall(VecCopy(X, s->Xn));
  for (attempt = 0; attempt < s->max_rejections; attempt++) {
    /* predictor: X* = X^n + dt/2 D^prev, tessellated and evaluated at t + dt/2 */
    PetscCall(VecWAXPY(s->Xs, 0.5 * dt, s->Dprev, s->Xn));
    if (s->positive) {
      const PetscScalar *xn, *d;
      PetscScalar       *xs;
      PetscCall(VecGetArrayRead(s->Xn, &xn));
      PetscCall(VecGetArrayRead(s->Dprev, &d));
      PetscCall(VecGetArray(s->Xs, &xs));
      svph->npospred += PositivePredictor(svph->p->nlocal, 2 * svph->dim + 2, 2 * svph->dim, 0.5 * dt, xn, d, xs);
      PetscCall(VecRestoreArray(s->Xs, &xs));
      PetscCall(VecRestoreArrayRead(s->Dprev, &d));
      PetscCall(VecRestoreArrayRead(s->Xn, &xn));
    }
    PetscCall(TSFunctionDomainError(ts, t + 0.5 * dt, s->Xs, &accept));
    if (!accept) { /* e.g. a particle beyond a wall: its tessellation would fail */
      PetscCall(PetscInfo(ts, "Step %" PetscInt_FMT ": predictor domain error with dt = %g, retrying with dt/2\n", ts->steps, (double)dt));
      dt *= 0.5;
      s->retries++;
      svph->retries++;
      nretry++;
      continue;
    }
    PetscCall(TSPreStage(ts, t + 0.5 * dt));
    PetscCall(TSComputeRHSFunction(ts, t + 0.5 * dt, s->Xs, s->Dstar));
    PetscCall(TSPostStage(ts, t + 0.5 * dt, 0, &s->Xs));
    /* corrector from X^n with the mid-step rates; u by the compatible update on the mid-step faces */
    PetscCall(VecWAXPY(X, dt, s->Dstar, s->Xn));
    if (svph->compatible) {
      const PetscScalar *xn;
      PetscScalar       *x;
      PetscCall(VecGetArrayRead(s->Xn, &xn));
      PetscCall(VecGetArray(X, &x));
      PetscCall(SVPHCompatibleEnergy(svph, dt, xn, x));
      PetscCall(VecRestoreArray(X, &x));
      PetscCall(VecRestoreArrayRead(s->Xn, &xn));
    }
    PetscCall(TSFunctionDomainError(ts, t + dt, X, &accept));
    if (accept) break;
    PetscCall(PetscInfo(ts, "Step %" PetscInt_FMT ": domain error with dt = %g, retrying with dt/2\n", ts->steps, (double)dt));
    dt *= 0.5;
    s->retries++;
    svph->retries++;
    nretry++;
  }
  if (!accept) { /* a Zeno-like loop of halvings: stop, naming the particle (and its rank) whose state was rejected */
    char msg[1024];
    PetscCall(VecCopy(s->Xn, X));
    ts->reason = TS_DIVERGED_STEP_REJECTED;
    PetscCall(SVPHDomainMessage(svph, msg, sizeof(msg), &svph->fail_id));
    SETERRQ(PetscObjectComm((PetscObject)ts), PETSC_ERR_NOT_CONVERGED, "TS svph: step %" PetscInt_FMT " at t = %g rejected %" PetscInt_FMT " times (-ts_svph_max_rejections), dt halved each time down to %g: %s", ts->steps, (double)t, s->max_rejections, (double)(2.0 * dt), msg);
  }
  PetscCall(SVPHCheckTimeStep(svph, t, dt));
  if (nretry) PetscCall(SVPHStallCheck(svph, PETSC_FALSE, t, dt, nretry)); /* the retries may have collapsed the step */
  if (svph->compatible) { /* book the accepted attempt's boundary work and impulse (a rejected one's are dropped) */
    svph->Wb += svph->Wb_try;
    svph->ncap += svph->ncap_try;
    for (PetscInt d = 0; d < svph->dim; d++) svph->Ib[d] += svph->Ib_try[d];
  }
  PetscCall(VecCopy(s->Dstar, s->Dprev));
  ts->time_step = dt;
  ts->ptime += dt;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode TSSVPHGetPreviousRates_SVPH(TS ts, Vec *D, PetscBool *have)
{
  TS_SVPH *s = (TS_SVPH *)ts->data;

  PetscFunctionBeginUser;
  *D    = s->Dprev;
  *have = s->have_prev;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode TSSVPHSetPreviousRatesValid_SVPH(TS ts, PetscBool have)
{
  TS_SVPH *s = (TS_SVPH *)ts->data;

  PetscFunctionBeginUser;
  PetscCheck(!have || s->Dprev, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_WRONGSTATE, "TS svph: set up the TS before marking its previous rates valid");
  s->have_prev = have;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   TSSVPHGetPreviousRates - the previous step's mid-step rates D^prev that the cheap predictor of TS svph
   reuses (method.md 7.2), laid out like the solution, and whether they are set; NULL and PETSC_FALSE for
   any other TS type. SVPHMigrate() carries them with the particles; after TSSetUp() on the new
   layout, the values are written into the new vector and TSSVPHSetPreviousRatesValid() marks them set.

   Not Collective

   Level: developer
@*/
PetscErrorCode TSSVPHGetPreviousRates(TS ts, Vec *D, PetscBool *have)
{
  PetscErrorCode (*f)(TS, Vec *, PetscBool *);

  PetscFunctionBeginUser;
  *D    = NULL;
  *have = PETSC_FALSE;
  PetscCall(PetscObjectQueryFunction((PetscObject)ts, "TSSVPHGetPreviousRates_C", &f));
  if (f) PetscCall((*f)(ts, D, have));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   TSSVPHSetPreviousRatesValid - marks the previous rates of TS svph as set (or not); no-op for another TS type

   Level: developer
@*/
PetscErrorCode TSSVPHSetPreviousRatesValid(TS ts, PetscBool have)
{
  PetscFunctionBeginUser;
  PetscTryMethod(ts, "TSSVPHSetPreviousRatesValid_C", (TS, PetscBool), (ts, have));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode TSSetUp_SVPH(TS ts)
{
  TS_SVPH *s = (TS_SVPH *)ts->data;

  PetscFunctionBeginUser;
  PetscCall(VecDestroy(&s->Xn));
  PetscCall(VecDestroy(&s->Xs));
  PetscCall(VecDestroy(&s->Dprev));
  PetscCall(VecDestroy(&s->Dstar));
  PetscCall(VecDuplicate(ts->vec_sol, &s->Xn));
  PetscCall(VecDuplicate(ts->vec_sol, &s->Xs));
  PetscCall(VecDuplicate(ts->vec_sol, &s->Dprev));
  PetscCall(VecDuplicate(ts->vec_sol, &s->Dstar));
  s->have_prev = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode TSReset_SVPH(TS ts)
{
  TS_SVPH *s = (TS_SVPH *)ts->data;

  PetscFunctionBeginUser;
  PetscCall(VecDestroy(&s->Xn));
  PetscCall(VecDestroy(&s->Xs));
  PetscCall(VecDestroy(&s->Dprev));
  PetscCall(VecDestroy(&s->Dstar));
  s->have_prev = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode TSDestroy_SVPH(TS ts)
{
  PetscFunctionBeginUser;
  PetscCall(TSReset_SVPH(ts));
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "TSSVPHGetPreviousRates_C", NULL));
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "TSSVPHSetPreviousRatesValid_C", NULL));
  PetscCall(PetscFree(ts->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode TSSetFromOptions_SVPH(TS ts, PetscOptionItems *PetscOptionsObject)
{
  TS_SVPH *s = (TS_SVPH *)ts->data;

  PetscFunctionBeginUser;
  PetscOptionsHeadBegin(PetscOptionsObject, "SVPH compatible predictor-corrector");
  PetscCall(PetscOptionsEnum("-ts_svph_predictor", "Predictor rates: cheap (previous mid-step, Spheral) or midpoint (fresh rates at t^n); default: the method's choice", "TSSVPH", TSSVPHPredictors, (PetscEnum)s->predictor, (PetscEnum *)&s->predictor, NULL));
  PetscCall(PetscOptionsInt("-ts_svph_max_rejections", "Rejected attempts (domain errors, each halving dt) of one step before the run stops with an error", "TSSVPH", s->max_rejections, &s->max_rejections, NULL));
  PetscCheck(s->max_rejections >= 1, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_OUTOFRANGE, "-ts_svph_max_rejections %" PetscInt_FMT " must be >= 1", s->max_rejections);
  PetscCall(PetscOptionsBool("-ts_svph_positive_predictor", "Predictor energies that would lose more than half of u^n follow the exponential tail u^n (1 + x0) exp((x - x0)/(1 + x0)), x0 = -1/2, x = (dt/2) udot/u^n: positive, the same value and slope at x0", "TSSVPH", s->positive, &s->positive, NULL));
  PetscOptionsHeadEnd();
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode TSView_SVPH(TS ts, PetscViewer viewer)
{
  TS_SVPH  *s = (TS_SVPH *)ts->data;
  PetscBool iascii;

  PetscFunctionBeginUser;
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &iascii));
  if (iascii) PetscCall(PetscViewerASCIIPrintf(viewer, "  compatible predictor-corrector (method.md 7.5): %s predictor, compatible energy update; %" PetscInt_FMT " domain-error retries\n", TSSVPHPredictors[s->predictor], s->retries));
  if (iascii && s->positive) PetscCall(PetscViewerASCIIPrintf(viewer, "  positive predictor energies (-ts_svph_positive_predictor)\n"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   TSSVPH - "svph": the compatible predictor-corrector of SVPH/SPH (Owen 2013; Spheral's CheapSynchronousRK2)

   Notes:
   Per step: X* = X^n + dt/2 D^prev (D^prev: the previous step's mid-step rates; at the first step the
   rates at t^n; a predictor energy that would lose more than half of u^n follows a positive exponential
   tail, -ts_svph_positive_predictor), rates D* at X*, X^{n+1} = X^n + dt D*, then u^{n+1} from the compatible energy update
   with the mid-step face forces, which conserves total energy to round-off. A negative energy or
   density is a domain error and the step is retried with dt/2 (up to -ts_svph_max_rejections, 10,
   times; then the run stops naming the rejected particle); an accepted step that the retries cut
   below the stall guard's bound stops the run too (SVPHStallCheck()).

   Options Database Keys:
+  -ts_svph_predictor <default> - cheap (previous mid-step rates) or midpoint
.  -ts_svph_max_rejections <10> - rejected attempts of one step before the run stops
-  -ts_svph_positive_predictor <true> - a predictor energy that would lose more than half of u^n follows the exponential tail (positive)

   Level: beginner

.seealso: `SVPHCompatibleEnergy()`
M*/
PetscErrorCode TSCreate_SVPH(TS ts)
{
  TS_SVPH *s;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&s));
  ts->data          = s;
  s->max_rejections = 10;
  s->positive       = PETSC_TRUE;
  ts->ops->step     = TSStep_SVPH;
  ts->ops->setup    = TSSetUp_SVPH;
  ts->ops->reset    = TSReset_SVPH;
  ts->ops->destroy  = TSDestroy_SVPH;
  ts->ops->view     = TSView_SVPH;
  ts->ops->setfromoptions = TSSetFromOptions_SVPH;
  ts->default_adapt_type = TSADAPTNONE;
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "TSSVPHGetPreviousRates_C", TSSVPHGetPreviousRates_SVPH));
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "TSSVPHSetPreviousRatesValid_C", TSSVPHSetPreviousRatesValid_SVPH));
  PetscFunctionReturn(PETSC_SUCCESS);
}
