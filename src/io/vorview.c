/* vorview.c - the Voronoi dual as an XML VTK UnstructuredGrid (.vtu): VTK_POLYHEDRON cells in 3D,
   VTK_POLYGON cells in 2D, VTK_LINE cells in 1D, one cell per local particle with its fields as cell
   data, inline base64 binary; and the -svph_voronoi_vtu series (PREFIX_NNNNNN.vtu plus the ParaView
   collection PREFIX.pvd). On N ranks every rank writes its local cells as a piece of its own
   (STEM_pRRRR.vtu) and rank 0 the PUnstructuredGrid STEM.pvtu listing them. Our own writer because
   PETSc's VTK and HDF5/XDMF viewers mislabel polygons (toolchain.md 4). */
#include <svph/private/svphimpl.h>
#include <errno.h>
#include <stdint.h>
#include <string.h>


/* ------------------------------------------------------------------ base64 (RFC 4648) of little-endian data */
typedef struct {
  FILE         *fp; /* this rank's file: written with PetscFPrintf() on PETSC_COMM_SELF */
  PetscBool     swap; /* big-endian host: reverse the bytes of every element */
  unsigned char carry[3];
  int           ncarry;
  size_t        nout;
  char          out[4100];
} B64;

static const char b64_alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

static PetscErrorCode B64Flush(B64 *b)
{
  PetscFunctionBeginUser;
  b->out[b->nout] = 0;
  if (b->nout) PetscCall(PetscFPrintf(PETSC_COMM_SELF, b->fp, "%s", b->out));
  b->nout = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static void B64Quad(B64 *b, int n) /* encode the n (1..3) carried bytes as 4 characters */
{
  const unsigned char *c = b->carry;
  const unsigned int   w = ((unsigned int)c[0] << 16) | ((unsigned int)(n > 1 ? c[1] : 0) << 8) | (unsigned int)(n > 2 ? c[2] : 0);
  b->out[b->nout++]      = b64_alphabet[(w >> 18) & 63];
  b->out[b->nout++]      = b64_alphabet[(w >> 12) & 63];
  b->out[b->nout++]      = n > 1 ? b64_alphabet[(w >> 6) & 63] : '=';
  b->out[b->nout++]      = n > 2 ? b64_alphabet[w & 63] : '=';
}

static PetscErrorCode B64Bytes(B64 *b, const unsigned char *s, size_t n)
{
  PetscFunctionBeginUser;
  for (size_t i = 0; i < n; i++) {
    b->carry[b->ncarry++] = s[i];
    if (b->ncarry == 3) {
      B64Quad(b, 3);
      b->ncarry = 0;
      if (b->nout >= 4096) PetscCall(B64Flush(b));
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* n elements of elsize bytes each, written little-endian */
static PetscErrorCode B64Elements(B64 *b, const void *data, size_t n, size_t elsize)
{
  const unsigned char *s = (const unsigned char *)data;

  PetscFunctionBeginUser;
  if (!b->swap) PetscCall(B64Bytes(b, s, n * elsize));
  else {
    for (size_t i = 0; i < n; i++)
      for (size_t k = elsize; k-- > 0;) PetscCall(B64Bytes(b, &s[i * elsize + k], 1));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode B64End(B64 *b)
{
  PetscFunctionBeginUser;
  if (b->ncarry) B64Quad(b, b->ncarry);
  b->ncarry = 0;
  PetscCall(B64Flush(b));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* One DataArray in format="binary": base64 of [UInt64 byte count][n elements], one stream (VTK's
   uncompressed inline layout, header_type="UInt64" in the VTKFile element). */
static PetscErrorCode WriteDataArray(B64 *b, const char type[], const char name[], PetscInt ncomp, const void *data, size_t n, size_t elsize)
{
  const uint64_t nbytes = (uint64_t)(n * elsize);

  PetscFunctionBeginUser;
  if (ncomp > 1) PetscCall(PetscFPrintf(PETSC_COMM_SELF, b->fp, "        <DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%" PetscInt_FMT "\" format=\"binary\">\n          ", type, name, ncomp));
  else PetscCall(PetscFPrintf(PETSC_COMM_SELF, b->fp, "        <DataArray type=\"%s\" Name=\"%s\" format=\"binary\">\n          ", type, name));
  PetscCall(B64Elements(b, &nbytes, 1, sizeof(nbytes)));
  PetscCall(B64Elements(b, data, n, elsize));
  PetscCall(B64End(b));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, b->fp, "\n        </DataArray>\n"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ file names and outcomes on N ranks */
/* STEM of filename: filename without a trailing .vtu or .pvtu */
static PetscErrorCode VTUStem(const char filename[], char stem[], size_t len)
{
  PetscBool pvtu, vtu;
  size_t    n;

  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(stem, filename, len));
  PetscCall(PetscStrendswith(stem, ".pvtu", &pvtu));
  PetscCall(PetscStrendswith(stem, ".vtu", &vtu));
  PetscCall(PetscStrlen(stem, &n));
  if (pvtu) stem[n - 5] = 0;
  else if (vtu) stem[n - 4] = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The piece rank r writes for filename on size ranks: filename itself on one rank, STEM_pRRRR.vtu on N */
static PetscErrorCode VTUPieceName(const char filename[], PetscMPIInt size, PetscMPIInt r, char name[], size_t len)
{
  char stem[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  if (size == 1) PetscCall(PetscStrncpy(name, filename, len));
  else {
    PetscCall(VTUStem(filename, stem, sizeof(stem)));
    PetscCall(PetscSNPrintf(name, len, "%s_p%04d.vtu", stem, (int)r));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The file name without its directories (a name relative to a file in the same directory) */
static const char *VTUBaseName(const char name[])
{
  const char *s = strrchr(name, '/');
  return s ? s + 1 : name;
}

/* Collective: ierr is this rank's outcome of writing its file (PETSC_SUCCESS on a rank that writes none,
   filename the file of every rank, or with pieces the name given to VTUPieceName()). The lowest rank that
   failed names its file in one error raised on every rank, so that no rank goes on to wait for one that
   stopped; that rank has printed (or, from Python, kept) its own message first. */
static PetscErrorCode VTUCheckWritten(MPI_Comm comm, PetscErrorCode ierr, const char filename[], PetscBool pieces)
{
  PetscMPIInt size, rank;
  int         in[2], out[2];
  char        name[PETSC_MAX_PATH_LEN + 16], where[32] = "";

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  in[0] = ierr ? (int)rank : (int)size; /* MPI_MINLOC: the lowest failed rank, with its error code */
  in[1] = (int)ierr;
  PetscCallMPI(MPI_Allreduce(in, out, 1, MPI_2INT, MPI_MINLOC, comm));
  if (out[0] == (int)size) PetscFunctionReturn(PETSC_SUCCESS);
  if (pieces) PetscCall(VTUPieceName(filename, size, (PetscMPIInt)out[0], name, sizeof(name)));
  else PetscCall(PetscStrncpy(name, filename, sizeof(name)));
  if (size > 1) PetscCall(PetscSNPrintf(where, sizeof(where), " on rank %d", out[0]));
  PetscCheck(out[1] != PETSC_ERR_FILE_OPEN, comm, PETSC_ERR_FILE_OPEN, "Cannot open file %s for writing%s", name, where);
  SETERRQ(comm, out[1] == PETSC_ERR_FILE_WRITE ? PETSC_ERR_FILE_WRITE : PETSC_ERR_LIB, "Writing file %s failed%s (error code %d)", name, where, out[1]);
}

/* fopen() of a file this rank writes alone; a PETSc error on PETSC_COMM_SELF naming it if it cannot */
static PetscErrorCode VTUOpen(const char name[], FILE **fp)
{
  PetscFunctionBeginUser;
  errno = 0;
  *fp   = fopen(name, "w");
  PetscCheck(*fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot open file %s for writing: %s", name, errno ? strerror(errno) : "unknown error");
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode VTUClose(const char name[], FILE *fp)
{
  int err;

  PetscFunctionBeginUser;
  err = ferror(fp);
  err = fclose(fp) || err;
  PetscCheck(!err, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "Writing file %s failed", name);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The cell-data array of field k of SVPHFieldTable: whether it is written, its VTK type and components */
static PetscBool VTUCellArray(SVPHParticles p, PetscInt k, const char **type, PetscInt *ncomp)
{
  const SVPHFieldInfo *f = &SVPHFieldTable[k];

  if (!(f->output & SVPH_OUTPUT_CELLS) || !SVPHParticlesFieldArray(p, k)) return PETSC_FALSE;
  if (f->type == PETSC_INT) *type = "Int64", *ncomp = 1;
  else if (f->shape == SVPH_FIELD_SCALAR) *type = "Float64", *ncomp = 1;
  else if (f->shape == SVPH_FIELD_VECTOR) *type = "Float64", *ncomp = 3; /* zero-padded to 3 */
  else return PETSC_FALSE;
  return PETSC_TRUE;
}

/* ------------------------------------------------------------------ the writers */
/* This rank's piece: the UnstructuredGrid of its local cells, in a file of its own */
static PetscErrorCode VTUWritePiece(SVPH svph, const char name[], PetscReal time)
{
  SVPHParticles  p   = svph->p;
  SVPHTess      *t   = &svph->tess;
  const PetscInt dim = svph->dim;
  PetscInt       nc, np, nconn, nstream = 0, *order = NULL;
  const PetscInt *cfoff = NULL, *fvoff = NULL, *fvert = NULL;
  PetscReal     *rwork = NULL;
  int64_t       *iwork = NULL;
  unsigned char *types = NULL;
  B64            b;

  PetscFunctionBeginUser;
  nc = t->ncell;
  PetscCheck(t->vol && nc == p->nlocal, PETSC_COMM_SELF, PETSC_ERR_PLIB, "SVPHVoronoiViewVTU(): the tessellation has %" PetscInt_FMT " cells for %" PetscInt_FMT " local particles", nc, p->nlocal);
  PetscCheck(dim == 1 || t->cvoff, PETSC_COMM_SELF, PETSC_ERR_PLIB, "SVPHVoronoiViewVTU(): the %" PetscInt_FMT "D tessellation has no cell vertex lists", dim);
  if (dim == 3) { /* the face stream of the polyhedra: per cell its face count, per face its size and vertices */
    PetscCall(SVPHTessCellPolyhedra(svph, &cfoff, &fvoff, &fvert));
    nstream = nc + cfoff[nc] + fvoff[cfoff[nc]];
  }

  /* cell order: grouped by vertex count (in 3D the cell's distinct vertices), stable (a counting sort) */
  PetscCall(PetscMalloc1(nc, &order));
  if (dim == 1) {
    for (PetscInt c = 0; c < nc; c++) order[c] = c;
    np    = 2 * nc;
    nconn = 2 * nc;
  } else {
    PetscInt maxv = 0, *count;
    for (PetscInt c = 0; c < nc; c++) maxv = PetscMax(maxv, t->cvoff[c + 1] - t->cvoff[c]);
    PetscCall(PetscCalloc1(maxv + 2, &count));
    for (PetscInt c = 0; c < nc; c++) count[t->cvoff[c + 1] - t->cvoff[c] + 1]++;
    for (PetscInt k = 1; k <= maxv + 1; k++) count[k] += count[k - 1];
    for (PetscInt c = 0; c < nc; c++) order[count[t->cvoff[c + 1] - t->cvoff[c]]++] = c;
    PetscCall(PetscFree(count));
    np    = t->nvert;
    nconn = t->cvoff[nc];
  }
  PetscCall(PetscMalloc3(3 * PetscMax(np, nc), &rwork, PetscMax(PetscMax(nconn, nc), nstream), &iwork, nc, &types));

  PetscCall(VTUOpen(name, &b.fp));
  {
    const uint16_t one = 1;
    b.swap   = (PetscBool)(*(const unsigned char *)&one != 1);
    b.ncarry = 0;
    b.nout   = 0;
  }
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, b.fp, "<?xml version=\"1.0\"?>\n<!-- svph: Voronoi dual of %s (%s), step %" PetscInt_FMT ", t = %.17g -->\n", svph->problem->type, svph->method->type, svph->steps, (double)time));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, b.fp, "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n"));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, b.fp, "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">%.17g</DataArray>\n    </FieldData>\n", (double)time));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, b.fp, "    <Piece NumberOfPoints=\"%" PetscInt_FMT "\" NumberOfCells=\"%" PetscInt_FMT "\">\n      <Points>\n", np, nc));

  /* points */
  if (dim == 1) {
    for (PetscInt k = 0; k < nc; k++) {
      const PetscInt c = order[k];
      rwork[6 * k + 0] = t->cen[c] - 0.5 * t->vol[c];
      rwork[6 * k + 3] = t->cen[c] + 0.5 * t->vol[c];
      rwork[6 * k + 1] = rwork[6 * k + 2] = rwork[6 * k + 4] = rwork[6 * k + 5] = 0.0;
    }
  } else {
    for (PetscInt v = 0; v < np; v++)
      for (PetscInt d = 0; d < 3; d++) rwork[3 * v + d] = d < dim ? t->vx[dim * v + d] : 0.0;
  }
  PetscCall(WriteDataArray(&b, "Float64", "Points", 3, rwork, 3 * (size_t)np, sizeof(PetscReal)));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, b.fp, "      </Points>\n      <Cells>\n"));

  /* cells: connectivity (2D the vertex cycle, 3D the cell's vertices each once), offsets, types */
  if (dim == 1) {
    for (PetscInt k = 0; k < 2 * nc; k++) iwork[k] = (int64_t)k;
  } else {
    PetscInt m = 0;
    for (PetscInt k = 0; k < nc; k++) {
      const PetscInt c = order[k];
      for (PetscInt j = t->cvoff[c]; j < t->cvoff[c + 1]; j++) {
        PetscCheck(t->cvert[j] >= 0 && t->cvert[j] < np, PETSC_COMM_SELF, PETSC_ERR_PLIB, "SVPHVoronoiViewVTU(): cell %" PetscInt_FMT " has vertex %" PetscInt_FMT " outside [0, %" PetscInt_FMT ")", c, t->cvert[j], np);
        iwork[m++] = (int64_t)t->cvert[j];
      }
    }
  }
  PetscCall(WriteDataArray(&b, "Int64", "connectivity", 1, iwork, (size_t)nconn, sizeof(int64_t)));
  {
    int64_t off = 0;
    for (PetscInt k = 0; k < nc; k++) {
      off += dim == 1 ? 2 : t->cvoff[order[k] + 1] - t->cvoff[order[k]];
      iwork[k] = off;
      types[k] = dim == 1 ? 3 : (dim == 2 ? 7 : 42); /* VTK_LINE, VTK_POLYGON, VTK_POLYHEDRON */
    }
  }
  PetscCall(WriteDataArray(&b, "Int64", "offsets", 1, iwork, (size_t)nc, sizeof(int64_t)));
  PetscCall(WriteDataArray(&b, "UInt8", "types", 1, types, (size_t)nc, 1));
  if (dim == 3) { /* the polyhedra: faces (the face stream of every cell) and faceoffsets (where each cell's ends) */
    PetscInt m = 0;
    for (PetscInt k = 0; k < nc; k++) {
      const PetscInt c = order[k];
      iwork[m++]       = (int64_t)(cfoff[c + 1] - cfoff[c]);
      for (PetscInt f = cfoff[c]; f < cfoff[c + 1]; f++) {
        iwork[m++] = (int64_t)(fvoff[f + 1] - fvoff[f]);
        for (PetscInt j = fvoff[f]; j < fvoff[f + 1]; j++) iwork[m++] = (int64_t)fvert[j];
      }
    }
    PetscCall(WriteDataArray(&b, "Int64", "faces", 1, iwork, (size_t)nstream, sizeof(int64_t)));
    m = 0;
    for (PetscInt k = 0; k < nc; k++) {
      const PetscInt c = order[k];
      m += 1 + cfoff[c + 1] - cfoff[c] + fvoff[cfoff[c + 1]] - fvoff[cfoff[c]];
      iwork[k] = (int64_t)m;
    }
    PetscCall(WriteDataArray(&b, "Int64", "faceoffsets", 1, iwork, (size_t)nc, sizeof(int64_t)));
  }
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, b.fp, "      </Cells>\n      <CellData Scalars=\"rho\" Vectors=\"v\">\n"));

  /* cell data: the fields of SVPHFieldTable marked for the cells, by their table names; vol is the cell's */
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    const SVPHFieldInfo *f = &SVPHFieldTable[k];
    const void          *a = SVPHParticlesFieldArray(p, k);
    const char          *type;
    PetscInt             ncomp;
    PetscBool            isvol;
    if (!VTUCellArray(p, k, &type, &ncomp)) continue;
    PetscCall(PetscStrcmp(f->name, "vol", &isvol));
    if (f->type == PETSC_INT) {
      for (PetscInt c = 0; c < nc; c++) iwork[c] = (int64_t)((const PetscInt *)a)[order[c]];
      PetscCall(WriteDataArray(&b, type, f->name, ncomp, iwork, (size_t)nc, sizeof(int64_t)));
    } else if (ncomp == 1) {
      const PetscReal *r = isvol ? t->vol : (const PetscReal *)a;
      for (PetscInt c = 0; c < nc; c++) rwork[c] = r[order[c]];
      PetscCall(WriteDataArray(&b, type, f->name, ncomp, rwork, (size_t)nc, sizeof(PetscReal)));
    } else {
      const PetscReal *r = (const PetscReal *)a;
      for (PetscInt c = 0; c < nc; c++)
        for (PetscInt d = 0; d < 3; d++) rwork[3 * c + d] = d < dim ? r[order[c] * dim + d] : 0.0;
      PetscCall(WriteDataArray(&b, type, f->name, ncomp, rwork, 3 * (size_t)nc, sizeof(PetscReal)));
    }
  }
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, b.fp, "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n"));
  PetscCall(VTUClose(name, b.fp));
  PetscCall(PetscFree3(rwork, iwork, types));
  PetscCall(PetscFree(order));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Rank 0 on N ranks: the PUnstructuredGrid STEM.pvtu declaring the pieces' arrays and listing the pieces
   STEM_pRRRR.vtu (names relative to it) */
static PetscErrorCode VTUWriteParallel(SVPH svph, const char filename[], PetscMPIInt size, PetscReal time)
{
  char  stem[PETSC_MAX_PATH_LEN], name[PETSC_MAX_PATH_LEN + 16];
  FILE *fp;

  PetscFunctionBeginUser;
  PetscCall(VTUStem(filename, stem, sizeof(stem)));
  PetscCall(PetscSNPrintf(name, sizeof(name), "%s.pvtu", stem));
  PetscCall(VTUOpen(name, &fp));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "<?xml version=\"1.0\"?>\n<!-- svph: Voronoi dual of %s (%s), step %" PetscInt_FMT ", t = %.17g, %d pieces -->\n", svph->problem->type, svph->method->type, svph->steps, (double)time, (int)size));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PUnstructuredGrid GhostLevel=\"0\">\n"));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "    <PPoints>\n      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n    </PPoints>\n"));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "    <PCellData Scalars=\"rho\" Vectors=\"v\">\n"));
  for (PetscInt k = 0; k < SVPHNumFields; k++) {
    const char *type;
    PetscInt    ncomp;
    if (!VTUCellArray(svph->p, k, &type, &ncomp)) continue;
    if (ncomp > 1) PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "      <PDataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%" PetscInt_FMT "\"/>\n", type, SVPHFieldTable[k].name, ncomp));
    else PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "      <PDataArray type=\"%s\" Name=\"%s\"/>\n", type, SVPHFieldTable[k].name));
  }
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "    </PCellData>\n"));
  for (PetscMPIInt r = 0; r < size; r++) {
    char piece[PETSC_MAX_PATH_LEN + 16];
    PetscCall(VTUPieceName(filename, size, r, piece, sizeof(piece)));
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "    <Piece Source=\"%s\"/>\n", VTUBaseName(piece)));
  }
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  </PUnstructuredGrid>\n</VTKFile>\n"));
  PetscCall(VTUClose(name, fp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHVoronoiViewVTU - writes the current Voronoi dual of the local particles as an XML VTK
   UnstructuredGrid file (.vtu) that ParaView, VisIt and meshio read; on N ranks one piece per rank
   and a parallel file (.pvtu) listing them

   Collective

   Input Parameters:
+  svph - the solver, set up (`SVPHSetUp()`)
-  filename - the file to write (the extension .vtu is not added)

   Options Database Keys:
+  -svph_voronoi_vtu PREFIX - write PREFIX_NNNNNN.vtu (NNNNNN the step; on N ranks PREFIX_NNNNNN.pvtu and its pieces) at
                              the start of `SVPHSolve()`, every -svph_voronoi_vtu_interval steps and at the end, listed
                              with their times in PREFIX.pvd
-  -svph_voronoi_vtu_interval <0> - steps between files (0: only the first and the final state)

   Notes:
   One cell per local particle: in 3D the cell as a VTK_POLYHEDRON (type 42): its vertices, each once, as the
   connectivity, and in the arrays "faces" and "faceoffsets" of the Cells element its face stream (the
   number of faces, then per face its vertex count and vertex numbers, counter-clockwise seen from outside
   the cell: SVPHGetCellPolyhedra()) and where each cell's stream ends; in 2D the cell's counter-clockwise
   vertex cycle as a VTK_POLYGON (type 7, points with z = 0), in 1D the interval centroid -/+ volume/2 as a
   VTK_LINE (type 3, y = z = 0). The cells are grouped by vertex count (stable within a group), so that
   meshio reads them as few "polygon" ("polyhedronN") blocks, in the order of their cell data;
   the cell data "id" maps a cell back to its particle. Cell data, named as the particle fields
   (SVPHFieldTable): "id" and "mat" (Int64), "x" and "v" (3 components, zero-padded), "rho", "P", "eps",
   "m", "h" and "vol" (the cell's volume, area or length); the field data "TimeValue" holds the time.

   Format: VTKFile version 1.0, byte_order LittleEndian, header_type UInt64; every array inline in
   format="binary" (base64 of a UInt64 byte count followed by the raw little-endian array, one stream), so
   the file holds the doubles exactly. Points and real fields are Float64, connectivity, offsets, faces and
   faceoffsets Int64, types UInt8.

   On one rank the file is filename. On N > 1 ranks, with STEM the filename without a trailing .vtu (or
   .pvtu), rank r writes its local cells (no halo cells) as the piece STEM_pRRRR.vtu (r in 4 digits at least,
   the same arrays as the one-rank file), and rank 0 writes the PUnstructuredGrid STEM.pvtu, which declares
   those arrays (PPoints, PCellData) and lists the N pieces by names relative to it; open the .pvtu in
   ParaView. The union of the pieces holds every particle once. Each rank opens its own file; if any rank
   cannot open or write its file, every rank returns one error naming the file of the lowest such rank.

   A method that does not tessellate at every state update (SPH with the kernel-sum density) gets a
   tessellation of the current particles here; the particle volumes used by the method are left unchanged.

   Level: beginner

.seealso: `SVPHSolve()`, `SVPHParticlesView()`, `SVPHGetCellGeometry()`
@*/
PetscErrorCode SVPHVoronoiViewVTU(SVPH svph, const char filename[])
{
  MPI_Comm       comm;
  PetscMPIInt    size, rank;
  SVPHParticles  p;
  PetscReal      time = 0.0;
  PetscErrorCode ierr;
  char           name[PETSC_MAX_PATH_LEN + 16];

  PetscFunctionBeginUser;
  PetscValidHeaderSpecific(svph, SVPH_CLASSID, 1);
  PetscValidCharPointer(filename, 2);
  comm = PetscObjectComm((PetscObject)svph);
  PetscCheck(svph->setupcalled && svph->p, comm, PETSC_ERR_ARG_WRONGSTATE, "Call SVPHSetUp() before SVPHVoronoiViewVTU()");
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(PetscLogEventBegin(SVPH_Output, 0, 0, 0, 0));
  p = svph->p;
  PetscCall(SVPHParticlesOpen(p));
  if (!svph->method->needs_tess) { /* tessellate for the picture only: keep the method's volumes */
    PetscReal *keep;
    PetscCall(PetscMalloc1(p->nlocal, &keep));
    PetscCall(PetscArraycpy(keep, p->vol, p->nlocal));
    PetscCall(SVPHTessBuild(svph));
    PetscCall(PetscArraycpy(p->vol, keep, p->nlocal));
    PetscCall(PetscFree(keep));
  }
  if (svph->ts) PetscCall(TSGetTime(svph->ts, &time));

  /* every rank its piece, then (N ranks) rank 0 the .pvtu; a failure on any rank is an error on all */
  PetscCall(VTUPieceName(filename, size, rank, name, sizeof(name)));
  ierr = VTUWritePiece(svph, name, time);
  PetscCall(VTUCheckWritten(comm, ierr, filename, PETSC_TRUE));
  if (size > 1) {
    ierr = rank == 0 ? VTUWriteParallel(svph, filename, size, time) : PETSC_SUCCESS;
    PetscCall(VTUStem(filename, name, sizeof(name)));
    PetscCall(PetscStrlcat(name, ".pvtu", sizeof(name)));
    PetscCall(VTUCheckWritten(comm, ierr, name, PETSC_FALSE));
  }
  PetscCall(PetscLogEventEnd(SVPH_Output, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Rank 0: the ParaView collection PREFIX.pvd of every file written so far (rewritten whole, valid if the run
   stops); the datasets are the .vtu files on one rank, the .pvtu files on N */
static PetscErrorCode VTUWritePVD(SVPH svph, PetscMPIInt size)
{
  const char *base = VTUBaseName(svph->vtu_prefix); /* file names relative to the .pvd */
  char        name[PETSC_MAX_PATH_LEN + 8];
  FILE       *fp;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(name, sizeof(name), "%s.pvd", svph->vtu_prefix));
  PetscCall(VTUOpen(name, &fp));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n"));
  for (PetscInt k = 0; k < svph->vtu_nwritten; k++) PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"%s_%06" PetscInt_FMT ".%s\"/>\n", (double)svph->vtu_time[k], base, svph->vtu_step[k], size > 1 ? "pvtu" : "vtu"));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  </Collection>\n</VTKFile>\n"));
  PetscCall(VTUClose(name, fp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHVoronoiVTUSeries - the -svph_voronoi_vtu hook: writes PREFIX_NNNNNN.vtu (on N ranks PREFIX_NNNNNN.pvtu
   and its pieces PREFIX_NNNNNN_pRRRR.vtu) for the current step and rewrites PREFIX.pvd, if a prefix is set
   and (final, or the step is a multiple of the interval)

   Collective

   Input Parameters:
+  svph - the solver
-  force - write whatever the interval (the first and the final state)

   Notes:
   A step already written is not written again (the final state of a run whose last step is a multiple of
   the interval).

   Level: developer

.seealso: `SVPHVoronoiViewVTU()`
@*/
PetscErrorCode SVPHVoronoiVTUSeries(SVPH svph, PetscBool force)
{
  const PetscInt n    = svph->vtu_nwritten;
  MPI_Comm       comm = PetscObjectComm((PetscObject)svph);
  PetscMPIInt    size, rank;
  char           name[PETSC_MAX_PATH_LEN + 32];
  PetscReal      time = 0.0;
  PetscErrorCode ierr;

  PetscFunctionBeginUser;
  if (!svph->vtu_prefix[0]) PetscFunctionReturn(PETSC_SUCCESS);
  if (!force && (svph->vtu_interval <= 0 || svph->steps % svph->vtu_interval)) PetscFunctionReturn(PETSC_SUCCESS);
  if (n > 0 && svph->vtu_step[n - 1] == svph->steps) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(TSGetTime(svph->ts, &time));
  PetscCall(PetscSNPrintf(name, sizeof(name), "%s_%06" PetscInt_FMT ".vtu", svph->vtu_prefix, svph->steps));
  PetscCall(SVPHVoronoiViewVTU(svph, name));
  if (n == svph->vtu_alloc) {
    const PetscInt na = PetscMax(16, 2 * n);
    PetscReal     *tt;
    PetscInt      *ss;
    PetscCall(PetscMalloc2(na, &tt, na, &ss));
    if (n) {
      PetscCall(PetscArraycpy(tt, svph->vtu_time, n));
      PetscCall(PetscArraycpy(ss, svph->vtu_step, n));
    }
    PetscCall(PetscFree2(svph->vtu_time, svph->vtu_step));
    svph->vtu_time  = tt;
    svph->vtu_step  = ss;
    svph->vtu_alloc = na;
  }
  svph->vtu_time[n]  = time;
  svph->vtu_step[n]  = svph->steps;
  svph->vtu_nwritten = n + 1;
  ierr               = rank == 0 ? VTUWritePVD(svph, size) : PETSC_SUCCESS;
  PetscCall(PetscSNPrintf(name, sizeof(name), "%s.pvd", svph->vtu_prefix));
  PetscCall(VTUCheckWritten(comm, ierr, name, PETSC_FALSE));
  PetscFunctionReturn(PETSC_SUCCESS);
}
