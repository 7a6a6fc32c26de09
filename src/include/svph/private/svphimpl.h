/* svphimpl.h - private data structures of svph: the SVPH object, the family ops tables,
   the particle working set (local particles followed by ghost images), the Voronoi dual
   geometry and the face/pair interaction list shared by every method. */
#ifndef SVPHIMPL_H
#define SVPHIMPL_H

#include <svph.h>
#include <petsc/private/petscimpl.h>
#include <petscsf.h>

#define SVPH_MAX_DIM 3
#define SVPH_REPORT_MAX_EVENTS 32 /* room for the log events of the report (src/io/report.c) */

PETSC_EXTERN PetscLogEvent SVPH_StateUpdate, SVPH_Ghosts, SVPH_Halo, SVPH_VorBuild, SVPH_VorPlex, SVPH_VorCGAL, SVPH_VorCircum, SVPH_VorCells, SVPH_VorGeom;
PETSC_EXTERN PetscLogEvent SVPH_Neighbors, SVPH_Smoothing, SVPH_EOS, SVPH_FacePressure, SVPH_Viscosity, SVPH_Force;
PETSC_EXTERN PetscLogEvent SVPH_Density, SVPH_Energy, SVPH_Timestep, SVPH_Report, SVPH_Output, SVPH_HaloExchange, SVPH_Migrate, SVPH_Checkpoint;
PETSC_EXTERN PetscLogStage SVPH_StageSetup, SVPH_StageSolve, SVPH_StageOutput;
PETSC_EXTERN PetscFunctionList SVPHKernelList, SVPHEOSList, SVPHViscosityList, SVPHMethodList, SVPHProblemList;
PETSC_EXTERN PetscErrorCode    SVPHFunctionListNames(PetscFunctionList, size_t, char[]);
PETSC_EXTERN PetscErrorCode    SVPHOptionsCheckNames(SVPH);
PETSC_EXTERN PetscErrorCode    SVPHProgress(SVPH, PetscInt);
PETSC_EXTERN PetscBool         SVPHProgressDefault(void);
PETSC_EXTERN PetscLogDouble    SVPHHeapInUse(void);

/* ------------------------------------------------------------------ kernels (data + one evaluator) */
/* W(q) = sum_k coef_k (a_k - q)_+^{p_k} poly_k(q), evaluated in this factored form so that W keeps
   its relative accuracy (and its sign) up to the edge of the support. */
#define SVPH_KERNEL_MAXTERM 4
#define SVPH_KERNEL_MAXPOLY 3
typedef struct {
  PetscReal coef, a;
  PetscInt  p, npoly;
  PetscReal poly[SVPH_KERNEL_MAXPOLY]; /* powers of q; npoly = 0 means poly = 1 */
} SVPHKernelTerm;
struct _n_SVPHKernel {
  char           type[32];
  PetscReal      kappa;                         /* support radius in q */
  PetscReal      sigma[3];                      /* normalisation per dimension */
  PetscInt       nterm[3];                      /* terms per dimension */
  SVPHKernelTerm term[3][SVPH_KERNEL_MAXTERM]; /* coef already includes sigma */
};

/* W(q) and dW/dq in dimension dim, without the det(H) factor */
static inline void SVPHKernelEval(const struct _n_SVPHKernel *k, PetscInt dim, PetscReal q, PetscReal *W, PetscReal *dW)
{
  PetscReal w = 0.0, dw = 0.0;
  if (q < k->kappa) {
    for (PetscInt t = 0; t < k->nterm[dim - 1]; t++) {
      const SVPHKernelTerm *tm = &k->term[dim - 1][t];
      const PetscReal       s  = tm->a - q;
      PetscReal             sp, P = 1.0, dP = 0.0;
      if (s <= 0.0) continue;
      sp = PetscPowRealInt(s, tm->p - 1);
      if (tm->npoly) {
        P  = tm->poly[tm->npoly - 1];
        dP = 0.0;
        for (PetscInt j = tm->npoly - 2; j >= 0; j--) {
          dP = dP * q + P;
          P  = P * q + tm->poly[j];
        }
      }
      w += tm->coef * sp * s * P;
      dw += tm->coef * sp * (s * dP - tm->p * P);
    }
  }
  *W = w;
  if (dW) *dW = dw;
}

/* ------------------------------------------------------------------ equations of state */
/* One EOS object serves every material: the particle field mat (0 .. nmat - 1) selects the
   material's parameters. pressure and u_from_p are hot-loop calls and do not check mat (the range
   is checked once at set-up, SVPHEOSCheckMaterials()). */
typedef struct {
  PetscErrorCode (*setfromoptions)(SVPHEOS, PetscOptionItems *);
  PetscErrorCode (*view)(SVPHEOS, PetscViewer);
  PetscErrorCode (*destroy)(SVPHEOS);
  PetscErrorCode (*setnummaterials)(SVPHEOS, PetscInt); /* resize the per-material parameters (eos->nmat is the old count) */
  void (*pressure)(SVPHEOS, PetscInt mat, PetscReal rho, PetscReal u, PetscReal *P, PetscReal *cs);
  PetscReal (*u_from_p)(SVPHEOS, PetscInt mat, PetscReal rho, PetscReal P);
  PetscErrorCode (*params)(SVPHEOS, char *, size_t); /* JSON fragment of the parameters */
} SVPHEOSOps;
struct _n_SVPHEOS {
  char       type[32];
  SVPHEOSOps ops;
  PetscInt   nmat; /* number of materials (>= 1), set by the problem before the options are read */
  void      *data;
};

/* ------------------------------------------------------------------ viscosities */
/* The face state seen by a face viscosity (method.md 6.1-6.3) */
typedef struct {
  PetscInt                      dim;
  const struct _n_SVPHKernel   *kernel;
  const PetscReal              *xf, *vf;   /* face point and face velocity */
  const PetscReal              *xa, *va;   /* the face's local particle a */
  const PetscReal              *xb, *vb;   /* the particle (or ghost) across the face; NULL on an open face */
  PetscReal                     rhof, cf, hf; /* two-sided averages; hf = tr((H_a^-1 + H_b^-1)/2)/nu */
} SVPHFaceState;
struct _p_SVPHParticles;
typedef struct {
  PetscErrorCode (*setfromoptions)(SVPHViscosity, PetscOptionItems *);
  PetscErrorCode (*view)(SVPHViscosity, PetscViewer);
  /* Face form: scalar q_f from the normalised stencil weights w[] of the face (SVPH) */
  PetscReal (*face)(SVPHViscosity, const SVPHFaceState *, const struct _p_SVPHParticles *, PetscInt n, const PetscInt idx[], const PetscReal w[]);
  /* Tensor face form: Q_f[dim*dim] from the face stencil idx[] (method.md 6.3); a viscosity sets face or facetensor */
  void (*facetensor)(SVPHViscosity, const SVPHFaceState *, const struct _p_SVPHParticles *, PetscInt n, const PetscInt idx[], PetscReal Q[]);
  /* Pair form: Pi_i and Pi_j (units of P/rho^2) for an SPH pair with separation xij = x_i - x_j */
  void (*pair)(SVPHViscosity, PetscInt dim, const PetscReal xij[], const PetscReal vij[], const PetscReal Hi[], const PetscReal Hj[], PetscReal hi, PetscReal hj, PetscReal ci, PetscReal cj, PetscReal rhoi, PetscReal rhoj, PetscReal *Pii, PetscReal *Pij);
  PetscErrorCode (*destroy)(SVPHViscosity);
} SVPHViscosityOps;
struct _n_SVPHViscosity {
  char             type[32];
  SVPHViscosityOps ops;
  PetscBool        active; /* PETSC_FALSE for "none": the methods skip every viscosity loop */
  PetscReal        Cl, Cq, eps2;
  void            *data;
};

/* ------------------------------------------------------------------ particles: one store, locals then ghosts */
/* The particle fields, listed once (SVPHFieldTable, src/particles/particles.c). The table drives the
   DMSwarm registration, the working pointers below, the ghost refresh, the particle output and the
   Python access; each quantity has this one name everywhere. */
typedef enum { SVPH_FIELD_SCALAR, SVPH_FIELD_VECTOR, SVPH_FIELD_TENSOR } SVPHFieldShape;
/* How a ghost (the image x' = S x + o of its source, S = diag(sgn)) carries a field: copied, as a
   point (S x + o), as a vector (S v), as a tensor (S H S). */
