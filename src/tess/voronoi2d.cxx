/* voronoi2d.cxx - the 2D Voronoi cells of the local generators, clipped to a convex polygon (the
   talk's "constrained Voronoi diagram"; method.md 3.1-3.3, toolchain.md 3). The only C++ of svph:
   CGAL's Delaunay triangulation with exact predicates gives the topology; everything else is plain
   arrays handed back through a C API (src/include/svph/private/svphimpl.h), and every CGAL or
   standard-library exception becomes a PETSc error.

   Construction
   1. The generators (local particles, then ghosts) and four far "frame" points are triangulated; the
      frame makes every real cell bounded and collinear generator sets two-dimensional. The frame is
      inserted first, then the generators along one Hilbert curve (Triangulate()), so that CGAL's
      storage, and with it every loop below, follows the curve. Steps 2-5 walk flat arrays of the
      faces' generators and neighbours (by face number), not CGAL's pointers.
   2. A Voronoi vertex is the circumcentre of a Delaunay face, computed from the face's three
      points taken in lexicographic order, so that its bits do not depend on the input order, and
      relative to the vertex opposite the longest side (accurate for near-coincident pairs).
   3. Degeneracy rule (co-circular points, e.g. lattices): a Voronoi edge shorter than
      SVPH_VOR_MERGE times the distance of its two generators is collapsed: its two Voronoi vertices
      are one (union-find over the Delaunay faces) and the two generators are not neighbours. The
      merged vertex is the circumcentre of the three lexicographically smallest generators of the
      merged faces: the same point for any triangulation of a co-circular set.
   4. A cell is the cycle of its (merged) Voronoi vertices around its generator, counter-clockwise,
      clipped side by side by the convex polygon (Sutherland-Hodgman with an on-the-line band of
      width tol, so that mirror faces lying on a wall up to round-off are not cut into slivers).
      A clip point is keyed by (generator pair, side) and computed as the crossing of the pair's
      bisector with the side, from the two generators in lexicographic order, so both cells of a
      face get bit-identical vertices whatever the rest of the triangulation (one rank or N).
   5. Vertices and edges are numbered once: an edge shared by two local cells is created by the
      cell built first and found again by the other. Cells are built in the triangulation's
      storage order (spatially coherent), and each starts at its lexicographically smallest vertex. */
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <exception>
#include <limits>
#include <unordered_map>
#include <vector>

#include <svph/private/svphimpl.h>

