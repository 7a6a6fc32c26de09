/* svph.c - the SVPH object: Create / SetFromOptions / SetUp / Solve / View / Destroy, its TS wiring
   (RHS, pre-step CFL vote, post-step end-of-step update, domain check) and accessors. */
#include <svph/private/svphimpl.h>

/*@C
   SVPHCreate - creates a particle hydrodynamics solver

   Collective

   Input Parameter:
.  comm - the communicator

   Output Parameter:
.  svph - the solver

   Level: beginner

.seealso: `SVPHSetFromOptions()`, `SVPHSolve()`, `SVPHDestroy()`
@*/
PetscErrorCode SVPHCreate(MPI_Comm comm, SVPH *svph)
{
  SVPH s;

  PetscFunctionBeginUser;
  PetscValidPointer(svph, 2);
  PetscCall(SVPHInitializePackage());
  PetscCall(PetscHeaderCreate(s, SVPH_CLASSID, "SVPH", "Smoothed Voronoi Particle Hydrodynamics", "SVPH", comm, SVPHDestroy, SVPHView));
  s->dim            = 1;
  s->n_global       = 400;
  s->rebalance_threshold = 0.1;
  s->migrate_fraction    = 0.005;
  s->halo_skin           = 0.25;
  s->state_reuse         = PETSC_TRUE;
  s->wall_images_needed  = PETSC_TRUE;
  s->nperh          = 2.01;
  s->cfl            = 0.5;
  s->hmin           = 1.0e-20;
  s->hmax           = 1.0e20;
  s->hminratio      = 0.1;
  s->dt_initial     = 0.0;
  s->dt_growth      = 2.0;
  s->dt_stall_factor = 1.0e4;
  s->domain_id       = -1;
  s->fail_id         = -1;
  s->fail_step       = -1;
  s->stall_steps     = 1.0e7;
  s->dt_length       = SVPH_DT_LENGTH_VOLUME; /* docs/timestep.md */
  s->density        = SVPH_DENSITY_FACESUM;
  s->sph_density    = SVPH_DENSITY_SPHSUM;
  s->xsvph          = PETSC_FALSE;
  s->linear_consistent = PETSC_FALSE;
  s->rk_corrected   = PETSC_TRUE;
  s->compatible     = PETSC_TRUE;
  s->open_face      = SVPH_OPEN_FREE;
  s->voids          = PETSC_FALSE;
  s->p_ext          = 0.0;
  s->visc_opening   = 0.1; /* docs/stiff.md: the 2D point-spike Sedov finishes; Sedov -15 %, the other shipped scenes within 0.3 % */
  s->void_gap_ratio = 3.0; /* docs/stiff.md: the 123 and vacuum tubes 2-4x closer to the exact solution, the shipped 1D scenes unchanged */
  s->void_closure   = SVPH_VOID_CLOSURE_EXTRAPOLATE; /* docs/stiff.md: the vacuum tube 1.17e-2 -> 6.9e-3, the 123 -7 %, the shipped scenes (no interior void) unchanged */
  s->energy_cap     = 0.25; /* docs/stiff.md 3.10: LeBlanc completes at every resolution; off where no cold side pays */
  s->contact_ratio  = 2.0; /* the contact limiter (docs/stiff.md: LeBlanc finishes; the shipped scenes change below 1e-4) */
  s->jitter_seed    = 14892042;
  s->ckpt_step      = -1;
  s->restart_step   = -1;
  PetscCall(SVPHDomainCreate(s->dim, &s->domain)); /* the problem sets it in its setup op */
  *svph = s;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHSetFromOptions - reads every option of the solver and its families

   Collective

   Options Database Keys:
+  -svph_problem_type <riemann> - the scene (riemann, noh)
.  -svph_method_type <svph> - svph, sph or asph
.  -svph_kernel_type <cubic> - cubic, quintic, wendlandc4
.  -svph_eos_type <ideal> - equation of state
.  -svph_visc_type <mg> - none, talk, mg, tensor (SVPH only)
.  -svph_problem_n <400> - total number of particles (1D)
.  -svph_nperh <2.01> - smoothing scale per particle spacing n_h
.  -svph_cfl <0.5> - Courant factor of the time-step vote
.  -svph_hmin, -svph_hmax - bounds of h (activations are counted)
.  -svph_hminratio <0.1> - tensor H: smallest ratio of the principal smoothing scales
.  -svph_dt_initial <0> - cap of the first step (0: none); -svph_dt_growth <2> - largest step ratio
.  -svph_dt_min <0> - smallest accepted step (0: 1e-12 x the final time); below it the run stops with an error
.  -svph_dt_stall_factor <1e4> - stall guard: a step this factor below the first step stops the run, naming the limiting particle
.  -svph_stall_steps <1e7> - stall guard: a rate of progress that projects more steps than this stops the run
.  -svph_contact_limiter <2> - SVPH: P_f within this factor of the static-contact pressure of the face's two particles (0: off)
.  -svph_stencil_reach <0> - SVPH: face-stencil members reach at most this times kappa max(h_a, h_b) of the face's two particles (0: off)
.  -svph_void_gap_ratio <3> - 1D: a gap wider than this times the spacings beyond it is a void (0: off)
.  -svph_void_closure <extrapolate> - 1D: a cell facing an interior void closes half its inner spacing out (mirror) or half the next spacing extrapolated from the last two (extrapolate)
.  -svph_visc_opening <0.1> - SVPH: no viscous stress on a face whose particles separate faster than this times c_f (< 0: off;
   0, SPH's pair rule, for strong shocks in 2D: the lattice Noh, Sedov and blast files; 0.1 for shear flows, docs/stiff.md 3.3)
.  -svph_energy_split <owen> - compatible energy split: owen, pdv or adiabatic
.  -svph_energy_split_cap <0.25> - a side of a cooling pair pays at most this fraction of its thermal energy m u per face and step (0: off)
.  -svph_mass_from_volume <false> - masses rho V from the first tessellation (uniform states exactly uniform)
.  -svph_compatible_energy <true> - compatible energy update (svph TS type)
.  -svph_report_json <file> - write the JSON report
.  -svph_particles_view <viewer> - write the final particles (ascii:f.csv:ascii_csv or hdf5:f.h5)
.  -svph_voronoi_vtu PREFIX - write the Voronoi dual as PREFIX_NNNNNN.vtu (first, final, every K steps; on N ranks PREFIX_NNNNNN.pvtu and its pieces) and PREFIX.pvd
.  -svph_voronoi_vtu_interval <0> - K, steps between Voronoi files (0: the first and the final state only)
.  -svph_checkpoint PREFIX, -svph_checkpoint_interval <0>, -svph_restart FILE.h5 - checkpoints and restart (SVPHCheckpointSetFromOptions())
-  -svph_view - print every chosen type and parameter at the end of SVPHSetUp()

   Level: beginner

.seealso: `SVPHCreate()`, `SVPHSetUp()`
@*/
PetscErrorCode SVPHSetFromOptions(SVPH svph)
{
  char      type[256];
  PetscBool set;

  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  PetscCall(SVPHOptionsCheckNames(svph)); /* a misspelt -svph_ name stops here, before anything is computed */
  PetscObjectOptionsBegin((PetscObject)svph);
  /* types first: the problem sets defaults in the others before their options are read */
  PetscCall(PetscStrncpy(type, svph->problem ? svph->problem->type : SVPHPROBLEMRIEMANN, sizeof(type)));
  PetscCall(PetscOptionsFList("-svph_problem_type", "Problem (scene)", "SVPHSetFromOptions", SVPHProblemList, type, type, sizeof(type), &set));
  if (set || !svph->problem) {
    PetscCall(SVPHProblemDestroy(&svph->problem));
    PetscCall(SVPHProblemCreate(type, &svph->problem));
  }
  PetscCall(PetscStrncpy(type, svph->method ? svph->method->type : SVPHMETHODSVPH, sizeof(type)));
  PetscCall(PetscOptionsFList("-svph_method_type", "Hydrodynamics method", "SVPHSetFromOptions", SVPHMethodList, type, type, sizeof(type), &set));
  if (set || !svph->method) {
    PetscCall(SVPHMethodDestroy(&svph->method));
    PetscCall(SVPHMethodCreate(type, &svph->method));
    PetscCall(PetscObjectChangeTypeName((PetscObject)svph, type));
  }
  PetscCall(PetscStrncpy(type, svph->kernel ? svph->kernel->type : SVPHKERNELCUBIC, sizeof(type)));
  PetscCall(PetscOptionsFList("-svph_kernel_type", "Interpolation kernel", "SVPHSetFromOptions", SVPHKernelList, type, type, sizeof(type), &set));
  if (set || !svph->kernel) {
    PetscCall(SVPHKernelDestroy(&svph->kernel));
    PetscCall(SVPHKernelCreate(type, &svph->kernel));
  }
  PetscCall(PetscStrncpy(type, svph->eos ? svph->eos->type : SVPHEOSIDEAL, sizeof(type)));
  PetscCall(PetscOptionsFList("-svph_eos_type", "Equation of state", "SVPHSetFromOptions", SVPHEOSList, type, type, sizeof(type), &set));
  if (set || !svph->eos) {
    PetscCall(SVPHEOSDestroy(&svph->eos));
    PetscCall(SVPHEOSCreate(type, &svph->eos));
  }
  PetscCall(PetscStrncpy(type, svph->visc ? svph->visc->type : SVPHVISCMG, sizeof(type)));
  PetscCall(PetscOptionsFList("-svph_visc_type", "Artificial viscosity", "SVPHSetFromOptions", SVPHViscosityList, type, type, sizeof(type), &set));
  if (set || !svph->visc) {
    PetscCall(SVPHViscosityDestroy(&svph->visc));
    PetscCall(SVPHViscosityCreate(type, &svph->visc));
  }
  PetscCall(PetscOptionsInt("-svph_problem_n", "Total number of particles of the scene (>= 2; a 2D lattice takes a perfect square)", "SVPHSetFromOptions", svph->n_global, &svph->n_global, NULL));
  PetscCheck(svph->n_global >= 2, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "-svph_problem_n %" PetscInt_FMT ": a scene needs at least 2 particles", svph->n_global);
  if (svph->problem->ops.setfromoptions) PetscCall(svph->problem->ops.setfromoptions(svph->problem, svph, PetscOptionsObject));
  PetscCall(SVPHDomainSetDimension(svph->domain, svph->dim)); /* the problem chose the dimension */
  if (svph->eos->ops.setfromoptions) PetscCall(svph->eos->ops.setfromoptions(svph->eos, PetscOptionsObject));
  if (svph->visc->ops.setfromoptions) PetscCall(svph->visc->ops.setfromoptions(svph->visc, PetscOptionsObject));
  PetscCheck(!svph->visc->active || (svph->method->faces ? (svph->visc->ops.face || svph->visc->ops.facetensor) : svph->visc->ops.pair != NULL), PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_visc_type %s has no %s form: -svph_method_type %s needs one of the other viscosities", svph->visc->type, svph->method->faces ? "face" : "SPH pair", svph->method->type);
  PetscCall(PetscOptionsReal("-svph_nperh", "Smoothing scale per particle spacing n_h (h = n_h dx)", "SVPHSetFromOptions", svph->nperh, &svph->nperh, NULL));
  PetscCheck(svph->nperh > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_nperh %g must be > 0", (double)svph->nperh);
  PetscCall(PetscOptionsReal("-svph_cfl", "Courant factor of the time-step vote", "SVPHSetFromOptions", svph->cfl, &svph->cfl, NULL));
  PetscCheck(svph->cfl > 0.0 && svph->cfl <= 2.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_cfl %g must be in (0, 2]", (double)svph->cfl);
  PetscCall(PetscOptionsReal("-svph_hmin", "Smallest smoothing scale (activations counted)", "SVPHSetFromOptions", svph->hmin, &svph->hmin, NULL));
  PetscCall(PetscOptionsReal("-svph_hmax", "Largest smoothing scale (activations counted)", "SVPHSetFromOptions", svph->hmax, &svph->hmax, NULL));
  PetscCheck(svph->hmin > 0.0 && svph->hmax > svph->hmin, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_hmin %g and -svph_hmax %g must satisfy 0 < hmin < hmax", (double)svph->hmin, (double)svph->hmax);
  PetscCall(PetscOptionsReal("-svph_hminratio", "Tensor H (asph, svph tensor mesh H): smallest ratio of the smallest to the largest principal smoothing scale (method.md 2.4)", "SVPHSetFromOptions", svph->hminratio, &svph->hminratio, NULL));
  PetscCheck(svph->hminratio > 0.0 && svph->hminratio <= 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_hminratio %g must be in (0, 1]", (double)svph->hminratio);
  PetscCall(PetscOptionsReal("-svph_dt_initial", "Cap of the first time step (0: the CFL vote alone)", "SVPHSetFromOptions", svph->dt_initial, &svph->dt_initial, NULL));
  PetscCall(PetscOptionsReal("-svph_dt_growth", "Largest ratio of successive time steps", "SVPHSetFromOptions", svph->dt_growth, &svph->dt_growth, NULL));
  PetscCall(PetscOptionsReal("-svph_dt_min", "Smallest accepted time step: a run whose step falls below it stops with an error (0: 1e-12 x the final time)", "SVPHSetFromOptions", svph->dt_min, &svph->dt_min, NULL));
  PetscCheck(svph->dt_min >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_dt_min %g must be >= 0", (double)svph->dt_min);
  PetscCall(PetscOptionsReal("-svph_dt_stall_factor", "Stall guard: stop with an error naming the particle that limits the step when a step falls this factor below the run's first step (0: off)", "SVPHStallCheck", svph->dt_stall_factor, &svph->dt_stall_factor, NULL));
  PetscCheck(svph->dt_stall_factor == 0.0 || svph->dt_stall_factor >= 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_dt_stall_factor %g must be >= 1 (or 0: off)", (double)svph->dt_stall_factor);
  PetscCall(PetscOptionsReal("-svph_stall_steps", "Stall guard: stop when the mean step of the last 128 steps projects more steps than this to the final time (0: off)", "SVPHStallCheck", svph->stall_steps, &svph->stall_steps, NULL));
  PetscCheck(svph->stall_steps >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_stall_steps %g must be >= 0 (0: off)", (double)svph->stall_steps);
  PetscCheck(svph->dt_initial >= 0.0 && svph->dt_growth >= 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_dt_initial %g must be >= 0 and -svph_dt_growth %g >= 1", (double)svph->dt_initial, (double)svph->dt_growth);
  PetscCall(PetscOptionsEnum("-svph_density_update", "SVPH density update: facesum (the talk's face sum), voronoicell (m/V) or integrate (method.md 5.3)", "SVPHSetFromOptions", SVPHDensityUpdates, (PetscEnum)svph->density, (PetscEnum *)&svph->density, NULL));
  PetscCall(PetscOptionsEnum("-svph_sph_density", "SPH density update: sphsum, voronoisum (the talk's Voronoi-summed density), voronoicell or integrate (continuity rate from a starting kernel sum; method.md 8.1-8.2)", "SVPHSetFromOptions", SVPHDensityUpdates, (PetscEnum)svph->sph_density, (PetscEnum *)&svph->sph_density, NULL));
  PetscCall(PetscOptionsBool("-svph_xsvph", "XSVPH: move with the area-averaged face velocity", "SVPHSetFromOptions", svph->xsvph, &svph->xsvph, NULL));
  PetscCall(PetscOptionsBool("-svph_linear_consistent", "Linear reproducing-kernel correction of the face sums", "SVPHSetFromOptions", svph->linear_consistent, &svph->linear_consistent, NULL));
  {
    const char *const norms[] = {"spheral", "corrected", "SVPHRKNormalization", "", NULL};
    PetscEnum         e       = svph->rk_corrected ? (PetscEnum)1 : (PetscEnum)0;
    PetscCall(PetscOptionsEnum("-svph_rk_normalization", "Normalisation of the RK face weights: corrected (partition of unity) or spheral (1/M0)", "SVPHSetFromOptions", norms, e, &e, NULL));
    svph->rk_corrected = (PetscBool)(e == 1);
  }
  PetscCall(PetscOptionsReal("-svph_fcentroidal", "Centroidal relaxation fraction f_c in [0, 1]", "SVPHSetFromOptions", svph->fcentroidal, &svph->fcentroidal, NULL));
  PetscCheck(svph->fcentroidal >= 0.0 && svph->fcentroidal <= 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_fcentroidal %g must be in [0, 1]", (double)svph->fcentroidal);
  PetscCall(PetscOptionsBool("-svph_face_pressure_bound", "SVPH: bound the interpolated face pressure by the pressures of the face's two particles (keeps a wide stencil from pushing two cold particles with a distant hot one's pressure)", "SVPHSetFromOptions", svph->face_pressure_bound, &svph->face_pressure_bound, NULL));
  PetscCall(PetscOptionsReal("-svph_contact_limiter", "SVPH: on a face whose two particle pressures differ by more than this factor r, keep P_f within a factor r of their static-contact pressure (the Riemann pressure of the two states at rest; 0: off)", "SVPHSetFromOptions", svph->contact_ratio, &svph->contact_ratio, NULL));
  PetscCheck(svph->contact_ratio == 0.0 || svph->contact_ratio >= 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_contact_limiter %g must be >= 1 (or 0: off)", (double)svph->contact_ratio);
  PetscCall(PetscOptionsReal("-svph_stencil_reach", "SVPH: a face-stencil member whose smoothing scale exceeds this factor c times the larger one of the face's two particles is weighted with its kernel shrunk to c max(h_a, h_b) (a wide cell next to fine ones no longer reaches across them; docs/stiff.md 3.9); 0: off, the scatter stencil (method.md 4.1)", "SVPHSetFromOptions", svph->stencil_reach, &svph->stencil_reach, NULL));
  PetscCheck(svph->stencil_reach == 0.0 || (svph->stencil_reach >= 1.0 && PetscIsNormalReal(svph->stencil_reach)), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_stencil_reach %g must be >= 1 (or 0: off)", (double)svph->stencil_reach);
  PetscCall(PetscOptionsReal("-svph_fcellpressure", "Cell-pressure blend f_cp in [0, 1]", "SVPHSetFromOptions", svph->fcellpressure, &svph->fcellpressure, NULL));
  PetscCheck(svph->fcellpressure >= 0.0 && svph->fcellpressure <= 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_fcellpressure %g must be in [0, 1]", (double)svph->fcellpressure);
  PetscCall(PetscOptionsBool("-svph_voids", "2D/3D free surfaces: close them with void generators about one spacing beyond the outermost particles (method.md 3.2); false: open cells reach the clip polygon (the domain boundary)", "SVPHSetFromOptions", svph->voids, &svph->voids, NULL));
  PetscCall(PetscOptionsReal("-svph_void_gap_ratio", "1D: separating neighbours whose gap exceeds this times the two spacings beyond each of them (a vacuum opening) get open faces, each cell closed as -svph_void_closure says (method.md 3.2; 0: off)", "SVPHTessBuild_1D", svph->void_gap_ratio, &svph->void_gap_ratio, NULL));
  PetscCheck(svph->void_gap_ratio == 0.0 || svph->void_gap_ratio > 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_void_gap_ratio %g must be > 1 (or 0: off)", (double)svph->void_gap_ratio);
  PetscCall(PetscOptionsEnum("-svph_void_closure", "1D: where the cell of a particle facing an interior void (-svph_void_gap_ratio) closes: half the spacing of its void generator, which mirrors the inner neighbour (mirror: half the inner spacing d1 out) or continues the growth of the last two spacings d1, d2 (extrapolate: d1 q / 2 out, q = d1/d2 limited to [1, -svph_void_gap_ratio]; the tail of a rarefaction into vacuum)", "SVPHTessBuild_1D", SVPHVoidClosures, (PetscEnum)svph->void_closure, (PetscEnum *)&svph->void_closure, NULL));
  PetscCall(PetscOptionsEnum("-svph_open_face", "Open-face rule: free (P_f = P_ext, no Q) or spheral (interpolated P_f)", "SVPHSetFromOptions", SVPHOpenFaces, (PetscEnum)svph->open_face, (PetscEnum *)&svph->open_face, NULL));
  PetscCall(PetscOptionsReal("-svph_open_pressure", "External pressure P_ext on free open faces", "SVPHSetFromOptions", svph->p_ext, &svph->p_ext, NULL));
  PetscCheck(svph->p_ext >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_open_pressure %g must be >= 0", (double)svph->p_ext);
  PetscCall(PetscOptionsReal("-svph_jitter", "Displace every particle at set-up by this fraction of its spacing times U(-1,1) (in [0, 0.5))", "SVPHSetFromOptions", svph->jitter, &svph->jitter, NULL));
  PetscCheck(svph->jitter >= 0.0 && svph->jitter < 0.5, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_jitter %g must be in [0, 0.5)", (double)svph->jitter);
  PetscCall(PetscOptionsInt("-svph_jitter_seed", "Seed of the set-up jitter", "SVPHSetFromOptions", svph->jitter_seed, &svph->jitter_seed, NULL));
  PetscCall(PetscOptionsReal("-svph_rebalance_threshold", "N ranks: repartition when the largest rank's particle count exceeds the mean by more than this fraction", "SVPHMigrateStep", svph->rebalance_threshold, &svph->rebalance_threshold, NULL));
  PetscCheck(svph->rebalance_threshold >= 0.0, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "-svph_rebalance_threshold %g must be >= 0", (double)svph->rebalance_threshold);
  PetscCall(PetscOptionsReal("-svph_migrate_fraction", "N ranks: migrate the particles that left their rank's range once they are this fraction of all (0: at every step)", "SVPHMigrateStep", svph->migrate_fraction, &svph->migrate_fraction, NULL));
  PetscCheck(svph->migrate_fraction >= 0.0 && svph->migrate_fraction < 1.0, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "-svph_migrate_fraction %g must be in [0, 1)", (double)svph->migrate_fraction);
  if (!svph->progress_set) {
    svph->progress     = SVPHProgressDefault();
    svph->progress_set = PETSC_TRUE;
  }
  PetscCall(PetscOptionsBool("-svph_progress", "Keep one line on stderr updated with t / t_final, step, dt, particle-steps/s and the time left (default: on when stderr is a terminal)", "SVPHProgress", svph->progress, &svph->progress, NULL));
  PetscCall(PetscOptionsBool("-svph_state_reuse", "Rates asked at the state the last state update ended on (the midpoint predictor's t^n, after the end-of-step update) skip the update: no second tessellation of the same positions (results unchanged; off: always update)", "SVPHEvaluateRates", svph->state_reuse, &svph->state_reuse, NULL));
  PetscCall(PetscOptionsReal("-svph_halo_skin", "N ranks, sph/asph: build the ghost list with (1 + skin) times the ghost reach and keep it while no particle moved skin/2 of it (0: rebuild at every state update)", "SVPHStateUpdate", svph->halo_skin, &svph->halo_skin, NULL));
  PetscCheck(svph->halo_skin >= 0.0 && svph->halo_skin <= 4.0, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "-svph_halo_skin %g must be in [0, 4]", (double)svph->halo_skin);
  PetscCall(PetscOptionsBool("-svph_wall_images_needed", "One rank, 2D SVPH without void generators: image each particle across a wall only where its kernel support or its cell reaches the wall (results the same to round-off; false: every particle within the ghost reach, as on N ranks)", "SVPHWallReachActive", svph->wall_images_needed, &svph->wall_images_needed, NULL));
  PetscCall(PetscOptionsEnum("-svph_partition", "How N ranks share the particles: morton (contiguous ranges of the space-filling curve) or random (a test of every halo path: particles scattered over the ranks)", "SVPHPartitionInitial", SVPHPartitionTypes, (PetscEnum)svph->partition, (PetscEnum *)&svph->partition, NULL));
  PetscCall(PetscOptionsBool("-svph_mass_from_volume", "Set every mass to rho V with the initial density and the first tessellation's cell volume (a uniform state is then exactly uniform on any point set)", "SVPHSetFromOptions", svph->mass_from_volume, &svph->mass_from_volume, NULL));
  PetscCall(PetscOptionsReal("-svph_visc_opening", "SVPH: a face whose two particles separate, (v_b - v_a).n > eps c_f, carries no viscous stress (the stencil can see compression there, and the work of that stress cools the pair); eps >= 0, < 0: off; 0 (SPH's pair rule) suits strong shocks in 2D, 0.1 shear flows (docs/stiff.md 3.3)", "SVPHSetFromOptions", svph->visc_opening, &svph->visc_opening, NULL));
  PetscCall(PetscOptionsEnum("-svph_energy_split", "Weights of the compatible energy split of a pair's work: owen (Spheral 2013, method.md 5.4), pdv (in proportion to each particle's own |m du/dt| of the mid-step pdV and viscous rate) or adiabatic (owen for a pair that heats; a pair that cools: in proportion to each side's m u)", "SVPHCompatibleEnergy", SVPHEnergySplits, (PetscEnum)svph->energy_split, (PetscEnum *)&svph->energy_split, NULL));
  PetscCall(PetscOptionsReal("-svph_energy_split_cap", "Positivity of the split: a side of a cooling pair pays at most this fraction of its own thermal energy m u per face and step, the rest goes to the other side (both short: in proportion to m u); 0: off", "SVPHCompatibleEnergy", svph->energy_cap, &svph->energy_cap, NULL));
  PetscCheck(svph->energy_cap >= 0.0 && svph->energy_cap <= 1.0, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "-svph_energy_split_cap %g must lie in [0, 1] (0: off)", (double)svph->energy_cap);
  PetscCall(PetscOptionsBool("-svph_compatible_energy", "Compatible (conservative) energy update in the svph TS type", "SVPHSetFromOptions", svph->compatible, &svph->compatible, NULL));
  PetscCall(PetscOptionsString("-svph_report_json", "Write the run report as JSON to this file", "SVPHSetFromOptions", svph->report_json, svph->report_json, sizeof(svph->report_json), NULL));
  PetscCall(PetscViewerDestroy(&svph->particles_viewer));
  PetscCall(PetscOptionsViewer("-svph_particles_view", "Write the final particles: ascii:FILE.csv:ascii_csv or hdf5:FILE.h5", "SVPHParticlesView", &svph->particles_viewer, &svph->particles_format, NULL));
  PetscCall(PetscOptionsString("-svph_voronoi_vtu", "Write the Voronoi dual as VTU cells (3D polyhedra, 2D polygons, 1D lines) PREFIX_NNNNNN.vtu (step NNNNNN: the first, every -svph_voronoi_vtu_interval steps, the final; on N ranks PREFIX_NNNNNN.pvtu and one piece PREFIX_NNNNNN_pRRRR.vtu per rank) and the ParaView collection PREFIX.pvd", "SVPHVoronoiViewVTU", svph->vtu_prefix, svph->vtu_prefix, sizeof(svph->vtu_prefix), &set));
  PetscCheck(!set || svph->vtu_prefix[0], PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONG, "-svph_voronoi_vtu needs a file PREFIX");
  PetscCall(PetscOptionsInt("-svph_voronoi_vtu_interval", "Steps between Voronoi VTU files (0: only the first and the final state)", "SVPHVoronoiViewVTU", svph->vtu_interval, &svph->vtu_interval, NULL));
  PetscCheck(svph->vtu_interval >= 0, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "-svph_voronoi_vtu_interval %" PetscInt_FMT " must be >= 0", svph->vtu_interval);
  PetscCall(SVPHCheckpointSetFromOptions(svph, PetscOptionsObject));
  if (svph->method->ops.setfromoptions) PetscCall(svph->method->ops.setfromoptions(svph->method, svph, PetscOptionsObject));
  PetscOptionsEnd();

  if (!svph->ts) {
    PetscCall(TSCreate(PetscObjectComm((PetscObject)svph), &svph->ts));
    PetscCall(TSSetType(svph->ts, TSSVPH));
    PetscCall(TSSetExactFinalTime(svph->ts, TS_EXACTFINALTIME_MATCHSTEP));
    PetscCall(TSSetMaxSteps(svph->ts, 100000000));
  }
  PetscCall(TSSetMaxTime(svph->ts, svph->problem->t_final));
  {
    TSAdapt adapt;
    PetscCall(TSGetAdapt(svph->ts, &adapt));
    PetscCall(TSAdaptSetType(adapt, TSADAPTNONE)); /* the CFL vote sets every step (pre-step hook) */
  }
  PetscCall(TSSetFromOptions(svph->ts));
  {
    PetscReal tmax;
    PetscCall(TSGetMaxTime(svph->ts, &tmax));
    PetscCheck(tmax >= 0.0, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "-ts_max_time %g must be >= 0 (0: the initial state only)", (double)tmax);
  }
  { /* TSSetFromOptions() gave the SNES a shell DM of its own, handed that DM's DMSNES to the TS's shell DM
       and freed it: the DMSNES still names the freed DM as its owner. TSSetRHSFunction() in SVPHSetUp()
       would then copy the DMSNES (a new object on the communicator: one message tag) unless the swarm
       happens to be allocated at the freed address, which depends on the heap. A rank that skips the copy
       is a tag behind the others and the next two-sided exchange never matches (2-rank Python runs hung).
       Setting the same function again makes that copy here, on every rank, before the swarm exists. */
    SNES snes;
    PetscErrorCode (*f)(SNES, Vec, Vec, void *);
    void *fctx;
    PetscCall(TSGetSNES(svph->ts, &snes));
    PetscCall(SNESGetFunction(snes, NULL, &f, &fctx));
    PetscCall(SNESSetFunction(snes, NULL, f, fctx));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHRHSFunction(TS ts, PetscReal t, Vec X, Vec F, void *ctx)
{
  SVPH      svph = (SVPH)ctx;
  PetscReal dt;

  PetscFunctionBeginUser;
  PetscCall(TSGetTimeStep(ts, &dt));
  PetscCall(SVPHEvaluateRates(svph, t, X, dt, F));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The CFL vote with the growth limit and the final-time clamp (method.md 7.1) */
static PetscErrorCode SVPHPreStep(TS ts)
{
  SVPH      svph;
  PetscReal t, tmax, dt, dtprev;
  Vec       X;

  PetscFunctionBeginUser;
  PetscCall(TSGetApplicationContext(ts, &svph));
  PetscCall(TSGetSolution(ts, &X));
  PetscCall(TSGetTime(ts, &t));
  PetscCall(TSGetMaxTime(ts, &tmax));
  PetscCall(TSGetTimeStep(ts, &dtprev));
  if (!svph->rates_valid) {
    Vec F;
    PetscCall(VecDuplicate(X, &F));
    PetscCall(SVPHEvaluateRates(svph, t, X, 0.0, F));
    PetscCall(VecDestroy(&F));
  }
  PetscCall(SVPHComputeTimeStep(svph, &dt));
  if (svph->steps == 0) {
    if (svph->dt_initial > 0.0) dt = PetscMin(dt, svph->dt_initial);
  } else dt = PetscMin(dt, svph->dt_growth * dtprev);
  svph->dt_vote = dt;
  if (t + dt > tmax || tmax - (t + dt) < 1e-12 * tmax) dt = tmax - t;
  svph->dt_cut = dt; /* SVPHSolveTo(): a chunk that ends on this cut gives the next one the vote to grow from */
  PetscCheck(dt > 0.0 && PetscIsNormalReal(dt), PetscObjectComm((PetscObject)svph), PETSC_ERR_FP, "SVPH: time step %g at t = %g, step %" PetscInt_FMT " is not a positive number", (double)dt, (double)t, svph->steps);
  PetscCall(SVPHCheckTimeStep(svph, t, dt)); /* every TS type: the CFL step itself may have collapsed */
  PetscCall(SVPHStallCheck(svph, PETSC_TRUE, t, dt, 0));
  PetscCall(TSSetTimeStep(ts, dt));
  if (svph->method->ops.prestep) PetscCall(svph->method->ops.prestep(svph));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* After a step, a particle that crossed a periodic side re-enters from the other:
   x <- lo + (x - lo) mod L (positions only; the images and the tessellation follow). */
static PetscErrorCode SVPHWrapPeriodic(SVPH svph, Vec X)
{
  const PetscInt   dim = svph->dim, bs = 2 * dim + 2;
  PetscBool        any, periodic[SVPH_MAX_DIM];
  const PetscReal *blo, *bhi;
  PetscScalar     *x;
  PetscInt         n;

  PetscFunctionBeginUser;
  PetscCall(SVPHDomainHasBoundary(svph->domain, SVPH_BC_PERIODIC, &any));
  if (!any) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(SVPHDomainGetBox(svph->domain, &blo, &bhi));
  for (PetscInt d = 0; d < dim; d++) {
    SVPHBoundaryType bc;
    PetscCall(SVPHDomainGetBoundary(svph->domain, d, 0, &bc));
    periodic[d] = (PetscBool)(bc == SVPH_BC_PERIODIC);
  }
  PetscCall(VecGetLocalSize(X, &n));
  PetscCall(VecGetArray(X, &x));
  for (PetscInt i = 0; i < n / bs; i++)
    for (PetscInt d = 0; d < dim; d++) {
      const PetscReal lo = blo[d], hi = bhi[d], L = hi - lo;
      PetscScalar    *xd = &x[i * bs + d];
      if (periodic[d] && (*xd < lo || *xd >= hi)) *xd = lo + (*xd - lo) - L * PetscFloorReal((*xd - lo) / L);
    }
  PetscCall(VecRestoreArray(X, &x));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Specular reflection at walls after a step: a particle beyond a wall side of the box (round-off, or
   a particle sliding out along it) is mirrored back, x_d -> 2 w - x_d, with its normal velocity
   turned inwards. Its kinetic and thermal energy are unchanged (energy stays exact); the momentum
   change m (v' - v) is booked as wall impulse, so the reported momentum drift stays meaningful. */
static PetscErrorCode SVPHReflectWalls(SVPH svph, Vec X)
{
  const PetscInt   dim = svph->dim, bs = 2 * dim + 2;
  PetscBool        any, wall[SVPH_MAX_DIM][2];
  const PetscReal *blo, *bhi;
  PetscScalar     *x;
  PetscInt         n;

  PetscFunctionBeginUser;
  PetscCall(SVPHDomainHasBoundary(svph->domain, SVPH_BC_WALL, &any));
  if (!any) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(SVPHDomainGetBox(svph->domain, &blo, &bhi));
  PetscCall(SVPHDomainGetWalls(svph->domain, wall));
  PetscCall(VecGetLocalSize(X, &n));
  PetscCall(VecGetArray(X, &x));
  for (PetscInt i = 0; i < n / bs; i++)
    for (PetscInt d = 0; d < dim; d++) {
      PetscScalar *xd = &x[i * bs + d], *vd = &x[i * bs + dim + d];
      for (PetscInt side = 0; side < 2; side++) {
        const PetscReal w = side ? bhi[d] : blo[d], out = side ? *xd - w : w - *xd; /* > 0: beyond */
        if (!wall[d][side] || !(out > 0.0)) continue;
        *xd = 2.0 * w - *xd;
        if (side ? *vd > 0.0 : *vd < 0.0) {
          svph->Ib[d] += -2.0 * svph->p->m[i] * *vd;
          *vd = -*vd;
        }
        svph->nreflect++;
      }
    }
  PetscCall(VecRestoreArray(X, &x));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHPostStep(TS ts)
{
  SVPH svph;
  Vec  X;

  PetscFunctionBeginUser;
  PetscCall(TSGetApplicationContext(ts, &svph));
  PetscCall(TSGetSolution(ts, &X));
  PetscCall(SVPHWrapPeriodic(svph, X));
  PetscCall(SVPHReflectWalls(svph, X));
  if (svph->method->ops.poststep) PetscCall(svph->method->ops.poststep(svph));
  PetscCall(SVPHMigrateStep(svph, X)); /* N ranks: particles go to their owners; X may be replaced */
  PetscCall(SVPHStateFinish(svph, svph->X));
  svph->steps++;
  PetscCall(SVPHProgress(svph, 1));
  PetscCall(SVPHVoronoiVTUSeries(svph, PETSC_FALSE));
  PetscCall(SVPHCheckpointPostStep(svph)); /* -svph_checkpoint: every K steps, and a signal's stop */
  PetscFunctionReturn(PETSC_SUCCESS);
}

const char *const SVPHEnergySplits[] = {"owen", "pdv", "adiabatic", "SVPHEnergySplit", "SVPH_SPLIT_", NULL};
const char *const SVPHVoidClosures[] = {"mirror", "extrapolate", "SVPHVoidClosure", "SVPH_VOID_CLOSURE_", NULL};

/* A domain error, after which TS svph retries the step with dt/2: a negative specific energy or
   density, or a particle beyond a wall or outside the clip polygon or polyhedron (the tessellation of that state
   would fail). The reason is kept in svph->domain_msg for the error raised if every retry fails. */
static PetscErrorCode SVPHFunctionDomainError(TS ts, PetscReal t, Vec X, PetscBool *accept)
{
  SVPH               svph;
  const PetscScalar *x;
  PetscInt           dim, bs, n, npoly, nplane;
  PetscBool          ok = PETSC_TRUE;
  PetscReal          tol;
  const PetscReal   *lo, *hi;

  PetscFunctionBeginUser;
  PetscCall(TSGetApplicationContext(ts, &svph));
  dim = svph->dim;
  bs  = 2 * dim + 2;
  PetscCall(SVPHDomainGetTolerance(svph->domain, &tol));
  PetscCall(SVPHDomainGetPolygon(svph->domain, &npoly, NULL));
  PetscCall(SVPHDomainGetPolyhedron(svph->domain, &nplane, NULL, NULL));
  PetscCall(SVPHDomainGetBox(svph->domain, &lo, &hi));
  PetscCall(VecGetLocalSize(X, &n));
  PetscCall(VecGetArrayRead(X, &x));
  for (PetscInt i = 0; i < n / bs && ok; i++) {
    const PetscScalar *xi = &x[i * bs];
    PetscBool          inside;
    PetscInt           side;
    PetscReal          dist;
    if (!(xi[2 * dim] >= 0.0) || !(xi[2 * dim + 1] > 0.0)) {
      char pos[96];
      if (dim == 1) PetscCall(PetscSNPrintf(pos, sizeof(pos), "%g", (double)xi[0]));
      else if (dim == 2) PetscCall(PetscSNPrintf(pos, sizeof(pos), "(%g, %g)", (double)xi[0], (double)xi[1]));
      else PetscCall(PetscSNPrintf(pos, sizeof(pos), "(%g, %g, %g)", (double)xi[0], (double)xi[1], (double)xi[2]));
      PetscCall(PetscSNPrintf(svph->domain_msg, sizeof(svph->domain_msg), "particle %" PetscInt_FMT " at x = %s has u = %g, rho = %g at t = %g", svph->p->id[i], pos, (double)xi[2 * dim], (double)xi[2 * dim + 1], (double)t));
      svph->domain_id = svph->p->id[i];
      ok              = PETSC_FALSE;
    }
    if (!svph->method->needs_tess || !ok) continue; /* no tessellation inside the step: SVPHReflectWalls() mends it */
    PetscCall(SVPHDomainLocate(svph->domain, SVPH_REGION_DOMAIN, xi, tol, &inside, &side, &dist));
    if (inside) continue;
    if (dim == 2 && npoly) PetscCall(PetscSNPrintf(svph->domain_msg, sizeof(svph->domain_msg), "particle %" PetscInt_FMT " at (%.17g, %.17g) lies %g outside side %" PetscInt_FMT " of the clip polygon at t = %g", svph->p->id[i], (double)xi[0], (double)xi[1], (double)dist, side, (double)t));
    else if (dim == 3 && nplane) PetscCall(PetscSNPrintf(svph->domain_msg, sizeof(svph->domain_msg), "particle %" PetscInt_FMT " at (%.17g, %.17g, %.17g) lies %g outside plane %" PetscInt_FMT " of the clip polyhedron at t = %g", svph->p->id[i], (double)xi[0], (double)xi[1], (double)xi[2], (double)dist, side, (double)t));
    else PetscCall(PetscSNPrintf(svph->domain_msg, sizeof(svph->domain_msg), "particle %" PetscInt_FMT " has crossed a wall: coordinate %" PetscInt_FMT " = %.17g outside [%g, %g] at t = %g", svph->p->id[i], side / 2, (double)xi[side / 2], (double)lo[side / 2], (double)hi[side / 2], (double)t));
    svph->domain_id = svph->p->id[i];
    ok              = PETSC_FALSE;
  }
  PetscCall(VecRestoreArrayRead(X, &x));
  if (!ok) PetscCall(PetscInfo(svph, "Domain error: %s\n", svph->domain_msg));
  PetscCall(MPIU_Allreduce(&ok, accept, 1, MPIU_BOOL, MPI_LAND, PetscObjectComm((PetscObject)svph)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The fields a problem's particles op fills, in the order of SVPHProblemGetFields()'s arguments */
static const char *const ProblemFields[] = {"x", "v", "m", "eps", "rho", "id", "mat"};

/*@C
   SVPHProblemGetFields - the swarm fields a problem's particles op fills: positions and velocities
   (dim per particle), mass, specific thermal energy eps, density, global id and material id

   Not Collective

   Level: developer

.seealso: `SVPHProblemRestoreFields()`, `SVPHProblemRegister()`
@*/
PetscErrorCode SVPHProblemGetFields(SVPH svph, PetscReal **x, PetscReal **v, PetscReal **m, PetscReal **eps, PetscReal **rho, PetscInt **id, PetscInt **mat)
{
  void **a[] = {(void **)x, (void **)v, (void **)m, (void **)eps, (void **)rho, (void **)id, (void **)mat};

  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < 7; k++) PetscCall(DMSwarmGetField(svph->swarm, ProblemFields[k], NULL, NULL, a[k]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHProblemRestoreFields - returns the fields of SVPHProblemGetFields()

   Level: developer
@*/
PetscErrorCode SVPHProblemRestoreFields(SVPH svph, PetscReal **x, PetscReal **v, PetscReal **m, PetscReal **eps, PetscReal **rho, PetscInt **id, PetscInt **mat)
{
  void **a[] = {(void **)x, (void **)v, (void **)m, (void **)eps, (void **)rho, (void **)id, (void **)mat};

  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < 7; k++) PetscCall(DMSwarmRestoreField(svph->swarm, ProblemFields[k], NULL, NULL, a[k]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* which optional field groups of SVPHFieldTable this run registers */
static void FieldNeeds(SVPH svph, PetscBool need[])
{
  need[SVPH_FIELD_ALWAYS]       = PETSC_TRUE;
  need[SVPH_FIELD_CELLPRESSURE] = (PetscBool)(svph->fcellpressure > 0.0);
}

static PetscErrorCode SVPHSwarmCreate(SVPH svph)
{
  PetscBool need[2];

  PetscFunctionBeginUser;
  PetscCall(DMCreate(PetscObjectComm((PetscObject)svph), &svph->swarm));
  PetscCall(PetscObjectSetName((PetscObject)svph->swarm, "particles"));
  PetscCall(DMSetType(svph->swarm, DMSWARM));
  PetscCall(DMSetDimension(svph->swarm, svph->dim));
  PetscCall(DMSwarmSetType(svph->swarm, DMSWARM_BASIC));
  FieldNeeds(svph, need);
  PetscCall(SVPHHistorySize(svph, &svph->nhistory));
  PetscCall(SVPHParticlesRegister(svph->swarm, svph->dim, need, svph->nhistory));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHSwarmSync - gives the DMSwarm back with exactly the local particles and their current fields
   (closes the particle store; the solver reopens it when it next computes)

   Level: intermediate
@*/
PetscErrorCode SVPHSwarmSync(SVPH svph)
{
  PetscFunctionBeginUser;
  if (svph->p) PetscCall(SVPHParticlesClose(svph->p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHStateCreate - a new packed state vector for the current local particles (bs 2 dim + 2, named
   "state"), filled from the particle fields (SVPHStatePack())

   Collective

   Level: developer
@*/
PetscErrorCode SVPHStateCreate(SVPH svph, Vec *X)
{
  const PetscInt bs = 2 * svph->dim + 2;

  PetscFunctionBeginUser;
  PetscCall(VecCreateMPI(PetscObjectComm((PetscObject)svph), svph->p->nlocal * bs, PETSC_DETERMINE, X));
  PetscCall(VecSetBlockSize(*X, bs));
  PetscCall(PetscObjectSetName((PetscObject)*X, "state"));
  PetscCall(SVPHStatePack(svph, *X));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHStatePack - writes x, v, eps, rho of the local particles into the packed state X (bs 2 dim + 2)

   Level: developer
@*/
PetscErrorCode SVPHStatePack(SVPH svph, Vec X)
{
  SVPHParticles  p   = svph->p;
  const PetscInt dim = svph->dim, bs = 2 * dim + 2;
  PetscScalar   *x;

  PetscFunctionBeginUser;
  PetscCall(SVPHParticlesOpen(p));
  PetscCall(VecGetArrayWrite(X, &x));
  for (PetscInt i = 0; i < p->nlocal; i++) {
    for (PetscInt d = 0; d < dim; d++) {
      x[i * bs + d]       = p->x[i * dim + d];
      x[i * bs + dim + d] = p->v[i * dim + d];
    }
    x[i * bs + 2 * dim]     = p->eps[i];
    x[i * bs + 2 * dim + 1] = p->rho[i];
  }
  PetscCall(VecRestoreArrayWrite(X, &x));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHSetUp - builds the particles from the problem, the first tessellation and the TS

   Collective

   Level: intermediate

.seealso: `SVPHSetFromOptions()`, `SVPHSolve()`
@*/
PetscErrorCode SVPHSetUp(SVPH svph)
{
  PetscInt nl;

  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  if (svph->setupcalled) PetscFunctionReturn(PETSC_SUCCESS);
  if (!svph->problem) PetscCall(SVPHSetFromOptions(svph));
  svph->heap0 = SVPHHeapInUse();
  PetscCall(SVPHReportMark(svph)); /* the report's timings: this run's events, not the process's */
  PetscCall(PetscLogStagePush(SVPH_StageSetup));
  svph->phase = SVPH_PHASE_SETUP;
  PetscCall(svph->problem->ops.setup(svph->problem, svph)); /* sets the domain */
  PetscCall(SVPHDomainSetUp(svph->domain));
  PetscCall(SVPHSwarmCreate(svph));
  PetscCall(svph->problem->ops.particles(svph->problem, svph));
  if (svph->custom) PetscCall(SVPHCustomParticlesApply(svph)); /* the caller's particles in the problem's domain */
  {
    PetscBool need[2];
    FieldNeeds(svph, need);
    PetscCall(SVPHParticlesCreate(svph->swarm, svph->dim, need, &svph->p));
  }
  nl = svph->p->nlocal;
  /* the fields the problem does not fill start at zero (the smoothing and the tessellation set them) */
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    PetscBool filled = PETSC_FALSE;
    void     *a      = SVPHParticlesFieldArray(svph->p, k);
    for (PetscInt j = 0; j < 7; j++) {
      PetscBool eq;
      PetscCall(PetscStrcmp(SVPHFieldTable[k].name, ProblemFields[j], &eq));
      filled = (PetscBool)(filled || eq);
    }
    if (a && !filled) PetscCall(PetscMemzero(a, (size_t)(nl * SVPHFieldBlockSize(&SVPHFieldTable[k], svph->dim)) * (SVPHFieldTable[k].type == PETSC_INT ? sizeof(PetscInt) : sizeof(PetscReal))));
  }
  for (PetscInt i = 0; i < nl; i++) { /* the starting smoothing scale n_h dx, dx = (m/rho)^{1/nu}: the first void rule reads it */
    const PetscInt  dim = svph->dim;
    const PetscReal dx  = PetscPowReal(svph->p->m[i] / svph->p->rho[i], 1.0 / dim), h = PetscMin(PetscMax(svph->nperh * dx, svph->hmin), svph->hmax);
    svph->p->h[i] = h;
    for (PetscInt d = 0; d < dim * dim; d++) svph->p->H[i * dim * dim + d] = 0.0;
    for (PetscInt d = 0; d < dim; d++) svph->p->H[i * dim * dim + d * dim + d] = 1.0 / h;
  }
  if (svph->jitter > 0.0) { /* random displacement by a fraction of the local spacing (m/rho)^(1/dim) */
    PetscRandom rnd;
    PetscCall(PetscRandomCreate(PETSC_COMM_SELF, &rnd));
    PetscCall(PetscRandomSetInterval(rnd, -1.0, 1.0));
    PetscCall(PetscRandomSetSeed(rnd, (unsigned long)svph->jitter_seed));
    PetscCall(PetscRandomSeed(rnd));
    for (PetscInt i = 0; i < nl; i++) {
      const PetscReal dx = PetscPowReal(svph->p->m[i] / svph->p->rho[i], 1.0 / svph->dim);
      for (PetscInt d = 0; d < svph->dim; d++) {
        PetscReal r;
        PetscCall(PetscRandomGetValueReal(rnd, &r));
        svph->p->x[i * svph->dim + d] += svph->jitter * dx * r;
      }
    }
    PetscCall(PetscRandomDestroy(&rnd));
  }
  for (PetscInt i = 0; i < nl; i++) {
    PetscCheck(svph->p->m[i] > 0.0 && svph->p->rho[i] > 0.0 && svph->p->eps[i] >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Problem %s: particle %" PetscInt_FMT " at x = %g has m = %g, rho = %g, u = %g (need m > 0, rho > 0, u >= 0)", svph->problem->type, svph->p->id[i], (double)svph->p->x[i * svph->dim], (double)svph->p->m[i], (double)svph->p->rho[i], (double)svph->p->eps[i]);
  }
  PetscCall(SVPHEOSCheckMaterials(svph->eos, nl, svph->p->mat, svph->p->id)); /* the EOS ops index by mat unchecked */
  if (svph->restart_file[0]) PetscCall(SVPHCheckpointLoadScene(svph)); /* -svph_restart: the checkpoint's particles and layout */
  else PetscCall(SVPHPartitionInitial(svph)); /* N ranks: each keeps its share of the scene, by space */
  nl = svph->p->nlocal;
  PetscCall(SVPHStateCreate(svph, &svph->X));
  if (svph->voids && svph->method->needs_tess && svph->dim >= 2) {
    /* the void rule reads the smoothing tensors: the first ones come from the cells without voids (on
       any number of ranks: SVPHStateUpdate() restores them if it tessellates twice) */
    svph->voids = PETSC_FALSE;
    PetscCall(SVPHStateUpdate(svph, svph->X));
    svph->voids = PETSC_TRUE;
  }
  PetscCall(SVPHStateUpdate(svph, svph->X));
  if (svph->mass_from_volume && !svph->restart) { /* m_i = rho_i V_i, then the state again with these masses */
    for (PetscInt i = 0; i < nl; i++) svph->p->m[i] = svph->p->rho[i] * svph->p->vol[i];
    PetscCall(SVPHStateUpdate(svph, svph->X));
  }
  if (svph->density == SVPH_DENSITY_INTEGRATE && svph->method->ops.initialdensity && !svph->restart) PetscCall(svph->method->ops.initialdensity(svph, svph->X));
  PetscCall(SVPHTotals(svph, &svph->M0, svph->P0, &svph->E0));
  PetscCall(TSSetApplicationContext(svph->ts, svph));
  PetscCall(TSSetDM(svph->ts, svph->swarm));
  PetscCall(TSSetSolution(svph->ts, svph->X));
  PetscCall(TSSetRHSFunction(svph->ts, NULL, SVPHRHSFunction, svph));
  PetscCall(TSSetPreStep(svph->ts, SVPHPreStep));
  PetscCall(TSSetPostStep(svph->ts, SVPHPostStep));
  PetscCall(TSSetFunctionDomainError(svph->ts, SVPHFunctionDomainError));
  PetscCall(TSSetTimeStep(svph->ts, svph->dt_initial > 0 ? svph->dt_initial : 1.0));
  PetscCall(TSSetUp(svph->ts));
  if (svph->restart) PetscCall(SVPHCheckpointRestore(svph)); /* the checkpoint's state over the set-up's */
  PetscCall(PetscLogStagePop());
  svph->phase       = SVPH_PHASE_SOLVE;
  svph->setupcalled = PETSC_TRUE;
  PetscCall(PetscObjectViewFromOptions((PetscObject)svph, NULL, "-svph_view"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The first state's outputs, and the run's end and step bound, once per run */
static PetscErrorCode SVPHSolveStart(SVPH svph)
{
  PetscFunctionBeginUser;
  if (svph->started) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(TSGetMaxTime(svph->ts, &svph->t_end));
  PetscCall(TSGetMaxSteps(svph->ts, &svph->max_steps_run));
  PetscCall(PetscLogStagePush(SVPH_StageOutput));
  PetscCall(SVPHVoronoiVTUSeries(svph, PETSC_TRUE)); /* the first state */
  PetscCall(PetscLogStagePop());
  svph->started = PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHSolveTo - advances the run to the stop time t_stop or by steps more steps, whichever comes first,
   then builds the report of the state reached; at the run's final time it also writes the outputs

   Collective

   Input Parameters:
+  svph - the solver
.  t_stop - the time to stop at (the last step is cut to land on it, as on the final time); PETSC_DETERMINE:
            the run's final time (-ts_max_time, default from the problem); a time beyond it extends the run
-  steps - the most steps to take in this call; PETSC_DETERMINE: no bound (but -ts_max_steps for the run)

   Notes:
   A run may be advanced in chunks (a steering script looks at the fields in between). A chunk that ends
   on a step count continues exactly as the uninterrupted run: its particles at the end are bitwise the
   same. A chunk that ends on a time cuts one step to land on it, and the next chunk's first step grows
   from the cut step's CFL vote (-svph_dt_growth), not from the cut, so that only that one step differs
   from the uninterrupted sequence. The report after each chunk scores the state reached (errors against
   the exact solution at that time), with the wall time and the event timings of all chunks so far. The
   outputs of the run's end (-svph_particles_view, the final -svph_voronoi_vtu file, -svph_report_json, the
   final checkpoint) are written when the run reaches its final time, or when it stops with an error.

   A run that stops (the stall guard, a step collapsed or rejected -ts_svph_max_rejections times, a TS
   failure, a non-finite state) raises PETSC_ERR_NOT_CONVERGED or PETSC_ERR_FP after building the report
   and writing the run's end outputs of the state reached (on N ranks, when every rank stopped: the
   collective checks; one rank's non-finite state returns at once); SVPHGetDivergence() then gives its
   time, step and the particle named in the message. Such a run cannot continue.

   Level: intermediate

.seealso: `SVPHSolve()`, `SVPHGetDivergence()`, `SVPHReportGetJSON()`
@*/
PetscErrorCode SVPHSolveTo(SVPH svph, PetscReal t_stop, PetscInt steps)
{
  PetscLogDouble    t0, t1, wall;
  TSConvergedReason reason;
  PetscReal         t;
  PetscInt          step0, nsteps;
  PetscBool         end, stopped;
  PetscMPIInt       size;
  PetscErrorCode    ierr;

  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  PetscCall(SVPHSetUp(svph));
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)svph), &size));
  PetscCheck(!svph->diverged, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "SVPHSolveTo: the run stopped at step %" PetscInt_FMT ", t = %g; it cannot continue", svph->fail_step, (double)svph->fail_t);
  PetscCall(SVPHSolveStart(svph));
  PetscCall(TSGetTime(svph->ts, &t));
  if (t_stop == (PetscReal)PETSC_DETERMINE) t_stop = svph->t_end;
  PetscCheck(PetscIsNormalReal(t_stop) || t_stop == 0.0, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "SVPHSolveTo: stop time %g is not a finite number", (double)t_stop);
  PetscCheck(t_stop >= t, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "SVPHSolveTo: stop time %g lies before the current time %g (step %" PetscInt_FMT ")", (double)t_stop, (double)t, svph->steps);
  PetscCheck(steps == PETSC_DETERMINE || steps >= 0, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_OUTOFRANGE, "SVPHSolveTo: step count %" PetscInt_FMT " must be >= 0 (PETSC_DETERMINE: no bound)", steps);
  if (t_stop > svph->t_end) svph->t_end = t_stop; /* the run goes on to this later time */
  if (svph->json && (steps == 0 || t_stop - t <= 1e-12 * PetscAbsReal(svph->t_end))) PetscFunctionReturn(PETSC_SUCCESS); /* nothing to advance: the report (and the swarm) stand */
  PetscCall(SVPHParticlesOpen(svph->p)); /* a chunk before gave the fields back to the swarm (SVPHSwarmSync()) */
  if (svph->vol_run) { /* and its report tessellated a method that does not: the run goes on with its own volumes */
    PetscCall(PetscArraycpy(svph->p->vol, svph->vol_run, svph->p->nlocal));
    PetscCall(PetscFree(svph->vol_run));
  }
  PetscCall(TSGetStepNumber(svph->ts, &step0));
  PetscCall(TSSetMaxTime(svph->ts, t_stop));
  PetscCall(TSSetMaxSteps(svph->ts, steps == PETSC_DETERMINE ? svph->max_steps_run : PetscMin(svph->max_steps_run, step0 + steps)));
  PetscCall(PetscLogStagePush(SVPH_StageSolve));
  PetscCall(PetscTime(&t0));
  PetscCall(SVPHProgress(svph, 0));
  /* the TS's own solution (TSSetSolution() in SVPHSetUp()): a migration replaces it by a vector of the
     new layout (svph->X), which TSSolve(ts, X) would try to copy back into the old X */
  PetscCall(SVPHCheckpointSignals(svph, PETSC_TRUE)); /* -svph_checkpoint: SIGINT/SIGTERM stop after a step, with a checkpoint */
  ierr = TSSolve(svph->ts, NULL);
  PetscCall(SVPHCheckpointSignals(svph, PETSC_FALSE));
  PetscCall(PetscTime(&t1));
  PetscCall(TSSetMaxTime(svph->ts, svph->t_end));
  PetscCall(TSSetMaxSteps(svph->ts, svph->max_steps_run));
  PetscCall(TSGetConvergedReason(svph->ts, &reason));
  PetscCall(TSGetTime(svph->ts, &t));
  stopped = (PetscBool)(ierr == PETSC_ERR_NOT_CONVERGED || ierr == PETSC_ERR_FP || (!ierr && reason < 0));
  if (stopped) { /* the run stopped: record where (SVPHGetDivergence()) */
    svph->diverged  = PETSC_TRUE;
    svph->fail_t    = t;
    svph->fail_step = svph->steps;
  }
  PetscCall(PetscLogStagePop());
  /* a stop every rank raised (the stall guard, a collapsed or rejected step: collective checks) still gets
     its report and outputs, as a finished run; any other error (e.g. one rank's non-finite state) returns now */
  if (ierr && !(ierr == PETSC_ERR_NOT_CONVERGED || (ierr == PETSC_ERR_FP && size == 1))) PetscCall(ierr);
  PetscCall(SVPHProgress(svph, 2));
  wall = t1 - t0;
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &wall, 1, MPI_DOUBLE, MPI_MAX, PetscObjectComm((PetscObject)svph))); /* the slowest rank's: one report on every rank */
  svph->wall += wall;
  svph->solved = PETSC_TRUE;
  /* a chunk cut its last step to land on t_stop: the next chunk grows from that step's vote */
  if (!stopped && t < svph->t_end && svph->steps > 0) { /* (not after the run's end: a checkpoint holds the step taken) */
    PetscReal dt;
    PetscCall(TSGetTimeStep(svph->ts, &dt));
    if (dt == svph->dt_cut && svph->dt_vote > dt) PetscCall(TSSetTimeStep(svph->ts, svph->dt_vote));
  }
  PetscCall(TSGetStepNumber(svph->ts, &nsteps));
  end = (PetscBool)(stopped || svph->interrupted || t >= svph->t_end - 1e-12 * PetscAbsReal(svph->t_end) || nsteps >= svph->max_steps_run); /* the run's end: its final time, -ts_max_steps, a signal, a stop */
  PetscCall(PetscLogStagePush(SVPH_StageOutput));
  if (end && !ierr) PetscCall(SVPHCheckpointFinal(svph)); /* the final checkpoint; the error of a run a signal stopped */
  PetscCall(SVPHReportBuild(svph));
  if (end) {
    if (svph->particles_viewer) PetscCall(SVPHParticlesView(svph, svph->particles_viewer));
    PetscCall(SVPHVoronoiVTUSeries(svph, PETSC_TRUE)); /* the final state */
    if (svph->report_json[0]) {
      FILE *fp;
      PetscCall(PetscFOpen(PetscObjectComm((PetscObject)svph), svph->report_json, "w", &fp));
      PetscCall(PetscFPrintf(PetscObjectComm((PetscObject)svph), fp, "%s\n", svph->json));
      PetscCall(PetscFClose(PetscObjectComm((PetscObject)svph), fp));
    }
  }
  PetscCall(SVPHSwarmSync(svph)); /* the swarm holds the current local particles */
  PetscCall(PetscLogStagePop());
  if (ierr) PetscCallMPI(MPI_Barrier(PetscObjectComm((PetscObject)svph))); /* every rank's files are closed before any rank's error may end the job (the executable aborts on N ranks) */
  PetscCall(ierr); /* the stop's own error, after its report and outputs */
  PetscCheck(reason >= 0, PetscObjectComm((PetscObject)svph), PETSC_ERR_NOT_CONVERGED, "SVPH: TS stopped with reason %s at step %" PetscInt_FMT "; the report up to that point was written", TSConvergedReasons[reason], svph->steps);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHSolve - integrates to the final time (-ts_max_time, default from the problem), then builds
   the report (errors against the exact solution, drifts, timings) and writes the requested outputs

   Collective

   Notes:
   SVPHSolveTo(svph, PETSC_DETERMINE, PETSC_DETERMINE): after a run advanced in chunks, the rest of it.

   Level: beginner

.seealso: `SVPHSolveTo()`, `SVPHReportView()`, `SVPHReportGetJSON()`
@*/
PetscErrorCode SVPHSolve(SVPH svph)
{
  PetscFunctionBeginUser;
  PetscCall(SVPHSolveTo(svph, PETSC_DETERMINE, PETSC_DETERMINE));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetDivergence - whether the run stopped (SVPHSolveTo() raised PETSC_ERR_NOT_CONVERGED or
   PETSC_ERR_FP: the stall guard, a collapsed or rejected step, a TS failure, a non-finite state), and where

   Not Collective

   Output Parameters:
+  diverged - PETSC_TRUE if it stopped
.  t - the time reached
.  step - the steps taken
-  id - the particle the error names (the one limiting the step, or whose state was rejected); -1 if none

   Level: intermediate

.seealso: `SVPHSolveTo()`
@*/
PetscErrorCode SVPHGetDivergence(SVPH svph, PetscBool *diverged, PetscReal *t, PetscInt *step, PetscInt *id)
{
  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  if (diverged) *diverged = svph->diverged;
  if (t) *t = svph->fail_t;
  if (step) *step = svph->fail_step;
  if (id) *id = svph->diverged ? svph->fail_id : -1;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHView - prints every chosen type and parameter (-svph_view)

   Collective

   Level: beginner
@*/
PetscErrorCode SVPHView(SVPH svph, PetscViewer viewer)
{
  PetscBool iascii;

  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  if (!viewer) PetscCall(PetscViewerASCIIGetStdout(PetscObjectComm((PetscObject)svph), &viewer));
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &iascii));
  if (!iascii) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscObjectPrintClassNamePrefixType((PetscObject)svph, viewer));
  PetscCall(PetscViewerASCIIPushTab(viewer));
  PetscCall(PetscViewerASCIIPrintf(viewer, "Dimension %" PetscInt_FMT ", %" PetscInt_FMT " particles\n", svph->dim, svph->n_global));
  if (svph->problem) {
    PetscCall(PetscViewerASCIIPrintf(viewer, "Problem: %s, t_final %g\n", svph->problem->type, (double)svph->problem->t_final));
    if (svph->problem->ops.view) {
      PetscCall(PetscViewerASCIIPushTab(viewer));
      PetscCall(svph->problem->ops.view(svph->problem, viewer));
      PetscCall(PetscViewerASCIIPopTab(viewer));
    }
    PetscCall(SVPHDomainView(svph->domain, viewer));
  }
  if (svph->method && svph->method->ops.view) PetscCall(svph->method->ops.view(svph->method, svph, viewer));
  if (svph->kernel) PetscCall(PetscViewerASCIIPrintf(viewer, "Kernel: %s (kappa %g), n_h %g, h in [%g, %g] (%" PetscInt_FMT " bound activations)\n", svph->kernel->type, (double)svph->kernel->kappa, (double)svph->nperh, (double)svph->hmin, (double)svph->hmax, svph->hclamp));
  if (svph->eos && svph->eos->ops.view) PetscCall(svph->eos->ops.view(svph->eos, viewer));
  if (svph->visc && svph->visc->ops.view) PetscCall(svph->visc->ops.view(svph->visc, viewer));
  if (svph->method) {
    char scale[160];
    PetscCall(SVPHDtLengthDescribe(svph, scale, sizeof(scale)));
    PetscCall(PetscViewerASCIIPrintf(viewer, "Time step: cfl %g, length scale %s, growth %g, initial cap %g; compatible energy %s\n", (double)svph->cfl, scale, (double)svph->dt_growth, (double)svph->dt_initial, PetscBools[svph->compatible]));
  }
  if (svph->vtu_prefix[0]) {
    PetscMPIInt size;
    PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)svph), &size));
    if (size == 1) PetscCall(PetscViewerASCIIPrintf(viewer, "Voronoi VTU: %s_NNNNNN.vtu and %s.pvd, the first and the final state, every %" PetscInt_FMT " steps (0: none between)\n", svph->vtu_prefix, svph->vtu_prefix, svph->vtu_interval));
    else PetscCall(PetscViewerASCIIPrintf(viewer, "Voronoi VTU: %s_NNNNNN.pvtu (pieces %s_NNNNNN_pRRRR.vtu, one per rank) and %s.pvd, the first and the final state, every %" PetscInt_FMT " steps (0: none between)\n", svph->vtu_prefix, svph->vtu_prefix, svph->vtu_prefix, svph->vtu_interval));
  }
  if (svph->ts) {
    TSType tstype;
    PetscCall(TSGetType(svph->ts, &tstype));
    PetscCall(PetscViewerASCIIPrintf(viewer, "TS type: %s\n", tstype));
  }
  PetscCall(PetscViewerASCIIPopTab(viewer));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHDestroy - destroys the solver and everything it owns

   Collective

   Level: beginner
@*/
PetscErrorCode SVPHDestroy(SVPH *svph)
{
  SVPH s;

  PetscFunctionBeginUser;
  if (!*svph) PetscFunctionReturn(PETSC_SUCCESS);
  s = *svph;
  if (--((PetscObject)s)->refct > 0) {
    *svph = NULL;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(SVPHKernelDestroy(&s->kernel));
  PetscCall(SVPHEOSDestroy(&s->eos));
  PetscCall(SVPHViscosityDestroy(&s->visc));
  PetscCall(SVPHMethodDestroy(&s->method));
  PetscCall(SVPHProblemDestroy(&s->problem));
  PetscCall(TSDestroy(&s->ts));
  PetscCall(DMDestroy(&s->swarm));
  PetscCall(VecDestroy(&s->X));
  PetscCall(PetscFree(s->split));
  PetscCall(PetscFree(s->preach));
  PetscCall(PetscFree(s->wreach));
  PetscCall(PetscFree(s->xbuilt));
  PetscCall(SVPHCustomDestroy(&s->custom));
  PetscCall(PetscFree(s->hsave));
  PetscCall(PetscFree(s->vol_run));
  PetscCall(SVPHParticlesDestroy(&s->p));
  PetscCall(SVPHTessDestroy(&s->tess));
  PetscCall(SVPHCellListDestroy(&s->cl));
  PetscCall(SVPHInteractionsDestroy(&s->ia));
  PetscCall(PetscFree6(s->a, s->xdot, s->udot, s->rhodot, s->G, s->qmax));
  PetscCall(PetscFree(s->work));
  PetscCall(PetscFree(s->nbr));
  PetscCall(PetscFree(s->json));
  PetscCall(SVPHDomainDestroy(&s->domain));
  PetscCall(PetscViewerDestroy(&s->particles_viewer));
  PetscCall(PetscFree2(s->vtu_time, s->vtu_step));
  PetscCall(SVPHCheckpointDestroy(s));
  PetscCall(PetscHeaderDestroy(svph));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHGetTS(SVPH svph, TS *ts)
{
  PetscFunctionBeginUser;
  *ts = svph->ts;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetSwarm - the DMSwarm that owns the particle fields (SVPHFieldTable names: x, v, rho, P, eps, m,
   vol, h, H, cs, id, mat), holding exactly the local particles

   Notes:
   The solver gives the fields back to the swarm before returning it (SVPHSwarmSync()), so that
   DMSwarmGetField() works on it; the solver takes them again when it next computes.

   Level: intermediate
@*/
PetscErrorCode SVPHGetSwarm(SVPH svph, DM *dm)
{
  PetscFunctionBeginUser;
  PetscCall(SVPHSwarmSync(svph));
  *dm = svph->swarm;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetTessellation - the Voronoi dual of the current state as a DMPlex (cells -> faces (-> edges) ->
   vertices, coordinates set, cell types set by hand), the local cells first in particle order

   Output Parameter:
.  dm - the plex, owned by the solver and valid until the next tessellation (take a reference to keep it)

   Notes:
   In 2D and 3D the plex is built on the first call after a tessellation (no step reads it), and reused when
   the topology equals that of the previous plex.

   Level: intermediate

.seealso: `SVPHGetGeometry()`, `SVPHGetFaces()`
@*/
PetscErrorCode SVPHGetTessellation(SVPH svph, DM *dm)
{
  PetscFunctionBeginUser;
  if (svph->setupcalled) PetscCall(SVPHTessGetPlex(svph, NULL)); /* 2D and 3D build the plex on demand */
  *dm = svph->tess.plex;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHGetDimension(SVPH svph, PetscInt *dim)
{
  PetscFunctionBeginUser;
  *dim = svph->dim;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHGetLocalSize(SVPH svph, PetscInt *n)
{
  PetscFunctionBeginUser;
  PetscCheck(svph->p, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() first");
  *n = svph->p->nlocal;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetCellGeometry - the Voronoi cell volumes and centroids of the local particles

   Level: intermediate
@*/
PetscErrorCode SVPHGetCellGeometry(SVPH svph, const PetscReal **vol, const PetscReal **cen)
{
  PetscFunctionBeginUser;
  PetscCheck(svph->tess.vol, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "No tessellation yet");
  if (vol) *vol = svph->tess.vol;
  if (cen) *cen = svph->tess.cen;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetFaces - the face list of the current tessellation: cells a (local) and b (generator or -1), area vectors, face points

   Level: intermediate
@*/
PetscErrorCode SVPHGetFaces(SVPH svph, PetscInt *nf, const PetscInt **fa, const PetscInt **fb, const PetscReal **fA, const PetscReal **fx)
{
  PetscFunctionBeginUser;
  *nf = svph->tess.nface;
  if (fa) *fa = svph->tess.fa;
  if (fb) *fb = svph->tess.fb;
  if (fA) *fA = svph->tess.fA;
  if (fx) *fx = svph->tess.fx;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetParticleField - a real particle field of the local particles by its table name (x, v, rho, P,
   eps, m, vol, h, H, cs, Pcell), its block size and a pointer valid until the solver next computes

   Level: intermediate
@*/
PetscErrorCode SVPHGetParticleField(SVPH svph, const char name[], PetscInt *bs, const PetscReal **a)
{
  PetscInt k;

  PetscFunctionBeginUser;
  PetscCheck(svph->p, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() before SVPHGetParticleField()");
  PetscCall(SVPHParticlesFindField(name, &k));
  PetscCheck(SVPHFieldTable[k].type == PETSC_REAL, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "Particle field \"%s\" holds integers: use SVPHGetParticleIntField()", name);
  PetscCheck(svph->p->registered[k], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "Particle field \"%s\" is not used by this run", name);
  PetscCall(SVPHParticlesOpen(svph->p));
  *bs = SVPHFieldBlockSize(&SVPHFieldTable[k], svph->dim);
  *a  = (const PetscReal *)SVPHParticlesFieldArray(svph->p, k);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHGetParticleIntField - an integer particle field of the local particles by its table name (id, mat)

   Level: intermediate
@*/
PetscErrorCode SVPHGetParticleIntField(SVPH svph, const char name[], const PetscInt **a)
{
  PetscInt k;

  PetscFunctionBeginUser;
  PetscCheck(svph->p, PetscObjectComm((PetscObject)svph), PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() before SVPHGetParticleIntField()");
  PetscCall(SVPHParticlesFindField(name, &k));
  PetscCheck(SVPHFieldTable[k].type == PETSC_INT, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "Particle field \"%s\" holds reals: use SVPHGetParticleField()", name);
  PetscCall(SVPHParticlesOpen(svph->p));
  *a = (const PetscInt *)SVPHParticlesFieldArray(svph->p, k);
  PetscFunctionReturn(PETSC_SUCCESS);
}