typedef enum { SVPH_GHOST_COPY, SVPH_GHOST_POINT, SVPH_GHOST_VECTOR, SVPH_GHOST_TENSOR } SVPHGhostRule;
typedef enum { SVPH_FIELD_ALWAYS, SVPH_FIELD_CELLPRESSURE } SVPHFieldNeed; /* registered only when the run needs it */
#define SVPH_OUTPUT_PARTICLES 1
#define SVPH_OUTPUT_CELLS     2
typedef struct {
  const char    *name;       /* swarm field, CSV/HDF5 column stem, Python name */
  SVPHFieldShape shape;
  PetscDataType  type;       /* PETSC_REAL or PETSC_INT */
  SVPHGhostRule  ghost;
  PetscInt       output;     /* SVPH_OUTPUT_PARTICLES: -svph_particles_view (CSV, HDF5); SVPH_OUTPUT_CELLS: Voronoi VTU cell data */
  PetscBool      checkpoint; /* part of the state a restart needs */
  SVPHFieldNeed  need;
  size_t         offset;     /* offsetof(struct _p_SVPHParticles, <the working pointer>) */
  const char    *help;
} SVPHFieldInfo;
PETSC_EXTERN const SVPHFieldInfo SVPHFieldTable[];
PETSC_EXTERN const PetscInt      SVPHNumFields;

/* The working pointers are the DMSwarm's own field arrays: during the solve the swarm holds the
   nlocal local particles followed by nghost ghosts (boundary images; MPI halo copies join the same
   range), so every loop indexes locals and ghosts alike. The store is "open" (the fields taken with
   DMSwarmGetField) while the solver computes; SVPHParticlesClose() gives the swarm back with exactly
   the local particles (SVPHGetSwarm(), output, migration). A ghost is an axis-aligned affine image
   of a local particle: x'_d = sgn_d x_d + off_d; reflections (sgn -1) are wall images, translations
   (sgn +1, off != 0) periodic images. */
typedef struct _p_SVPHParticles {
  PetscInt   dim, nlocal, nghost;
  DM         swarm;
  PetscBool  open;
  PetscBool  registered[32];  /* [SVPHNumFields] the fields this run registered */
  PetscReal *x, *v, *H, *h, *m, *eps, *rho, *P, *cs, *vol, *Pcell;
  PetscInt  *id, *mat;
  /* ghost metadata (not swarm fields) */
  PetscInt   ghost_alloc;
  PetscInt  *src;      /* [nghost] local source of each ghost */
  PetscInt  *sgn;      /* [nghost*dim] +-1 */
  PetscReal *off;      /* [nghost*dim] */
  PetscBool *periodic; /* [nghost] pure translation (no mirror): the face reaction goes to the source */
  PetscBool *remote;   /* [nghost] halo copy: the source is a particle of another rank */
  PetscReal *gx;       /* [nghost*dim] ghost positions while the ghost list is built */
  /* MPI halo (src/particles/halo.c): ghosts [nimage, nghost) are copies (or images) of other ranks'
     particles, refreshed through the star forest halo (roots: the local particles); none on one rank */
  PetscInt     nimage;
  PetscSF      halo;
  MPI_Datatype unit[2]; /* contiguous dim and dim x dim reals, for the halo's vector and tensor fields */
} *SVPHParticles;

/* ------------------------------------------------------------------ 2D Voronoi cells from CGAL (src/tess/voronoi2d.cxx)
   Input: n generators x[2n], the first nl local; the domain, whose clip polygon (nclip vertices, CCW)
   and its sides as half-spaces (SVPHDomainGetClipSides()) the cells are clipped to.
   Output (owned by the tessellator, valid until the next compute): for each local cell c, with
   k = cslot[c], its edges counter-clockwise, cedge[cstart[k] .. cstart[k+1]); edge e runs
   ev[2e] -> ev[2e+1], which is counter-clockwise for cell ea[e] (a local generator); eb[e] is the
   generator on the other side (local or ghost), or -1 - s for an edge on clip side s. Vertex
   coordinates vx[2 nvert]. Cells are stored in a spatially coherent order (cslot). */
typedef struct {
  PetscInt         ncell, nvert, nedge;
  const PetscInt  *cstart, *cslot, *cedge, *ev, *ea, *eb;
  const PetscReal *vx;
  PetscInt         nmerged; /* Voronoi edges collapsed by the degeneracy rule */
} SVPHVoronoi2DCells;

/* ------------------------------------------------------------------ 3D Voronoi polyhedra from CGAL (src/tess/voronoi3d.cxx)
   Input: n generators x[3n], the first nl local; a convex clip polyhedron as nplane half-spaces
   n . x <= c (4 numbers per plane).
   Output (owned by the tessellator, valid until the next compute): for each local cell c, with
   k = cslot[c], its faces cface[cstart[k] .. cstart[k+1]). Face f is the vertex loop
   fvert[fstart[f] .. fstart[f+1]) (starting at its lexicographically smallest vertex), counter-clockwise
   seen from outside cell fa[f] (a local generator); fb[f] is the generator on the other side (local or
   ghost), or -1 - s for a face on clip plane s. fedge (parallel to fvert) numbers the edge from each
   loop vertex to the next; edge e runs ev[2e] -> ev[2e+1]. fA[3f] is the area vector (pointing from
   fa to fb), fx[3f] the area centroid, both computed once per face in a canonical orientation. vol and
   cen are the volume and centroid of each local cell, in particle order. tol is the on-the-plane band
   used. Cells are stored in a spatially coherent order (cslot). */
typedef struct {
  PetscInt         ncell, nvert, nface, nedge;
  const PetscInt  *cstart, *cslot, *cface, *fstart, *fvert, *fedge, *fa, *fb, *ev;
  const PetscReal *fA, *fx, *vx, *vol, *cen;
  PetscInt         nmerged; /* Voronoi edges collapsed by the degeneracy rule */
  PetscReal        tol;
} SVPHVoronoi3DCells;

/* ------------------------------------------------------------------ Voronoi dual geometry (ours; DMPlex holds the topology) */
typedef struct {
  PetscInt   dim, ncell;  /* cells of the local particles */
  PetscReal *vol, *cen;   /* [ncell], [ncell*dim] */
  PetscInt   nface, nface_alloc;
  PetscInt  *fa, *fb;     /* a: local generator; b: generator (local or ghost) or -1 for an open face */
  PetscReal *fA, *fx;     /* area vector oriented from a to b, face point */
  PetscInt  *ftag;        /* for b = -1 in 2D/3D: the side of the clip polygon the face lies on, or nclip for a
                             face on a void cell (method.md 3.2); else -1 */
  PetscInt  *fpoint;      /* the plex point of each face (a vertex in 1D, an edge in 2D) */
  Vec        cellgeom, facegeom; /* SVPHGetGeometry(): built on demand, dropped by each tessellation */
  DM         plex;        /* cells -> faces (-> vertices): built on demand (SVPHTessGetPlex()), no hot loop reads it */
  PetscBool  plex_stale;  /* the plex is not yet the last tessellation's, whose cells vc2 (2D) or vc3 (3D) hold */
  SVPHVoronoi2DCells vc2; /* 2D: the cells of the last build (owned by the tessellator, valid until its next compute) */
  SVPHVoronoi3DCells vc3; /* 3D: the same */
  PetscInt  *cellgen;     /* [ncell] local particle of each plex cell */
  PetscInt  *cone, ncone, cone_alloc; /* plex cones of the last build, for topology reuse */
  PetscInt  *perm, perm_alloc;        /* scratch: sort permutation */
  PetscReal *key;                     /* scratch: sort keys */
  PetscInt  *iscratch, iscratch_alloc; /* scratch of a build (face ids, cones), kept across steps */
  PetscReal *rscratch, rscratch_alloc;
  /* 2D: each local cell as a CCW cycle of vertices (the plex holds the same topology); 3D: the vertices of
     each local cell, in the order of its faces */
  PetscInt   nvert, vert_alloc;
  PetscReal *vx;                   /* [nvert*dim] vertex coordinates (the plex coordinates too) */
  PetscInt  *cvoff;                /* [ncell+1] offsets into cvert */
  PetscInt  *cvert, cvert_alloc;   /* vertex cycle of each local cell, counter-clockwise */
  PetscInt   nedge;                /* plex edges (every edge of a local cell, periodic duplicates too) */
  void      *vor;                  /* the CGAL tessellator (src/tess/voronoi2d.cxx), kept across steps */
  PetscInt   nmerged;              /* Voronoi edges collapsed by the degeneracy rule in the last build */
  /* 2D void generators (method.md 3.2): the generator set of the second pass, n + nvoid points;
     3D: the generators within reach (xgen, ggen as ids), perm maps them to particles */
  PetscInt   nvoid, gen_alloc;
  PetscReal *xgen;                 /* 2D: [2 (ngen2 + nvoid)] locals, the ghosts without a reflection, voids */
  PetscInt  *ggen;                 /* [ngen2 + nvoid] their ids (voids: n_global + k) */
  PetscReal *r1;                   /* [nlocal] N ranks, 2D voids: the largest vertex distance of each first-pass cell */
  PetscInt   ngen2;                /* 2D: generators of the last build before its voids (locals, then the ghosts without a reflection) */
  PetscInt  *gmap2, gmap2_alloc;   /* 2D: [ngen2] the particle of each generator */
  PetscInt  *wimg2, wimg2_alloc;   /* 2D: [4 nlocal] the mirror image of local i across wall 2 d + (hi side), or -1 */
  PetscInt  *eb2, eb2_alloc;       /* 2D: [nedge] the cells' eb in particle numbering (SVPHVoronoi2DCells.eb points here) */
  PetscInt   r1_alloc;
  /* 3D: the tessellator (src/tess/voronoi3d.cxx), the cone orientations of a plex build, and the
     geometry of every plex face (periodic copies too; owned by the tessellator, valid until the next build) */
  void            *vor3;
  PetscReal        talpha; /* 3D: the reach of a local without its own (treach): talpha h_i / n_h (0: unknown, take all) */
  PetscReal       *treach; /* 3D: [treach_n] the generator reach R_i of local i (2.2 r_i of its last first-pass cell), valid while treach_id[i] is its id */
  PetscInt        *treach_id, treach_n, treach_alloc;
  PetscInt         ntgen; /* 3D: generators of the last build (locals, then the ghosts within reach) */
  PetscInt        *oscratch, oscratch_alloc;
  const PetscReal *pfA, *pfx;
  /* void generators of the last build (SVPHTessVoidGenerators()): positions, ids void_id0 + k */
  PetscReal       *xvoid;
  PetscInt         xvoid_alloc, void_id0;
  /* the first-pass faces the void rule reads (SVPHTessCellFaces) */
  PetscInt        *vfint, vfint_alloc;
  PetscReal       *vfreal;
  PetscInt         vfreal_alloc;
  /* 3D: the local cells as polyhedra read back from the plex (SVPHTessCellPolyhedra()), kept across steps */
  PetscInt        *poly, poly_alloc;
} SVPHTess;

