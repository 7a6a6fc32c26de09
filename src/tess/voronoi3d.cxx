/* voronoi3d.cxx - the 3D Voronoi cells of the local generators, clipped to a convex polyhedron given as
   half-spaces (method.md 3.1-3.3, 3.6; toolchain.md 3). CGAL's Delaunay_triangulation_3 with exact
   predicates gives the topology; the polyhedra, their clipping and their geometry are ours, handed
   back as plain arrays through a C API (src/include/svph/private/svphimpl.h). Every CGAL or
   standard-library exception becomes a PETSc error.

   Construction
   1. The generators (local particles, then ghosts) and eight far "frame" points (the corners of a cube
      twice the size of the box around the generators and the clip polyhedron) are triangulated: every
      real cell is bounded and no frame point shapes any part of a cell inside the clip polyhedron.
   2. A Voronoi vertex is the circumcentre of a Delaunay tetrahedron, from its four points in
      lexicographic order (EquidistantPoint()): three bisector conditions of point pairs, the shortest
      pair first, each difference taken from the points themselves (exact for a near pair) -- so its
      bits do not depend on the input order and a pair 1e-12 apart still gets a planar face. A
      tetrahedron of normalised volume below SVPH_VOR_EXACT (1e-3) has its circumcentre solved in
      exact rational arithmetic and rounded.
   3. Degeneracy rule (co-spherical points, e.g. lattices): a Voronoi edge (dual to a Delaunay facet)
      shorter than SVPH_VOR_MERGE (1e-12) times the shortest side of its facet is collapsed: the two
      tetrahedra's vertices are one (union-find over the tetrahedra). A merged group's point is the
      circumcentre of its best-shaped member (largest normalised volume, ties by the sorted points):
      CGAL's triangulation is unique for a point set (symbolic perturbation), so this is the same
      point for the same points in any order. A Voronoi face left with fewer than three distinct
      vertices is dropped: its two generators are not neighbours (a cubic lattice gives exact cubes).
   4. The face between generators i and j is the cycle of (merged) vertices of the tetrahedra around
      the Delaunay edge ij, walked so that its area vector points from i to j. Faces are keyed by the
      generator pair: the face of two local cells is built by the first and reused by the second.
   5. Cells with a vertex beyond a clip plane (by more than tol) are clipped plane by plane
      (Sutherland-Hodgman on every face, the cut closed by a new face on the plane; vertices within
      tol of the plane count as on it, so mirror faces on a wall are not cut into slivers). A clip
      vertex is keyed by the two end vertices of the edge it cuts and the plane (every cell that has
      the edge has the same two ends, also when more than three cells share a degenerate edge), and
      computed from the edge's sites -- the generators and planes both ends are equidistant from or
      lie on -- in a canonical order: every cell that has it gets the same bits.
   6. Face geometry once per face, in a canonical orientation (from the lexicographically smaller
      generator; start at the lexicographically smallest vertex): area vector
      S = 1/2 sum_k (p_k - q) x (p_{k+1} - q) about the vertex mean q, and the area centroid x_f.
      Cell volume and centroid from the pyramids on the faces with apex the generator x_c:
      V = 1/3 sum_f S_f . (x_f - x_c), centroid x_c + sum_f V_f 3/4 (x_f - x_c) / V, the faces summed
      in the lexicographic order of their neighbours. Both are the same bits for the same points in
      any order.
   7. Edges are numbered from the face loops (the first face that has an edge names its direction). */
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Exact_rational.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <unordered_map>
#include <vector>

#include <svph/private/svphimpl.h>

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel               K;
typedef CGAL::Triangulation_vertex_base_with_info_3<PetscInt, K>          Vb;
typedef CGAL::Delaunay_triangulation_cell_base_3<K>                       Cb0;
typedef CGAL::Triangulation_cell_base_with_info_3<PetscInt, K, Cb0>       Cb;
typedef CGAL::Triangulation_data_structure_3<Vb, Cb>                      Tds;
typedef CGAL::Delaunay_triangulation_3<K, Tds>                            DT;
typedef K::Point_3                                                        Point;
typedef DT::Cell_handle                                                   Cell;
typedef DT::Vertex_handle                                                 Vert;

const double   SVPH_VOR_MERGE = 1e-12;       /* relative length below which a Voronoi edge is collapsed */
const double   SVPH_VOR_EXACT = 1e-3;        /* normalised volume below which a circumcentre is solved exactly (EquidistantPoint()) */
const PetscInt FRAME          = -1000000000; /* info of the eight frame points: FRAME ... FRAME - 7 */

