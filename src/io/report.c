/* report.c - the end-of-run report: errors against the problem's exact solution (L1, L2, Linf,
   volume-weighted, on the problem's error region), mass/momentum/energy drifts with the boundary
   impulse and work booked, run time, particle-steps per second and seconds per log event. The JSON
   form is the contract read by tests, benchmarks and studies. */
#include <malloc.h>
#include <sys/resource.h>
#include <svph/private/svphimpl.h>

/* the log events of the report's "timings" / "event_counts" (address constants: the events are registered at run time) */
static PetscLogEvent *const ReportEvents[] = {&SVPH_StateUpdate, &SVPH_Ghosts, &SVPH_Halo, &SVPH_HaloExchange, &SVPH_Migrate, &SVPH_VorBuild, &SVPH_VorPlex, &SVPH_VorCGAL, &SVPH_Neighbors, &SVPH_Smoothing, &SVPH_EOS, &SVPH_FacePressure, &SVPH_Viscosity, &SVPH_Force, &SVPH_Density, &SVPH_Energy, &SVPH_Timestep};
static const char *const   ReportEventNames[] = {"SVPHStateUpdate", "SVPHGhosts", "SVPHHalo", "SVPHHaloExchange", "SVPHMigrate", "SVPHVorBuild", "SVPHVorPlex", "SVPHVorCGAL", "SVPHNeighbors", "SVPHSmoothing", "SVPHEOS", "SVPHFacePressure", "SVPHViscosity", "SVPHForce", "SVPHDensity", "SVPHEnergy", "SVPHTimestep"};
#define NREPORTEVENTS ((PetscInt)(sizeof(ReportEvents) / sizeof(ReportEvents[0])))

/* the process's totals of one event since logging began: seconds and count, summed over the stages
   (the main stage and the three SVPH stages) */