/* The faces of the local cells as the void rule reads them (SVPHTessVoidGenerators()): the faces of
   local cell c (particle order) are start[c] .. start[c + 1]), each with the generator across it (>= 0)
   or -1 - s for a face on side (plane) s of the clip region, its face point xf[dim] and (N ranks only,
   else vstart NULL) its vertices vx[dim vert[k]], k in vstart[q] .. vstart[q + 1]); nclip sides. */
typedef struct {
  PetscInt         nclip;
  const PetscInt  *start, *nbr, *vstart, *vert;
  const PetscReal *xf, *vx;
} SVPHTessCellFaces;

/* One stratum of the DMPlex of the dual below the vertices' parents (SVPHTessPlexFromStrata()): point k
   of the stratum has the cone cone[start[slot[k]] .. start[slot[k] + 1]) (start NULL: cone[size k ..
   size (k + 1)); slot NULL: the identity) of numbers in the stratum below it (the vertices for the last),
   with the orientations ornt (parallel to cone; NULL: all 0). */
typedef struct {
  PetscInt        n, size;
  const PetscInt *start, *slot, *cone, *ornt;
} SVPHTessStratum;

/* ------------------------------------------------------------------ the domain (src/interface/domain.c)
   Each side of the 2D clip polygon (the problem's polygon, else the tessellation box) as a half-space,
   computed once when the domain changes: inside is n . x <= c (n the unit outward normal). The
   distances themselves are computed from the side's start a and edge e = b - a, as
   (e x (x - a)) / |e| (positive inside): robust far from the origin, and the one formula the
   tessellator's clipping, the domain checks and the void generators all use. */
typedef struct {
  PetscReal n[2], c;  /* unit outward normal and offset */
  PetscReal a[2], e[2]; /* start vertex and edge vector (counter-clockwise) */
  PetscReal len, ilen;  /* |e| and 1/|e| */
} SVPHDomainSide;

/* signed distance of x inside side s (negative beyond it) */
static inline PetscReal SVPHDomainSideDistance(const SVPHDomainSide *s, const PetscReal x[])
{
  return (s->e[0] * (x[1] - s->a[1]) - s->e[1] * (x[0] - s->a[0])) / s->len;
}
PETSC_EXTERN PetscErrorCode SVPHDomainGetClipSides(SVPHDomain, PetscInt *, const PetscReal **, const SVPHDomainSide **);
PETSC_EXTERN PetscErrorCode SVPHDomainGetClipPlanes(SVPHDomain, PetscInt *, const PetscReal **);

/* A convex polyhedron given as half-spaces n . x <= c (src/interface/polyhedron.c): the unit planes and,
   from them, the face polygon of every plane, its volume, bounding box and vertex count */
typedef struct {
  PetscInt   n;          /* planes (0: none) */
  PetscReal *plane;      /* [4 n]: unit outward normal, offset */
  PetscInt  *fstart;     /* [n + 1]: face s is the loop fx[3 fstart[s] .. 3 fstart[s + 1]) */
  PetscReal *fx;         /* the face loops, counter-clockwise seen from outside */
  PetscInt   fx_alloc;
  PetscReal  volume, lo[3], hi[3];
  PetscInt   nvert;      /* distinct vertices (Euler: 2 + edges - faces) */
} SVPHPolyhedron;
PETSC_INTERN PetscErrorCode SVPHPolyhedronSetUp(SVPHPolyhedron *, PetscInt, const PetscReal[]);
PETSC_INTERN PetscErrorCode SVPHPolyhedronReset(SVPHPolyhedron *);

/* The clip grid of a 2D domain (SVPHDomainGetClipGrid()): D at the nodes lo + (i h[0], j h[1]),
   d[j n[0] + i], of the distance to the clip boundary (min over the sides of SVPHDomainSideDistance()) */
typedef struct {
  PetscInt   n[2];
  PetscReal  lo[2], h[2], ih[2];
  PetscReal *d;
} SVPHDomainClipGrid;

/* A lower bound of min_s SVPHDomainSideDistance(side s, x) (1-Lipschitz from the nearest node; valid
   for any x, also outside the grid), up to rounding of size eps diam; NaN for a NaN x; -inf if no grid */
static inline PetscReal SVPHDomainClipGridBound(const SVPHDomainClipGrid *g, const PetscReal x[])
{
  PetscReal f[2], r2 = 0.0;
  PetscInt  c[2];
  if (!g->n[0]) return PETSC_MIN_REAL;
  for (PetscInt d = 0; d < 2; d++) {
    f[d] = (x[d] - g->lo[d]) * g->ih[d] + 0.5;
    if (!(f[d] > 0.0)) f[d] = 0.0;
    if (!(f[d] < g->n[d] - 1)) f[d] = g->n[d] - 1;
    c[d] = (PetscInt)f[d];
    r2 += PetscSqr(x[d] - (g->lo[d] + c[d] * g->h[d]));
  }
  return g->d[c[1] * g->n[0] + c[0]] - PetscSqrtReal(r2);
}
PETSC_EXTERN PetscErrorCode SVPHDomainGetClipGrid(SVPHDomain, const SVPHDomainClipGrid **);

PETSC_EXTERN PetscErrorCode SVPHVoronoi2DCreate(void **);
PETSC_EXTERN PetscErrorCode SVPHVoronoi2DDestroy(void **);
PETSC_EXTERN PetscErrorCode SVPHVoronoi2DCompute(void *, PetscInt n, PetscInt nl, const PetscReal x[], const PetscInt gid[], SVPHDomain, PetscReal tol, SVPHVoronoi2DCells *);
PETSC_EXTERN PetscErrorCode SVPHVoronoi2DComputeAppend(void *, PetscInt n, PetscInt nl, PetscInt nkeep, const PetscReal x[], const PetscInt gid[], SVPHDomain, PetscReal tol, SVPHVoronoi2DCells *);
PETSC_EXTERN PetscErrorCode SVPHVoronoi2DDelaunayOnly(void *, PetscInt n, const PetscReal x[]);
PETSC_EXTERN PetscErrorCode SVPHVoronoi2DMoveOnly(void *, PetscInt n, const PetscReal x[]);