namespace {

/* a face's number in the current compute; -1 in a face created since (a face CGAL changes in place
   keeps its old number, but not its old vertices: FaceVerts tells them apart) */
struct FaceInfo {
  PetscInt k = -1;
};

typedef CGAL::Exact_predicates_inexact_constructions_kernel        K;

/* The kernel with one predicate answered before CGAL's filters: four points that are the corners of
   an axis-parallel rectangle (each x and each y value taken by exactly two of them) are co-circular in
   exact arithmetic, whatever the rounding of their coordinates (the circle is centred on the
   rectangle's centre). On a square lattice every cell of the triangulation is such a rectangle;
   CGAL's static and interval filters cannot certify a zero there and evaluate the determinant in
   multi-precision (Mpzf), about a tenth of a Sedov run. The answer is the exact one, so the
   triangulation (and every result) is the same; any other quadruple goes to CGAL's predicate. */
struct Kernel : K {
  struct Side_of_oriented_circle_2 {
    typedef CGAL::Oriented_side result_type;
    static int Pairs(double a, double b, double c, double d) { return (a == b) + (a == c) + (a == d) + (b == c) + (b == d) + (c == d); }
    result_type operator()(const K::Point_2 &p, const K::Point_2 &q, const K::Point_2 &r, const K::Point_2 &t) const
    {
      /* exactly two equal pairs among four values is the pattern {a, a, b, b} with a != b ({a, a, a, b} has
         three, {a, a, b, c} one, {a, a, a, a} six); with four distinct points the two patterns are the four
         corners (a, c), (a, d), (b, c), (b, d) */
      if (Pairs(p.x(), q.x(), r.x(), t.x()) == 2 && Pairs(p.y(), q.y(), r.y(), t.y()) == 2) return CGAL::ON_ORIENTED_BOUNDARY;
      return K().side_of_oriented_circle_2_object()(p, q, r, t);
    }
  };
  Side_of_oriented_circle_2 side_of_oriented_circle_2_object() const { return Side_of_oriented_circle_2(); }
};

typedef CGAL::Triangulation_vertex_base_with_info_2<PetscInt, Kernel> Vb;
typedef CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>   Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb>                  Tds;
typedef CGAL::Delaunay_triangulation_2<Kernel, Tds>                   DT;
typedef K::Point_2                                                 Point;

const double SVPH_VOR_MERGE = 1e-12; /* relative length below which a Voronoi edge is collapsed */
const PetscInt FRAME        = -1000000000; /* info of the four frame points: FRAME ... FRAME - 3 */

struct Pt {
  double x, y;
};
inline bool LexLess(const Pt &a, const Pt &b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

/* circumcentre of three points, taken in lexicographic order (order-independent bits) */
Pt Circumcentre(Pt a, Pt b, Pt c)
{
  if (LexLess(b, a)) std::swap(a, b);
  if (LexLess(c, b)) std::swap(b, c);
  if (LexLess(b, a)) std::swap(a, b);
  { /* the origin of the formula: the vertex opposite the longest side (ties: the lexicographic order).
       With a near pair b, c and a far a, the origin a would make d = 2 (b - a) x (c - a) the difference
       of two products of size L^2 for a result of size L |b - c| (relative error eps L / |b - c|:
       1e-4 for a pair 1e-12 apart); from b, the short side c - b is exact and d is accurate. */
    const double lab = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y), lbc = (c.x - b.x) * (c.x - b.x) + (c.y - b.y) * (c.y - b.y), lca = (a.x - c.x) * (a.x - c.x) + (a.y - c.y) * (a.y - c.y);
    if (lca > lbc && lca >= lab) std::swap(a, b); /* longest c-a: origin b */
    else if (lab > lbc && lab > lca) std::swap(a, c); /* longest a-b: origin c */
  }
  const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const double d = 2.0 * (bx * cy - by * cx), b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  return Pt{a.x + (cy * b2 - by * c2) / d, a.y + (bx * c2 - cx * b2) / d};
}

/* a polygon vertex during clipping: coordinates, key, label of the edge leaving it */
struct PV {
  Pt       p;
  int      kind;    /* 0: Voronoi vertex (a = merged face); 1: clip point (a, b generator pair, c side); 2: corner (a, b sides) */
  PetscInt a, b, c;
  PetscInt label;   /* generator across the outgoing edge, or -1 - side for a clip edge */
};

struct KeyHash {
  size_t operator()(const std::array<PetscInt, 4> &k) const
  {
    size_t h = 1469598103934665603ull;
    for (PetscInt v : k) h = (h ^ (size_t)v) * 1099511628211ull;
    return h;
  }
};

struct Vor2D {
  DT                                     dt;
  std::vector<std::pair<Point, PetscInt>> pts;
  std::vector<Pt>                        cc;      /* per face: circumcentre, then the merged-group point (NaN: no local generator) */
  std::vector<std::array<PetscInt, 3>>   fverts;  /* per face: its generators (vertex infos), in CGAL's order */
  std::vector<std::array<PetscInt, 3>>   fnbr;    /* per face: the number of the face across from each vertex (-1: infinite) */
  std::vector<PetscInt>                  vface;   /* per local generator: a face of its star */
  double                                 frame[4][2]; /* the frame points (infos FRAME ... FRAME - 3) */
  std::vector<Pt>                        cc0;     /* the circumcentres of the previous compute, */
  std::vector<std::array<PetscInt, 3>>   fverts0; /* and its faces' generators (the append reuses them) */
  std::vector<std::pair<PetscInt, Pt>>   ccraw;   /* the circumcentres that merged-group points replaced in cc */
  PetscInt                               nlcc = -1; /* the local generators of the compute that set cc */
  std::vector<PetscInt>                  parent;  /* union-find over faces */
  std::vector<PetscInt>                  vid;     /* per merged face: vertex id, or -1 */
  std::vector<PetscInt>                  merged, gnext, groots; /* the degeneracy rule's groups (kept: no allocation per build) */
  std::vector<PV>                        poly, tmp;
  std::unordered_map<std::array<PetscInt, 4>, PetscInt, KeyHash> special; /* clip points, corners */
  /* output */
  std::vector<PetscInt>  cstart, cslot, cedge, ev, ea, eb;
  std::vector<PetscInt>  cnbr; /* parallel to cedge: the label (generator or side) across the edge from the cell */
  std::vector<PetscReal> vx;
  PetscInt               nmerged = 0;
  PetscInt               ntri    = 0; /* generators in dt (the frame not counted) */

  /* the coordinates of the generator with info g (a frame point for g <= FRAME) */
  const double *Coord(const PetscReal x[], PetscInt g) const { return g >= 0 ? &x[2 * g] : frame[FRAME - g]; }