struct P3 {
  double x, y, z;
};
inline bool   LexLess(const P3 &a, const P3 &b) { return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z))); }
inline P3     Sub(const P3 &a, const P3 &b) { return P3{a.x - b.x, a.y - b.y, a.z - b.z}; }
inline P3     Add(const P3 &a, const P3 &b) { return P3{a.x + b.x, a.y + b.y, a.z + b.z}; }
inline P3     Scale(double s, const P3 &a) { return P3{s * a.x, s * a.y, s * a.z}; }
inline double Dot(const P3 &a, const P3 &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline P3     Cross(const P3 &a, const P3 &b) { return P3{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double Norm2(const P3 &a) { return Dot(a, a); }
inline P3     ToP3(const Point &p) { return P3{p.x(), p.y(), p.z()}; }

/* A plane n . x = c with the unit outward normal n (inside: n . x <= c). */
struct Plane {
  P3     n;
  double c;
};
inline double Dist(const Plane &s, const P3 &p) { return s.c - Dot(s.n, p); } /* > 0 inside */

/* The point y with w_k . y = r_k (k = 1, 2, 3), by Cramer's rule; false if the three normals are
   nearly dependent (|det| below 1e-6 of the product of their lengths). */
bool Solve3(const P3 &w1, const P3 &w2, const P3 &w3, double r1, double r2, double r3, P3 &y)
{
  const P3     c23 = Cross(w2, w3), c31 = Cross(w3, w1), c12 = Cross(w1, w2);
  const double det = Dot(w1, c23);
  if (!(std::fabs(det) > 1e-6 * std::sqrt(Norm2(w1) * Norm2(w2) * Norm2(w3)))) return false;
  y = Scale(1.0 / det, Add(Add(Scale(r1, c23), Scale(r2, c31)), Scale(r3, c12)));
  return true;
}

/* Insertion sort of a few items. */
template <class T, class Less>
inline void SortFew(T *p, int m, Less less)
{
  for (int i = 1; i < m; i++)
    for (int j = i; j > 0 && less(p[j], p[j - 1]); j--) std::swap(p[j], p[j - 1]);
}
inline void Sort4(P3 p[4]) { SortFew(p, 4, LexLess); }

/* The point of three rows (plane (-1, k) of pl, or bisector of the pair (a, b) of g) in exact
   rational arithmetic, rounded to doubles. False if the rows are dependent. */
bool ExactPoint(const P3 *g, const Plane *const *pl, const int rk[3][2], P3 &p)
{
  typedef CGAL::Exact_rational Q;
  Q w[3][3], r[3];
  for (int m = 0; m < 3; m++) {
    if (rk[m][0] < 0) {
      const Plane &s = *pl[rk[m][1]];
      w[m][0]        = s.n.x;
      w[m][1]        = s.n.y;
      w[m][2]        = s.n.z;
      r[m]           = s.c;
    } else {
      const P3 &a = g[rk[m][0]], &b = g[rk[m][1]];
      w[m][0]     = Q(b.x) - Q(a.x);
      w[m][1]     = Q(b.y) - Q(a.y);
      w[m][2]     = Q(b.z) - Q(a.z);
      r[m]        = Q(w[m][0] * (Q(a.x) + Q(b.x)) + w[m][1] * (Q(a.y) + Q(b.y)) + w[m][2] * (Q(a.z) + Q(b.z))) / 2;
    }
  }
  auto det3 = [](const Q &a0, const Q &a1, const Q &a2, const Q &b0, const Q &b1, const Q &b2, const Q &c0, const Q &c1, const Q &c2) -> Q { /* -> Q: no expression template left dangling */
    const Q m0 = b1 * c2 - b2 * c1, m1 = b0 * c2 - b2 * c0, m2 = b0 * c1 - b1 * c0;
    return Q(a0 * m0 - a1 * m1 + a2 * m2);
  };
  const Q det = det3(w[0][0], w[0][1], w[0][2], w[1][0], w[1][1], w[1][2], w[2][0], w[2][1], w[2][2]);
  if (CGAL::is_zero(det)) return false;
  const Q x = det3(r[0], w[0][1], w[0][2], r[1], w[1][1], w[1][2], r[2], w[2][1], w[2][2]) / det;
  const Q y = det3(w[0][0], r[0], w[0][2], w[1][0], r[1], w[1][2], w[2][0], r[2], w[2][2]) / det;
  const Q z = det3(w[0][0], w[0][1], r[0], w[1][0], w[1][1], r[1], w[2][0], w[2][1], r[2]) / det;
  p         = P3{CGAL::to_double(x), CGAL::to_double(y), CGAL::to_double(z)};
  return true;
}

/* The point on the given planes (at most three) and equidistant from the ng generators g (sorted
   lexicographically), relative to g_0: the planes, then bisector rows of generator pairs a < b,
   w = g_b - g_a, w . y = w . ((g_a + g_b) / 2 - g_0), the shortest pair first and then each time the
   shortest pair at least 0.1 independent of the rows so far (else the most independent). A near
   pair's condition is thus imposed itself (a condition only implied by the others would carry their
   round-off, eps L^2, divided by the pair's distance), its difference is exact and its mid-point term
   accurate: near pairs give accurate, planar faces. *quality: the normalised |det| of the three rows
   (the point's relative error is about eps / quality). Below SVPH_VOR_EXACT the point is solved
   again in exact rational arithmetic from the same rows and rounded (the same bits whatever the
   rounding of the floating solve). False if the rows are dependent (exactly, or to 1e-14 when no
   exact solve is possible). */
bool EquidistantPoint(const P3 *g, int ng, const Plane *const *pl, int np, P3 &p, double *quality)
{
  int rk[3][2]; /* the rows: plane (-1, k) or pair (a, b) */
  const P3 o = ng ? g[0] : P3{0, 0, 0};
  const int n = std::min(ng, 16);
  P3       w[3], rel[16];
  double   r[3];
  int      m = 0;
  for (int k = 0; k < n; k++) rel[k] = Sub(g[k], o);
  for (int k = 0; k < np && m < 3; k++, m++) {
    w[m]     = pl[k]->n;
    r[m]     = pl[k]->c - Dot(w[m], o);
    rk[m][0] = -1;
    rk[m][1] = k;
  }
  struct Pair {
    double l2;
    int    a, b;
  } pr[120];
  int npr = 0;
  for (int a = 0; a < n; a++)
    for (int b = a + 1; b < n; b++) {
      const double l2 = Norm2(Sub(g[b], g[a]));
      if (l2 > 0.0) pr[npr++] = Pair{l2, a, b};
    }
  SortFew(pr, npr, [](const Pair &x, const Pair &y) { return x.l2 < y.l2 || (x.l2 == y.l2 && (x.a < y.a || (x.a == y.a && x.b < y.b))); });
  char used[120] = {0}; /* npr <= 16 * 15 / 2 */
  while (m < 3) {
    int    pick = -1, most = -1;
    double bq   = -1.0;
    P3     c{0, 0, 0};
    double cl = 1.0, w0l = 1.0;
    if (m == 1) w0l = std::sqrt(Norm2(w[0]));
    if (m == 2) {
      c  = Cross(w[0], w[1]);
      cl = std::sqrt(Norm2(c));
    }
    for (int k = 0; k < npr && pick < 0; k++) {
      if (used[k]) continue;
      const P3     e  = Sub(g[pr[k].b], g[pr[k].a]);
      const double el = std::sqrt(pr[k].l2);
      const double q  = m == 0 ? 1.0 : (m == 1 ? std::sqrt(Norm2(Cross(w[0], e))) / (w0l * el) : std::fabs(Dot(c, e)) / (cl * el));
      if (q >= 0.1) pick = k;
      else if (q > bq) {
        bq   = q;
        most = k;
      }
    }
    if (pick < 0) pick = most;
    if (pick < 0) return false;
    used[pick] = 1;
    rk[m][0]   = pr[pick].a;
    rk[m][1]   = pr[pick].b;
    w[m]       = Sub(g[pr[pick].b], g[pr[pick].a]) /* from the points: exact for a near pair */;
    r[m]       = Dot(w[m], Scale(0.5, Add(rel[pr[pick].a], rel[pr[pick].b])));
    m++;
  }
  const P3     c23 = Cross(w[1], w[2]), c31 = Cross(w[2], w[0]), c12 = Cross(w[0], w[1]);
  const double det  = Dot(w[0], c23);
  const double qual = std::fabs(det) / (std::sqrt(Norm2(w[0])) * std::sqrt(Norm2(w[1])) * std::sqrt(Norm2(w[2])));
  if (quality) *quality = qual;
  if (qual < SVPH_VOR_EXACT) return ExactPoint(g, pl, rk, p);
  p = Add(o, Scale(1.0 / det, Add(Add(Scale(r[0], c23), Scale(r[1], c31)), Scale(r[2], c12))));
  return true;
}

/* Circumcentre of four points given in lexicographic order (EquidistantPoint()). */
P3 Circumcentre(const P3 p[4], double *quality)
{
  static const int rk[3][2] = {{0, 1}, {0, 2}, {0, 3}};
  P3               y;
  if (EquidistantPoint(p, 4, nullptr, 0, y, quality)) return y;
  if (ExactPoint(p, nullptr, rk, y)) return y; /* rows of the greedy choice dependent: these are not (a CGAL tetrahedron has volume) */
  *quality = 0.0;
  return Scale(0.25, Add(Add(p[0], p[1]), Add(p[2], p[3])));
}

/* Open-addressing map from an ordered vertex pair to an edge number. */
const uint64_t EMPTY = ~(uint64_t)0;
struct EdgeMap {
  std::vector<uint64_t> key;
  std::vector<PetscInt> val;
  size_t                mask = 0, count = 0;

  void Reset(size_t n)
  {
    size_t cap = 64;
    while (cap < 2 * n) cap <<= 1;
    key.assign(cap, EMPTY);
    val.resize(cap);
    mask  = cap - 1;
    count = 0;
  }
  static size_t Hash(uint64_t k) { return (size_t)((k * 0x9E3779B97F4A7C15ull) >> 17); }
  /* the slot of k (inserted with value v if absent: *fresh set) */
  PetscInt Get(uint64_t k, PetscInt v, bool *fresh)
  {
    if (2 * (count + 1) > key.size()) Grow();
    size_t h = Hash(k) & mask;
    while (key[h] != EMPTY && key[h] != k) h = (h + 1) & mask;
    if (key[h] == k) {
      *fresh = false;
      return val[h];
    }
    key[h] = k;
    val[h] = v;
    count++;
    *fresh = true;
    return v;
  }
  void Grow()
  {
    std::vector<uint64_t> k0;
    std::vector<PetscInt> v0;
    k0.swap(key);
    v0.swap(val);
    Reset(k0.size());
    for (size_t h = 0; h < k0.size(); h++)
      if (k0[h] != EMPTY) {
        bool f;
        Get(k0[h], v0[h], &f);
      }
  }
};

struct KeyHash {
  size_t operator()(const std::array<PetscInt, 3> &k) const
  {
    size_t h = 1469598103934665603ull;
    for (PetscInt v : k) h = (h ^ (size_t)v) * 1099511628211ull;
    return h;
  }
};

/* A cell being clipped: local vertices (coordinates, reference, distance to the current plane) and
   faces as loops of local vertex numbers with the label of the face's other side. A reference is
   r >= 0 for the (merged) Voronoi vertex of tetrahedron r, -1 - k for clip vertex k. */
struct LV {
  P3       p;
  PetscInt ref;
  double   d;
};
struct Poly {
  std::vector<LV>       lv;
  std::vector<int>      fv, fs; /* face f: fv[fs[f] .. fs[f+1]) */
  std::vector<PetscInt> fl;     /* labels: generator (>= 0 or frame), or -1 - s for clip plane s */
  /* scratch of the clip */
  std::vector<int>              nfv, nfs, exitpos;
  std::vector<PetscInt>         nfl;
  std::vector<std::array<int, 3>> split;
  std::vector<std::pair<int, int>> cap;

  void Clear()
  {
    lv.clear();
    fv.clear();
    fs.assign(1, 0);
    fl.clear();
  }
  int NFaces() const { return (int)fl.size(); }
  /* label of the face holding the directed edge a -> b (-2 - 1e9 if none) */
  PetscInt LabelOf(int a, int b) const
  {
    for (int f = 0; f < NFaces(); f++)
      for (int k = fs[f]; k < fs[f + 1]; k++) {
        const int kn = k + 1 < fs[f + 1] ? k + 1 : fs[f];
        if (fv[k] == a && fv[kn] == b) return fl[f];
      }
    return PETSC_MIN_INT;
  }
};

/* Clip P by plane s (index si) with the on-the-plane band tol; mk(P, A, B, si) makes the crossing
   vertex of the edge A - B (made once per edge, for both faces that share it). Returns false if the
   cut could not be closed into one polygon (a PLIB condition: the caller names the cell). */
template <class Maker>
bool ClipPoly(Poly &P, const Plane &s, PetscInt si, double tol, Maker mk)
{
  bool any = false;
  for (LV &v : P.lv) {
    v.d = Dist(s, v.p);
    any = any || v.d < -tol;
  }
  if (!any) return true;
  P.nfv.clear();
  P.nfs.assign(1, 0);
  P.nfl.clear();
  P.split.clear();
  P.cap.clear();
  auto crossing = [&](int A, int B) {
    const int lo = std::min(A, B), hi = std::max(A, B);
    for (const auto &t : P.split)
      if (t[0] == lo && t[1] == hi) return t[2];
    LV x = mk(P, A, B, si);
    x.d  = 0.0;
    P.lv.push_back(x);
    P.split.push_back(std::array<int, 3>{lo, hi, (int)P.lv.size() - 1});
    return (int)P.lv.size() - 1;
  };
  for (int f = 0; f < P.NFaces(); f++) {
    const int b = P.fs[f], m = P.fs[f + 1] - b, start = (int)P.nfv.size();
    P.exitpos.clear();
    for (int k = 0; k < m; k++) {
      const int    A = P.fv[b + k], B = P.fv[b + (k + 1) % m];
      const double dA = P.lv[A].d, dB = P.lv[B].d;
      const bool   Aout = dA < -tol, Bout = dB < -tol, Aon = !Aout && dA <= tol, Bon = !Bout && dB <= tol;
      if (!Aout) {
        P.nfv.push_back(A);
        if (Bout) {
          if (!Aon) P.nfv.push_back(crossing(A, B));
          P.exitpos.push_back((int)P.nfv.size() - 1);
        }
      } else if (!Bout && !Bon) P.nfv.push_back(crossing(A, B));
    }
    const int mm = (int)P.nfv.size() - start;
    for (int e : P.exitpos) { /* the cut runs from the exit point to the next point of the new loop */
      const int u = P.nfv[e], w = P.nfv[start + (e - start + 1) % mm];
      if (u != w) P.cap.push_back(std::make_pair(w, u)); /* the cap face traverses it backwards */
    }
    if (mm >= 3) {
      P.nfs.push_back((int)P.nfv.size());
      P.nfl.push_back(P.fl[f]);
    } else P.nfv.resize(start);
  }
  /* the cap: chain its edges into one loop */
  if (P.cap.size() >= 3) {
    const size_t nc = P.cap.size();
    const int    first = P.cap[0].first;
    int          cur = P.cap[0].second;
    P.nfv.push_back(first);
    for (size_t k = 1; k < nc && cur != first; k++) {
      size_t e = nc;
      for (size_t q = 1; q < nc && e == nc; q++)
        if (P.cap[q].first == cur) e = q;
      if (e == nc) return false;
      P.nfv.push_back(cur);
      cur = P.cap[e].second;
    }
    if (cur != first || P.nfv.size() - (size_t)P.nfs.back() != nc) return false;
    P.nfs.push_back((int)P.nfv.size());
    P.nfl.push_back(-1 - si);
  } else if (!P.cap.empty()) return false;
  P.fv.swap(P.nfv);
  P.fs.swap(P.nfs);
  P.fl.swap(P.nfl);
  return true;
}

struct Vor3D {
  DT                                     dt;
  std::vector<std::pair<Point, PetscInt>> pts;
  std::vector<P3>                        gx;     /* generator coordinates (frame after the n real ones) */
  PetscInt                               ngen = 0;
  std::vector<Cell>                      tets;
  std::vector<P3>                        cc;     /* per tetrahedron: circumcentre; the group's point at its root */
  std::vector<double>                    qual;   /* per tetrahedron: normalised volume (Circumcentre()) */
  /* per tetrahedron: its own circumcentre and its generators (as stored), of this compute and of the
     last (an appending compute takes over the circumcentre of a tetrahedron that survived the insertion) */
  bool                                   appendable = false; /* SVPHVoronoi3DSetAppendable() */
  std::vector<P3>                        ccown, ccown0;
  std::vector<double>                    qual0;
  std::vector<std::array<PetscInt, 4>>   tgen, tgen0;
  std::vector<PetscInt>                  parent; /* union-find over tetrahedra */
  std::vector<char>                      tout;   /* per tetrahedron: its point lies beyond a clip plane */
  std::vector<PetscInt>                  vid;    /* per root: vertex number, or -1 */
  std::vector<PetscInt>                  lmark, lidx; /* per tetrahedron: the cell (stamp) and local vertex in it */
  std::vector<PetscInt>                  seen;   /* per generator (+ frame): the cell (stamp) that saw it */
  std::vector<Cell>                      inc, istack; /* the tetrahedra around a vertex (IncidentCells()) and its search stack */
  std::vector<PetscInt>                  incmark;     /* per tetrahedron: the vertex (stamp) whose incident tetrahedra hold it */
  std::vector<PetscInt>                  ring;
  std::unordered_map<std::array<PetscInt, 3>, PetscInt, KeyHash> special; /* clip vertex (edge ends, plane) -> index */
  std::vector<P3>                        specp;
  std::vector<PetscInt>                  specvid;
  std::vector<std::vector<PetscInt>>     specsites; /* the sites of each clip vertex, sorted */
  std::unordered_map<PetscInt, std::vector<PetscInt>> groupsites; /* per merged root: its generators, sorted */
  std::vector<PetscInt>                  tsites;
  std::vector<Plane>                     planes;
  P3                                     ball_c{0, 0, 0}; /* a ball inside the clip polyhedron */
  double                                 ball_r = 0.0;
  Poly                                   P;
  EdgeMap                                emap;   /* edges beyond a vertex's slots */
  std::vector<PetscInt>                  slotw, slote; /* per vertex: the other ends and numbers of its first edges */
  std::vector<PetscInt>                  rank;   /* per generator (+ frame): its place in lexicographic order */
  /* output */
  std::vector<PetscInt>  cstart, cslot, cface, fstart, fvert, fedge, fa, fb, ev;
  std::vector<PetscInt>  cnbr; /* parallel to cface: the generator on the face's other side */
  std::vector<char>      cown; /* parallel to cface: the cell is the face's fa (its area vector points out of it) */
  std::vector<PetscReal> vx, fA, fx, vol, cen;
  PetscInt               nmerged = 0;

  PetscInt Find(PetscInt t)
  {
    while (parent[t] != t) t = parent[t] = parent[parent[t]];
    return t;
  }
  const P3 &Gen(PetscInt info) const { return info >= 0 ? gx[info] : gx[ngen + (FRAME - info)]; }
  /* tetrahedra ordered by their sorted points (lexicographically): a choice by the points alone */
  bool TetLess(PetscInt a, PetscInt b) const
  {
    P3 p[4], q[4];
    for (int k = 0; k < 4; k++) {
      p[k] = Gen(tets[a]->vertex(k)->info());
      q[k] = Gen(tets[b]->vertex(k)->info());
    }
    Sort4(p);
    Sort4(q);
    for (int k = 0; k < 4; k++) {
      if (LexLess(p[k], q[k])) return true;
      if (LexLess(q[k], p[k])) return false;
    }
    return false;
  }
  /* the sites of a vertex reference: the generators of a (merged) tetrahedron, or a clip vertex's sites */
  const std::vector<PetscInt> &Sites(PetscInt ref)
  {
    if (ref < 0) return specsites[-1 - ref];
    auto it = groupsites.find(ref);
    if (it != groupsites.end()) return it->second;
    tsites.resize(4);
    for (int q = 0; q < 4; q++) tsites[q] = tets[ref]->vertex(q)->info();
    std::sort(tsites.begin(), tsites.end());
    return tsites;
  }
  /* The point of a sorted site set (generators, then -1 - plane): on its planes (the three smallest
     indices if more) and equidistant from its generators (EquidistantPoint(), the generators in
     lexicographic order of position). False if fewer than three independent conditions. */
  bool SitePoint(const std::vector<PetscInt> &st, P3 &p) const
  {
    P3           g[64];
    const Plane *pl[3];
    int          ng = 0, np = 0;
    PetscInt     pls[3];
    double       q;
    for (PetscInt s : st) {
      if (s >= 0 || s <= FRAME) {
        if (ng < 64) g[ng++] = Gen(s);
      } else if (np < 3) pls[np++] = -1 - s;
    }
    SortFew(pls, np, std::less<PetscInt>());
    SortFew(g, ng, LexLess);
    for (int k = 0; k < np; k++) pl[k] = &planes[pls[k]];
    return EquidistantPoint(g, ng, pl, np, p, &q);
  }
  PetscInt  SeenSlot(PetscInt info) const { return info >= 0 ? info : ngen + (FRAME - info); }
  /* The tetrahedra around the vertex vh of local generator i into inc, in the order of CGAL's
     finite_incident_cells() (Triangulation_data_structure_3::incident_cells_3() of CGAL 5.5: depth
     first from vh->cell(), a tetrahedron listed when first reached, the neighbours across the faces
     through vh in index order): the cells are built in that order, so it fixes the face and vertex
     numbering. Our own marks (incmark, stamped i) and stack instead of CGAL's flags, deque and second
     pass. A local generator lies inside the frame, so no tetrahedron around it is infinite; if one
     were, CGAL's own routine gives the list. */
  void IncidentCells(Vert vh, PetscInt i)
  {
    const Cell d = vh->cell();
    inc.clear();
    istack.clear();
    if (d->info() < 0) {
      dt.finite_incident_cells(vh, std::back_inserter(inc));
      return;
    }
    incmark[d->info()] = i;
    inc.push_back(d);
    istack.push_back(d);
    while (!istack.empty()) {
      const Cell c = istack.back();
      istack.pop_back();
      for (int q = 0; q < 4; q++) {
        if (c->vertex(q) == vh) continue;
        const Cell     nx = c->neighbor(q);
        const PetscInt k  = nx->info();
        if (k < 0) { /* an infinite tetrahedron (never around a local generator) */
          inc.clear();
          dt.finite_incident_cells(vh, std::back_inserter(inc));
          return;
        }
        if (incmark[k] == i) continue;
        incmark[k] = i;
        istack.push_back(nx);
        inc.push_back(nx);
      }
    }
  }
};

/* The clip polyhedron {x : n_k . x <= c_k}: checked bounded and non-empty; its vertex bounding box and
   an inscribed ball (about the vertex mean) returned. */
PetscErrorCode ClipPolytope(Vor3D &V, const P3 &centre, double size, double lo[3], double hi[3])
{
  const PetscInt K = (PetscInt)V.planes.size();
  Poly           Q;

  PetscFunctionBeginUser;
  for (int attempt = 0; attempt < 5; attempt++, size *= 1e3) {
    /* a cube of half-size H about the centre, its faces labelled as planes K .. K + 5 */
    const double        H = size;
    std::vector<Plane>  pl(V.planes);
    static const double N[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    const double        C[3]    = {centre.x, centre.y, centre.z};
    for (int a = 0; a < 6; a++) pl.push_back(Plane{P3{N[a][0], N[a][1], N[a][2]}, (a % 2 ? 1.0 : -1.0) * C[a / 2] + H});
    /* corners: bit b of k set -> the hi side of axis b */
    Q.Clear();
    for (int k = 0; k < 8; k++) Q.lv.push_back(LV{P3{C[0] + (k & 1 ? H : -H), C[1] + (k & 2 ? H : -H), C[2] + (k & 4 ? H : -H)}, -1 - k, 0.0});
    static const int F[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}}; /* outward, counter-clockwise */
    for (int a = 0; a < 6; a++) {
      for (int q = 0; q < 4; q++) Q.fv.push_back(F[a][q]);
      Q.fs.push_back((int)Q.fv.size());
      Q.fl.push_back(-1 - (K + a));
    }
    bool bad    = false;
    auto corner = [&](Poly &P, int A, int B, PetscInt s) { /* the corner of the planes of the two faces at A - B and s */
      PetscInt L = P.LabelOf(A, B), G = P.LabelOf(B, A);
      if (L == PETSC_MIN_INT || G == PETSC_MIN_INT) bad = true;
      PetscInt t[3] = {-1 - L, -1 - G, s};
      SortFew(t, 3, std::less<PetscInt>());
      P3 y;
      if (bad || !Solve3(pl[t[0]].n, pl[t[1]].n, pl[t[2]].n, pl[t[0]].c, pl[t[1]].c, pl[t[2]].c, y)) {
        const P3    &a = P.lv[A].p, &b = P.lv[B].p;
        const double da = P.lv[A].d, db = P.lv[B].d;
        y                = Add(a, Scale(da / (da - db), Sub(b, a)));
      }
      return LV{y, -1, 0.0};
    };
    bool ok = true;
    for (PetscInt s = 0; s < K && ok && Q.NFaces(); s++) ok = ClipPoly(Q, pl[s], s, 0.0, corner);
    PetscCheck(ok && !bad, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Cannot clip a cube by the clip planes");
    PetscCheck(Q.NFaces() >= 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The %" PetscInt_FMT " clip planes bound no region (their half-spaces do not intersect)", K);
    bool bounded = true;
    for (int f = 0; f < Q.NFaces(); f++) bounded = bounded && Q.fl[f] > -1 - K;
    if (!bounded) continue;
    /* the vertices in use */
    std::vector<char> used(Q.lv.size(), 0);
    for (int v : Q.fv) used[v] = 1;
    P3     m{0, 0, 0};
    double nv = 0;
    for (int d = 0; d < 3; d++) lo[d] = PETSC_MAX_REAL, hi[d] = PETSC_MIN_REAL;
    for (size_t v = 0; v < Q.lv.size(); v++)
      if (used[v]) {
        const double c[3] = {Q.lv[v].p.x, Q.lv[v].p.y, Q.lv[v].p.z};
        for (int d = 0; d < 3; d++) lo[d] = std::min(lo[d], c[d]), hi[d] = std::max(hi[d], c[d]);
        m = Add(m, Q.lv[v].p);
        nv += 1;
      }
    V.ball_c = Scale(1.0 / nv, m);
    V.ball_r = PETSC_MAX_REAL;
    for (const Plane &s : V.planes) V.ball_r = std::min(V.ball_r, Dist(s, V.ball_c));
    PetscCheck(V.ball_r > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The clip polyhedron has no interior");
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The %" PetscInt_FMT " clip planes do not bound a finite region", K);
}

/* Triangulate the n generators and the eight frame points. */
void Triangulate(Vor3D &V, PetscInt n, const PetscReal x[], const double blo[3], const double bhi[3])
{
  double lo[3] = {blo[0], blo[1], blo[2]}, hi[3] = {bhi[0], bhi[1], bhi[2]};
  for (PetscInt i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) {
      lo[d] = std::min(lo[d], (double)x[3 * i + d]);
      hi[d] = std::max(hi[d], (double)x[3 * i + d]);
    }
  const double c[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  const double R    = std::max(2.0 * std::max(hi[0] - lo[0], std::max(hi[1] - lo[1], hi[2] - lo[2])), 1e-300);
  V.ngen            = n;
  V.pts.resize(n + 8);
  V.gx.resize(n + 8);
  for (PetscInt i = 0; i < n; i++) {
    V.pts[i] = std::make_pair(Point(x[3 * i], x[3 * i + 1], x[3 * i + 2]), i);
    V.gx[i]  = P3{x[3 * i], x[3 * i + 1], x[3 * i + 2]};
  }
  for (int k = 0; k < 8; k++) {
    const P3 q      = P3{c[0] + (k & 1 ? R : -R), c[1] + (k & 2 ? R : -R), c[2] + (k & 4 ? R : -R)};
    V.pts[n + k]    = std::make_pair(Point(q.x, q.y, q.z), FRAME - k);
    V.gx[n + k]     = q;
  }
  V.dt.clear();
  V.dt.insert(V.pts.begin(), V.pts.end());
}

/* Insert the generators x[3 nkeep ..) into the triangulation of the first nkeep (the last Triangulate()
   or Append(), whose frame must enclose them): the frame points move behind the new generators in gx. */
void Append(Vor3D &V, PetscInt nkeep, PetscInt n, const PetscReal x[])
{
  const std::vector<P3> frame(V.gx.begin() + nkeep, V.gx.begin() + nkeep + 8);
  V.gx.resize(n + 8);
  V.pts.resize(n - nkeep);
  for (PetscInt i = nkeep; i < n; i++) {
    V.pts[i - nkeep] = std::make_pair(Point(x[3 * i], x[3 * i + 1], x[3 * i + 2]), i);
    V.gx[i]          = P3{x[3 * i], x[3 * i + 1], x[3 * i + 2]};
  }
  for (int k = 0; k < 8; k++) V.gx[n + k] = frame[k];
  V.ngen = n;
  V.dt.insert(V.pts.begin(), V.pts.end());
}

/* Canonical face geometry: the loop fvert[b .. b+m) as stored (for cell fa), traversed backwards if
   flip, from its lexicographically smallest vertex (the first: new_face() of Compute() starts every loop
   there); S (negated back if flip) and the area centroid. */
void FaceGeometry(const Vor3D &V, const PetscInt *loop, PetscInt m, bool flip, PetscReal *S, PetscReal *xf)
{
  auto X  = [&](PetscInt k) { return P3{V.vx[3 * loop[k]], V.vx[3 * loop[k] + 1], V.vx[3 * loop[k] + 2]}; };
  auto at = [&](PetscInt k) { return X(flip ? (m - k) % m : k); };
  P3   q{0, 0, 0};
  for (PetscInt k = 0; k < m; k++) q = Add(q, at(k));
  q = Scale(1.0 / (double)m, q);
  P3 A{0, 0, 0}, M{0, 0, 0};
  std::vector<P3> t;
  P3 prev = Sub(at(0), q);
  P3 tk[64];
  const bool small = m <= 64;
  if (!small) t.resize(m);
  for (PetscInt k = 0; k < m; k++) {
    const P3 next = Sub(at((k + 1) % m), q), c = Cross(prev, next);
    (small ? tk[k] : t[k]) = c;
    A                      = Add(A, c);
    prev                   = next;
  }
  const double AA = Norm2(A);
  double       W  = 0.0;
  prev            = Sub(at(0), q);
  for (PetscInt k = 0; k < m; k++) {
    const P3     next = Sub(at((k + 1) % m), q);
    const double w    = Dot(small ? tk[k] : t[k], A); /* the triangle's area times |A|, signed */
    M                 = Add(M, Scale(w, Add(prev, next)));
    W += w;
    prev = next;
  }
  const double sg = flip ? -0.5 : 0.5;
  S[0]            = sg * A.x;
  S[1]            = sg * A.y;
  S[2]            = sg * A.z;
  if (AA > 0.0 && W != 0.0) {
    xf[0] = q.x + M.x / (3.0 * W);
    xf[1] = q.y + M.y / (3.0 * W);
    xf[2] = q.z + M.z / (3.0 * W);
  } else {
    xf[0] = q.x;
    xf[1] = q.y;
    xf[2] = q.z;
  }
}

PetscErrorCode Compute(Vor3D &V, PetscInt n, PetscInt nl, PetscInt nkeep, const PetscReal x[], const PetscInt gid[], PetscInt nplane, const PetscReal plane[], PetscReal tol, SVPHVoronoi3DCells *out)
{
  PetscFunctionBeginUser;
  PetscCheck(nplane >= 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The 3D tessellation needs a clip polyhedron of at least 4 planes, got %" PetscInt_FMT, nplane);
  PetscCheck(nl >= 0 && nl <= n, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%" PetscInt_FMT " local generators of %" PetscInt_FMT, nl, n);
  /* the planes, normalised */
  V.planes.resize(nplane);
  for (PetscInt s = 0; s < nplane; s++) {
    const P3     nn{plane[4 * s], plane[4 * s + 1], plane[4 * s + 2]};
    const double l = std::sqrt(Norm2(nn));
    PetscCheck(l > 0.0 && std::isfinite(l) && std::isfinite((double)plane[4 * s + 3]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Clip plane %" PetscInt_FMT ": normal (%g, %g, %g), offset %g is not a plane", s, (double)nn.x, (double)nn.y, (double)nn.z, (double)plane[4 * s + 3]);
    V.planes[s] = Plane{Scale(1.0 / l, nn), plane[4 * s + 3] / l};
  }
  double lo[3], hi[3];
  {
    P3     c{0, 0, 0};
    double size = 1.0;
    if (n) {
      double glo[3] = {x[0], x[1], x[2]}, ghi[3] = {x[0], x[1], x[2]};
      for (PetscInt i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) glo[d] = std::min(glo[d], (double)x[3 * i + d]), ghi[d] = std::max(ghi[d], (double)x[3 * i + d]);
      c    = P3{0.5 * (glo[0] + ghi[0]), 0.5 * (glo[1] + ghi[1]), 0.5 * (glo[2] + ghi[2])};
      size = std::max(ghi[0] - glo[0], std::max(ghi[1] - glo[1], ghi[2] - glo[2]));
    }
    for (const Plane &s : V.planes) size = std::max(size, std::fabs(s.c - Dot(s.n, c)));
    PetscCall(ClipPolytope(V, c, 4.0 * std::max(size, 1e-300), lo, hi));
  }
  if (tol < 0.0) tol = 64.0 * PETSC_MACHINE_EPSILON * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  /* locals inside the polyhedron (within tol) */
  for (PetscInt i = 0; i < nl; i++) {
    const P3 p{x[3 * i], x[3 * i + 1], x[3 * i + 2]};
    PetscCheck(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle %" PetscInt_FMT " at (%g, %g, %g) has a non-finite position", gid[i], p.x, p.y, p.z);
    if (Norm2(Sub(p, V.ball_c)) < V.ball_r * V.ball_r) continue;
    for (PetscInt s = 0; s < nplane; s++) {
      const double d = Dist(V.planes[s], p);
      PetscCheck(d >= -tol, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle %" PetscInt_FMT " at (%.17g, %.17g, %.17g) lies outside the domain, %g beyond clip plane %" PetscInt_FMT " (n = (%g, %g, %g), n . x <= %g)", gid[i], p.x, p.y, p.z, -d, s, V.planes[s].n.x, V.planes[s].n.y, V.planes[s].n.z, V.planes[s].c);
    }
  }
  /* 1. triangulate */
  PetscCall(PetscLogEventBegin(SVPH_VorCGAL, 0, 0, 0, 0));
  if (nkeep > 0) {
    PetscCheck(nkeep == V.ngen && nkeep <= n, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Appending to a triangulation of %" PetscInt_FMT " generators, not %" PetscInt_FMT, V.ngen, nkeep);
    Append(V, nkeep, n, x);
  } else Triangulate(V, n, x, lo, hi);
  PetscCall(PetscLogEventEnd(SVPH_VorCGAL, 0, 0, 0, 0));
  if ((PetscInt)V.dt.number_of_vertices() != n + 8) { /* duplicates: name the first pair */
    std::vector<char> seen(n, 0);
    for (auto v = V.dt.finite_vertices_begin(); v != V.dt.finite_vertices_end(); ++v)
      if (v->info() >= 0) seen[v->info()] = 1;
    for (PetscInt i = 0; i < n; i++)
      if (!seen[i]) {
        const PetscInt j = V.dt.nearest_vertex(Point(x[3 * i], x[3 * i + 1], x[3 * i + 2]))->info();
        if (j >= 0)
          SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "Duplicate generator positions: particle %" PetscInt_FMT " and particle %" PetscInt_FMT " (global ids%s) both at (%.17g, %.17g, %.17g)", gid[i], gid[j], (i >= nl || j >= nl) ? "; one of them a boundary image" : "", (double)x[3 * i], (double)x[3 * i + 1], (double)x[3 * i + 2]);
        SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "Particle %" PetscInt_FMT " at (%.17g, %.17g, %.17g) coincides with the tessellation frame (domain far too large?)", gid[i], (double)x[3 * i], (double)x[3 * i + 1], (double)x[3 * i + 2]);
      }
  }
  /* 2. tetrahedra and circumcentres */
  PetscCall(PetscLogEventBegin(SVPH_VorCircum, 0, 0, 0, 0));
  const PetscInt nt = (PetscInt)V.dt.number_of_finite_cells();
  /* the tetrahedra of a compute that an append may follow keep their own circumcentres and generators;
     an appending compute reads them by the info its surviving tetrahedra still hold */
  const bool store = nkeep == 0 && V.appendable;
  if (nkeep > 0) {
    V.ccown0.swap(V.ccown);
    V.tgen0.swap(V.tgen);
    V.qual0.swap(V.qual);
  }
  V.ccown.clear();
  V.tgen.clear();
  V.tets.resize(nt);
  V.cc.resize(nt);
  V.qual.resize(nt);
  V.parent.resize(nt);
  if (store) {
    V.ccown.resize(nt);
    V.tgen.resize(nt);
  }
  {
    const PetscInt nt0 = nkeep > 0 ? (PetscInt)V.tgen0.size() : 0;
    PetscInt       k   = 0;
    for (auto c = V.dt.finite_cells_begin(); c != V.dt.finite_cells_end(); ++c, ++k) {
      const PetscInt                k0 = c->info();
      const std::array<PetscInt, 4> g{c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()};
      c->info()   = k;
      V.tets[k]   = c;
      V.parent[k] = k;
      if (k0 >= 0 && k0 < nt0 && V.tgen0[k0] == g) { /* the same four generators: the same bits */
        V.cc[k]   = V.ccown0[k0];
        V.qual[k] = V.qual0[k0];
      } else {
        P3 p[4];
        for (int q = 0; q < 4; q++) p[q] = ToP3(c->vertex(q)->point()); /* = V.Gen(g[q]), from the vertex already in cache */
        Sort4(p);
        V.cc[k] = Circumcentre(p, &V.qual[k]);
      }
      if (store) {
        V.ccown[k] = V.cc[k];
        V.tgen[k]  = g;
      }
    }
    for (auto c = V.dt.all_cells_begin(); c != V.dt.all_cells_end(); ++c)
      if (V.dt.is_infinite(c)) c->info() = -1;
  }
  /* 3. degeneracy rule over the facets with a local generator */
  V.nmerged = 0;
  std::vector<PetscInt> merged;
  V.groupsites.clear();
  for (PetscInt t = 0; t < nt; t++) {
    const Cell c = V.tets[t];
    for (int e = 0; e < 4; e++) {
      const PetscInt g = c->neighbor(e)->info();
      if (g < t) continue; /* infinite (-1) or seen from g */
      P3   p[3];
      bool local = false, frame = false;
      for (int q = 0, m = 0; q < 4; q++)
        if (q != e) {
          const PetscInt info = c->vertex(q)->info();
          local               = local || (info >= 0 && info < nl);
          frame               = frame || info <= FRAME;
          p[m++]              = ToP3(c->vertex(q)->point()); /* = V.Gen(info) */
        }
      if (!local) continue;
      const double s2 = std::min(Norm2(Sub(p[0], p[1])), std::min(Norm2(Sub(p[1], p[2])), Norm2(Sub(p[2], p[0]))));
      if (Norm2(Sub(V.cc[t], V.cc[g])) <= SVPH_VOR_MERGE * SVPH_VOR_MERGE * s2) {
        const PetscInt rt = V.Find(t), rg = V.Find(g);
        if (!frame) V.nmerged++; /* not counted: a generator co-spherical with a face of the frame cube (always; clipped away) */
        merged.push_back(t);
        merged.push_back(g);
        if (rt != rg) V.parent[std::max(rt, rg)] = std::min(rt, rg);
      }
    }
  }
  if (!merged.empty()) {
    /* each group's point: the circumcentre of its best-shaped member (largest normalised volume;
       ties: the smaller sorted points), the same for the same points in any order (CGAL's Delaunay
       triangulation is unique, degenerate sets included, by symbolic perturbation) */
    std::unordered_map<PetscInt, PetscInt> best;
    V.groupsites.clear();
    for (PetscInt t : merged) {
      const PetscInt r  = V.Find(t);
      auto           it = best.emplace(r, t).first;
      if (V.qual[t] > V.qual[it->second] || (V.qual[t] == V.qual[it->second] && V.TetLess(t, it->second))) it->second = t;
      std::vector<PetscInt> &g = V.groupsites[r];
      for (int q = 0; q < 4; q++) g.push_back(V.tets[t]->vertex(q)->info());
    }
    for (auto &kv : V.groupsites) {
      std::sort(kv.second.begin(), kv.second.end());
      kv.second.erase(std::unique(kv.second.begin(), kv.second.end()), kv.second.end());
    }
    for (auto &kv : best) V.cc[kv.first] = V.cc[kv.second];
    for (PetscInt t = 0; t < nt; t++) V.cc[t] = V.cc[V.Find(t)];
  }
  /* which tetrahedra's points lie beyond a plane: their generators' cells need clipping */
  V.tout.assign(nt, 0);
  for (PetscInt t = 0; t < nt; t++) {
    const P3 &p = V.cc[t];
    if (Norm2(Sub(p, V.ball_c)) < V.ball_r * V.ball_r) continue;
    for (const Plane &s : V.planes)
      if (Dist(s, p) < -tol) {
        V.tout[t] = 1;
        break;
      }
  }
  std::vector<char> needclip(nl, 0);
  for (PetscInt t = 0; t < nt; t++)
    if (V.tout[t])
      for (int q = 0; q < 4; q++) {
        const PetscInt info = V.tets[t]->vertex(q)->info();
        if (info >= 0 && info < nl) needclip[info] = 1;
      }
  PetscCall(PetscLogEventEnd(SVPH_VorCircum, 0, 0, 0, 0));
  /* 4-5. cells */
  PetscCall(PetscLogEventBegin(SVPH_VorCells, 0, 0, 0, 0));
  V.vid.assign(nt, -1);
  V.lmark.assign(nt, -1);
  V.incmark.assign(nt, -1);
  V.lidx.resize(nt);
  V.seen.assign(n + 8, -1);
  V.special.clear();
  V.specp.clear();
  V.specvid.clear();
  V.specsites.clear();
  V.cstart.assign(1, 0);
  V.cslot.assign(nl, -1);
  V.cface.clear();
  V.cnbr.clear();
  V.cown.clear();
  V.fstart.assign(1, 0);
  V.fvert.clear();
  V.fa.clear();
  V.fb.clear();
  V.vx.clear();
  auto vertex_id = [&](PetscInt ref) -> PetscInt {
    PetscInt *slot;
    P3        p;
    if (ref >= 0) {
      slot = &V.vid[ref];
      p    = V.cc[ref];
    } else {
      slot = &V.specvid[-1 - ref];
      p    = V.specp[-1 - ref];
    }
    if (*slot < 0) {
      *slot = (PetscInt)(V.vx.size() / 3);
      V.vx.push_back(p.x);
      V.vx.push_back(p.y);
      V.vx.push_back(p.z);
    }
    return *slot;
  };
  /* a new face from a loop of references (start at the lexicographically smallest vertex) */
  auto new_face = [&](PetscInt a, PetscInt b, const PetscInt *refs, PetscInt m) {
    PetscInt s0 = 0;
    for (PetscInt k = 1; k < m; k++) {
      const P3 &pk = refs[k] >= 0 ? V.cc[refs[k]] : V.specp[-1 - refs[k]], &ps = refs[s0] >= 0 ? V.cc[refs[s0]] : V.specp[-1 - refs[s0]];
      if (LexLess(pk, ps)) s0 = k;
    }
    for (PetscInt k = 0; k < m; k++) V.fvert.push_back(vertex_id(refs[(s0 + k) % m]));
    V.fstart.push_back((PetscInt)V.fvert.size());
    V.fa.push_back(a);
    V.fb.push_back(b);
    return (PetscInt)V.fa.size() - 1;
  };
  /* the face of built local cell j whose other side is i, or -1 (from j's own lists: a face of j with i
     on its other side has fa j, since i is being built after j) */
  auto find_face = [&](PetscInt j, PetscInt i) -> PetscInt {
    const PetscInt k = V.cslot[j];
    for (PetscInt q = V.cstart[k]; q < V.cstart[k + 1]; q++)
      if (V.cnbr[q] == i) return V.cface[q];
    return -1;
  };
  /* face f of the cell being built, j on its other side, own if the cell is its fa */
  auto add_face = [&](PetscInt f, PetscInt j, bool own) {
    V.cface.push_back(f);
    V.cnbr.push_back(j);
    V.cown.push_back((char)own);
  };
  /* the ring of (merged) tetrahedra around the edge (vh, w) of tetrahedron c, area vector from vh to w */
  auto walk = [&](Cell c, Vert vh, Vert w) {
    V.ring.clear();
    const int iu = c->index(vh), iw = c->index(w);
    int       r[2], m = 0;
    for (int q = 0; q < 4; q++)
      if (q != iu && q != iw) r[m++] = q;
    { /* (iu, iw, ia, ib) an even permutation of (0, 1, 2, 3): orientation (u, w, a, b) positive */
      const int p[4] = {iu, iw, r[0], r[1]};
      int       inv  = 0;
      for (int x0 = 0; x0 < 4; x0++)
        for (int y0 = x0 + 1; y0 < 4; y0++) inv += p[x0] > p[y0];
      if (inv % 2) std::swap(r[0], r[1]);
    }
    Vert a = c->vertex(r[0]), b = c->vertex(r[1]);
    Cell cur = c;
    do {
      const PetscInt g = V.Find(cur->info());
      if (V.ring.empty() || V.ring.back() != g) V.ring.push_back(g);
      const Cell nx = cur->neighbor(cur->index(a));
      a             = b;
      b             = nx->vertex(6 - nx->index(vh) - nx->index(w) - nx->index(a));
      cur           = nx;
    } while (cur != c);
    while (V.ring.size() > 1 && V.ring.back() == V.ring.front()) V.ring.pop_back();
  };
  /* The crossing of the edge A - B of a cell being clipped with plane s: keyed by the edge's two end
     vertices and s (every cell with that edge has the same two ends), computed from its sites: the
     generators and planes both ends are equidistant from or lie on (the generators of a Voronoi
     edge, also when more than three are co-circular about it), in a canonical order. */
  auto maker = [&](Poly &P, int A, int B, PetscInt s) -> LV {
    const PetscInt ra = std::min(P.lv[A].ref, P.lv[B].ref), rb = std::max(P.lv[A].ref, P.lv[B].ref);
    const std::array<PetscInt, 3> key = {ra, rb, s};
    auto it = V.special.find(key);
    if (it != V.special.end()) return LV{V.specp[it->second], -1 - it->second, 0.0};
    const std::vector<PetscInt> sa = V.Sites(ra), &sb = V.Sites(rb); /* a copy: Sites() may return its scratch */
    std::vector<PetscInt>       st;
    std::set_intersection(sa.begin(), sa.end(), sb.begin(), sb.end(), std::back_inserter(st));
    st.push_back(-1 - s); /* sites: generator infos (frame <= FRAME), then -1 - plane, sorted */
    std::sort(st.begin(), st.end());
    P3 p;
    if (!V.SitePoint(st, p)) { /* too few or dependent sites: the crossing from the end points, in lexicographic order */
      int a = A, b = B;
      if (LexLess(P.lv[b].p, P.lv[a].p)) std::swap(a, b);
      const double da = P.lv[a].d, db = P.lv[b].d;
      p               = Add(P.lv[a].p, Scale(da / (da - db), Sub(P.lv[b].p, P.lv[a].p)));
    }
    const PetscInt idx = (PetscInt)V.specp.size();
    V.specp.push_back(p);
    V.specvid.push_back(-1);
    V.specsites.push_back(st);
    V.special.emplace(key, idx);
    return LV{p, -1 - idx, 0.0};
  };
  PetscInt nslot = 0;
  for (auto vh = V.dt.finite_vertices_begin(); vh != V.dt.finite_vertices_end(); ++vh) {
    const PetscInt i = vh->info();
    if (i < 0 || i >= nl) continue;
    const P3 &xi = V.gx[i];
    V.IncidentCells(vh, i);
    /* each Delaunay neighbour w (generator j) of i once, with a tetrahedron c of the edge: fn(c, w, j) */
    auto each_neighbour = [&](auto fn) {
      for (const Cell c : V.inc) {
        const int ic = c->index(vh);
        for (int q = 0; q < 4; q++) {
          if (q == ic) continue;
          const Vert     w = c->vertex(q);
          const PetscInt j = w->info(), sj = V.SeenSlot(j);
          if (V.seen[sj] == i) continue;
          V.seen[sj] = i;
          fn(c, w, j);
        }
      }
    };
    if (!needclip[i]) {
      bool frame = false;
      each_neighbour([&](Cell c, Vert w, PetscInt j) {
        PetscInt f = -1;
        bool     own = false;
        frame        = frame || j <= FRAME;
        if (j >= 0 && j < nl && V.cslot[j] >= 0) f = find_face(j, i);
        if (f < 0) {
          walk(c, vh, w);
          if (V.ring.size() >= 3) f = new_face(i, j, V.ring.data(), (PetscInt)V.ring.size());
          own = true;
        }
        if (f >= 0) add_face(f, j, own);
      });
      PetscCheck(!frame, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The unclipped Voronoi cell of particle %" PetscInt_FMT " at (%g, %g, %g) borders the tessellation frame", gid[i], xi.x, xi.y, xi.z);
    } else { /* the whole polyhedron, clipped plane by plane */
      Poly &P = V.P;
      P.Clear();
      each_neighbour([&](Cell c, Vert w, PetscInt j) {
        walk(c, vh, w);
        if (V.ring.size() < 3) return;
        for (PetscInt r : V.ring) {
          if (V.lmark[r] != i) {
            V.lmark[r] = i;
            V.lidx[r]  = (PetscInt)P.lv.size();
            P.lv.push_back(LV{V.cc[r], r, 0.0});
          }
          P.fv.push_back((int)V.lidx[r]);
        }
        P.fs.push_back((int)P.fv.size());
        P.fl.push_back(j);
      });
      double R = 0.0;
      for (const LV &v : P.lv) R = std::max(R, Norm2(Sub(v.p, xi)));
      R      = std::sqrt(R) * (1.0 + 1e-12);
      for (PetscInt s = 0; s < nplane && P.NFaces(); s++) {
        if (Dist(V.planes[s], xi) - R > -tol) continue; /* no vertex can be beyond it */
        PetscCheck(ClipPoly(P, V.planes[s], s, tol, maker), PETSC_COMM_SELF, PETSC_ERR_PLIB, "Particle %" PetscInt_FMT " at (%g, %g, %g): the cut of its Voronoi cell by clip plane %" PetscInt_FMT " is not one polygon", gid[i], xi.x, xi.y, xi.z, s);
      }
      PetscCheck(P.NFaces() >= 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle %" PetscInt_FMT " at (%.17g, %.17g, %.17g): its Voronoi cell is empty after clipping to the domain (outside it?)", gid[i], xi.x, xi.y, xi.z);
      std::vector<PetscInt> &refs = V.ring; /* scratch */
      for (int f = 0; f < P.NFaces(); f++) {
        const PetscInt j = P.fl[f];
        PetscCheck(j > FRAME, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The clipped cell of particle %" PetscInt_FMT " at (%g, %g, %g) borders the tessellation frame", gid[i], xi.x, xi.y, xi.z);
        PetscInt g = -1;
        bool     own = false;
        if (j >= 0 && j < nl && V.cslot[j] >= 0) {
          g = find_face(j, i);
          PetscCheck(g >= 0 && V.fstart[g + 1] - V.fstart[g] == P.fs[f + 1] - P.fs[f], PETSC_COMM_SELF, PETSC_ERR_PLIB, "Voronoi face between particles %" PetscInt_FMT " and %" PetscInt_FMT " differs between the two cells", gid[j], gid[i]);
        } else {
          refs.clear();
          for (int k = P.fs[f]; k < P.fs[f + 1]; k++) refs.push_back(P.lv[P.fv[k]].ref);
          g   = new_face(i, j, refs.data(), (PetscInt)refs.size());
          own = true;
        }
        add_face(g, j, own);
      }
    }
    V.cstart.push_back((PetscInt)V.cface.size());
    V.cslot[i] = nslot++;
  }
  PetscCheck(nslot == nl, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%" PetscInt_FMT " of %" PetscInt_FMT " local cells built", nslot, nl);
  PetscCall(PetscLogEventEnd(SVPH_VorCells, 0, 0, 0, 0));
  PetscCall(PetscLogEventBegin(SVPH_VorGeom, 0, 0, 0, 0));
  /* the generators' lexicographic ranks (the order in which a cell sums its faces) */
  {
    std::vector<PetscInt> idx(n);
    for (PetscInt i = 0; i < n; i++) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](PetscInt a, PetscInt b) { return LexLess(V.gx[a], V.gx[b]); });
    V.rank.resize(n);
    for (PetscInt r = 0; r < n; r++) V.rank[idx[r]] = r;
  }
  /* 6. face geometry, canonical */
  const PetscInt nf = (PetscInt)V.fa.size();
  V.fA.resize(3 * nf);
  V.fx.resize(3 * nf);
  for (PetscInt f = 0; f < nf; f++) {
    const PetscInt a = V.fa[f], b = V.fb[f];
    const bool     flip = b >= 0 && LexLess(V.gx[b], V.gx[a]);
    FaceGeometry(V, &V.fvert[V.fstart[f]], V.fstart[f + 1] - V.fstart[f], flip, &V.fA[3 * f], &V.fx[3 * f]);
  }
  /* edges: numbered in face order; each looked up among the (few) edges of its smaller vertex
     (SLOTS per vertex, the rest in a hash map): vertex numbers are spatially coherent, so are these */
  {
    const PetscInt nv = (PetscInt)(V.vx.size() / 3);
    const int      SLOTS = 6;
    V.slotw.assign((size_t)SLOTS * nv, -1);
    V.slote.resize((size_t)SLOTS * nv);
    V.emap.Reset(64);
    V.fedge.resize(V.fvert.size());
    V.ev.clear();
    for (PetscInt f = 0; f < nf; f++) {
      const PetscInt b = V.fstart[f], m = V.fstart[f + 1] - b;
      for (PetscInt k = 0; k < m; k++) {
        const PetscInt u = V.fvert[b + k], w = V.fvert[b + (k + 1) % m], lo = std::min(u, w), hi = std::max(u, w);
        PetscInt      *sw = &V.slotw[(size_t)SLOTS * lo], *se = &V.slote[(size_t)SLOTS * lo], e = -1;
        int            q  = 0;
        for (; q < SLOTS && sw[q] >= 0; q++)
          if (sw[q] == hi) {
            e = se[q];
            break;
          }
        if (e < 0) {
          const PetscInt ne = (PetscInt)(V.ev.size() / 2);
          bool           fresh = true;
          if (q < SLOTS) {
            sw[q] = hi;
            se[q] = ne;
            e     = ne;
          } else e = V.emap.Get(((uint64_t)(uint32_t)lo << 32) | (uint32_t)hi, ne, &fresh);
          if (fresh) {
            V.ev.push_back(u);
            V.ev.push_back(w);
          }
        }
        V.fedge[b + k] = e;
      }
    }
  }
  /* cell volumes and centroids, faces summed in the order of their neighbours */
  V.vol.resize(nl);
  V.cen.resize(3 * nl);
  {
    std::vector<std::pair<PetscInt, PetscInt>> ord; /* (key, face q of the cell): generators by rank, then planes */
    for (PetscInt c = 0; c < nl; c++) {
      const PetscInt k = V.cslot[c];
      const P3      &xc = V.gx[c];
      ord.clear();
      for (PetscInt q = V.cstart[k]; q < V.cstart[k + 1]; q++) {
        const PetscInt o = V.cnbr[q], f = V.cface[q];
        ord.push_back(std::make_pair(o >= 0 ? V.rank[o] : n - 1 - o, q));
        __builtin_prefetch(&V.fA[3 * f]); /* the faces lie all over the arrays: fetch them while sorting */
        __builtin_prefetch(&V.fx[3 * f]);
      }
      SortFew(ord.data(), (int)ord.size(), [](const std::pair<PetscInt, PetscInt> &a, const std::pair<PetscInt, PetscInt> &b) { return a.first < b.first; });
      double vsum = 0.0;
      P3     m{0, 0, 0};
      for (const auto &kq : ord) {
        const PetscInt f  = V.cface[kq.second];
        const double   sg = V.cown[kq.second] ? 1.0 : -1.0;
        const P3     S{sg * V.fA[3 * f], sg * V.fA[3 * f + 1], sg * V.fA[3 * f + 2]};
        const P3     r = Sub(P3{V.fx[3 * f], V.fx[3 * f + 1], V.fx[3 * f + 2]}, xc);
        const double v = Dot(S, r) / 3.0;
        vsum += v;
        m = Add(m, Scale(0.75 * v, r));
      }
      PetscCheck(vsum > 0.0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Particle %" PetscInt_FMT " at (%.17g, %.17g, %.17g) has a Voronoi cell of volume %g", gid[c], xc.x, xc.y, xc.z, vsum);
      V.vol[c]         = vsum;
      V.cen[3 * c]     = xc.x + m.x / vsum;
      V.cen[3 * c + 1] = xc.y + m.y / vsum;
      V.cen[3 * c + 2] = xc.z + m.z / vsum;
    }
  }
  PetscCall(PetscLogEventEnd(SVPH_VorGeom, 0, 0, 0, 0));
  out->ncell   = nl;
  out->nvert   = (PetscInt)(V.vx.size() / 3);
  out->nface   = nf;
  out->nedge   = (PetscInt)(V.ev.size() / 2);
  out->cstart  = V.cstart.data();
  out->cslot   = V.cslot.data();
  out->cface   = V.cface.data();
  out->fstart  = V.fstart.data();
  out->fvert   = V.fvert.data();
  out->fedge   = V.fedge.data();
  out->fa      = V.fa.data();
  out->fb      = V.fb.data();
  out->fA      = V.fA.data();
  out->fx      = V.fx.data();
  out->ev      = V.ev.data();
  out->vx      = V.vx.data();
  out->vol     = V.vol.data();
  out->cen     = V.cen.data();
  out->nmerged = V.nmerged;
  out->tol     = tol;
  PetscFunctionReturn(PETSC_SUCCESS);
}

} /* namespace */

PetscErrorCode SVPHVoronoi3DCreate(void **ctx)
{
  PetscFunctionBeginUser;
  try {
    *ctx = new Vor3D();
  } catch (const std::exception &e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_MEM, "Cannot create the 3D tessellator: %s", e.what());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHVoronoi3DDestroy(void **ctx)
{
  PetscFunctionBeginUser;
  delete static_cast<Vor3D *>(*ctx);
  *ctx = nullptr;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHVoronoi3DCompute - the Voronoi polyhedra of the first nl of n generators, clipped to a convex
   polyhedron given as half-spaces

   Input Parameters:
+  ctx - the tessellator (SVPHVoronoi3DCreate()), its storage kept across calls
.  n, nl - generators and how many of them (the first) are local
.  x - positions, 3 n
.  gid - global ids (for error messages)
.  nplane - number of clip planes (at least 4; a box has 6)
.  plane - the planes, 4 numbers each: an outward normal n (any length) and an offset c, the inside
           being n . x <= c; their intersection must be bounded and non-empty
-  tol - distance within which a vertex counts as on a clip plane; negative: 64 machine epsilons
         times the diagonal of the polyhedron's bounding box (as the 2D domain's tolerance)

   Output Parameter:
.  cells - faces, edges, vertices and the cell geometry (see SVPHVoronoi3DCells), valid until the
           next call

   Notes:
   Every local generator must lie inside the polyhedron (within tol); duplicate positions are an
   error naming both particles. The same points in any order give the same vertex coordinates, face
   geometry and cell geometry, bit for bit (the numbering of vertices, edges and faces follows the
   triangulation's storage order).

   Level: developer
@*/
PetscErrorCode SVPHVoronoi3DCompute(void *ctx, PetscInt n, PetscInt nl, const PetscReal x[], const PetscInt gid[], PetscInt nplane, const PetscReal plane[], PetscReal tol, SVPHVoronoi3DCells *cells)
{
  PetscFunctionBeginUser;
  try {
    PetscCall(Compute(*static_cast<Vor3D *>(ctx), n, nl, 0, x, gid, nplane, plane, tol, cells));
  } catch (const std::exception &e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "3D Voronoi tessellation (CGAL) failed: %s", e.what());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHVoronoi3DSetAppendable - whether an SVPHVoronoi3DComputeAppend() may follow the computes of this
   tessellator (default no): a compute then keeps its tetrahedra's circumcentres (about 50 bytes per
   tetrahedron) for the append to take over

   Level: developer

.seealso: `SVPHVoronoi3DComputeAppend()`
@*/
PetscErrorCode SVPHVoronoi3DSetAppendable(void *ctx, PetscBool flg)
{
  PetscFunctionBeginUser;
  static_cast<Vor3D *>(ctx)->appendable = flg;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHVoronoi3DComputeAppend - as SVPHVoronoi3DCompute(), for generators whose first nkeep are those of
   the previous compute on the same tessellator, unchanged (the void generators' second pass): only
   x[3 nkeep ..) are inserted into the kept triangulation, and a tetrahedron the insertion left in place
   keeps its circumcentre (if the tessellator is appendable, SVPHVoronoi3DSetAppendable(); else every
   circumcentre is computed again). The frame of the previous call must still enclose them (points inside its
   clip polyhedron do). The cells are those of SVPHVoronoi3DCompute() on all n points, bit for bit; their
   numbering follows the triangulation's storage order, which differs.

   Level: developer

.seealso: `SVPHVoronoi3DCompute()`
@*/
PetscErrorCode SVPHVoronoi3DComputeAppend(void *ctx, PetscInt n, PetscInt nl, PetscInt nkeep, const PetscReal x[], const PetscInt gid[], PetscInt nplane, const PetscReal plane[], PetscReal tol, SVPHVoronoi3DCells *cells)
{
  PetscFunctionBeginUser;
  try {
    PetscCall(Compute(*static_cast<Vor3D *>(ctx), n, nl, nkeep, x, gid, nplane, plane, tol, cells));
  } catch (const std::exception &e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "3D Voronoi tessellation (CGAL) failed: %s", e.what());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The bare triangulation of n points (plus the frame about their box), for the tessellation benchmark. */
PetscErrorCode SVPHVoronoi3DDelaunayOnly(void *ctx, PetscInt n, const PetscReal x[])
{
  Vor3D &V = *static_cast<Vor3D *>(ctx);

  PetscFunctionBeginUser;
  try {
    const double lo[3] = {PETSC_MAX_REAL, PETSC_MAX_REAL, PETSC_MAX_REAL}, hi[3] = {PETSC_MIN_REAL, PETSC_MIN_REAL, PETSC_MIN_REAL};
    PetscCheck(n > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "No points to triangulate");
    Triangulate(V, n, x, lo, hi);
  } catch (const std::exception &e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "Delaunay triangulation (CGAL) failed: %s", e.what());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}