PETSC_EXTERN PetscErrorCode SVPHVoronoi3DCreate(void **);
PETSC_EXTERN PetscErrorCode SVPHVoronoi3DDestroy(void **);
PETSC_EXTERN PetscErrorCode SVPHVoronoi3DCompute(void *, PetscInt n, PetscInt nl, const PetscReal x[], const PetscInt gid[], PetscInt nplane, const PetscReal plane[], PetscReal tol, SVPHVoronoi3DCells *);
PETSC_EXTERN PetscErrorCode SVPHVoronoi3DSetAppendable(void *, PetscBool);
PETSC_EXTERN PetscErrorCode SVPHVoronoi3DComputeAppend(void *, PetscInt n, PetscInt nl, PetscInt nkeep, const PetscReal x[], const PetscInt gid[], PetscInt nplane, const PetscReal plane[], PetscReal tol, SVPHVoronoi3DCells *);
PETSC_EXTERN PetscErrorCode SVPHVoronoi3DDelaunayOnly(void *, PetscInt n, const PetscReal x[]);

/* ------------------------------------------------------------------ uniform-bin neighbour search (src/particles/celllist.c) */
/* Bins of a few points each (at most size wide), points sorted by bin (index order within a bin)
   with copies of their coordinates; the supports of scatter queries are filled lazily, and the
   candidates of the last scatter query are kept for the queries that follow near it. */
typedef struct {
  PetscInt   dim, n, nbin[SVPH_MAX_DIM], ntot, nalloc_bins, nalloc_pts, nalloc_gap;
  PetscReal  lo[SVPH_MAX_DIM], inv[SVPH_MAX_DIM], w[SVPH_MAX_DIM], tol[SVPH_MAX_DIM];
  PetscReal  size;                /* the largest search radius, kappa max h */
  PetscReal  spacing;             /* mean point spacing */
  PetscInt  *start, *idx, *fill;  /* bin offsets [ntot+1], point of each slot [n]; fill: sort scratch */
  PetscInt  *bin;                 /* [n] bin of each point (sort scratch) */
  PetscReal *xs;                  /* [n*dim] coordinates in slot order */
  PetscReal *gap;                 /* [nbin[0]] query scratch */
  PetscBool  have_support;        /* s1, s2, s1bin, s1max are current */
  PetscReal *s1, *s2, *s1bin, s1max; /* support radius (and squared) per slot, its maximum per bin and overall */
  PetscBool  cvalid;              /* cand holds the candidates of a scatter query at cx */
  PetscInt  *cand, ncand, cand_alloc;
  PetscReal  cx[SVPH_MAX_DIM], cpad, crg2;
  PetscBool  have_order;          /* order holds the local particles in slot order */
  PetscInt  *order, order_alloc;
  PetscInt  *boff, boff_alloc, *bidx, bidx_alloc; /* the lists of the last SVPHNeighborsBatch() */
} SVPHCellList;

/* ------------------------------------------------------------------ interactions: faces (SVPH) or pairs (SPH) */
/* Each interaction carries the force F on a; b receives -F if it is local (or the periodic source). */
typedef struct {
  PetscInt   n, nalloc, dim;
  PetscInt  *a, *b;
  PetscReal *F;
} SVPHInteractions;

/* ------------------------------------------------------------------ methods */
typedef struct {
  PetscErrorCode (*setfromoptions)(SVPHMethod, SVPH, PetscOptionItems *);
  PetscErrorCode (*view)(SVPHMethod, SVPH, PetscViewer);
  PetscErrorCode (*destroy)(SVPHMethod);
  PetscErrorCode (*smoothing)(SVPH);           /* H (and anything else) from the current tessellation/state */
  PetscErrorCode (*rhs)(SVPH, PetscReal tau);  /* rates and interactions at the current state */
  PetscErrorCode (*density)(SVPH);             /* end-of-step density (sum options) */
  PetscErrorCode (*initialdensity)(SVPH, Vec); /* starting density of an integrated density, written into the state (NULL: the problem's) */
  PetscErrorCode (*timestep)(SVPH, PetscReal *); /* CFL vote, before the cfl factor */
  PetscErrorCode (*prestep)(SVPH);             /* optional: before a time step (t^n, after the time step is chosen) */
  PetscErrorCode (*poststep)(SVPH);            /* optional: the step is accepted, before the end-of-step update on x^{n+1} */
  /* optional: per-particle state the method keeps outside the swarm fields from one step to the next
     (the committed ideal H): with buf NULL, *nper = reals per particle; else pack (PETSC_TRUE) the
     nlocal particles' state into, or unpack it from, buf[i stride + 0 .. nper-1] (SVPHMigrate()) */
  PetscErrorCode (*history)(SVPH, PetscBool pack, PetscInt stride, PetscReal buf[], PetscInt *nper);
} SVPHMethodOps;
struct _n_SVPHMethod {
  char          type[32];
  SVPHMethodOps ops;
  PetscBool     needs_tess;      /* the state update tessellates every time */
  PetscBool     cheap_predictor; /* stable with the cheap (previous mid-step) predictor of TS svph */
  PetscBool     faces;           /* forces are Voronoi face integrals: face viscosities (scalar or tensor) only */
  void         *data;
};

/* ------------------------------------------------------------------ problems */
typedef struct {
  PetscErrorCode (*setfromoptions)(SVPHProblem, SVPH, PetscOptionItems *);
  PetscErrorCode (*view)(SVPHProblem, PetscViewer);
  PetscErrorCode (*destroy)(SVPHProblem);
  PetscErrorCode (*setup)(SVPHProblem, SVPH);       /* checks; domain; boundaries */
  PetscErrorCode (*particles)(SVPHProblem, SVPH);   /* fill the swarm with the initial particles */
  /* exact solution at x and t (NULL if none): rho, v[dim], P, eps */
  PetscErrorCode (*exact)(SVPHProblem, PetscInt dim, const PetscReal x[], PetscReal t, PetscReal *rho, PetscReal v[], PetscReal *P, PetscReal *eps);
  PetscBool (*in_error_region)(SVPHProblem, PetscInt dim, const PetscReal x[], PetscReal t);
  PetscErrorCode (*diagnostics)(SVPHProblem, SVPH, char *, size_t); /* JSON fragment */
  PetscErrorCode (*params)(SVPHProblem, char *, size_t);            /* JSON fragment */
  /* optional: state the problem accumulates during the run (e.g. a diagnostics snapshot), saved to
     (save PETSC_TRUE) or restored from a string for checkpoints (src/io/checkpoint.c) */
  PetscErrorCode (*runstate)(SVPHProblem, PetscBool save, char *, size_t);
} SVPHProblemOps;
struct _n_SVPHProblem {
  char           type[32];
  SVPHProblemOps ops;
  void          *data;
  PetscReal      t_final; /* default -ts_max_time */
};

static inline PetscReal SVPHDot(PetscInt dim, const PetscReal a[], const PetscReal b[])
{
  PetscReal s = 0.0;
  for (PetscInt d = 0; d < dim; d++) s += a[d] * b[d];
  return s;
}

/* ------------------------------------------------------------------ time-step candidates (method.md 7.1)
   Per particle, with length scale l: sound speed l/c, viscosity l/sqrt(q_max/rho), divergence 1/|tr G|,
   acceleration sqrt(l/|a|) (each denominator guarded by FLT_MIN), and with -svph_dt_length signal the
   face signal min_f 2 r_ab / (c_a + c_b - min(0, (v_b - v_a).n_f)) over the particle's faces. The
   methods' timestep ops vote with SVPHDtCandidates() and keep the particle with the smallest candidate in
   svph->dtlim, which the stall guard (SVPHStallCheck(), src/interface/stall.c) names. */
typedef enum { SVPH_DT_SOUND, SVPH_DT_VISCOSITY, SVPH_DT_DIVERGENCE, SVPH_DT_ACCELERATION, SVPH_DT_SIGNAL, SVPH_DT_NCAND } SVPHDtCandidate;
PETSC_EXTERN const char *const SVPHDtCandidateNames[];
/* The SVPH time-step length scale l_i (-svph_dt_length; docs/timestep.md): spheral V^{1/nu}/2 (method.md
   7.1), volume V^{1/nu}, face 2 min_f d_f (d_f the distance from the generator to the plane of its face
   f), inradius 2 nu V / sum_f |A_f|, h min(h, n_h 2 min_f d_f), signal: face plus the face signal candidate */
