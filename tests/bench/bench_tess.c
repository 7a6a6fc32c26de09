/* bench_tess.c - cost of the Voronoi dual against the bare CGAL Delaunay triangulation (issues 3, 12).

   For the points scene (-svph_problem_type points, uniform random points in the unit square, no
   ghosts) it times, each -repeat times on the same generators, and prints the medians as one JSON line:
     t_delaunay_s  the CGAL triangulation alone (SVPHVoronoi2DDelaunayOnly),
     t_pipeline_s  SVPHTessBuild: triangulation + Voronoi cells + clipping + face list + geometry +
                   DMPlex, with the plex rebuilt from scratch every time (no topology reuse),
     t_reuse_s     the same with an unchanged topology (the plex and its arrays reused),
   and their ratio.

   With -move d1,d2,... it also times, for each displacement d (in mean spacings), moving every
   generator of the bare triangulation by up to d/2 spacings per coordinate (uniform, fixed seed) with
   CGAL's move() (SVPHVoronoi2DMoveOnly) against triangulating the moved points again, one JSON line
   per d ("t_move_s", "t_rebuild_s"): whether keeping the triangulation between steps could pay.

   With -dim 3 (the 3D tessellator, not yet behind SVPHTessBuild) it times, on n uniform random points
   in the unit cube (a fixed seed), the bare CGAL Delaunay_3 (SVPHVoronoi3DDelaunayOnly) against
   SVPHVoronoi3DCompute: triangulation + circumcentres + degeneracy rule + polyhedra + clipping by the
   six planes of the cube + face geometry + edges + cell volumes and centroids, one JSON line with
   "dim": 3. Run by tests/bench/bench_tess.py (make bench-tess). */
#include <svph/private/svphimpl.h>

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