  PetscInt Find(PetscInt f)
  {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  }
};

inline double SideDistance(const SVPHDomainSide *side, PetscInt s, const Pt &p)
{
  const PetscReal q[2] = {p.x, p.y};
  return SVPHDomainSideDistance(&side[s], q);
}

/* intersection of the segment pq with the line of side s, from the lexicographically ordered ends */
Pt ClipPoint(const SVPHDomainSide *side, PetscInt s, Pt p, Pt q)
{
  if (LexLess(q, p)) std::swap(p, q);
  const double dp = SideDistance(side, s, p), dq = SideDistance(side, s, q);
  const double t  = dp / (dp - dq);
  return Pt{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
}

/* The point where the bisector of the generators p and q (lexicographically ordered) crosses the line of
   side s: from the two generators and the side alone, so that it has the same bits whatever else the
   triangulation holds (on N ranks the far end of an edge leaving the clip polygon can be another
   vertex than on one rank: the generators that end it there lie beyond the halo). Falls back to the
   edge's end points when the bisector runs (nearly) along the side. */
Pt BisectorClipPoint(const SVPHDomainSide *side, PetscInt s, Pt p, Pt q, Pt a, Pt b)
{
  if (LexLess(q, p)) std::swap(p, q);
  const SVPHDomainSide &d  = side[s];
  const double          mx = 0.5 * (p.x + q.x), my = 0.5 * (p.y + q.y), tx = p.y - q.y, ty = q.x - p.x;
  const double          f = d.e[0] * (my - d.a[1]) - d.e[1] * (mx - d.a[0]), g = d.e[0] * ty - d.e[1] * tx;
  if (!(std::fabs(g) > 1e-6 * d.len * std::hypot(tx, ty))) return ClipPoint(side, s, a, b);
  const double t = -f / g;
  return Pt{mx + t * tx, my + t * ty};
}

/* (e x (p - a)) / |e| with a multiply by the domain's 1/|e| instead of the division: the fast test */
inline double FastDistance(const SVPHDomainSide &d, double x, double y)
{
  return (d.e[0] * (y - d.a[1]) - d.e[1] * (x - d.a[0])) * d.ilen;
}

/* Is vertex p beyond side s (SideDistance < -tol)? A multiply instead of SideDistance's division
   and square root; only inside a band of half a tol around the threshold (where the two
   roundings could disagree) is the exact SideDistance consulted, so the answer is the exact one. */
inline bool Beyond(const SVPHDomainSide *side, PetscInt s, const Pt &p, double tol, double band)
{
  const double dd = FastDistance(side[s], p.x, p.y);
  if (dd < -tol - band) return true;
  if (dd > -tol + band) return false;
  return SideDistance(side, s, p) < -tol;
}

/* Clip the cell polygon V.poly (generator i) by the convex polygon, side by side. */
void ClipCell(Vor2D &V, PetscInt i, const PetscReal *clip, const SVPHDomainSide *side, PetscInt nclip, const SVPHDomainClipGrid *grid, double tol, const PetscReal *x)
{
  const PetscReal *xi = &x[2 * i];
  /* the crossing of side s by the edge A -> B, which separates i from generator j >= 0 */
  auto cross = [&](PetscInt s, const PV &A, const PV &B, PetscInt j) {
    return j >= 0 ? BisectorClipPoint(side, s, Pt{xi[0], xi[1]}, Pt{x[2 * j], x[2 * j + 1]}, A.p, B.p) : ClipPoint(side, s, A.p, B.p);
  };
  const double band = 0.5 * tol; /* tol = 64 eps diam: far wider than the two roundings can differ near a side */
  double       R2   = 0.0, R;  /* the cell lies in the disk of radius R about its generator */
  for (const PV &v : V.poly) R2 = std::max(R2, (v.p.x - xi[0]) * (v.p.x - xi[0]) + (v.p.y - xi[1]) * (v.p.y - xi[1]));
  R = std::sqrt(R2) * (1.0 + 1e-12); /* a bound: the relative rounding of the root is ~1e-16 */
  /* every side passes the disk test below if the disk lies inside the clip polygon by more than the
     rounding of the fast distances (a few eps diam, far below tol): the cells away from the clip
     boundary skip the side loop (the domain's clip grid, a Lipschitz lower bound of the distance) */
  if (SVPHDomainClipGridBound(grid, xi) - R > 2.0 * tol) return;
  for (PetscInt s = 0; s < nclip; s++) {
    const size_t n   = V.poly.size();
    bool         any = false;
    /* no vertex can be beyond side s if the disk is inside it by more than the band (the cells
       clipped by earlier sides only shrink, so the disk stays a bound) */
    if (FastDistance(side[s], xi[0], xi[1]) - R > -tol + 2.0 * band) continue;
    for (size_t k = 0; k < n && !any; k++) any = Beyond(side, s, V.poly[k].p, tol, band);
    if (!any) continue;
    V.tmp.clear();
    for (size_t k = 0; k < n; k++) {
      const PV    &A = V.poly[k], &B = V.poly[(k + 1) % n];
      const double dA = SideDistance(side, s, A.p), dB = SideDistance(side, s, B.p);
      const bool   Aout = dA < -tol, Bout = dB < -tol, Aon = !Aout && dA <= tol, Bon = !Bout && dB <= tol;
      if (!Aout) {
        PV out = A;
        if (Bout) {
          if (Aon) out.label = -1 - s;
          else {
            V.tmp.push_back(out);
            out = PV{cross(s, A, B, A.label), 1, 0, 0, s, -1 - s};
            if (A.label >= 0) {
              out.a = PetscMin(i, A.label);
              out.b = PetscMax(i, A.label);
            } else { /* a clip edge cut by another side: a corner of the two sides */
              out.kind = 2;
              out.a    = PetscMin(-1 - A.label, s);
              out.b    = PetscMax(-1 - A.label, s);
              out.c    = 0;
            }
          }
        }
        V.tmp.push_back(out);
      } else if (!Bout && !Bon) {
        PV in{cross(s, A, B, A.label), 1, 0, 0, s, A.label};
        if (A.label >= 0) {
          in.a = PetscMin(i, A.label);
          in.b = PetscMax(i, A.label);
        } else {
          in.kind = 2;
          in.a    = PetscMin(-1 - A.label, s);
          in.b    = PetscMax(-1 - A.label, s);
          in.c    = 0;
        }
        V.tmp.push_back(in);
      }
    }
    /* a corner between adjacent sides is the clip polygon's own vertex, exactly */
    for (PV &v : V.tmp)
      if (v.kind == 2) {
        const PetscInt s1 = v.a, s2 = v.b;
        if (s2 == s1 + 1 || (s1 == 0 && s2 == nclip - 1)) {
          const PetscInt k = (s2 == s1 + 1) ? s2 : 0;
          v.p              = Pt{clip[2 * k], clip[2 * k + 1]};
        }
      }
    V.poly.swap(V.tmp);
    if (V.poly.empty()) return;
  }
}

/* Whether the n points x[] are in an order that sweeps the plane locally: the mean distance between
   consecutive points at most INPUT_ORDER_LOCAL mean spacings (sqrt of the box area per point). The rows of
   a lattice give about 2 (a spacing along a row, a row's length at each of its ends), a Hilbert curve 1-2,
   a random order about 0.5 sqrt(n). Inserted in such an order (each from the last one's face) the points
   cost CGAL no more than along a Hilbert curve (the Sedov lattice less: 1.71 against 2.13 s of CGAL per
   run at 60 x 60), the curve's sort (a tenth of the tessellation) is saved, and the cells come out in the
   particles' own order. */
#define INPUT_ORDER_LOCAL 4.0
static bool InputOrderIsLocal(PetscInt n, const PetscReal x[], const double lo[], const double hi[])
{
  const double area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
  double       s    = 0.0;
  if (n < 2 || !(area > 0.0)) return true;
  for (PetscInt i = 1; i < n; i++) {
    const double dx = x[2 * i] - x[2 * i - 2], dy = x[2 * i + 1] - x[2 * i - 1];
    s += std::sqrt(dx * dx + dy * dy);
  }
  return s / (n - 1) <= INPUT_ORDER_LOCAL * std::sqrt(area / n);
}

/* Triangulate the n generators and the four frame points: a square 4x the half-size of the box
   around the generators and the clip polygon, so that no frame point shapes a cell inside it. */
void Triangulate(Vor2D &V, PetscInt n, const PetscReal x[], PetscInt nclip, const PetscReal clip[])
{
  double lo[2] = {x[0], x[1]}, hi[2] = {x[0], x[1]};
  auto   grow  = [&](const PetscReal *q) {
    for (int d = 0; d < 2; d++) {
      lo[d] = std::min(lo[d], (double)q[d]);
      hi[d] = std::max(hi[d], (double)q[d]);
    }
  };
  for (PetscInt k = 0; k < nclip; k++) grow(&clip[2 * k]);
  for (PetscInt i = 0; i < n; i++) grow(&x[2 * i]);
  const double cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]), R = std::max(2.0 * std::max(hi[0] - lo[0], hi[1] - lo[1]), 1e-300);
  V.pts.resize(n + 4);
  for (PetscInt i = 0; i < n; i++) V.pts[i] = std::make_pair(Point(x[2 * i], x[2 * i + 1]), i);
  V.pts[n]     = std::make_pair(Point(cx - R, cy - R), FRAME);
  V.pts[n + 1] = std::make_pair(Point(cx + R, cy - R), FRAME - 1);
  V.pts[n + 2] = std::make_pair(Point(cx + R, cy + R), FRAME - 2);
  V.pts[n + 3] = std::make_pair(Point(cx - R, cy + R), FRAME - 3);
  for (int k = 0; k < 4; k++) {
    V.frame[k][0] = V.pts[n + k].first.x();
    V.frame[k][1] = V.pts[n + k].first.y();
  }
  V.dt.clear();
  /* the frame first (every generator then falls inside the triangulation), then the generators in one
     sweep, each located from the last one's face. Not CGAL's range insertion, whose spatial sort inserts
     in rounds of growing density (BRIO): the vertices and faces are stored in insertion order, and the
     cells, built in that order, then sweep the box several times. One sweep keeps the cells, their faces
     and the face sums local (a fifth of a 2D run at 4e4-1e5 particles); the degeneracy rule makes the
     cells independent of the order (a co-circular set's diagonals). The sweep is the generators' own
     order if it is already local (InputOrderIsLocal(): a lattice's rows, as every scene starts), so that
     the cells, faces and sums follow the particle arrays too; else one Hilbert curve */
  for (PetscInt k = 0; k < 4; k++) V.dt.insert(V.pts[n + k].first)->info() = V.pts[n + k].second;
  if (!InputOrderIsLocal(n, x, lo, hi)) {
    typedef CGAL::First_of_pair_property_map<std::pair<Point, PetscInt>> PointOf;
    CGAL::hilbert_sort(V.pts.begin(), V.pts.begin() + n, CGAL::Spatial_sort_traits_adapter_2<K, PointOf>(PointOf()), CGAL::Hilbert_sort_median_policy());
  }
  DT::Face_handle hint;
  for (PetscInt q = 0; q < n; q++) {
    const DT::Vertex_handle v = V.dt.insert(V.pts[q].first, hint);
    v->info()                 = V.pts[q].second; /* a duplicate point: the count check below names it */
    hint                      = v->face();
  }
}