typedef enum { SVPH_DT_LENGTH_SPHERAL, SVPH_DT_LENGTH_VOLUME, SVPH_DT_LENGTH_FACE, SVPH_DT_LENGTH_INRADIUS, SVPH_DT_LENGTH_H, SVPH_DT_LENGTH_SIGNAL } SVPHDtLength;
PETSC_EXTERN const char *const SVPHDtLengths[];
PETSC_EXTERN const char *const SVPHDtLengthFormulas[];
typedef struct {
  PetscInt  i;                    /* local particle with the smallest candidate (-1: no particle) */
  PetscInt  which;                /* its smallest candidate (SVPHDtCandidate) */
  PetscReal l;                    /* its length scale */
  PetscReal cand[SVPH_DT_NCAND];  /* all its candidates, before the cfl factor (SVPH_DT_SIGNAL: PETSC_MAX_REAL when off) */
  PetscReal qmax, divv, anorm;    /* the rates they came from */
  /* the particle's state at the vote (SVPHStallCheck()) */
  PetscInt  id;
  PetscReal x[SVPH_MAX_DIM], v[SVPH_MAX_DIM], rho, P, eps, cs, h, V;
} SVPHDtLimiter;
/* The candidates of one particle (length scale l, rates of the last evaluation, face signal candidate sig
   or PETSC_MAX_REAL); returns the smallest */
static inline PetscReal SVPHDtCandidates(PetscInt dim, PetscReal l, PetscReal cs, PetscReal qmax, PetscReal rho, const PetscReal G[], const PetscReal a[], PetscReal sig, PetscReal cand[], PetscReal *divv, PetscReal *anorm, PetscInt *which)
{
  const PetscReal tiny = 1.17549435e-38; /* FLT_MIN (method.md 7.1) */
  PetscReal       dv = 0.0, an = PetscSqrtReal(SVPHDot(dim, a, a)), m;
  for (PetscInt d = 0; d < dim; d++) dv += G[d * dim + d];
  cand[SVPH_DT_SOUND]        = l / (cs + tiny);
  cand[SVPH_DT_VISCOSITY]    = l / (PetscSqrtReal(qmax / rho) + tiny);
  cand[SVPH_DT_DIVERGENCE]   = 1.0 / (PetscAbsReal(dv) + tiny);
  cand[SVPH_DT_ACCELERATION] = PetscSqrtReal(l / (an + tiny));
  cand[SVPH_DT_SIGNAL]       = sig;
  m                          = cand[0];
  *which                     = 0;
  for (PetscInt k = 1; k < SVPH_DT_NCAND; k++)
    if (cand[k] < m) {
      m      = cand[k];
      *which = k;
    }
  *divv  = dv;
  *anorm = an;
  return m;
}
/* One particle's vote (SVPHDtCandidates()) against the smallest so far, m: the smaller of the two,
   and the particle recorded in lim when its candidate is the new smallest */
static inline PetscReal SVPHDtVote(PetscInt dim, PetscInt i, PetscReal l, PetscReal cs, PetscReal qmax, PetscReal rho, const PetscReal G[], const PetscReal a[], PetscReal sig, PetscReal m, SVPHDtLimiter *lim)
{
  PetscReal cand[SVPH_DT_NCAND], divv, an, c;
  PetscInt  which;
  c = SVPHDtCandidates(dim, l, cs, qmax, rho, G, a, sig, cand, &divv, &an, &which);
  if (!(c < m)) return m;
  lim->i     = i;
  lim->which = which;
  lim->l     = l;
  lim->qmax  = qmax;
  lim->divv  = divv;
  lim->anorm = an;
  for (PetscInt k = 0; k < SVPH_DT_NCAND; k++) lim->cand[k] = cand[k];
  return c;
}

typedef enum { SVPH_PARTITION_MORTON, SVPH_PARTITION_RANDOM } SVPHPartitionType;
PETSC_EXTERN const char *const SVPHPartitionTypes[];
/* Where the run is: set up (startup iterations may run) or solving (state updates of the steps) */
typedef enum { SVPH_PHASE_SETUP, SVPH_PHASE_SOLVE } SVPHPhase;
typedef enum { SVPH_DENSITY_DEFAULT, SVPH_DENSITY_FACESUM, SVPH_DENSITY_SPHSUM, SVPH_DENSITY_VORONOISUM, SVPH_DENSITY_VORONOICELL, SVPH_DENSITY_INTEGRATE } SVPHDensityUpdate;
PETSC_EXTERN const char *const SVPHDensityUpdates[];
typedef enum { SVPH_SPLIT_OWEN, SVPH_SPLIT_PDV, SVPH_SPLIT_ADIABATIC } SVPHEnergySplit;
PETSC_EXTERN const char *const SVPHEnergySplits[];
typedef enum { SVPH_OPEN_FREE, SVPH_OPEN_SPHERAL } SVPHOpenFace;
/* 1D interior voids: where the cell of a particle facing one closes (docs/stiff.md): half the spacing of its void
   generator, which mirrors the inner neighbour (the spacing d1) or continues the last two spacings (d1^2/d2) */
typedef enum { SVPH_VOID_CLOSURE_MIRROR, SVPH_VOID_CLOSURE_EXTRAPOLATE } SVPHVoidClosure;
PETSC_EXTERN const char *const SVPHVoidClosures[];
PETSC_EXTERN const char *const SVPHOpenFaces[];

/* the caller's initial particles (SVPHSetInitialParticles(), src/interface/custom.c) */
typedef struct {
  PetscInt   n, dim;
  PetscReal *x, *v, *m, *rho, *eps;
  PetscInt  *mat;
} SVPHCustom;
PETSC_EXTERN PetscErrorCode SVPHCustomDestroy(SVPHCustom **);
PETSC_EXTERN PetscErrorCode SVPHCustomParticlesApply(SVPH);

/* ------------------------------------------------------------------ the solver object */
struct _p_SVPH {
  PETSCHEADER(int);
  PetscInt dim;
  SVPHKernel    kernel;
  SVPHEOS       eos;
  SVPHViscosity visc;
  SVPHMethod    method;
  SVPHProblem   problem;

  /* numerical parameters (method.md Appendix A) */
  PetscInt          n_global;
  PetscReal         nperh, cfl, hmin, hmax, dt_initial, dt_growth, dt_min;
  PetscReal         hminratio;     /* ASPH: smallest ratio of principal smoothing scales (method.md 2.4) */
  PetscBool         svph_htensor;  /* SVPH: the tensor (ASPH) mesh ideal H of method.md 2.5 */
  SVPHDensityUpdate density;     /* the update in use (from -svph_density_update or -svph_sph_density) */
  SVPHDensityUpdate sph_density;
  PetscBool         xsvph, linear_consistent, rk_corrected, compatible, first_step_rk2, mass_from_volume;
  PetscReal         fcentroidal, fcellpressure, p_ext, jitter;
  PetscInt          jitter_seed;
  SVPHOpenFace      open_face;
  PetscBool         voids;       /* 2D: close open surfaces with void generators (method.md 3.2) */
  PetscReal         void_gap_ratio; /* 1D: a gap wider than this times the spacing beyond each side is a void (0: off) */
  SVPHVoidClosure   void_closure;   /* 1D: where a cell facing an interior void closes */
  PetscBool         face_pressure_bound; /* SVPH: bound P_f by the pressures of the face's two particles */
  PetscReal         visc_opening;        /* SVPH: no viscous stress on a face whose two particles separate faster than this times c_f (< 0: off) */
  SVPHEnergySplit   energy_split;        /* weights of the compatible energy split (method.md 5.4) */
  PetscReal         energy_cap;          /* -svph_energy_split_cap: a side of a cooling pair pays at most this fraction of its m u per face and step (0: off) */
  PetscReal         stencil_reach;       /* SVPH: face-stencil members reach at most this times kappa max(h_a, h_b) (0: off) */
  PetscReal         contact_ratio;       /* SVPH contact limiter: P_f within this factor of the face's static-contact pressure (0: off) */
  SVPHPhase         phase;
  SVPHPartitionType partition;
  PetscReal         rebalance_threshold; /* -svph_rebalance_threshold: repartition when max/mean - 1 of the rank counts exceeds it */
  PetscReal         migrate_fraction;    /* -svph_migrate_fraction: migrate once this fraction of the particles is off its rank's range */
  uint64_t         *split;               /* [size + 1] the key splitters: rank r owns the keys in [split[r], split[r + 1]) */
  PetscInt          nhistory;            /* reals per particle of the "history" swarm field (0: not registered, one rank) */
  PetscInt          migrations, migrated, rebalances; /* migration events, particles sent, repartitions (summed over ranks for migrated) */
  PetscReal         imbalance_max;       /* largest max/mean - 1 of the rank counts seen after a step */

  SVPHDomain domain; /* box, boundary kinds, tessellation box, 2D polygon: set by the problem's setup op (src/interface/domain.c) */

  /* PETSc objects */
  DM  swarm, celldm;
  TS  ts;
  Vec X; /* packed state per local particle: x[dim], v[dim], u, rho */

