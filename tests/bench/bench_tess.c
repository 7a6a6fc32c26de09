/* bench_tess.c - cost of the Voronoi dual against the bare CGAL Delaunay triangulation (issues 3, 12).

   For the points scene (-svph_problem_type points, n uniform random points in the unit square or, with
   -dim 3, the unit cube; open sides, no ghosts) it times, each -repeat times on the same generators, and
   prints the medians as one JSON line:
     t_delaunay_s  the CGAL triangulation alone (SVPHVoronoi2DDelaunayOnly / SVPHVoronoi3DDelaunayOnly),
     t_cells_s     3D only: the tessellator alone (SVPHVoronoi3DCompute: triangulation + circumcentres +
                   degeneracy rule + polyhedra + clipping by the six planes + face geometry + edges +
                   cell volumes and centroids),
     t_build_s     SVPHTessBuild alone: cells + face list + cell geometry + cell vertex lists, what a
                   time step pays (whatever DMPlex work the build itself does included),
     t_plex_s      SVPHTessGetPlex right after it: the DMPlex from scratch (no topology reuse), what an
                   output step (or SVPHGetTessellation()) pays on top,
     t_pipeline_s  t_build_s + t_plex_s (medians of the sums),
     t_reuse_s     the build and the plex again on the same points (the plex topology reused),
   and the ratios to t_delaunay_s ("ratio_build", "ratio" = pipeline, "ratio_reuse").

   With -move d1,d2,... (2D) it also times, for each displacement d (in mean spacings), moving every
   generator of the bare triangulation by up to d/2 spacings per coordinate (uniform, fixed seed) with
   CGAL's move() (SVPHVoronoi2DMoveOnly) against triangulating the moved points again, one JSON line
   per d ("t_move_s", "t_rebuild_s"): whether keeping the triangulation between steps could pay.
   With -cpu_time every timing is the process's CPU time (clock_gettime(CLOCK_PROCESS_CPUTIME_ID)) instead of
   the wall clock: on a shared machine the time the process waits for a core then does not count.
   Run by tests/bench/bench_tess.py (make bench-tess). */
#include <svph/private/svphimpl.h>
#include <sys/resource.h>
#include <time.h>

static PetscBool cpu_time = PETSC_FALSE; /* -cpu_time */