PetscErrorCode Compute(Vor2D &V, PetscInt n, PetscInt nl, const PetscReal x[], const PetscInt gid[], SVPHDomain dom, PetscReal tol, PetscInt nkeep, SVPHVoronoi2DCells *out)
{
  const PetscReal      *clip;
  const SVPHDomainSide *side;
  const SVPHDomainClipGrid *grid;
  PetscInt              nclip;

  PetscFunctionBeginUser;
  PetscCall(SVPHDomainGetClipSides(dom, &nclip, &clip, &side));
  PetscCall(SVPHDomainGetClipGrid(dom, &grid));
  PetscCheck(nclip >= 3, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "The 2D tessellation needs a 2D domain (its clip polygon)");
  /* 1. triangulate generators + frame (or insert the generators after the first nkeep into the last triangulation) */
  PetscCall(PetscLogEventBegin(SVPH_VorCGAL, 0, 0, 0, 0));
  if (nkeep > 0) {
    PetscCheck(nkeep == V.ntri && nkeep <= n, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Appending to a triangulation of %" PetscInt_FMT " generators, not %" PetscInt_FMT, V.ntri, nkeep);
    const size_t n0 = V.pts.size();
    for (PetscInt i = nkeep; i < n; i++) V.pts.push_back(std::make_pair(Point(x[2 * i], x[2 * i + 1]), i));
    V.dt.insert(V.pts.begin() + n0, V.pts.end());
  } else Triangulate(V, n, x, nclip, clip);
  V.ntri = n;
  PetscCall(PetscLogEventEnd(SVPH_VorCGAL, 0, 0, 0, 0));
  if ((PetscInt)V.dt.number_of_vertices() != n + 4) { /* duplicates: name the first pair */
    std::vector<char> seen(n, 0);
    for (auto v = V.dt.finite_vertices_begin(); v != V.dt.finite_vertices_end(); ++v)
      if (v->info() >= 0) seen[v->info()] = 1;
    for (PetscInt i = 0; i < n; i++)
      if (!seen[i]) {
        const PetscInt j = V.dt.nearest_vertex(Point(x[2 * i], x[2 * i + 1]))->info();
        if (j >= 0)
          SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "Duplicate generator positions: particle %" PetscInt_FMT " and particle %" PetscInt_FMT " (global ids%s) both at (%.17g, %.17g)", gid[i], gid[j], (i >= nl || j >= nl) ? "; one of them a boundary image" : "", (double)x[2 * i], (double)x[2 * i + 1]);
        SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "Particle %" PetscInt_FMT " at (%.17g, %.17g) coincides with the tessellation frame (domain far too large?)", gid[i], (double)x[2 * i], (double)x[2 * i + 1]);
      }
  }
  /* 2. faces and circumcentres. Only the faces with a local generator have a use for theirs (the
     cells and the degeneracy rule see no other). Appending, a face whose generators are those of face
     k0 of the previous compute (the same three, so none of them new) has its circumcentre, bit for
     bit: it is taken over (a face CGAL created or changed since holds a new generator). */
  const PetscInt nf = (PetscInt)V.dt.number_of_faces();
  for (const auto &kv : V.ccraw) V.cc[kv.first] = kv.second; /* the faces' own circumcentres again */
  V.ccraw.clear();
  if (nkeep > 0 && V.nlcc == nl) {
    V.cc0.swap(V.cc);
    V.fverts0.swap(V.fverts);
  } else {
    V.cc0.clear();
    V.fverts0.clear();
  }
  V.cc.resize(nf);
  V.fverts.resize(nf);
  V.fnbr.resize(nf);
  V.vface.resize(nl);
  V.parent.resize(nf);
  {
    const PetscInt nf0 = (PetscInt)V.cc0.size();
    const double   nan = std::numeric_limits<double>::quiet_NaN();
    PetscInt       k   = 0;
    for (auto f = V.dt.finite_faces_begin(); f != V.dt.finite_faces_end(); ++f, ++k) {
      const PetscInt                k0 = f->info().k;
      const std::array<PetscInt, 3> g{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
      f->info().k = k;
      V.parent[k] = k;
      V.fverts[k] = g;
      for (int e = 0; e < 3; e++)
        if (g[e] >= 0 && g[e] < nl) V.vface[g[e]] = k;
      if (!((g[0] >= 0 && g[0] < nl) || (g[1] >= 0 && g[1] < nl) || (g[2] >= 0 && g[2] < nl))) V.cc[k] = Pt{nan, nan};
      else if (k0 >= 0 && k0 < nf0 && V.fverts0[k0] == g && !std::isnan(V.cc0[k0].x)) V.cc[k] = V.cc0[k0];
      else {
        const Point &a = f->vertex(0)->point(), &b = f->vertex(1)->point(), &c = f->vertex(2)->point();
        V.cc[k]        = Circumcentre(Pt{a.x(), a.y()}, Pt{b.x(), b.y()}, Pt{c.x(), c.y()});
      }
    }
    /* the faces' adjacency by number: the degeneracy rule and the cells below walk these flat arrays
       instead of CGAL's faces and vertices (a third of the memory per face, in one place; at 1e5
       generators the pointer chase was a quarter of a 2D run) */
    k = 0;
    for (auto f = V.dt.finite_faces_begin(); f != V.dt.finite_faces_end(); ++f, ++k)
      for (int e = 0; e < 3; e++) {
        const DT::Face_handle gh = f->neighbor(e);
        V.fnbr[k][e]             = V.dt.is_infinite(gh) ? -1 : gh->info().k;
      }
  }
  V.nlcc = nl;
  /* 3. degeneracy rule: collapse the short Voronoi edges around local generators */
  V.nmerged = 0;
  std::vector<PetscInt> &merged = V.merged; /* faces whose group has more than one member (with repeats) */
  merged.clear();
  for (PetscInt f = 0; f < nf; f++) {
    for (int e = 0; e < 3; e++) {
      const PetscInt g = V.fnbr[f][e];
      if (g < f) continue; /* an infinite neighbour (-1) too */
      const PetscInt i = V.fverts[f][DT::cw(e)], j = V.fverts[f][DT::ccw(e)];
      if (!((i >= 0 && i < nl) || (j >= 0 && j < nl))) continue;
      const double *pi = V.Coord(x, i), *pj = V.Coord(x, j);
      const double  lx = V.cc[f].x - V.cc[g].x, ly = V.cc[f].y - V.cc[g].y, dx = pi[0] - pj[0], dy = pi[1] - pj[1];
      if (lx * lx + ly * ly <= SVPH_VOR_MERGE * SVPH_VOR_MERGE * (dx * dx + dy * dy)) {
        const PetscInt rf = V.Find(f), rg = V.Find(g);
        V.nmerged++;
        merged.push_back(f);
        merged.push_back(g);
        if (rf != rg) V.parent[std::max(rf, rg)] = std::min(rf, rg);
      }
    }
  }
  if (!merged.empty()) {
    /* the point of a merged group: the circumcentre of the three lexicographically smallest distinct
       generators of its faces. The faces are bucketed by root (a list through gnext, heads in vid, which
       the cells reset below), and the three points kept sorted as the faces stream by: a lattice has a
       group per square, so no per-group container. */
    std::vector<PetscInt> &head = V.vid, &next = V.gnext, &roots = V.groots;
    head.assign(nf, -1);
    next.resize(merged.size());
    roots.clear();
    for (size_t q = 0; q < merged.size(); q++) {
      const PetscInt r = V.Find(merged[q]);
      if (head[r] < 0) roots.push_back(r);
      next[q] = head[r];
      head[r] = (PetscInt)q;
    }
    for (PetscInt r : roots) {
      Pt  best[3];
      int nb = 0;
      for (PetscInt q = head[r]; q >= 0; q = next[q]) {
        for (int k = 0; k < 3; k++) {
          const double *pq = V.Coord(x, V.fverts[merged[q]][k]);
          const Pt      u{pq[0], pq[1]};
          int          at = nb;
          bool         dup = false;
          for (int m = 0; m < nb; m++) {
            if (u.x == best[m].x && u.y == best[m].y) {
              dup = true;
              break;
            }
            if (LexLess(u, best[m])) {
              at = m;
              break;
            }
          }
          if (dup || at >= 3) continue;
          for (int m = std::min(nb, 2); m > at; m--) best[m] = best[m - 1];
          best[at] = u;
          nb       = std::min(nb + 1, 3);
        }
      }
      V.ccraw.emplace_back(r, V.cc[r]);
      V.cc[r] = Circumcentre(best[0], best[1], best[2]);
    }
  }
  /* 4-5. cells */
  V.vid.assign(nf, -1);
  V.special.clear();
  V.cstart.assign(1, 0);
  V.cedge.clear();
  V.cnbr.clear();
  V.ev.clear();
  V.ea.clear();
  V.eb.clear();
  V.vx.clear();
  auto vertex_id = [&](const PV &v) -> PetscInt {
    PetscInt *slot;
    if (v.kind == 0) slot = &V.vid[v.a];
    else {
      auto it = V.special.emplace(std::array<PetscInt, 4>{(PetscInt)v.kind, v.a, v.b, v.c}, -1).first;
      slot    = &it->second;
    }
    if (*slot < 0) {
      *slot = (PetscInt)(V.vx.size() / 2);
      V.vx.push_back(v.p.x);
      V.vx.push_back(v.p.y);
    }
    return *slot;
  };
  /* cells in the triangulation's storage order (the insertion order: the particles' own if it is local,
     else a Hilbert curve, Triangulate()), which keeps the face and cell accesses local whatever the order
     of the particles */
  V.cslot.assign(nl, -1);
  PetscInt nslot = 0;
  std::vector<PetscInt> cvid;
  for (auto vh = V.dt.finite_vertices_begin(); vh != V.dt.finite_vertices_end(); ++vh) {
    const PetscInt i = vh->info();
    if (i < 0 || i >= nl) continue;
    /* the merged Voronoi vertices around i, counter-clockwise, and the neighbour across each edge */
    V.poly.clear();
    /* counter-clockwise, as CGAL's face circulator: across the edge at ccw(k) of the face where i is
       vertex k (from the last face numbered with i: the cycle is rotated to its smallest vertex below) */
    const PetscInt f0 = V.vface[i];
    PetscInt       f  = f0;
    do {
      const std::array<PetscInt, 3> &fv  = V.fverts[f];
      const int                      k   = fv[0] == i ? 0 : (fv[1] == i ? 1 : 2);
      const PetscInt                 nbr = fv[DT::cw(k)]; /* shared with the next face counter-clockwise */
      const PetscInt                 r   = V.Find(f);
      if (!V.poly.empty() && V.poly.back().a == r) V.poly.back().label = nbr;
      else V.poly.push_back(PV{V.cc[r], 0, r, 0, 0, nbr});
      f = V.fnbr[f][DT::ccw(k)];
      PetscCheck(f >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The Delaunay star of particle %" PetscInt_FMT " at (%g, %g) reaches the infinite vertex", gid[i], (double)x[2 * i], (double)x[2 * i + 1]);
    } while (f != f0);
    while (V.poly.size() > 1 && V.poly.back().a == V.poly.front().a) V.poly.pop_back(); /* a run across the start */
    PetscCheck(V.poly.size() >= 3, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Voronoi cell of particle %" PetscInt_FMT " at (%g, %g) has %d vertices", gid[i], (double)x[2 * i], (double)x[2 * i + 1], (int)V.poly.size());
    ClipCell(V, i, clip, side, nclip, grid, tol, x);
    PetscCheck(V.poly.size() >= 3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle %" PetscInt_FMT " at (%.17g, %.17g): its Voronoi cell is empty after clipping to the domain (outside it?)", gid[i], (double)x[2 * i], (double)x[2 * i + 1]);
    /* start at the lexicographically smallest vertex */
    size_t s0 = 0;
    for (size_t k = 1; k < V.poly.size(); k++)
      if (LexLess(V.poly[k].p, V.poly[s0].p)) s0 = k;
    std::rotate(V.poly.begin(), V.poly.begin() + s0, V.poly.end());
    const size_t m = V.poly.size();
    cvid.resize(m);
    for (size_t k = 0; k < m; k++) cvid[k] = vertex_id(V.poly[k]);
    for (size_t k = 0; k < m; k++) {
      const PetscInt j = V.poly[k].label;
      PetscInt       e = -1;
      PetscCheck(j > FRAME, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The clipped cell of particle %" PetscInt_FMT " at (%g, %g) borders the tessellation frame", gid[i], (double)x[2 * i], (double)x[2 * i + 1]);
      if (j >= 0 && j < nl && V.cslot[j] >= 0) { /* created by cell j: find it in j's lists (an edge of j with i across it has ea j: i is built after j) */
        for (PetscInt q = V.cstart[V.cslot[j]]; q < V.cstart[V.cslot[j] + 1] && e < 0; q++)
          if (V.cnbr[q] == i) e = V.cedge[q];
        PetscCheck(e >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Voronoi face between particles %" PetscInt_FMT " and %" PetscInt_FMT " is seen by one cell only", gid[j], gid[i]);
      } else {
        e = (PetscInt)V.ea.size();
        V.ev.push_back(cvid[k]);
        V.ev.push_back(cvid[(k + 1) % m]);
        V.ea.push_back(i);
        V.eb.push_back(j);
      }
      V.cedge.push_back(e);
      V.cnbr.push_back(j);
    }
    V.cstart.push_back((PetscInt)V.cedge.size());
    V.cslot[i] = nslot++;
  }
  PetscCheck(nslot == nl, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%" PetscInt_FMT " of %" PetscInt_FMT " local cells built", nslot, nl);
  out->ncell   = nl;
  out->cslot   = V.cslot.data();
  out->nvert   = (PetscInt)(V.vx.size() / 2);
  out->nedge   = (PetscInt)V.ea.size();
  out->cstart  = V.cstart.data();
  out->cedge   = V.cedge.data();
  out->ev      = V.ev.data();
  out->ea      = V.ea.data();
  out->eb      = V.eb.data();
  out->vx      = V.vx.data();
  out->nmerged = V.nmerged;
  PetscFunctionReturn(PETSC_SUCCESS);
}

} /* namespace */

PetscErrorCode SVPHVoronoi2DCreate(void **ctx)
{
  PetscFunctionBeginUser;
  try {
    *ctx = new Vor2D();
  } catch (const std::exception &e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_MEM, "Cannot create the 2D tessellator: %s", e.what());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHVoronoi2DDestroy(void **ctx)
{
  PetscFunctionBeginUser;
  delete static_cast<Vor2D *>(*ctx);
  *ctx = nullptr;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHVoronoi2DCompute - the Voronoi cells of the first nl of n generators, clipped to a convex polygon

   Input Parameters:
+  ctx - the tessellator (SVPHVoronoi2DCreate()), its storage kept across calls
.  n, nl - generators and how many of them (the first) are local
.  x - positions, 2 n
.  gid - global ids (for error messages)
.  dom - the domain: its clip polygon (SVPHDomainGetClipPolygon(), counter-clockwise) and that
         polygon's sides as half-spaces, computed once by the domain
-  tol - distance within which a vertex counts as on a clip side (usually SVPHDomainGetTolerance())

   Output Parameter:
.  cells - cycles, edges and vertices (see SVPHVoronoi2DCells), valid until the next call

   Level: developer
@*/
PetscErrorCode SVPHVoronoi2DCompute(void *ctx, PetscInt n, PetscInt nl, const PetscReal x[], const PetscInt gid[], SVPHDomain dom, PetscReal tol, SVPHVoronoi2DCells *cells)
{
  PetscFunctionBeginUser;
  try {
    PetscCall(Compute(*static_cast<Vor2D *>(ctx), n, nl, x, gid, dom, tol, 0, cells));
  } catch (const std::exception &e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "2D Voronoi tessellation (CGAL) failed: %s", e.what());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHVoronoi2DComputeAppend - as SVPHVoronoi2DCompute(), for generators whose first nkeep are those of
   the previous compute on the same tessellator, unchanged (the void generators' second pass): only
   x[2 nkeep ..) are inserted into the kept triangulation. The frame of the previous call must still
   enclose them (points inside its clip polygon do).

   Level: developer

.seealso: `SVPHVoronoi2DCompute()`
@*/
PetscErrorCode SVPHVoronoi2DComputeAppend(void *ctx, PetscInt n, PetscInt nl, PetscInt nkeep, const PetscReal x[], const PetscInt gid[], SVPHDomain dom, PetscReal tol, SVPHVoronoi2DCells *cells)
{
  PetscFunctionBeginUser;
  try {
    PetscCall(Compute(*static_cast<Vor2D *>(ctx), n, nl, x, gid, dom, tol, nkeep, cells));
  } catch (const std::exception &e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "2D Voronoi tessellation (CGAL) failed: %s", e.what());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The bare triangulation of n points (plus the frame), for the tessellation benchmark. */
PetscErrorCode SVPHVoronoi2DDelaunayOnly(void *ctx, PetscInt n, const PetscReal x[])
{
  Vor2D &V = *static_cast<Vor2D *>(ctx);

  PetscFunctionBeginUser;
  try {
    Triangulate(V, n, x, 0, NULL);
    V.ntri = -1; /* not a tessellation: nothing to append to */
  } catch (const std::exception &e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "Delaunay triangulation (CGAL) failed: %s", e.what());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* For the tessellation benchmark (tests/bench/bench_tess.c -move): move every generator of the bare
   triangulation of the last SVPHVoronoi2DDelaunayOnly() call on the same n points to x[] (CGAL's
   Delaunay_triangulation_2::move(), which re-locates and flips where the displacement needs it), the
   alternative to a rebuild when points only move a little. */
PetscErrorCode SVPHVoronoi2DMoveOnly(void *ctx, PetscInt n, const PetscReal x[])
{
  Vor2D &V = *static_cast<Vor2D *>(ctx);

  PetscFunctionBeginUser;
  PetscCheck(V.ntri == -1 && (PetscInt)V.dt.number_of_vertices() == n + 4, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "SVPHVoronoi2DMoveOnly() moves the %" PetscInt_FMT " points of the last SVPHVoronoi2DDelaunayOnly()", n);
  try {
    std::vector<DT::Vertex_handle> vh(n);
    for (auto v = V.dt.finite_vertices_begin(); v != V.dt.finite_vertices_end(); ++v)
      if (v->info() >= 0) vh[v->info()] = v;
    for (PetscInt i = 0; i < n; i++) V.dt.move(vh[i], Point(x[2 * i], x[2 * i + 1]));
  } catch (const std::exception &e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "Moving the Delaunay triangulation (CGAL) failed: %s", e.what());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}