  /* working set */
  SVPHParticles    p;
  SVPHTess         tess;
  SVPHCellList     cl;
  SVPHInteractions ia;
  PetscReal       *a, *xdot, *udot, *rhodot, *G, *qmax; /* rates of the local particles, then the ghosts' reaction slots */
  PetscInt         rates_alloc;
  PetscReal       *work;                                 /* scratch, work_alloc reals */
  PetscInt         work_alloc;
  PetscInt        *nbr;                                  /* neighbour buffer */
  PetscInt         nbr_alloc;
  PetscBool        rates_valid;
  PetscBool        state_reuse;   /* -svph_state_reuse: rates asked at the state the last update ended on skip the update */
  Vec              state_X;       /* the state vector the derived quantities were last made consistent with (not referenced) */
  PetscObjectState state_Xstate;  /* its object state then: any write to it since invalidates (SVPHStateCurrent()) */
  PetscInt         state_reuses;  /* rate evaluations that skipped the state update */
  PetscReal        ghost_reach;
  PetscReal       *preach;       /* [nlocal] N ranks: the halo reach each local particle needs (SVPHHaloBuild()) */
  PetscInt         preach_alloc;
  PetscReal       *wreach;       /* [nlocal] one rank, 2D tessellation: how far from a wall each local particle is imaged (SVPHWallReachActive()) */
  PetscInt         wreach_alloc;
  PetscBool        wall_images_needed; /* -svph_wall_images_needed: SVPHWallReachActive() may hold */
  PetscReal        halo_skin;     /* -svph_halo_skin: N ranks, a method that does not tessellate: the ghost list is built with (1 + skin) R and kept while no particle moved skin R / 2 */
  PetscReal        ghost_built;   /* the reach the current ghost list was built with (0: no list to keep, e.g. after a migration) */
  PetscReal       *xbuilt;        /* [nbuilt dim] the local positions at that build */
  PetscInt         nbuilt, xbuilt_alloc;
  PetscInt         ghost_builds, ghost_reuses; /* state updates that built the ghost list, and that kept it */
  SVPHCustom      *custom;                     /* the caller's particles in place of the problem's, or NULL */
  PetscLogDouble   heap0;                      /* heap bytes in use before the set-up (the report's memory block) */
  PetscBool        progress, progress_set;     /* -svph_progress: the one-line display of src/io/progress.c */
  PetscLogDouble   progress_wall0, progress_last;
  PetscReal        progress_t0;
  PetscInt         progress_step0;
  PetscReal       *hsave;        /* [nlocal (dim^2 + 1)] H and h at the start of a state update (the void rule) */
  PetscBool        hsave_restored; /* a checkpoint gave hsave: the restart's first update places the voids with it */
  PetscInt         hsave_alloc;

  /* diagnostics */
  PetscReal      M0, E0, P0[SVPH_MAX_DIM], Wb, Ib[SVPH_MAX_DIM];
  PetscReal      Wb_try, Ib_try[SVPH_MAX_DIM]; /* of the step attempt in progress (SVPHCompatibleEnergy) */
  PetscInt       hclamp, steps, retries, nreflect; /* nreflect: particles mirrored back at walls (SVPHReflectWalls) */
  PetscInt       nempty;          /* SVPH faces that no support covered (h bounded by -svph_hmax): the face's two particles served */
  PetscInt       ncap, ncap_try;  /* pair splits changed by -svph_energy_split_cap (accepted steps; the attempt in progress) */
  PetscInt       npospred;        /* predictor energies on the positive tail of TS svph (-ts_svph_positive_predictor; every attempt) */
  /* the stall guard (src/interface/stall.c) */
  SVPHDtLimiter  dtlim;            /* the particle that set the last CFL vote (the methods' timestep ops) */
  SVPHDtLength   dt_length;        /* -svph_dt_length: the SVPH time-step length scale (docs/timestep.md) */
  PetscInt       dt_limited[SVPH_DT_NCAND]; /* votes of this run that each candidate set (the report's dt_limiters) */
  PetscReal      dt_stall_factor;  /* -svph_dt_stall_factor: stop when a step falls this factor below the first step */
  PetscReal      stall_steps;      /* -svph_stall_steps: stop when the rate of progress projects more steps than this */
  PetscReal      dt_ref;           /* the first step of the run (0: not taken yet) */
  PetscReal      stall_t[128];     /* times at the last 128 steps (ring), for the projected step count */
  char           domain_msg[512]; /* the last domain error (SVPHFunctionDomainError) */
  PetscInt       domain_id;        /* the particle of domain_msg (-1: none) */
  /* SVPHSolveTo(): a run advanced in chunks */
  PetscBool      started;          /* the first chunk has begun (the first state's outputs are written) */
  PetscReal      t_end;            /* the run's final time (-ts_max_time, or a later stop time asked for) */
  PetscInt       max_steps_run;    /* -ts_max_steps of the run */
  PetscReal      dt_vote, dt_cut;  /* the last CFL vote before and after the cut to land on the stop time (SVPHPreStep) */
  PetscReal     *vol_run;          /* [nlocal] a method without a tessellation: its volumes before the report tessellated (restored for the next chunk) */
  PetscBool      diverged;         /* the run stopped: a collapsed or stalled step, a rejected state, a TS failure */
  PetscReal      fail_t;           /* time, step and particle (-1: none named) where it stopped */
  PetscInt       fail_step, fail_id;
  PetscLogDouble t_solve0, wall;
  PetscLogDouble ev_time0[SVPH_REPORT_MAX_EVENTS]; /* the process's event totals at the start of this report's window (SVPHReportMark()) */
  PetscInt       ev_count0[SVPH_REPORT_MAX_EVENTS];
  PetscLogDouble ev_time_acc[SVPH_REPORT_MAX_EVENTS]; /* this run's events of the windows closed before (chunks of SVPHSolveTo()) */
  PetscInt       ev_count_acc[SVPH_REPORT_MAX_EVENTS];
  PetscBool      solved, have_err;
  PetscReal      err[4][3]; /* L1, L2, Linf of rho, v, P, eps at the end of the run */
  char          *json;
  char           report_json[PETSC_MAX_PATH_LEN];
  PetscViewer    particles_viewer;
  PetscViewerFormat particles_format;
  /* -svph_voronoi_vtu series (src/io/vorview.c): PREFIX_NNNNNN.vtu files and PREFIX.pvd */
  char       vtu_prefix[PETSC_MAX_PATH_LEN];
  PetscInt   vtu_interval;                       /* steps between files; 0: the first and the final only */
  PetscInt   vtu_nwritten, vtu_alloc;
  PetscReal *vtu_time;                           /* [vtu_nwritten] time and step of each file written */
  PetscInt  *vtu_step;
  /* checkpoint / restart (src/io/checkpoint.c) */
  char                      ckpt_prefix[PETSC_MAX_PATH_LEN];  /* -svph_checkpoint: files PREFIX_NNNNNN.h5 */
  PetscInt                  ckpt_interval;                    /* -svph_checkpoint_interval: steps between them (0: the end and a signal only) */
  PetscInt                  ckpt_step;                        /* step of the last checkpoint written (-1: none) */
  char                     *ckpt_list;                        /* the files written, as JSON strings joined by ", " (the report) */
  char                     *ckpt_options;                     /* the options database when SVPHSetFromOptions() read it (PetscOptionsGetAll()) */
  char                      restart_file[PETSC_MAX_PATH_LEN]; /* -svph_restart FILE.h5 */
  PetscInt                  restart_step;                     /* the step it was written at (-1: not restarted) */
  struct _n_SVPHCheckpoint *restart;                          /* the checkpoint being restored, during SVPHSetUp() */
  int                       interrupted;                      /* the signal that stopped the run (0: none) */
  PetscBool      setupcalled;
};

/* SVPH with void generators (2D, 3D): the void rule reads the smoothing tensors the state update started
   with (SVPHStateUpdate()), so those are part of the state a step leaves behind (SVPHHistoryPack()) */
static inline PetscBool SVPHVoidsReadSmoothing(SVPH svph)
{
  return (PetscBool)(svph->method->needs_tess && svph->voids && svph->dim >= 2);
}