/* The 3D rows: n random points in the unit cube. */
static PetscErrorCode Bench3D(PetscInt n, PetscInt repeat)
{
  void              *vor;
  PetscReal         *x, *td, *tp;
  PetscInt          *gid;
  PetscRandom        rnd;
  PetscLogDouble     t0, t1;
  SVPHVoronoi3DCells vc;
  const PetscReal    planes[24] = {-1, 0, 0, 0, 1, 0, 0, 1, 0, -1, 0, 0, 0, 1, 0, 1, 0, 0, -1, 0, 0, 0, 1, 1};

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc4(3 * n, &x, n, &gid, repeat, &td, repeat, &tp));
  PetscCall(PetscRandomCreate(PETSC_COMM_SELF, &rnd));
  PetscCall(PetscRandomSetSeed(rnd, 12));
  PetscCall(PetscRandomSeed(rnd));
  for (PetscInt i = 0; i < 3 * n; i++) PetscCall(PetscRandomGetValueReal(rnd, &x[i]));
  for (PetscInt i = 0; i < n; i++) gid[i] = i;
  PetscCall(PetscRandomDestroy(&rnd));
  PetscCall(SVPHVoronoi3DCreate(&vor));
  for (PetscInt k = 0; k < repeat; k++) {
    PetscCall(PetscTime(&t0));
    PetscCall(SVPHVoronoi3DDelaunayOnly(vor, n, x));
    PetscCall(PetscTime(&t1));
    td[k] = t1 - t0;
    PetscCall(PetscTime(&t0));
    PetscCall(SVPHVoronoi3DCompute(vor, n, n, x, gid, 6, planes, -1.0, &vc));
    PetscCall(PetscTime(&t1));
    tp[k] = t1 - t0;
  }
  {
    const PetscReal d = Median(repeat, td), p = Median(repeat, tp);
    PetscReal       V = 0.0;
    for (PetscInt c = 0; c < n; c++) V += vc.vol[c];
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "{\"dim\": 3, \"n\": %" PetscInt_FMT ", \"t_delaunay_s\": %.6g, \"t_pipeline_s\": %.6g, \"ratio\": %.4g, \"n_faces\": %" PetscInt_FMT ", \"n_edges\": %" PetscInt_FMT ", \"n_vertices\": %" PetscInt_FMT ", \"volume_error\": %.3g, \"repeat\": %" PetscInt_FMT "}\n", n, (double)d, (double)p, (double)(p / d), vc.nface, vc.nedge, vc.nvert, (double)(V - 1.0), repeat));
  }
  PetscCall(SVPHVoronoi3DDestroy(&vor));
  PetscCall(PetscFree4(x, gid, td, tp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* -move: CGAL's move() of every generator by up to d/2 spacings per coordinate against a rebuild */
static PetscErrorCode BenchMove(SVPH svph, PetscInt nmove, const PetscReal moves[], PetscInt repeat, PetscReal tm[], PetscReal tb[])
{
  const PetscInt n = svph->p->nlocal + svph->p->nghost;
  PetscReal     *x1, lo[2] = {PETSC_MAX_REAL, PETSC_MAX_REAL}, hi[2] = {PETSC_MIN_REAL, PETSC_MIN_REAL}, dx;
  PetscRandom    rnd;
  PetscLogDouble t0, t1;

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
      PetscCall(PetscTime(&t0));
      PetscCall(SVPHVoronoi2DMoveOnly(svph->tess.vor, n, x1));
      PetscCall(PetscTime(&t1));
      tm[k] = t1 - t0;
      PetscCall(PetscTime(&t0));
      PetscCall(SVPHVoronoi2DDelaunayOnly(svph->tess.vor, n, x1));
      PetscCall(PetscTime(&t1));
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
  PetscReal     *td, *tp, *tr;
  PetscLogDouble t0, t1;
  char           opts[512], dist[64] = "random";
  PetscReal      moves[16];
  PetscInt       nmove = 16;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-n", &n, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-repeat", &repeat, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-distribution", dist, sizeof(dist), NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-dim", &dim, NULL));
  if (dim == 3) {
    PetscCall(Bench3D(n, repeat));
    PetscCall(PetscFinalize());
    return 0;
  }
  PetscCall(PetscSNPrintf(opts, sizeof(opts), "-svph_problem_type points -svph_points_distribution %s -svph_points_bc open -svph_problem_n %" PetscInt_FMT, dist, n));
  PetscCall(PetscOptionsInsertString(NULL, opts));
  PetscCall(PetscLogDefaultBegin()); /* the solver's report reads its log events (as build/svph starts them) */
  PetscCall(SVPHCreate(PETSC_COMM_WORLD, &svph));
  PetscCall(SVPHSetFromOptions(svph));
  PetscCall(SVPHSetUp(svph));
  PetscCall(PetscMalloc3(repeat, &td, repeat, &tp, repeat, &tr));
  for (PetscInt k = 0; k < repeat; k++) {
    PetscCall(PetscTime(&t0));
    PetscCall(SVPHVoronoi2DDelaunayOnly(svph->tess.vor, svph->p->nlocal + svph->p->nghost, svph->p->x));
    PetscCall(PetscTime(&t1));
    td[k] = t1 - t0;
    PetscCall(DMDestroy(&svph->tess.plex));
    PetscCall(PetscTime(&t0));
    PetscCall(SVPHTessBuild(svph));
    PetscCall(PetscTime(&t1));
    tp[k] = t1 - t0;
    PetscCall(PetscTime(&t0));
    PetscCall(SVPHTessBuild(svph));
    PetscCall(PetscTime(&t1));
    tr[k] = t1 - t0;
  }
  {
    const PetscReal d = Median(repeat, td), p = Median(repeat, tp), r = Median(repeat, tr);
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "{\"n\": %" PetscInt_FMT ", \"t_delaunay_s\": %.6g, \"t_pipeline_s\": %.6g, \"t_reuse_s\": %.6g, \"ratio\": %.4g, \"ratio_reuse\": %.4g, \"n_faces\": %" PetscInt_FMT ", \"n_vertices\": %" PetscInt_FMT ", \"repeat\": %" PetscInt_FMT "}\n", n, (double)d, (double)p, (double)r, (double)(p / d), (double)(r / d), svph->tess.nface, svph->tess.nvert, repeat));
  }
  PetscCall(PetscOptionsGetRealArray(NULL, NULL, "-move", moves, &nmove, NULL));
  if (nmove) PetscCall(BenchMove(svph, nmove, moves, repeat, td, tp));
  PetscCall(PetscFree3(td, tp, tr));
  PetscCall(SVPHDestroy(&svph));
  PetscCall(PetscFinalize());
  return 0;
}