static PetscErrorCode EventTotals(PetscLogEvent ev, PetscLogDouble *sec, PetscInt *count)
{
  PetscLogStage      stages[4] = {0, SVPH_StageSetup, SVPH_StageSolve, SVPH_StageOutput};
  PetscEventPerfInfo info;

  PetscFunctionBeginUser;
  *sec   = 0.0;
  *count = 0;
  for (PetscInt s = 0; s < 4; s++) {
    PetscCall(PetscLogEventGetPerfInfo(stages[s], ev, &info));
    *sec += info.time;
    *count += info.count;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHReportMark - starts the window of the next report's timings: records the process's event totals,
   which SVPHReportBuild() subtracts

   Not Collective

   Notes:
   PETSc's event log holds the totals of the whole process, so two solvers run one after the other
   in one process (two `svph.Solver` in Python) would otherwise see their timings pile up. SVPHSetUp()
   marks the start of a run and SVPHReportBuild() adds the window to the run's totals and marks again,
   so every report gives the events of its own run: the set-up, the solve (all chunks of
   SVPHSolveTo() so far) and the reports' scoring, as the executable's report always did. Events logged in between by another solver of the same process
   (two solvers stepped alternately) count in both windows.

   Level: developer

.seealso: `SVPHReportBuild()`, `SVPHSetUp()`
@*/
PetscErrorCode SVPHReportMark(SVPH svph)
{
  PetscFunctionBeginUser;
  PetscCheck(NREPORTEVENTS <= SVPH_REPORT_MAX_EVENTS, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%" PetscInt_FMT " report events exceed SVPH_REPORT_MAX_EVENTS %d", NREPORTEVENTS, SVPH_REPORT_MAX_EVENTS);
  for (PetscInt k = 0; k < NREPORTEVENTS; k++) PetscCall(EventTotals(*ReportEvents[k], &svph->ev_time0[k], &svph->ev_count0[k]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode Append(char **buf, size_t *len, size_t *cap, const char *fmt, ...)
{
  va_list ap;
  size_t  fl;

  PetscFunctionBeginUser;
  for (;;) {
    va_start(ap, fmt);
    PetscCall(PetscVSNPrintf(*buf + *len, *cap - *len, fmt, &fl, ap));
    va_end(ap);
    if (*len + fl + 1 < *cap) break;
    {
      char *nb;
      PetscCall(PetscMalloc1(2 * *cap + fl, &nb));
      PetscCall(PetscMemcpy(nb, *buf, *len + 1));
      PetscCall(PetscFree(*buf));
      *buf = nb;
      *cap = 2 * *cap + fl;
    }
  }
  *len += fl - 1; /* PetscVSNPrintf counts the terminating zero */
  PetscFunctionReturn(PETSC_SUCCESS);
}

static void JSONReal(char *s, size_t n, PetscReal v)
{
  if (PetscIsInfOrNanReal(v)) snprintf(s, n, "null");
  else snprintf(s, n, "%.10g", (double)v);
}

/* the heap bytes in use (glibc: the arena and the mmap-ed blocks) */
PetscLogDouble SVPHHeapInUse(void)
{
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 mi = mallinfo2();
  return (PetscLogDouble)mi.uordblks + (PetscLogDouble)mi.hblkhd;
#else
  return 0.0;
#endif
}

/*@C
   SVPHReportBuild - computes the report of the state reached (called by SVPHSolveTo() after each chunk)

   Collective

   Level: developer
@*/
PetscErrorCode SVPHReportBuild(SVPH svph)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim;
  MPI_Comm       comm = PetscObjectComm((PetscObject)svph);
  PetscReal      t, M, E, Pm[SVPH_MAX_DIM], W = 0.0, dP = 0.0, (*err)[3] = svph->err, Wb, Ib[SVPH_MAX_DIM];
  PetscBool      have_exact = (PetscBool)(svph->problem->ops.exact != NULL && !svph->custom), exact; /* the caller's particles: the problem's solution does not describe them */
  PetscMPIInt    size;
  char          *buf;
  size_t         len = 0, cap = 4096;
  char           r1[32], r2[32], r3[32];
  const char    *names[4] = {"rho", "v", "P", "eps"};

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Report, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(TSGetTime(svph->ts, &t));
  PetscCall(SVPHParticlesOpen(p));
  if (!svph->method->needs_tess) { /* volumes for the weights (and the outputs); the run's own (e.g. SPH's
                                       -svph_density_update voronoicell) are kept for a next chunk (SVPHSolveTo()) */
    PetscCall(PetscFree(svph->vol_run));
    PetscCall(PetscMalloc1(p->nlocal, &svph->vol_run));
    PetscCall(PetscArraycpy(svph->vol_run, p->vol, p->nlocal));
    PetscCall(SVPHTessBuild(svph));
  }
  PetscCall(SVPHTotals(svph, &M, Pm, &E));
  PetscCall(SVPHBoundaryTotals(svph, &Wb, Ib));
  for (PetscInt d = 0; d < dim; d++) dP += PetscSqr(Pm[d] - svph->P0[d] - Ib[d]);
  dP = PetscSqrtReal(dP);
  PetscCall(PetscArrayzero(&err[0][0], 12));
  svph->have_err = have_exact;
  if (have_exact) {
    PetscReal l[9] = {0}, g[9], mx[4] = {0}, gmx[4];
    for (PetscInt i = 0; i < p->nlocal; i++) {
      const PetscReal *x = &p->x[i * dim];
      PetscReal        rho, v[SVPH_MAX_DIM], P, eps, e[4], dv = 0.0;
      if (svph->problem->ops.in_error_region && !svph->problem->ops.in_error_region(svph->problem, dim, x, t)) continue;
      PetscCall(svph->problem->ops.exact(svph->problem, dim, x, t, &rho, v, &P, &eps));
      for (PetscInt d = 0; d < dim; d++) dv += PetscSqr(p->v[i * dim + d] - v[d]);
      e[0] = PetscAbsReal(p->rho[i] - rho);
      e[1] = PetscSqrtReal(dv);
      e[2] = PetscAbsReal(p->P[i] - P);
      e[3] = PetscAbsReal(p->eps[i] - eps);
      l[8] += p->vol[i];
      for (PetscInt k = 0; k < 4; k++) {
        l[k] += p->vol[i] * e[k];
        l[4 + k] += p->vol[i] * e[k] * e[k];
        mx[k] = PetscMax(mx[k], e[k]);
      }
    }
    PetscCall(MPIU_Allreduce(l, g, 9, MPIU_REAL, MPIU_SUM, comm));
    PetscCall(MPIU_Allreduce(mx, gmx, 4, MPIU_REAL, MPIU_MAX, comm));
    W = g[8];
    PetscCheck(W > 0.0, comm, PETSC_ERR_ARG_WRONGSTATE, "No particle lies in the error region of problem %s", svph->problem->type);
    for (PetscInt k = 0; k < 4; k++) {
      err[k][0] = g[k] / W;
      err[k][1] = PetscSqrtReal(g[4 + k] / W);
      err[k][2] = gmx[k];
    }
  }
  PetscCall(PetscFree(svph->json));
  PetscCall(PetscMalloc1(cap, &buf));
  buf[0] = 0;
  {
    TSType    tstype;
    PetscInt  ng;
    PetscReal rate;
    PetscCall(TSGetType(svph->ts, &tstype));
    PetscCall(VecGetSize(svph->X, &ng));
    ng /= 2 * dim + 2;
    rate = svph->wall > 0 ? (PetscReal)ng * svph->steps / svph->wall : 0.0;
    PetscCall(Append(&buf, &len, &cap, "{\"problem\": \"%s\", \"method\": \"%s\", \"kernel\": \"%s\", \"viscosity\": \"%s\", \"ts_type\": \"%s\", \"dim\": %" PetscInt_FMT ", \"n_particles\": %" PetscInt_FMT ", \"n_ranks\": %d, \"steps\": %" PetscInt_FMT ", \"t_final\": %.10g, \"wall_s\": %.6g, \"particle_steps_per_s\": %.6g", svph->problem->type, svph->method->type, svph->kernel->type, svph->visc->type, tstype, dim, ng, (int)size, svph->steps, (double)t, svph->wall, (double)rate));
  }
  {
    char scale[160];
    PetscCall(SVPHDtLengthDescribe(svph, scale, sizeof(scale)));
    PetscCall(Append(&buf, &len, &cap, ", \"time_step\": {\"cfl\": %.10g, \"length\": \"%s\", \"limited_by\": {", (double)svph->cfl, scale));
    for (PetscInt k = 0; k < SVPH_DT_NCAND; k++) PetscCall(Append(&buf, &len, &cap, "%s\"%s\": %" PetscInt_FMT, k ? ", " : "", SVPHDtCandidateNames[k], svph->dt_limited[k]));
    PetscCall(Append(&buf, &len, &cap, "}}"));
  }
  PetscCall(Append(&buf, &len, &cap, ", \"errors\": {"));
  for (PetscInt k = 0; k < 4; k++) {
    if (have_exact) {
      JSONReal(r1, sizeof(r1), err[k][0]);
      JSONReal(r2, sizeof(r2), err[k][1]);
      JSONReal(r3, sizeof(r3), err[k][2]);
      PetscCall(Append(&buf, &len, &cap, "%s\"%s\": {\"L1\": %s, \"L2\": %s, \"Linf\": %s}", k ? ", " : "", names[k], r1, r2, r3));
    } else PetscCall(Append(&buf, &len, &cap, "%s\"%s\": null", k ? ", " : "", names[k]));
  }
  PetscCall(Append(&buf, &len, &cap, "}"));
  {
    PetscBool issvph;
    PetscCall(PetscObjectTypeCompare((PetscObject)svph->ts, TSSVPH, &issvph));
    exact = (PetscBool)(issvph && svph->compatible); /* otherwise energy is conserved to truncation error only */
  }
  JSONReal(r1, sizeof(r1), PetscAbsReal(M - svph->M0) / svph->M0);
  JSONReal(r2, sizeof(r2), dP);
  JSONReal(r3, sizeof(r3), PetscAbsReal(E - svph->E0 - Wb) / PetscAbsReal(svph->E0));
  PetscCall(Append(&buf, &len, &cap, ", \"conservation\": {\"mass_rel\": %s, \"momentum_abs\": %s, \"energy_rel\": %s, \"energy_exact\": %s, \"boundary_work\": %.10g, \"boundary_impulse\": [", r1, r2, r3, exact ? "true" : "false", (double)Wb));
  for (PetscInt d = 0; d < dim; d++) PetscCall(Append(&buf, &len, &cap, "%s%.10g", d ? ", " : "", (double)Ib[d]));
  PetscCall(Append(&buf, &len, &cap, "], \"mass\": %.17g, \"energy\": %.17g, \"energy0\": %.17g}", (double)M, (double)E, (double)svph->E0));
  {
    PetscInt cl[5] = {svph->hclamp, svph->nreflect, svph->nempty, svph->ncap, svph->npospred}, cg[5];
    PetscCall(MPIU_Allreduce(cl, cg, 5, MPIU_INT, MPI_SUM, comm));
    PetscCall(Append(&buf, &len, &cap, ", \"h_bound_activations\": %" PetscInt_FMT ", \"domain_retries\": %" PetscInt_FMT ", \"wall_reflections\": %" PetscInt_FMT ", \"empty_face_stencils\": %" PetscInt_FMT ", \"energy_split_capped\": %" PetscInt_FMT ", \"predictor_energy_tail\": %" PetscInt_FMT ", \"state_reuses\": %" PetscInt_FMT, cg[0], svph->retries, cg[1], cg[2], cg[3], cg[4], svph->state_reuses));
  }
  {
    char  *frag;
    size_t fl = 0;
    if (svph->ckpt_list) PetscCall(PetscStrlen(svph->ckpt_list, &fl));
    fl += 4 * PETSC_MAX_PATH_LEN + 128;
    PetscCall(PetscMalloc1(fl, &frag));
    PetscCall(SVPHCheckpointReport(svph, frag, fl));
    PetscCall(Append(&buf, &len, &cap, ", %s", frag));
    PetscCall(PetscFree(frag));
  }
  {
    PetscInt tl[7] = {svph->tess.ncell, 0, 0, 0, 0, svph->tess.nvoid, 0}, tg[7];
    /* the points the last build triangulated: 2D the locals, the ghosts without a reflection and the voids; 3D the
       generators within reach and the voids; 1D the cells */
    tl[6] = dim == 2 ? svph->tess.ngen2 + svph->tess.nvoid : (dim == 3 ? svph->tess.ntgen + svph->tess.nvoid : svph->tess.ncell);
    if (!svph->tess.ncell) tl[6] = 0;
    PetscReal V = 0.0, Vg;
    if (svph->tess.ncell) { /* the final tessellation (SVPH tessellates every step; SPH for scoring) */
      PetscCall(SVPHGetTessellationStats(svph, &tl[1], &tl[2], &tl[4], &V));
      tl[3] = dim == 1 ? tl[1] : svph->tess.nvert;
    }
    /* sums over the ranks: cells, faces (a face shared by two ranks is listed by one), open faces, the
       ranks' vertices (shared ones once per rank), merged edges; the volume; the voids (the same on every rank) */
    PetscCall(MPIU_Allreduce(tl, tg, 5, MPIU_INT, MPI_SUM, comm));
    PetscCall(MPIU_Allreduce(&tl[5], &tg[5], 1, MPIU_INT, MPI_MAX, comm)); /* every rank holds all the voids */
    PetscCall(MPIU_Allreduce(&tl[6], &tg[6], 1, MPIU_INT, MPI_SUM, comm)); /* voids counted on every rank */
    PetscCall(MPIU_Allreduce(&V, &Vg, 1, MPIU_REAL, MPIU_SUM, comm));
    if (tg[0]) PetscCall(Append(&buf, &len, &cap, ", \"tessellation\": {\"n_cells\": %" PetscInt_FMT ", \"n_faces\": %" PetscInt_FMT ", \"n_open_faces\": %" PetscInt_FMT ", \"n_vertices\": %" PetscInt_FMT ", \"n_merged_edges\": %" PetscInt_FMT ", \"n_voids\": %" PetscInt_FMT ", \"n_generators\": %" PetscInt_FMT ", \"volume\": %.17g}", tg[0], tg[1], tg[2], tg[3], tg[4], tg[5], tg[6], (double)Vg));
  }
  { /* memory: the process's peak resident set, and the heap in use now (everything the scene holds:
       fields, ghosts, tessellation, TS vectors, interactions) less the heap in use before the set-up,
       per local particle (the largest rank's). The heap, not the resident set: MPI's shared-memory
       segments and the libraries would blur the resident set by megabytes between runs. */
    struct rusage  ru;
    PetscLogDouble l[2], g[2];
    getrusage(RUSAGE_SELF, &ru);
    l[0] = 1024.0 * (PetscLogDouble)ru.ru_maxrss; /* Linux: kilobytes */
    l[1] = p->nlocal ? (SVPHHeapInUse() - svph->heap0) / p->nlocal : 0.0;
    PetscCall(MPIU_Allreduce(l, g, 2, MPI_DOUBLE, MPI_MAX, comm));
    PetscCall(Append(&buf, &len, &cap, ", \"memory\": {\"peak_bytes\": %.0f, \"bytes_per_particle\": %.0f}", g[0], g[1]));
  }
  { /* the layout over the ranks: particles and halo copies per rank, migrations, balance */
    const PetscInt nh = p->nghost - p->nimage;
    PetscInt       l[4] = {p->nlocal, -p->nlocal, nh, -nh}, gmax[4], s2[2] = {p->nlocal, nh}, gsum[2];
    PetscCall(MPIU_Allreduce(l, gmax, 4, MPIU_INT, MPI_MAX, comm));
    PetscCall(MPIU_Allreduce(s2, gsum, 2, MPIU_INT, MPI_SUM, comm));
    PetscCall(Append(&buf, &len, &cap, ", \"parallel\": {\"n_ranks\": %d, \"partition\": \"%s\", \"particles_per_rank\": {\"min\": %" PetscInt_FMT ", \"mean\": %.6g, \"max\": %" PetscInt_FMT "}, \"halo_per_rank\": {\"min\": %" PetscInt_FMT ", \"mean\": %.6g, \"max\": %" PetscInt_FMT "}, \"halo_fraction\": %.6g", (int)size, SVPHPartitionTypes[svph->partition], -gmax[1], (double)gsum[0] / size, gmax[0], -gmax[3], (double)gsum[1] / size, gmax[2], gsum[0] ? (double)gsum[1] / gsum[0] : 0.0));
    PetscCall(Append(&buf, &len, &cap, ", \"migrations\": %" PetscInt_FMT ", \"migrated_particles\": %" PetscInt_FMT ", \"rebalances\": %" PetscInt_FMT ", \"rebalance_threshold\": %.6g, \"imbalance\": %.6g, \"imbalance_max\": %.6g", svph->migrations, svph->migrated, svph->rebalances, (double)svph->rebalance_threshold, gsum[0] ? (double)gmax[0] * size / gsum[0] - 1.0 : 0.0, (double)svph->imbalance_max));
    PetscCall(Append(&buf, &len, &cap, ", \"halo_skin\": %.6g, \"ghost_builds\": %" PetscInt_FMT ", \"ghost_reuses\": %" PetscInt_FMT, (double)svph->halo_skin, svph->ghost_builds, svph->ghost_reuses));
    { /* the boundary images of the last ghost build (wall mirrors and periodic translates), and their rule */
      PetscInt  ni = p->nimage, nig;
      PetscBool wall;
      PetscCall(MPIU_Allreduce(&ni, &nig, 1, MPIU_INT, MPI_SUM, comm));
      PetscCall(SVPHWallReachActive(svph, &wall));
      PetscCall(Append(&buf, &len, &cap, ", \"n_images\": %" PetscInt_FMT ", \"wall_images\": \"%s\"}", nig, wall ? "needed" : "reach"));
    }
  }
  {
    char frag[2048];
    if (svph->problem->ops.params) {
      PetscCall(svph->problem->ops.params(svph->problem, frag, sizeof(frag)));
      PetscCall(Append(&buf, &len, &cap, ", \"problem_params\": {%s", frag));
      if (svph->eos->ops.params) {
        PetscCall(svph->eos->ops.params(svph->eos, frag, sizeof(frag)));
        PetscCall(Append(&buf, &len, &cap, ", %s", frag));
      }
      PetscCall(Append(&buf, &len, &cap, "}"));
    }
    if (svph->problem->ops.diagnostics) {
      PetscCall(svph->problem->ops.diagnostics(svph->problem, svph, frag, sizeof(frag)));
      PetscCall(Append(&buf, &len, &cap, ", \"diagnostics\": {%s}", frag));
    }
  }
  {
    const PetscInt nev = NREPORTEVENTS;
    PetscReal      sec[SVPH_REPORT_MAX_EVENTS], smax[SVPH_REPORT_MAX_EVENTS], smean[SVPH_REPORT_MAX_EVENTS];
    PetscInt       cnt[SVPH_REPORT_MAX_EVENTS];
    for (PetscInt k = 0; k < nev; k++) { /* this run's share of the process's totals (SVPHReportMark()) */
      PetscLogDouble s;
      PetscCall(EventTotals(*ReportEvents[k], &s, &cnt[k]));
      svph->ev_time_acc[k] += s - svph->ev_time0[k]; /* this window joins the run's earlier ones (SVPHSolveTo() chunks) */
      svph->ev_count_acc[k] += cnt[k] - svph->ev_count0[k];
      sec[k] = (PetscReal)svph->ev_time_acc[k];
      cnt[k] = svph->ev_count_acc[k];
    }
    /* the slowest rank's seconds (what the run waited for; -log_view's Max) and the mean over the ranks;
       the largest count: the same report on every rank */
    PetscCall(MPIU_Allreduce(sec, smax, (PetscMPIInt)nev, MPIU_REAL, MPIU_MAX, comm));
    PetscCall(MPIU_Allreduce(sec, smean, (PetscMPIInt)nev, MPIU_REAL, MPIU_SUM, comm));
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, cnt, (PetscMPIInt)nev, MPIU_INT, MPI_MAX, comm));
    PetscCall(Append(&buf, &len, &cap, ", \"timings\": {"));
    for (PetscInt k = 0; k < nev; k++) PetscCall(Append(&buf, &len, &cap, "%s\"%s\": %.6g", k ? ", " : "", ReportEventNames[k], (double)smax[k]));
    PetscCall(Append(&buf, &len, &cap, "}, \"timings_mean\": {"));
    for (PetscInt k = 0; k < nev; k++) PetscCall(Append(&buf, &len, &cap, "%s\"%s\": %.6g", k ? ", " : "", ReportEventNames[k], (double)(smean[k] / size)));
    PetscCall(Append(&buf, &len, &cap, "}, \"event_counts\": {"));
    for (PetscInt k = 0; k < nev; k++) PetscCall(Append(&buf, &len, &cap, "%s\"%s\": %" PetscInt_FMT, k ? ", " : "", ReportEventNames[k], cnt[k]));
    PetscCall(Append(&buf, &len, &cap, "}}"));
  }
  svph->json = buf;
  PetscCall(PetscLogEventEnd(SVPH_Report, 0, 0, 0, 0));
  PetscCall(SVPHReportMark(svph)); /* the next window starts here: a later chunk adds its events to these */
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHReportGetJSON - the JSON report of the last SVPHSolve() (owned by svph)

   Not Collective

   Level: intermediate
@*/
PetscErrorCode SVPHReportGetJSON(SVPH svph, const char **json)
{
  PetscFunctionBeginUser;
  PetscCheck(svph->json, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "No report yet: call SVPHSolve() first");
  *json = svph->json;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHReportView - prints the short human-readable report: errors next to run time, drifts

   Collective

   Level: beginner
@*/
PetscErrorCode SVPHReportView(SVPH svph, PetscViewer viewer)
{
  const PetscInt dim = svph->dim;
  PetscReal      t, M, E, Pm[SVPH_MAX_DIM], dP = 0.0, Wb, Ib[SVPH_MAX_DIM];
  PetscInt       ng;

  PetscFunctionBeginUser;
  PetscCheck(svph->json, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "No report yet: call SVPHSolve() first");
  if (!viewer) PetscCall(PetscViewerASCIIGetStdout(PetscObjectComm((PetscObject)svph), &viewer));
  PetscCall(TSGetTime(svph->ts, &t));
  PetscCall(SVPHTotals(svph, &M, Pm, &E));
  PetscCall(SVPHBoundaryTotals(svph, &Wb, Ib));
  for (PetscInt d = 0; d < dim; d++) dP += PetscSqr(Pm[d] - svph->P0[d] - Ib[d]);
  PetscCall(VecGetSize(svph->X, &ng));
  ng /= 2 * dim + 2;
  PetscCall(PetscViewerASCIIPrintf(viewer, "svph report: %s / %s, %" PetscInt_FMT "D, %" PetscInt_FMT " particles, %" PetscInt_FMT " steps to t = %g in %.3f s (%.3g particle-steps/s)\n", svph->problem->type, svph->method->type, dim, ng, svph->steps, (double)t, svph->wall, svph->wall > 0 ? ng * svph->steps / svph->wall : 0.0));
  if (svph->have_err) {
    const char *names[4] = {"rho", "v", "P", "eps"};
    PetscCall(PetscViewerASCIIPrintf(viewer, "  errors vs exact (L1, L2, Linf):"));
    for (PetscInt k = 0; k < 4; k++) PetscCall(PetscViewerASCIIPrintf(viewer, "%s %s %.3e %.3e %.3e", k ? ";" : "", names[k], (double)svph->err[k][0], (double)svph->err[k][1], (double)svph->err[k][2]));
    PetscCall(PetscViewerASCIIPrintf(viewer, "\n"));
  } else PetscCall(PetscViewerASCIIPrintf(viewer, "  errors vs exact: none (the problem has no exact solution)\n"));
  {
    char scale[160];
    PetscCall(SVPHDtLengthDescribe(svph, scale, sizeof(scale)));
    PetscCall(PetscViewerASCIIPrintf(viewer, "  time step: cfl %g, length scale %s; votes set by", (double)svph->cfl, scale));
    for (PetscInt k = 0; k < SVPH_DT_NCAND; k++)
      if (svph->dt_limited[k]) PetscCall(PetscViewerASCIIPrintf(viewer, " %s %" PetscInt_FMT, SVPHDtCandidateNames[k], svph->dt_limited[k]));
    PetscCall(PetscViewerASCIIPrintf(viewer, "\n"));
  }
  PetscCall(PetscViewerASCIIPrintf(viewer, "  drift: mass %.3e (rel), momentum %.3e (abs, wall impulse booked), energy %.3e (rel, boundary work %.3e booked)\n", (double)(PetscAbsReal(M - svph->M0) / svph->M0), (double)PetscSqrtReal(dP), (double)(PetscAbsReal(E - svph->E0 - Wb) / PetscAbsReal(svph->E0)), (double)Wb));
  PetscFunctionReturn(PETSC_SUCCESS);
}