/* ------------------------------------------------------------------ internal API */
PETSC_EXTERN PetscErrorCode SVPHKernelSetType(SVPHKernel, const char[]);
PETSC_EXTERN PetscErrorCode SVPHEOSCreate(const char[], SVPHEOS *);
PETSC_EXTERN PetscErrorCode SVPHEOSDestroy(SVPHEOS *);
PETSC_EXTERN PetscErrorCode SVPHEOSSetNumMaterials(SVPHEOS, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHEOSGetNumMaterials(SVPHEOS, PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHEOSCheckMaterials(SVPHEOS, PetscInt, const PetscInt[], const PetscInt[]);
PETSC_EXTERN PetscErrorCode SVPHEOSIdealGetGamma(SVPHEOS, PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHEOSIdealSetGamma(SVPHEOS, PetscReal);
PETSC_EXTERN PetscErrorCode SVPHEOSIdealGetMaterialGamma(SVPHEOS, PetscInt, PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHEOSIdealSetMaterialGamma(SVPHEOS, PetscInt, PetscReal);
PETSC_EXTERN PetscErrorCode SVPHViscosityCreate(const char[], SVPHViscosity *);
PETSC_EXTERN PetscErrorCode SVPHViscosityDestroy(SVPHViscosity *);
PETSC_EXTERN PetscErrorCode SVPHMethodCreate(const char[], SVPHMethod *);
PETSC_EXTERN PetscErrorCode SVPHMethodDestroy(SVPHMethod *);
PETSC_EXTERN PetscErrorCode SVPHProblemCreate(const char[], SVPHProblem *);
PETSC_EXTERN PetscErrorCode SVPHProblemTakeResolution(SVPH, PetscBool, const char[], PetscBool, const char[], PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHProblemDestroy(SVPHProblem *);

PETSC_EXTERN PetscErrorCode SVPHParticlesRegister(DM, PetscInt, const PetscBool[], PetscInt);
PETSC_EXTERN PetscErrorCode SVPHParticlesCreate(DM, PetscInt, const PetscBool[], SVPHParticles *);
PETSC_EXTERN PetscErrorCode SVPHParticlesDestroy(SVPHParticles *);
PETSC_EXTERN PetscErrorCode SVPHParticlesOpen(SVPHParticles);
PETSC_EXTERN PetscErrorCode SVPHParticlesClose(SVPHParticles);
PETSC_EXTERN PetscErrorCode SVPHParticlesSetGhostCount(SVPHParticles, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHParticlesFindField(const char[], PetscInt *);
PETSC_EXTERN PetscInt       SVPHFieldBlockSize(const SVPHFieldInfo *, PetscInt);
PETSC_EXTERN void          *SVPHParticlesFieldArray(SVPHParticles, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHGhostsBuild(SVPH, PetscReal);
PETSC_EXTERN PetscErrorCode SVPHWallReachActive(SVPH, PetscBool *);
PETSC_EXTERN PetscErrorCode SVPHGhostsRefresh(SVPH);
PETSC_EXTERN PetscErrorCode SVPHGhostsScatter(SVPHParticles, PetscInt, SVPHGhostRule, PetscReal[]);
PETSC_EXTERN PetscErrorCode SVPHGhostsScatterInt(SVPHParticles, PetscInt[]);
PETSC_EXTERN PetscErrorCode SVPHGhostsReduce(SVPHParticles, PetscInt, MPI_Op, PetscReal[]);
PETSC_EXTERN PetscErrorCode SVPHHaloBuild(SVPH, PetscReal);
PETSC_INTERN PetscErrorCode SVPHGhostsReserve(SVPHParticles, PetscInt, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHHaloDestroy(SVPHParticles);
PETSC_EXTERN PetscErrorCode SVPHPartitionInitial(SVPH);
PETSC_EXTERN PetscErrorCode SVPHMigrateStep(SVPH, Vec);
PETSC_EXTERN PetscErrorCode SVPHStatePack(SVPH, Vec);
PETSC_EXTERN PetscErrorCode SVPHStateCreate(SVPH, Vec *);
PETSC_EXTERN PetscErrorCode SVPHStateReserve(SVPH);
PETSC_EXTERN PetscErrorCode SVPHHistorySize(SVPH, PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHHistoryRecordSize(SVPH, PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHHistoryPack(SVPH, PetscInt, PetscReal[], PetscBool *);
PETSC_EXTERN PetscErrorCode SVPHHistoryUnpack(SVPH, PetscInt, const PetscReal[], PetscBool);
PETSC_EXTERN PetscErrorCode SVPHGatherRowsById(SVPH, PetscInt, PetscInt, const PetscReal[], PetscInt *, PetscReal **);
/* checkpoint / restart (src/io/checkpoint.c) */
PETSC_INTERN PetscErrorCode SVPHCheckpointSetFromOptions(SVPH, PetscOptionItems *);
PETSC_INTERN PetscErrorCode SVPHCheckpointLoadScene(SVPH);
PETSC_INTERN PetscErrorCode SVPHCheckpointRestore(SVPH);
PETSC_INTERN PetscErrorCode SVPHCheckpointSignals(SVPH, PetscBool);
PETSC_INTERN PetscErrorCode SVPHCheckpointPostStep(SVPH);
PETSC_INTERN PetscErrorCode SVPHCheckpointFinal(SVPH);
PETSC_INTERN PetscErrorCode SVPHCheckpointReport(SVPH, char *, size_t);
PETSC_INTERN PetscErrorCode SVPHCheckpointDestroy(SVPH);
PETSC_EXTERN PetscErrorCode TSSVPHGetPreviousRates(TS, Vec *, PetscBool *);
PETSC_EXTERN PetscErrorCode TSSVPHSetPreviousRatesValid(TS, PetscBool);
PETSC_EXTERN PetscErrorCode DMSwarmMigrate_Basic(DM, PetscBool); /* exported by libpetsc 3.18, missing from its header */
PETSC_EXTERN PetscErrorCode SVPHCellListBuild(SVPHCellList *, PetscInt, PetscInt, const PetscReal[], PetscReal);
PETSC_EXTERN PetscErrorCode SVPHCellListDestroy(SVPHCellList *);
PETSC_EXTERN PetscErrorCode SVPHNeighbors(SVPH, const PetscReal[], PetscReal, PetscInt *, PetscInt **);
PETSC_EXTERN PetscErrorCode SVPHNeighborsScatter(SVPH, const PetscReal[], PetscReal, PetscInt *, PetscInt **);
PETSC_EXTERN PetscErrorCode SVPHNeighborsBatch(SVPH, PetscInt, const PetscReal[], const PetscReal[], PetscBool, const PetscInt **, const PetscInt **);
PETSC_EXTERN PetscErrorCode SVPHNeighborsLocalOrder(SVPH, const PetscInt **);

PETSC_EXTERN PetscErrorCode SVPHTessBuild(SVPH);
PETSC_EXTERN PetscErrorCode SVPHTessGetPlex(SVPH, DM *);
PETSC_EXTERN PetscErrorCode SVPHTessPlex_2D(SVPH);
PETSC_EXTERN PetscErrorCode SVPHTessPlex_3D(SVPH);
PETSC_EXTERN PetscErrorCode SVPHTessBuild_1D(SVPH);
PETSC_EXTERN PetscErrorCode SVPHTessBuild_2D(SVPH);
PETSC_EXTERN PetscErrorCode SVPHTessBuild_3D(SVPH);
PETSC_EXTERN PetscErrorCode SVPHTessPlexFromStrata(SVPH, PetscInt, PetscInt, const PetscReal[], const SVPHTessStratum[]);
PETSC_EXTERN PetscErrorCode SVPHTessReserveOrientations(SVPHTess *, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHTessReserveVertices(SVPHTess *, PetscInt, PetscInt, PetscInt);
PETSC_EXTERN PetscBool      SVPHTessPeriodicKeep(const struct _p_SVPHParticles *, PetscInt, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHTessVoidGenerators(SVPH, const SVPHTessCellFaces *, PetscReal);
PETSC_EXTERN PetscErrorCode SVPHTessReserveCellFaces(SVPHTess *, PetscInt, PetscInt, PetscBool, PetscInt, PetscInt, PetscInt **, PetscInt **, PetscInt **, PetscInt **, PetscReal **);
PETSC_EXTERN PetscErrorCode SVPHTessGrow(void **, PetscInt *, PetscInt, size_t);
PETSC_EXTERN PetscErrorCode SVPHTessReserveGenerators(SVPHTess *, PetscInt, PetscInt, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHTessCellPolyhedra(SVPH, const PetscInt **, const PetscInt **, const PetscInt **);
PETSC_EXTERN PetscErrorCode SVPHTessPlexSetCoordinates(SVPHTess *, PetscInt, PetscInt, PetscInt, const PetscReal[], PetscBool);
PETSC_EXTERN PetscErrorCode SVPHTessReserveFaces(SVPHTess *, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHTessReserveCells(SVPHTess *, PetscInt, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHTessReserveScratch(SVPHTess *, PetscInt, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHTessDestroy(SVPHTess *);

PETSC_EXTERN PetscErrorCode SVPHInteractionsReserve(SVPHInteractions *, PetscInt, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHInteractionsDestroy(SVPHInteractions *);
PETSC_EXTERN PetscErrorCode SVPHAccelerationsFromInteractions(SVPH);
PETSC_EXTERN PetscErrorCode SVPHCompatibleEnergy(SVPH, PetscReal, const PetscReal[], PetscReal[]);

PETSC_EXTERN PetscErrorCode SVPHStateLoad(SVPH, Vec);
PETSC_EXTERN PetscErrorCode SVPHStateUpdate(SVPH, Vec);
PETSC_EXTERN PetscErrorCode SVPHStateFinish(SVPH, Vec);
PETSC_EXTERN PetscErrorCode SVPHEvaluateRates(SVPH, PetscReal, Vec, PetscReal, Vec);
PETSC_EXTERN PetscErrorCode SVPHComputeTimeStep(SVPH, PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHStateInvalidate(SVPH);
PETSC_EXTERN PetscErrorCode SVPHStateCurrent(SVPH, Vec, PetscBool *);
PETSC_EXTERN PetscErrorCode SVPHCheckTimeStep(SVPH, PetscReal, PetscReal);
PETSC_EXTERN PetscErrorCode SVPHStallCheck(SVPH, PetscBool, PetscReal, PetscReal, PetscInt);
PETSC_EXTERN PetscErrorCode SVPHDomainMessage(SVPH, char[], size_t, PetscInt *);
PETSC_EXTERN PetscErrorCode SVPHDtLengthDescribe(SVPH, char[], size_t);
PETSC_EXTERN PetscErrorCode SVPHTotals(SVPH, PetscReal *, PetscReal[], PetscReal *);
PETSC_EXTERN PetscErrorCode SVPHBoundaryTotals(SVPH, PetscReal *, PetscReal[]);
PETSC_EXTERN PetscErrorCode SVPHCheckState(SVPH, PetscBool *);
PETSC_EXTERN PetscErrorCode SVPHSwarmSync(SVPH);
PETSC_EXTERN PetscReal      SVPHProfileCrossing(PetscInt, const PetscReal[], const PetscReal[], const PetscReal[], PetscReal); /* problems/profile.c */
PETSC_EXTERN PetscErrorCode SVPHProblemGetFields(SVPH, PetscReal **, PetscReal **, PetscReal **, PetscReal **, PetscReal **, PetscInt **, PetscInt **);
PETSC_EXTERN PetscErrorCode SVPHProblemRestoreFields(SVPH, PetscReal **, PetscReal **, PetscReal **, PetscReal **, PetscReal **, PetscInt **, PetscInt **);

PETSC_EXTERN PetscErrorCode TSCreate_SVPH(TS);
PETSC_EXTERN PetscErrorCode SVPHReportBuild(SVPH);
PETSC_INTERN PetscErrorCode SVPHReportMark(SVPH); /* src/io/report.c: the start of a report's timing window */
PETSC_INTERN PetscErrorCode SVPHVoronoiVTUSeries(SVPH, PetscBool); /* src/io/vorview.c: the -svph_voronoi_vtu series */

/* The particle that takes the reaction of an interaction with generator b: b itself if local, the
   source of a periodic image, b itself (a reaction slot, >= nlocal, sent to the owner by
   SVPHGhostsReduce()) for a halo copy or a periodic image of another rank's particle, or -1 (a wall
   image, whose work and impulse are booked as boundary terms, or an open face). */
static inline PetscInt SVPHPartner(const struct _p_SVPHParticles *p, PetscInt b)
{
  PetscInt k;
  if (b < 0) return -1;
  if (b < p->nlocal) return b;
  k = b - p->nlocal;
  if (!p->periodic[k]) return -1;
  return p->remote[k] ? b : p->src[k];
}

/* Zero the reaction slots of the halo ghosts (bs entries per generator) of an array before its sums */
static inline void SVPHReactionsZero(const struct _p_SVPHParticles *p, PetscInt bs, PetscReal a[])
{
  for (PetscInt k = (p->nlocal + p->nimage) * bs; k < (p->nlocal + p->nghost) * bs; k++) a[k] = 0.0;
}

/* small dense helpers, dimension as data */
/* Morton key of x in the box [lo, hi]: 2^(62/dim) cells per axis, bits interleaved (keys < 2^62) */
static inline uint64_t SVPHMortonKey(PetscInt dim, const PetscReal x[], const PetscReal lo[], const PetscReal hi[])
{
  const PetscInt bits = 62 / dim;
  uint64_t       c[SVPH_MAX_DIM], key = 0;
  for (PetscInt d = 0; d < dim; d++) {
    const PetscReal L = hi[d] - lo[d];
    PetscReal       f = L > 0 ? (x[d] - lo[d]) / L : 0.0;
    f                 = PetscMin(PetscMax(f, 0.0), 1.0 - PETSC_MACHINE_EPSILON);
    c[d]              = (uint64_t)(f * (PetscReal)((uint64_t)1 << bits));
  }
  for (PetscInt b = bits - 1; b >= 0; b--)
    for (PetscInt d = 0; d < dim; d++) key = (key << 1) | ((c[d] >> b) & 1);
  return key;
}

/* y = H r for a dim x dim row-major H */
static inline void SVPHMatVec(PetscInt dim, const PetscReal H[], const PetscReal r[], PetscReal y[])
{
  for (PetscInt d = 0; d < dim; d++) {
    y[d] = 0.0;
    for (PetscInt e = 0; e < dim; e++) y[d] += H[d * dim + e] * r[e];
  }
}
static inline PetscReal SVPHDet(PetscInt dim, const PetscReal H[])
{
  if (dim == 1) return H[0];
  if (dim == 2) return H[0] * H[3] - H[1] * H[2];
  return H[0] * (H[4] * H[8] - H[5] * H[7]) - H[1] * (H[3] * H[8] - H[5] * H[6]) + H[2] * (H[3] * H[7] - H[4] * H[6]);
}
/* Kernel of particle j at x: W_j = det(H_j) W(|H_j r|), grad W_j = det(H_j) W'(q) H_j^T eta/q, r = x - x_j */
static inline PetscReal SVPHKernelAt(const struct _n_SVPHKernel *k, PetscInt dim, const PetscReal H[], const PetscReal r[], PetscReal grad[])
{
  PetscReal eta[SVPH_MAX_DIM], q, W, dW, det = SVPHDet(dim, H);
  SVPHMatVec(dim, H, r, eta);
  q = PetscSqrtReal(SVPHDot(dim, eta, eta));
  SVPHKernelEval(k, dim, q, &W, grad ? &dW : NULL);
  if (grad) {
    for (PetscInt d = 0; d < dim; d++) grad[d] = 0.0;
    if (q > 0.0 && dW != 0.0) {
      for (PetscInt d = 0; d < dim; d++)
        for (PetscInt e = 0; e < dim; e++) grad[d] += H[e * dim + d] * eta[e];
      for (PetscInt d = 0; d < dim; d++) grad[d] *= det * dW / q;
    }
  }
  return det * W;
}

/* inverse of a small symmetric dim x dim matrix; returns PETSC_FALSE when (relatively) singular */
static inline PetscBool SVPHSmallInverse(PetscInt dim, const PetscReal M[], PetscReal inv[])
{
  const PetscReal det = SVPHDet(dim, M);
  PetscReal       tr  = 0.0;
  for (PetscInt d = 0; d < dim; d++) tr += M[d * dim + d];
  if (!(PetscAbsReal(det) > 1e-12 * PetscPowRealInt(tr / dim, dim))) return PETSC_FALSE;
  if (dim == 1) inv[0] = 1.0 / M[0];
  else if (dim == 2) {
    inv[0] = M[3] / det;
    inv[1] = -M[1] / det;
    inv[2] = -M[2] / det;
    inv[3] = M[0] / det;
  } else {
    inv[0] = (M[4] * M[8] - M[5] * M[7]) / det;
    inv[1] = (M[2] * M[7] - M[1] * M[8]) / det;
    inv[2] = (M[1] * M[5] - M[2] * M[4]) / det;
    inv[3] = (M[5] * M[6] - M[3] * M[8]) / det;
    inv[4] = (M[0] * M[8] - M[2] * M[6]) / det;
    inv[5] = (M[2] * M[3] - M[0] * M[5]) / det;
    inv[6] = (M[3] * M[7] - M[4] * M[6]) / det;
    inv[7] = (M[1] * M[6] - M[0] * M[7]) / det;
    inv[8] = (M[0] * M[4] - M[1] * M[3]) / det;
  }
  return PETSC_TRUE;
}

#endif
