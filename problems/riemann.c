/* riemann.c - the Riemann problem: any left/right state of an ideal gas, diaphragm, domain; presets
   for classic Sod (Toro test 1) and the talk's Sod (method.md 9.1); 1D, or 2D/3D as the planar tube of
   method.md 9.2 (walls in x, periodic in y and z); scored against the exact 1D solution along x
   (Toro ch. 4, src/exact/riemannexact.c). */
#include <svph/private/svphimpl.h>
#include <svph/private/riemannexact.h>

typedef struct {
  PetscReal        rhoL, vL, PL, rhoR, vR, PR, x0, xmin, xmax;
  PetscReal        elo, ehi; /* -svph_riemann_error_xmin/_xmax: the scored x range (default: every particle) */
  PetscBool        three;    /* 1D: a third state (rho_r2, v_r2, P_r2) beyond x1 (Woodward-Colella); no exact solution */
  PetscReal        x1, rhoR2, vR2, PR2;
  PetscBool        equal_mass;
  SVPHBoundaryType bc;
  SVPHRiemannExact rs;
  /* 2D/3D: y (and z) in [0, ly], periodic; two cell-centred lattices nxl x nyl^(dim-1) (left) and
     nxr x nyr^(dim-1) (right) */
  PetscInt  dim, nx, ny;        /* -svph_riemann_dim, _nx (columns, both sides), _ny (rows of the left lattice per transverse axis) */
  PetscReal ly, ly_opt;         /* the height (and depth) in use; -svph_riemann_ly (0: nyl left x-spacings) */
  PetscInt  nxl, nxr, nyl, nyr; /* the two lattices */
} Problem_Riemann;

/* The particles of one lattice column: ny rows on each of the dim - 1 transverse axes */
static inline PetscInt RiemannColumn(PetscInt dim, PetscInt ny)
{
  return dim == 3 ? ny * ny : ny;
}

/* The 2D/3D lattices. Equal spacing: nx columns split by length (the 1D rule), ny rows per transverse
   axis on both sides. Equal mass: the right lattice has nyr = round(ny (rhoR/rhoL)^(1/dim)) rows (the
   spacing ratio of equal masses on square or cubic cells), and the nx columns are split so that
   nxl nyl^(dim-1) / (nxr nyr^(dim-1)) = ML / MR (the 1D rule with the mass per column). The default
   height makes the left cells square (cubic). */