/* The clock of the benchmark: wall (PetscTime()) or the process's CPU time (-cpu_time) */
static PetscErrorCode Clock(PetscLogDouble *t)
{
  struct timespec ts;

  PetscFunctionBeginUser;
  if (!cpu_time) {
    PetscCall(PetscTime(t));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCheck(!clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts), PETSC_COMM_SELF, PETSC_ERR_SYS, "clock_gettime(CLOCK_PROCESS_CPUTIME_ID) failed");
  *t = (PetscLogDouble)ts.tv_sec + 1e-9 * (PetscLogDouble)ts.tv_nsec;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static int CmpReal(const void *a, const void *b)
{
  const PetscReal x = *(const PetscReal *)a, y = *(const PetscReal *)b;
  return (x > y) - (x < y);
}

static PetscReal Median(PetscInt n, PetscReal t[])
{
  qsort(t, (size_t)n, sizeof(PetscReal), CmpReal);
  return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

/* -move: CGAL's move() of every generator by up to d/2 spacings per coordinate against a rebuild */
static PetscErrorCode BenchMove(SVPH svph, PetscInt nmove, const PetscReal moves[], PetscInt repeat, PetscReal tm[], PetscReal tb[])
{
  const PetscInt n = svph->p->nlocal + svph->p->nghost;
  PetscReal     *x1, lo[2] = {PETSC_MAX_REAL, PETSC_MAX_REAL}, hi[2] = {PETSC_MIN_REAL, PETSC_MIN_REAL}, dx;
  PetscRandom    rnd;
  PetscLogDouble t0 = 0.0, t1 = 0.0;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < n; i++)
    for (PetscInt d = 0; d < 2; d++) {
      lo[d] = PetscMin(lo[d], svph->p->x[2 * i + d]);
      hi[d] = PetscMax(hi[d], svph->p->x[2 * i + d]);
    }
  dx = PetscSqrtReal((hi[0] - lo[0]) * (hi[1] - lo[1]) / n);
  PetscCall(PetscMalloc1(2 * n, &x1));
  PetscCall(PetscRandomCreate(PETSC_COMM_SELF, &rnd));
  PetscCall(PetscRandomSetInterval(rnd, -0.5, 0.5));
  PetscCall(PetscRandomSetSeed(rnd, 21));
  PetscCall(PetscRandomSeed(rnd));
  for (PetscInt m = 0; m < nmove; m++) {
    for (PetscInt k = 0; k < repeat; k++) {
      for (PetscInt i = 0; i < 2 * n; i++) {
        PetscReal r;
        PetscCall(PetscRandomGetValueReal(rnd, &r));
        x1[i] = svph->p->x[i] + moves[m] * dx * r;
      }
      PetscCall(SVPHVoronoi2DDelaunayOnly(svph->tess.vor, n, svph->p->x));
      PetscCall(Clock(&t0));
      PetscCall(SVPHVoronoi2DMoveOnly(svph->tess.vor, n, x1));
      PetscCall(Clock(&t1));
      tm[k] = t1 - t0;
      PetscCall(Clock(&t0));
      PetscCall(SVPHVoronoi2DDelaunayOnly(svph->tess.vor, n, x1));
      PetscCall(Clock(&t1));
      tb[k] = t1 - t0;
    }
    {
      const PetscReal a = Median(repeat, tm), b = Median(repeat, tb);
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "{\"n\": %" PetscInt_FMT ", \"move_spacings\": %g, \"t_move_s\": %.6g, \"t_rebuild_s\": %.6g, \"ratio_move\": %.4g, \"repeat\": %" PetscInt_FMT "}\n", n, (double)moves[m], (double)a, (double)b, (double)(a / b), repeat));
    }
  }
  PetscCall(PetscRandomDestroy(&rnd));
  PetscCall(PetscFree(x1));
  /* the solver's tessellator holds a bare triangulation now: tessellate again before anything reads it */
  PetscCall(SVPHTessBuild(svph));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  SVPH           svph;
  PetscInt       n = 100000, repeat = 5, dim = 2;
  PetscReal     *td, *tc, *tb, *tx, *tp, *tr;
  PetscLogDouble t0 = 0.0, t1 = 0.0, t2 = 0.0;
  char           opts[512], dist[64] = "random";
  PetscReal      moves[16];
  PetscInt       nmove = 16;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-n", &n, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-repeat", &repeat, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-distribution", dist, sizeof(dist), NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-dim", &dim, NULL));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-cpu_time", &cpu_time, NULL));
  PetscCheck(dim == 2 || dim == 3, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-dim %" PetscInt_FMT ": the benchmark is 2D or 3D", dim);
  PetscCall(PetscSNPrintf(opts, sizeof(opts), "-svph_problem_type points -svph_points_dim %" PetscInt_FMT " -svph_points_distribution %s -svph_points_bc open -svph_problem_n %" PetscInt_FMT, dim, dist, n));
  PetscCall(PetscOptionsInsertString(NULL, opts));
  PetscCall(PetscLogDefaultBegin()); /* the solver's report reads its log events (as build/svph starts them) */
  PetscCall(SVPHCreate(PETSC_COMM_WORLD, &svph));
  PetscCall(SVPHSetFromOptions(svph));
  PetscCall(SVPHSetUp(svph));
  PetscCall(PetscMalloc6(repeat, &td, repeat, &tc, repeat, &tb, repeat, &tx, repeat, &tp, repeat, &tr));
  for (PetscInt k = 0; k < repeat; k++) {
    const PetscInt ng = svph->p->nlocal + svph->p->nghost;
    PetscCall(Clock(&t0));
    if (dim == 2) PetscCall(SVPHVoronoi2DDelaunayOnly(svph->tess.vor, ng, svph->p->x));
    else PetscCall(SVPHVoronoi3DDelaunayOnly(svph->tess.vor3, ng, svph->p->x));
    PetscCall(Clock(&t1));
    td[k] = t1 - t0;
    tc[k] = 0.0;
    if (dim == 3) { /* the tessellator alone, on the solver's clip planes and tolerance */
      SVPHVoronoi3DCells vc;
      const PetscReal   *plane;
      PetscInt           nplane;
      PetscReal          tol;
      PetscCall(SVPHDomainGetClipPlanes(svph->domain, &nplane, &plane));
      PetscCall(SVPHDomainGetTolerance(svph->domain, &tol));
      PetscCall(Clock(&t0));
      PetscCall(SVPHVoronoi3DCompute(svph->tess.vor3, ng, svph->p->nlocal, svph->p->x, svph->p->id, nplane, plane, tol, &vc));
      PetscCall(Clock(&t1));
      tc[k] = t1 - t0;
    }
    PetscCall(DMDestroy(&svph->tess.plex)); /* no topology to reuse: the plex from scratch */
    PetscCall(Clock(&t0));
    PetscCall(SVPHTessBuild(svph));
    PetscCall(Clock(&t1));
    PetscCall(SVPHTessGetPlex(svph, NULL));
    PetscCall(Clock(&t2));
    tb[k] = t1 - t0;
    tx[k] = t2 - t1;
    tp[k] = t2 - t0;
    PetscCall(Clock(&t0));
    PetscCall(SVPHTessBuild(svph));
    PetscCall(SVPHTessGetPlex(svph, NULL));
    PetscCall(Clock(&t1));
    tr[k] = t1 - t0;
  }
  {
    const PetscReal d = Median(repeat, td), c = Median(repeat, tc), b = Median(repeat, tb), x = Median(repeat, tx), p = Median(repeat, tp), r = Median(repeat, tr);
    PetscReal       V;
    PetscInt        ng, nf, ninc;
    struct rusage   ru;
    char            extra[256] = "";
    PetscCall(SVPHGetTessellationStats(svph, &nf, NULL, NULL, &V));
    ng   = svph->p->nlocal + svph->p->nghost;
    ninc = nf; /* cell-face incidences: a face between two local cells counts for both */
    for (PetscInt f = 0; f < nf; f++) ninc += svph->tess.fb[f] >= 0 && svph->tess.fb[f] < svph->p->nlocal;
    getrusage(RUSAGE_SELF, &ru);
    if (dim == 3) PetscCall(PetscSNPrintf(extra, sizeof(extra), "\"t_cells_s\": %.6g, \"ratio_cells\": %.4g, \"n_edges\": %" PetscInt_FMT ", ", (double)c, (double)(c / d), svph->tess.nedge));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "{\"dim\": %" PetscInt_FMT ", \"n\": %" PetscInt_FMT ", \"t_delaunay_s\": %.6g, %s\"t_build_s\": %.6g, \"t_plex_s\": %.6g, \"t_pipeline_s\": %.6g, \"t_reuse_s\": %.6g, \"ratio_build\": %.4g, \"ratio\": %.4g, \"ratio_reuse\": %.4g, \"n_faces\": %" PetscInt_FMT ", \"faces_per_cell\": %.4g, \"n_vertices\": %" PetscInt_FMT ", \"volume_error\": %.3g, \"peak_rss_bytes\": %.0f, \"clock\": \"%s\", \"repeat\": %" PetscInt_FMT "}\n", dim, ng, (double)d, extra, (double)b, (double)x, (double)p, (double)r, (double)(b / d), (double)(p / d), (double)(r / d), nf, (double)ninc / (double)svph->p->nlocal, svph->tess.nvert, (double)(V - 1.0), 1024.0 * (double)ru.ru_maxrss, cpu_time ? "cpu" : "wall", repeat));
  }
  PetscCall(PetscOptionsGetRealArray(NULL, NULL, "-move", moves, &nmove, NULL));
  if (nmove && dim == 2) PetscCall(BenchMove(svph, nmove, moves, repeat, td, tp));
  PetscCall(PetscFree6(td, tc, tb, tx, tp, tr));
  PetscCall(SVPHDestroy(&svph));
  PetscCall(PetscFinalize());
  return 0;
}