static PetscErrorCode RiemannLattice(Problem_Riemann *r)
{
  const PetscReal LL = r->x0 - r->xmin, LR = r->xmax - r->x0, q = r->rhoR / r->rhoL;

  PetscFunctionBeginUser;
  r->nyl = r->ny;
  r->nyr = r->equal_mass ? PetscMax(1, (PetscInt)PetscFloorReal(0.5 + r->ny * (r->dim == 2 ? PetscSqrtReal(q) : PetscPowReal(q, 1.0 / r->dim)))) : r->ny;
  if (r->equal_mass) {
    const PetscReal wl = r->rhoL * LL / RiemannColumn(r->dim, r->nyl), wr = r->rhoR * LR / RiemannColumn(r->dim, r->nyr);
    r->nxl = (PetscInt)PetscFloorReal(0.5 + r->nx * wl / (wl + wr));
  } else r->nxl = (PetscInt)PetscFloorReal(0.5 + r->nx * LL / (LL + LR));
  r->nxl = PetscMin(PetscMax(r->nxl, 1), r->nx - 1);
  r->nxr = r->nx - r->nxl;
  r->ly  = r->ly_opt > 0.0 ? r->ly_opt : r->nyl * LL / r->nxl;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscBool SVPHProblemInErrorRegion_Riemann(SVPHProblem pr, PetscInt dim, const PetscReal x[], PetscReal t)
{
  Problem_Riemann *r = (Problem_Riemann *)pr->data;
  return (PetscBool)(x[0] >= r->elo && x[0] <= r->ehi);
}

static PetscErrorCode SVPHProblemExact_Riemann(SVPHProblem, PetscInt, const PetscReal[], PetscReal, PetscReal *, PetscReal[], PetscReal *, PetscReal *);

static const char *const RiemannPresets[] = {"sod", "sod_talk", "custom", "RiemannPreset", "", NULL};

static PetscErrorCode SVPHProblemSetFromOptions_Riemann(SVPHProblem pr, SVPH svph, PetscOptionItems *PetscOptionsObject)
{
  Problem_Riemann *r      = (Problem_Riemann *)pr->data;
  PetscEnum        preset = (PetscEnum)0;
  PetscReal        gamma  = 1.4;
  PetscBool        bcset, nset;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(PetscOptionsObject->options, PetscOptionsObject->prefix, "-svph_problem_n", &nset));
  PetscOptionsHeadBegin(PetscOptionsObject, "Riemann problem");
  PetscCall(PetscOptionsEnum("-svph_riemann_preset", "Preset states: sod (Toro 1, gamma 1.4, [0,1], t 0.2), sod_talk (method.md 9.1, gamma 5/3, [-0.5,0.5], t 0.15) or custom", "", RiemannPresets, preset, &preset, NULL));
  if (preset == 1) {
    r->rhoL = 1.0; r->vL = 0.0; r->PL = 1.0; r->rhoR = 0.25; r->vR = 0.0; r->PR = 0.1795;
    r->x0 = 0.0; r->xmin = -0.5; r->xmax = 0.5;
    gamma = 5.0 / 3.0; pr->t_final = 0.15;
  } else {
    r->rhoL = 1.0; r->vL = 0.0; r->PL = 1.0; r->rhoR = 0.125; r->vR = 0.0; r->PR = 0.1;
    r->x0 = 0.5; r->xmin = 0.0; r->xmax = 1.0;
    gamma = 1.4; pr->t_final = 0.2;
  }
  PetscCall(PetscOptionsReal("-svph_riemann_rho_l", "Left density", "", r->rhoL, &r->rhoL, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_v_l", "Left velocity", "", r->vL, &r->vL, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_p_l", "Left pressure", "", r->PL, &r->PL, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_rho_r", "Right density", "", r->rhoR, &r->rhoR, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_v_r", "Right velocity", "", r->vR, &r->vR, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_p_r", "Right pressure", "", r->PR, &r->PR, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_xmin", "Left end of the domain", "", r->xmin, &r->xmin, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_xmax", "Right end of the domain", "", r->xmax, &r->xmax, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_x0", "Diaphragm position", "", r->x0, &r->x0, NULL));
  r->x1    = r->xmax;
  r->rhoR2 = r->rhoR;
  r->vR2   = r->vR;
  r->PR2   = r->PR;
  PetscCall(PetscOptionsReal("-svph_riemann_x1", "1D: a second diaphragm; beyond it the third state -svph_riemann_{rho,v,p}_r2 (the Woodward-Colella blast waves; no exact solution then, the report gives the density peak)", "", r->x1, &r->x1, &r->three));
  PetscCall(PetscOptionsReal("-svph_riemann_rho_r2", "Density beyond -svph_riemann_x1 (the spacing stays the right side's)", "", r->rhoR2, &r->rhoR2, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_v_r2", "Velocity beyond -svph_riemann_x1", "", r->vR2, &r->vR2, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_p_r2", "Pressure beyond -svph_riemann_x1", "", r->PR2, &r->PR2, NULL));
  PetscCheck(!r->three || (r->x1 > r->x0 && r->x1 < r->xmax), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_x1 %g must lie between -svph_riemann_x0 %g and -svph_riemann_xmax %g", (double)r->x1, (double)r->x0, (double)r->xmax);
  PetscCheck(!r->three || (r->rhoR2 > 0.0 && r->PR2 >= 0.0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_rho_r2 %g must be > 0 and -svph_riemann_p_r2 %g >= 0", (double)r->rhoR2, (double)r->PR2);
  pr->ops.exact = r->three ? NULL : SVPHProblemExact_Riemann;
  r->elo = PETSC_MIN_REAL; /* default: every particle */
  r->ehi = PETSC_MAX_REAL;
  PetscCall(PetscOptionsReal("-svph_riemann_error_xmin", "Left end of the x range scored against the exact solution (default: every particle); open ends let the ends' own rarefactions in, a wider domain and a narrower range keep them out", "", r->elo, &r->elo, NULL));
  PetscCall(PetscOptionsReal("-svph_riemann_error_xmax", "Right end of the x range scored against the exact solution (default: every particle)", "", r->ehi, &r->ehi, NULL));
  PetscCheck(r->ehi > r->elo, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_error_xmin %g must be below -svph_riemann_error_xmax %g", (double)r->elo, (double)r->ehi);
  PetscCall(PetscOptionsBool("-svph_riemann_equal_mass", "Equal-mass particles (else equal spacing)", "", r->equal_mass, &r->equal_mass, NULL));
  r->bc = (r->vL == 0.0 && r->vR == 0.0) ? SVPH_BC_WALL : SVPH_BC_OPEN;
  PetscCall(PetscOptionsEnum("-svph_riemann_bc", "Both ends: wall or open (default: walls if both sides are at rest)", "", SVPHBoundaryTypes, (PetscEnum)r->bc, (PetscEnum *)&r->bc, &bcset));
  PetscCall(PetscOptionsInt("-svph_riemann_dim", "Space dimension: 1 (the tube), 2 or 3 (the planar tube: y (and z) in [0, Ly], periodic, states along x)", "", r->dim, &r->dim, NULL));
  if (r->dim >= 2) {
    PetscCall(PetscOptionsInt("-svph_riemann_nx", "2D/3D: lattice columns along x, left + right (>= 2)", "", r->nx, &r->nx, NULL));
    PetscCall(PetscOptionsInt("-svph_riemann_ny", "2D/3D: lattice rows of the left side per transverse axis (equal mass: the right side has round(ny (rho_r/rho_l)^(1/dim)))", "", r->ny, &r->ny, NULL));
    PetscCall(PetscOptionsReal("-svph_riemann_ly", "2D/3D: height (and 3D depth) Ly of the periodic strip or slab (0: ny left x-spacings, square left cells)", "", r->ly_opt, &r->ly_opt, NULL));
  }
  PetscOptionsHeadEnd();
  PetscCheck(r->xmax > r->xmin, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_xmin %g must be below -svph_riemann_xmax %g", (double)r->xmin, (double)r->xmax);
  PetscCheck(r->x0 > r->xmin && r->x0 < r->xmax, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_x0 %g: the diaphragm must lie inside the domain (%g, %g)", (double)r->x0, (double)r->xmin, (double)r->xmax);
  PetscCheck(r->rhoL > 0.0 && r->rhoR > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_rho_l %g and -svph_riemann_rho_r %g must be > 0", (double)r->rhoL, (double)r->rhoR);
  PetscCheck(r->PL >= 0.0 && r->PR >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_p_l %g and -svph_riemann_p_r %g must be >= 0", (double)r->PL, (double)r->PR);
  PetscCheck(r->bc != SVPH_BC_PERIODIC, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_bc periodic is not a Riemann problem (use wall or open)");
  PetscCheck(r->dim >= 1 && r->dim <= 3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_dim %" PetscInt_FMT ": the Riemann problem is 1D, 2D or 3D", r->dim);
  PetscCheck(!r->three || r->dim == 1, PETSC_COMM_SELF, PETSC_ERR_SUP, "-svph_riemann_x1 (a third state) is 1D only");
  if (r->dim >= 2) {
    PetscCheck(r->bc == SVPH_BC_WALL, PETSC_COMM_SELF, PETSC_ERR_SUP, "-svph_riemann_bc %s%s with -svph_riemann_dim %" PetscInt_FMT ": open ends need void generators, which only the 1D tessellation has (the %" PetscInt_FMT "D cells are clipped at x = xmin, xmax); use -svph_riemann_bc wall", SVPHBoundaryTypes[r->bc], bcset ? "" : " (the default for moving states)", r->dim, r->dim);
    PetscCheck(r->nx >= 2, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_nx %" PetscInt_FMT " must be >= 2 (a column on each side)", r->nx);
    PetscCheck(r->ny >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_ny %" PetscInt_FMT " must be >= 1", r->ny);
    PetscCheck(r->ly_opt >= 0.0 && !PetscIsInfOrNanReal(r->ly_opt), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-svph_riemann_ly %g must be > 0 (or 0 for the default)", (double)r->ly_opt);
    PetscCall(RiemannLattice(r));
    {
      const PetscInt cl = RiemannColumn(r->dim, r->nyl), cr = RiemannColumn(r->dim, r->nyr);
      PetscCheck(!nset || svph->n_global == r->nxl * cl + r->nxr * cr, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-svph_problem_n %" PetscInt_FMT " contradicts the %" PetscInt_FMT "D lattices (-svph_riemann_nx %" PetscInt_FMT ", -svph_riemann_ny %" PetscInt_FMT ": %" PetscInt_FMT " x %" PetscInt_FMT " + %" PetscInt_FMT " x %" PetscInt_FMT " = %" PetscInt_FMT " particles); give the lattice only", svph->n_global, r->dim, r->nx, r->ny, r->nxl, cl, r->nxr, cr, r->nxl * cl + r->nxr * cr);
      svph->n_global = r->nxl * cl + r->nxr * cr;
    }
  }
  PetscCall(SVPHEOSIdealSetGamma(svph->eos, gamma));
  svph->dim = r->dim;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemSetUp_Riemann(SVPHProblem pr, SVPH svph)
{
  Problem_Riemann *r = (Problem_Riemann *)pr->data;
  const PetscReal  L = r->xmax - r->xmin;
  SVPHDomain       dom;

  PetscFunctionBeginUser;
  PetscCall(SVPHGetDomain(svph, &dom));
  if (r->dim == 1) { /* 1D open ends: the void generators close the outer cells inside this box */
    const PetscReal lo = r->xmin, hi = r->xmax, blo = r->bc == SVPH_BC_WALL ? r->xmin : r->xmin - 10.0 * L, bhi = r->bc == SVPH_BC_WALL ? r->xmax : r->xmax + 10.0 * L;
    PetscCall(SVPHDomainSetBox(dom, &lo, &hi));
    PetscCall(SVPHDomainSetTessellationBox(dom, &blo, &bhi));
  } else { /* 2D/3D: cells clipped at the walls x = xmin, xmax; periodic y (and z): the box reaches one period beyond */
    const PetscReal lo[3] = {r->xmin, 0.0, 0.0}, hi[3] = {r->xmax, r->ly, r->ly}, blo[3] = {r->xmin, -r->ly, -r->ly}, bhi[3] = {r->xmax, 2.0 * r->ly, 2.0 * r->ly};
    PetscCall(SVPHDomainSetBox(dom, lo, hi));
    PetscCall(SVPHDomainSetTessellationBox(dom, blo, bhi));
    for (PetscInt d = 1; d < r->dim; d++) {
      PetscCall(SVPHDomainSetBoundary(dom, d, 0, SVPH_BC_PERIODIC));
      PetscCall(SVPHDomainSetBoundary(dom, d, 1, SVPH_BC_PERIODIC));
    }
  }
  PetscCall(SVPHDomainSetBoundary(dom, 0, 0, r->bc));
  PetscCall(SVPHDomainSetBoundary(dom, 0, 1, r->bc));
  PetscCall(SVPHEOSIdealGetGamma(svph->eos, &r->rs.gamma));
  r->rs.rhoL = r->rhoL;
  r->rs.vL   = r->vL;
  r->rs.PL   = r->PL;
  r->rs.rhoR = r->rhoR;
  r->rs.vR   = r->vR;
  r->rs.PR   = r->PR;
  PetscCall(SVPHRiemannExactSetUp(&r->rs));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* 2D/3D: the left lattice nxl x nyl^(dim-1) on [xmin, x0] x [0, ly]^(dim-1), the right one
   nxr x nyr^(dim-1) on [x0, xmax] x [0, ly]^(dim-1), cell-centred (no particle on the diaphragm or on a
   periodic side), ordered by column (id grows with x; within a column y first, then z) */
static PetscErrorCode RiemannParticlesLattice(Problem_Riemann *r, SVPH svph)
{
  const PetscInt dim = r->dim, n = r->nxl * RiemannColumn(dim, r->nyl) + r->nxr * RiemannColumn(dim, r->nyr);
  PetscReal     *x, *v, *m, *u, *rho;
  PetscInt      *gid, *mat, c = 0;

  PetscFunctionBeginUser;
  PetscCall(DMSwarmSetLocalSizes(svph->swarm, n, 0));
  PetscCall(SVPHProblemGetFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  for (PetscInt side = 0; side < 2; side++) {
    const PetscInt  nxs = side ? r->nxr : r->nxl, nys = side ? r->nyr : r->nyl, ncol = RiemannColumn(dim, nys);
    const PetscReal xs = side ? r->x0 : r->xmin, dx = (side ? r->xmax - r->x0 : r->x0 - r->xmin) / nxs, dy = r->ly / nys;
    const PetscReal rs = side ? r->rhoR : r->rhoL, vs = side ? r->vR : r->vL, us = svph->eos->ops.u_from_p(svph->eos, 0, rs, side ? r->PR : r->PL);
    PetscReal       ms = rs * dx;
    for (PetscInt d = 1; d < dim; d++) ms *= dy;
    for (PetscInt i = 0; i < nxs; i++)
      for (PetscInt j = 0; j < ncol; j++, c++) {
        x[dim * c] = xs + (i + 0.5) * dx;
        v[dim * c] = vs;
        for (PetscInt d = 1, jj = j; d < dim; d++, jj /= nys) { /* transverse index j = j_y + nys j_z */
          x[dim * c + d] = (jj % nys + 0.5) * dy;
          v[dim * c + d] = 0.0;
        }
        rho[c] = rs;
        m[c]   = ms;
        u[c]   = us;
        gid[c] = c;
        mat[c] = 0;
      }
  }
  PetscCall(SVPHProblemRestoreFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* 1D: n particles, split between the sides by mass (equal mass) or by length (equal spacing), each at
   the centre of its interval; 2D/3D: the two lattices */
static PetscErrorCode SVPHProblemParticles_Riemann(SVPHProblem pr, SVPH svph)
{
  Problem_Riemann *r = (Problem_Riemann *)pr->data;
  const PetscInt   n = svph->n_global;
  const PetscReal  ML = r->rhoL * (r->x0 - r->xmin), MR = r->rhoR * (r->xmax - r->x0);
  PetscInt         nL;
  PetscReal       *x, *v, *m, *u, *rho;
  PetscInt        *gid, *mat;

  PetscFunctionBeginUser;
  if (r->dim >= 2) {
    PetscCall(RiemannParticlesLattice(r, svph));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  nL = (PetscInt)PetscFloorReal(0.5 + (r->equal_mass ? n * ML / (ML + MR) : n * (r->x0 - r->xmin) / (r->xmax - r->xmin)));
  nL = PetscMin(PetscMax(nL, 1), n - 1);
  PetscCall(DMSwarmSetLocalSizes(svph->swarm, n, 0));
  PetscCall(SVPHProblemGetFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  for (PetscInt i = 0; i < n; i++) {
    const PetscBool left = (PetscBool)(i < nL);
    const PetscReal dx   = left ? (r->x0 - r->xmin) / nL : (r->xmax - r->x0) / (n - nL);
    const PetscBool far  = (PetscBool)(!left && r->three && r->x0 + (i - nL + 0.5) * dx > r->x1);
    x[i]   = left ? r->xmin + (i + 0.5) * dx : r->x0 + (i - nL + 0.5) * dx;
    rho[i] = left ? r->rhoL : (far ? r->rhoR2 : r->rhoR);
    v[i]   = left ? r->vL : (far ? r->vR2 : r->vR);
    m[i]   = rho[i] * dx;
    u[i]   = svph->eos->ops.u_from_p(svph->eos, 0, rho[i], left ? r->PL : (far ? r->PR2 : r->PR));
    gid[i] = i;
    mat[i] = 0;
  }
  PetscCall(SVPHProblemRestoreFields(svph, &x, &v, &m, &u, &rho, &gid, &mat));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemExact_Riemann(SVPHProblem pr, PetscInt dim, const PetscReal x[], PetscReal t, PetscReal *rho, PetscReal v[], PetscReal *P, PetscReal *eps)
{
  Problem_Riemann *r = (Problem_Riemann *)pr->data;
  const PetscReal  g = r->rs.gamma;

  PetscFunctionBeginUser;
  if (t <= 0.0) {
    const PetscBool left = (PetscBool)(x[0] < r->x0);
    *rho                 = left ? r->rhoL : r->rhoR;
    v[0]                 = left ? r->vL : r->vR;
    *P                   = left ? r->PL : r->PR;
  } else SVPHRiemannExactSample(&r->rs, (x[0] - r->x0) / t, rho, v, P);
  for (PetscInt d = 1; d < dim; d++) v[d] = 0.0; /* planar: the solution of the tube along x */
  *eps = *rho > 0.0 ? *P / ((g - 1.0) * *rho) : 0.0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemParams_Riemann(SVPHProblem pr, char *buf, size_t len)
{
  Problem_Riemann *r = (Problem_Riemann *)pr->data;
  char             d2[512] = "";

  PetscFunctionBeginUser;
  if (r->dim >= 2) PetscCall(PetscSNPrintf(d2, sizeof(d2), ", \"ly\": %.17g, \"nx\": %" PetscInt_FMT ", \"ny\": %" PetscInt_FMT ", \"nx_l\": %" PetscInt_FMT ", \"ny_l\": %" PetscInt_FMT ", \"nx_r\": %" PetscInt_FMT ", \"ny_r\": %" PetscInt_FMT ", \"equal_mass\": %s", (double)r->ly, r->nx, r->ny, r->nxl, r->nyl, r->nxr, r->nyr, r->equal_mass ? "true" : "false"));
  PetscCall(PetscSNPrintf(buf, len, "\"dim\": %" PetscInt_FMT "%s, \"rho_l\": %.17g, \"v_l\": %.17g, \"p_l\": %.17g, \"rho_r\": %.17g, \"v_r\": %.17g, \"p_r\": %.17g, \"x0\": %.17g, \"xmin\": %.17g, \"xmax\": %.17g, \"bc\": \"%s\", \"pstar\": %.17g, \"vstar\": %.17g", r->dim, d2, (double)r->rhoL, (double)r->vL, (double)r->PL, (double)r->rhoR, (double)r->vR, (double)r->PR, (double)r->x0, (double)r->xmin, (double)r->xmax, SVPHBoundaryTypes[r->bc], (double)r->rs.pstar, (double)r->rs.vstar));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Diagnostics: the exact contact position and the largest |P - P*| near it (the talk's pressure blip) */
static PetscErrorCode SVPHProblemDiagnostics_Riemann(SVPHProblem pr, SVPH svph, char *buf, size_t len)
{
  Problem_Riemann *r = (Problem_Riemann *)pr->data;
  SVPHParticles    p = svph->p;
  PetscReal        t, xc, blip = 0.0, g;

  PetscFunctionBeginUser;
  PetscCall(TSGetTime(svph->ts, &t));
  if (r->three) { /* the Woodward-Colella blasts: the density peak and where it is */
    struct {
      double      v;
      PetscMPIInt r;
    } in = {0.0, 0}, out;
    PetscReal xp = 0.0;
    PetscInt  ip = -1;
    PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)svph), &in.r));
    for (PetscInt i = 0; i < p->nlocal; i++)
      if (p->rho[i] > in.v) {
        in.v = p->rho[i];
        ip   = i;
      }
    PetscCallMPI(MPIU_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MAXLOC, PetscObjectComm((PetscObject)svph)));
    if (ip >= 0) xp = p->x[ip * svph->dim];
    PetscCallMPI(MPI_Bcast(&xp, 1, MPIU_REAL, out.r, PetscObjectComm((PetscObject)svph)));
    PetscCall(PetscSNPrintf(buf, len, "\"density_peak\": %.10g, \"density_peak_x\": %.10g", out.v, (double)xp));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  xc = r->x0 + r->rs.vstar * t;
  for (PetscInt i = 0; i < p->nlocal; i++)
    if (PetscAbsReal(p->x[i * svph->dim] - xc) < 0.05) blip = PetscMax(blip, PetscAbsReal(p->P[i] - r->rs.pstar));
  PetscCall(MPIU_Allreduce(&blip, &g, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)svph)));
  PetscCall(PetscSNPrintf(buf, len, "\"x_contact\": %.10g, \"contact_pressure_dev_max\": %.10g", (double)xc, (double)g));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemView_Riemann(SVPHProblem pr, PetscViewer viewer)
{
  Problem_Riemann *r = (Problem_Riemann *)pr->data;

  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Riemann: left (rho %g, v %g, P %g), right (rho %g, v %g, P %g), diaphragm %g, %s particles, %s ends\n", (double)r->rhoL, (double)r->vL, (double)r->PL, (double)r->rhoR, (double)r->vR, (double)r->PR, (double)r->x0, r->equal_mass ? "equal-mass" : "equally spaced", SVPHBoundaryTypes[r->bc]));
  if (r->dim == 2) PetscCall(PetscViewerASCIIPrintf(viewer, "  2D: y in [0, %g] periodic; left lattice %" PetscInt_FMT " x %" PetscInt_FMT ", right %" PetscInt_FMT " x %" PetscInt_FMT " (-svph_riemann_nx %" PetscInt_FMT ", -svph_riemann_ny %" PetscInt_FMT ")\n", (double)r->ly, r->nxl, r->nyl, r->nxr, r->nyr, r->nx, r->ny));
  if (r->dim == 3) PetscCall(PetscViewerASCIIPrintf(viewer, "  3D: y, z in [0, %g] periodic; left lattice %" PetscInt_FMT " x %" PetscInt_FMT "^2, right %" PetscInt_FMT " x %" PetscInt_FMT "^2 (-svph_riemann_nx %" PetscInt_FMT ", -svph_riemann_ny %" PetscInt_FMT ")\n", (double)r->ly, r->nxl, r->nyl, r->nxr, r->nyr, r->nx, r->ny));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SVPHProblemDestroy_Riemann(SVPHProblem pr)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(pr->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*MC
   SVPHPROBLEMRIEMANN - a shock tube with any left/right state (presets sod, sod_talk), walls or open ends;
   1D, or the planar 2D tube / 3D slab (states along x, periodic in y and z)

   Options Database Keys:
+  -svph_riemann_preset <sod> - sod, sod_talk, custom
.  -svph_riemann_{rho,v,p}_{l,r} - the two states
.  -svph_riemann_x0, -svph_riemann_xmin, -svph_riemann_xmax - diaphragm and domain
.  -svph_riemann_equal_mass <true> - equal-mass particles (else equal spacing)
.  -svph_riemann_bc <wall|open> - both ends (in x; 2D/3D: wall only)
.  -svph_riemann_dim <1> - 1, 2 or 3
.  -svph_riemann_nx <100> - 2D/3D: lattice columns along x, left + right
.  -svph_riemann_ny <10> - 2D/3D: lattice rows of the left side (per transverse axis)
-  -svph_riemann_ly <0> - 2D/3D: height (and depth) of the periodic strip y (and z) in [0, Ly] (0: ny left x-spacings)

   Notes:
   1D: -svph_problem_n particles (default 400), split between the sides by mass (equal mass) or by
   length, each at the centre of its interval.

   2D (method.md 9.2): two cell-centred lattices, nx_l x ny_l on [xmin, x0] x [0, Ly] and nx_r x ny_r on
   [x0, xmax] x [0, Ly]; the diaphragm lies between columns and every row is inside the strip, so no
   particle sits on x0, y = 0 or y = Ly. Equal spacing: the nx columns are split by length as in 1D
   (so the x-spacing is the 1D one at -svph_problem_n nx) and both sides have ny rows. Equal mass: the
   right side has ny_r = round(ny sqrt(rho_r/rho_l)) rows, the spacing ratio of equal masses on square
   cells (Spheral's Sod-planar-2d: 200 x 80 and 100 x 40), and the nx columns are split so that the
   masses are equal up to the rounding, as in 1D; each side's y-spacing Ly/ny_s divides Ly, so the
   periodic images of both lattices are lattices. Default Ly: ny x the left x-spacing (square left
   cells; equal mass: roughly square right cells too). The particle count is nx_l ny_l + nx_r ny_r;
   -svph_problem_n, if given, must equal it. Walls at x = xmin, xmax (open ends need the void
   generators of the 1D tessellation), periodic in y; the tessellation box reaches one period beyond
   y = 0 and Ly. The exact solution is the 1D one along x with v = (v_x, 0); errors and diagnostics are
   as in 1D (the whole strip, volume-weighted).

   3D: the same with a square cross-section [0, Ly]^2, periodic in y and z: columns of ny_s x ny_s
   particles (ids grow with x; y fastest within a column), ny_r = round(ny (rho_r/rho_l)^(1/3)) for
   equal masses (exactly ny/2 for Sod's density ratio 8). The extruded 1D lattice (equal spacing) is the
   dimensional-consistency scene (options/sod-3d.opts); ny = 2 is unstable in 2D and 3D alike (the
   zig-zag mode of a period of two particles grows from round-off), ny >= 3 is not.

   Level: beginner
M*/
PetscErrorCode SVPHProblemCreate_Riemann(SVPHProblem pr)
{
  Problem_Riemann *r;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&r));
  r->equal_mass           = PETSC_TRUE;
  r->dim                  = 1;
  r->nx                   = 100;
  r->ny                   = 10;
  pr->data                = r;
  pr->t_final             = 0.2;
  pr->ops.setfromoptions  = SVPHProblemSetFromOptions_Riemann;
  pr->ops.setup           = SVPHProblemSetUp_Riemann;
  pr->ops.particles       = SVPHProblemParticles_Riemann;
  pr->ops.exact           = SVPHProblemExact_Riemann;
  pr->ops.in_error_region = SVPHProblemInErrorRegion_Riemann;
  pr->ops.params          = SVPHProblemParams_Riemann;
  pr->ops.diagnostics     = SVPHProblemDiagnostics_Riemann;
  pr->ops.view            = SVPHProblemView_Riemann;
  pr->ops.destroy         = SVPHProblemDestroy_Riemann;
  PetscFunctionReturn(PETSC_SUCCESS);
}
