"""The C side of the Python layer: PETSc's initialisation, ``libsvph.so`` and a declared prototype
for every C function the package calls, the ctypes types of PETSc's scalars, the error translation
(:class:`Error`, :func:`_call`) and petsc4py's C API (wrapping C handles as petsc4py objects).

Importing it

* initialises PETSc with ``sys.argv`` (``petsc4py.init``), unless :mod:`petsc4py.PETSc` has already
  been imported, in which case the existing initialisation is used;
* switches PETSc's default logging on (``PETSc.Log.begin()``), so the timings of the run report are
  filled in;
* loads ``libsvph.so`` from ``$SVPH_BUILD_DIR``, or else from ``<repo>/build``, with
  ``RTLD_GLOBAL``, and declares :data:`PROTOTYPES` on it.

Every function called through :data:`lib` must be in :data:`PROTOTYPES` (argument types; every one
returns a ``PetscErrorCode``): :func:`_call` refuses a name that is not.
"""

import ctypes
import os
import sys

import numpy as np
import petsc4py

if "petsc4py.PETSc" not in sys.modules:
    petsc4py.init(sys.argv)
from petsc4py import PETSc  # noqa: E402

PETSc.Log.begin()

# --------------------------------------------------------------------------- the shared library
def _library_path():
    """The path of ``libsvph.so``: ``$SVPH_BUILD_DIR`` or ``<repo>/build``."""
    build = os.environ.get("SVPH_BUILD_DIR")
    if not build:
        repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        build = os.path.join(repo, "build")
    return os.path.join(build, "libsvph.so")


_libpath = _library_path()
try:
    # PyDLL, not CDLL: the GIL stays held during the C calls. PETSc calls back into Python from
    # C -- petsc4py replaces PetscVFPrintf (viewer output goes to sys.stdout) and installs a Python
    # error handler -- and those callbacks crash (segfault in PyList_New) if the GIL was released.
    lib = ctypes.PyDLL(_libpath, mode=ctypes.RTLD_GLOBAL)
    """The :class:`ctypes.PyDLL` of ``libsvph.so`` (its PETSc dependency is reachable through it)."""
except OSError as e:  # pragma: no cover - depends on the build
    raise ImportError(f"svph: cannot load {_libpath} ({e}); run `make build` or set SVPH_BUILD_DIR") from e


def _ctype_of(dtype):
    return {np.dtype(np.int32): ctypes.c_int32, np.dtype(np.int64): ctypes.c_int64,
            np.dtype(np.float64): ctypes.c_double, np.dtype(np.float32): ctypes.c_float}[np.dtype(dtype)]


PetscInt = _ctype_of(PETSc.IntType)
"""ctypes type of ``PetscInt`` (32-bit in the usual build)."""
PetscReal = _ctype_of(PETSc.RealType)
"""ctypes type of ``PetscReal`` (double)."""
PetscBool = ctypes.c_int
"""ctypes type of ``PetscBool`` (an int-sized enum)."""
_IntDtype = np.dtype(PETSc.IntType)
_RealDtype = np.dtype(PETSc.RealType)
_vp = ctypes.c_void_p
_pInt = ctypes.POINTER(PetscInt)
_pReal = ctypes.POINTER(PetscReal)
_ppInt = ctypes.POINTER(_pInt)
_ppReal = ctypes.POINTER(_pReal)


def _mpi_comm_ctype():
    """ctypes type of ``MPI_Comm``: a pointer with Open MPI, an int with MPICH."""
    try:
        from mpi4py import MPI
        return ctypes.c_int if MPI._sizeof(MPI.Comm) == ctypes.sizeof(ctypes.c_int) else ctypes.c_void_p
    except Exception:  # pragma: no cover - mpi4py missing: assume Open MPI (the toolchain's MPI)
        return ctypes.c_void_p


MPI_Comm = _mpi_comm_ctype()


class _Voronoi2DCells(ctypes.Structure):
    """``SVPHVoronoi2DCells`` (src/include/svph/private/svphimpl.h): the cells of the bare tessellator."""
    _fields_ = [("ncell", PetscInt), ("nvert", PetscInt), ("nedge", PetscInt),
                ("cstart", _pInt), ("cslot", _pInt), ("cedge", _pInt), ("ev", _pInt), ("ea", _pInt), ("eb", _pInt),
                ("vx", _pReal), ("nmerged", PetscInt)]


class _Voronoi3DCells(ctypes.Structure):
    """``SVPHVoronoi3DCells`` (src/include/svph/private/svphimpl.h): the polyhedra of the bare 3D tessellator."""
    _fields_ = [("ncell", PetscInt), ("nvert", PetscInt), ("nface", PetscInt), ("nedge", PetscInt),
                ("cstart", _pInt), ("cslot", _pInt), ("cface", _pInt), ("fstart", _pInt), ("fvert", _pInt),
                ("fedge", _pInt), ("fa", _pInt), ("fb", _pInt), ("ev", _pInt),
                ("fA", _pReal), ("fx", _pReal), ("vx", _pReal), ("vol", _pReal), ("cen", _pReal),
                ("nmerged", PetscInt), ("tol", PetscReal)]


PROTOTYPES = {
    "SVPHInitializePackage": [],
    "SVPHCreate": [MPI_Comm, ctypes.POINTER(_vp)],
    "SVPHSetFromOptions": [_vp],
    "SVPHSetUp": [_vp],
    "SVPHSetInitialParticles": [_vp, PetscInt, _pReal, _pReal, _pReal, _pReal, _pReal, _pInt],
    "SVPHSolve": [_vp],
    "SVPHSolveTo": [_vp, PetscReal, PetscInt],
    "SVPHGetDivergence": [_vp, ctypes.POINTER(PetscBool), ctypes.POINTER(PetscReal), ctypes.POINTER(PetscInt), ctypes.POINTER(PetscInt)],
    "SVPHView": [_vp, _vp],
    "SVPHDestroy": [ctypes.POINTER(_vp)],
    "SVPHGetTS": [_vp, ctypes.POINTER(_vp)],
    "SVPHGetSwarm": [_vp, ctypes.POINTER(_vp)],
    "SVPHGetTessellation": [_vp, ctypes.POINTER(_vp)],
    "SVPHGetDimension": [_vp, _pInt],
    "SVPHReportView": [_vp, _vp],
    "SVPHReportGetJSON": [_vp, ctypes.POINTER(ctypes.c_char_p)],
    "SVPHRegisteredNames": [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_size_t],
    "SVPHKernelCreate": [ctypes.c_char_p, ctypes.POINTER(_vp)],
    "SVPHKernelDestroy": [ctypes.POINTER(_vp)],
    "SVPHKernelGetExtent": [_vp, _pReal],
    "SVPHKernelEvaluate": [_vp, PetscInt, PetscReal, _pReal, _pReal],
    "SVPHGetLocalSize": [_vp, _pInt],
    "SVPHGetCellGeometry": [_vp, _ppReal, _ppReal],
    "SVPHGetFaces": [_vp, _pInt, _ppInt, _ppInt, _ppReal, _ppReal],
    "SVPHInterpolateAtParticles": [_vp, PetscBool, _pReal, _pReal, _pReal],
    "SVPHGetParticleField": [_vp, ctypes.c_char_p, _pInt, _ppReal],
    "SVPHGetParticleIntField": [_vp, ctypes.c_char_p, _ppInt],
    "SVPHGetNumFields": [_pInt],
    "SVPHGetFieldInfo": [PetscInt, ctypes.POINTER(ctypes.c_char_p), _pInt, ctypes.POINTER(PetscBool)],
    "SVPHGetFaceTags": [_vp, _ppInt],
    "SVPHGetGeometry": [_vp, ctypes.POINTER(_vp), ctypes.POINTER(_vp)],
    "SVPHGetCellPolygons": [_vp, _pInt, _ppReal, _ppInt, _ppInt],
    "SVPHGetCellPolyhedra": [_vp, _pInt, _ppReal, _ppInt, _ppInt, _ppInt],
    "SVPHGetTessellationStats": [_vp, _pInt, _pInt, _pInt, _pReal],
    "SVPHVoronoi2DCreate": [ctypes.POINTER(_vp)],
    "SVPHVoronoi2DDestroy": [ctypes.POINTER(_vp)],
    "SVPHVoronoi2DCompute": [_vp, PetscInt, PetscInt, _pReal, _pInt, _vp, PetscReal, ctypes.POINTER(_Voronoi2DCells)],
    "SVPHVoronoi3DCreate": [ctypes.POINTER(_vp)],
    "SVPHVoronoi3DDestroy": [ctypes.POINTER(_vp)],
    "SVPHVoronoi3DCompute": [_vp, PetscInt, PetscInt, _pReal, _pInt, PetscInt, _pReal, PetscReal,
                             ctypes.POINTER(_Voronoi3DCells)],
    "SVPHVoronoi3DSetAppendable": [_vp, PetscBool],
    "SVPHVoronoi3DComputeAppend": [_vp, PetscInt, PetscInt, PetscInt, _pReal, _pInt, PetscInt, _pReal, PetscReal,
                                   ctypes.POINTER(_Voronoi3DCells)],
    "SVPHRiemannExactEvaluate": [PetscReal] * 7 + [PetscInt, _pReal, _pReal, _pReal, _pReal, _pReal],
    "SVPHSedovExactEvaluate": [PetscInt, PetscReal, PetscReal, PetscReal, PetscReal, PetscInt] + [_pReal] * 6,
    "SVPHVoronoiViewVTU": [_vp, ctypes.c_char_p],
    "SVPHCheckpointWrite": [_vp, ctypes.c_char_p],
    "SVPHGetDomain": [_vp, ctypes.POINTER(_vp)],
    "SVPHDomainCreate": [PetscInt, ctypes.POINTER(_vp)],
    "SVPHDomainDestroy": [ctypes.POINTER(_vp)],
    "SVPHDomainGetDimension": [_vp, _pInt],
    "SVPHDomainSetBox": [_vp, _pReal, _pReal],
    "SVPHDomainGetBox": [_vp, _ppReal, _ppReal],
    "SVPHDomainSetBoundary": [_vp, PetscInt, PetscInt, ctypes.c_int],
    "SVPHDomainGetBoundary": [_vp, PetscInt, PetscInt, ctypes.POINTER(ctypes.c_int)],
    "SVPHDomainSetTessellationBox": [_vp, _pReal, _pReal],
    "SVPHDomainGetTessellationBox": [_vp, _ppReal, _ppReal],
    "SVPHDomainSetPolygon": [_vp, PetscInt, _pReal],
    "SVPHDomainGetPolygon": [_vp, _pInt, _ppReal],
    "SVPHDomainGetClipPolygon": [_vp, _pInt, _ppReal],
    "SVPHDomainSetPolyhedron": [_vp, PetscInt, _pReal],
    "SVPHDomainGetPolyhedron": [_vp, _pInt, _ppReal, _pInt],
    "SVPHDomainGetPolyhedronFace": [_vp, PetscInt, _pInt, _ppReal],
    "SVPHDomainGetClipPlanes": [_vp, _pInt, _ppReal],
    "SVPHDomainGetVolume": [_vp, _pReal],
    "SVPHDomainGetHalfSpace": [_vp, PetscInt, _pReal, _pReal],
    "SVPHDomainGetTolerance": [_vp, _pReal],
    "SVPHDomainLocate": [_vp, ctypes.c_int, _pReal, PetscReal, ctypes.POINTER(PetscBool), _pInt, _pReal],
    # PETSc itself (resolved through libsvph's dependencies)
    "PetscErrorMessage": [ctypes.c_int, ctypes.POINTER(ctypes.c_char_p), ctypes.POINTER(ctypes.c_char_p)],
    "PetscObjectSetOptionsPrefix": [_vp, ctypes.c_char_p],
    "TSSetOptionsPrefix": [_vp, ctypes.c_char_p],
    "TSGetTime": [_vp, ctypes.POINTER(PetscReal)],
    "TSGetMaxTime": [_vp, ctypes.POINTER(PetscReal)],
    "TSGetStepNumber": [_vp, ctypes.POINTER(PetscInt)],
    "TSSetFromOptions": [_vp],
    "DMPlexCheckSymmetry": [_vp],
    "DMPlexCheckSkeleton": [_vp, PetscInt],
    "PetscObjectGetId": [_vp, ctypes.POINTER(ctypes.c_int64)],  # PetscObjectId is a PetscInt64
}
"""The C functions the package calls, by name: their argument types (each returns a ``PetscErrorCode``)."""
_missing = []
for _name, _argtypes in PROTOTYPES.items():
    try:
        _f = getattr(lib, _name)
    except AttributeError:
        _missing.append(_name)
        continue
    _f.argtypes = _argtypes
    _f.restype = ctypes.c_int


# --------------------------------------------------------------------------- errors
class Error(RuntimeError):
    """A PETSc error code returned by an svph (or PETSc) C function.

    :arg code: the ``PetscErrorCode``.
    :arg message: the message of the failed check (``SETERRQ``/``PetscCheck``) if PETSc has one,
        otherwise a generic text including the code.
    :kwarg function: the name of the C function that returned the code.

    The attributes :attr:`code`, :attr:`message` and :attr:`function` hold the arguments;
    :attr:`text` is PETSc's generic description of the code (e.g. "Argument out of range").

    On N ranks, an error of a collective method is raised on every rank of the solver's
    communicator: :attr:`ranks` lists the ranks that failed and :attr:`rank` is the rank whose
    error this is (a rank that did not fail raises the lowest failing rank's). Both are ``None``
    for an error of one rank only (a one-rank solver, a local method).
    """

    def __init__(self, code, message, function=None, text=None, rank=None, ranks=None):
        self.code = int(code)
        self.message = message
        self.function = function
        self.text = text
        self.rank = rank
        self.ranks = ranks
        super().__init__(self.code, message)

    def __str__(self):
        where = f"rank {self.rank}: " if self.rank is not None else ""
        where += f"{self.function}: " if self.function else ""
        what = f" [PETSc error {self.code}: {self.text}]" if self.text else f" [PETSc error {self.code}]"
        return f"{where}{self.message}{what}"


class DivergedError(Error):
    """A run that stopped (:meth:`svph.Solver.solve`): the stall guard, a time step that collapsed
    or was rejected ``-ts_svph_max_rejections`` times, a TS failure, a non-finite state.

    Besides the attributes of :class:`Error`: :attr:`t` (the time reached), :attr:`step` (the steps
    taken) and :attr:`particle` (the id of the particle the message names: the one limiting the time
    step, or whose state was rejected; ``None`` if it names none). The report up to that point is
    built (:meth:`svph.Solver.report`).
    """

    def __init__(self, code, message, t, step, particle, function=None, text=None, rank=None, ranks=None):
        super().__init__(code, message, function=function, text=text, rank=rank, ranks=ranks)
        self.t = float(t)
        self.step = int(step)
        self.particle = None if particle is None or particle < 0 else int(particle)

    def __str__(self):
        where = f" (stopped at t = {self.t:g}, step {self.step}" + (f", particle {self.particle})" if self.particle is not None else ")")
        return super().__str__() + where


def _error_text(code):
    """PETSc's generic text for ``code`` and the message of the last error raised (or ``None``)."""
    text, spec = ctypes.c_char_p(), ctypes.c_char_p()
    try:
        if lib.PetscErrorMessage(int(code), ctypes.byref(text), ctypes.byref(spec)) != 0:
            return None, None
    except Exception:  # pragma: no cover
        return None, None
    t = text.value.decode(errors="replace") if text.value else None
    s = spec.value.decode(errors="replace").strip() if spec.value else None
    return t, s


def _call(name, *args):
    """Call the C function ``name`` of :data:`lib`; raise :class:`Error` on a nonzero code."""
    if name not in PROTOTYPES:
        raise Error(-1, f"{name} has no prototype in svph.capi.PROTOTYPES: declare its argument types there", function=name)
    try:
        f = getattr(lib, name)
    except AttributeError:
        raise Error(-1, f"{name} is not in {_libpath} (rebuild with `make build`?)", function=name) from None
    code = f(*args)
    if code != 0:
        text, spec = _error_text(code)
        raise Error(code, spec or f"PETSc error code {code}", function=name, text=text)


# --------------------------------------------------------------------------- petsc4py C API
def _capi(name, restype, *argtypes):
    """A function of petsc4py's C API (``PETSc.__pyx_capi__[name]``) as a ctypes callable."""
    cap = PETSc.__pyx_capi__[name]
    getname = ctypes.pythonapi.PyCapsule_GetName
    getname.restype, getname.argtypes = ctypes.c_char_p, [ctypes.py_object]
    getptr = ctypes.pythonapi.PyCapsule_GetPointer
    getptr.restype, getptr.argtypes = ctypes.c_void_p, [ctypes.py_object, ctypes.c_char_p]
    return ctypes.PYFUNCTYPE(restype, *argtypes)(getptr(cap, getname(cap)))


# The *_New wrappers take a new PETSc reference (PetscObjectReference) on the handle; the Python
# object releases it when it is garbage collected (or .destroy()ed).
_PyPetscTS_New = _capi("PyPetscTS_New", ctypes.py_object, ctypes.c_void_p)
_PyPetscDM_New = _capi("PyPetscDM_New", ctypes.py_object, ctypes.c_void_p)
_PyPetscVec_New = _capi("PyPetscVec_New", ctypes.py_object, ctypes.c_void_p)
_PyPetscComm_Get = _capi("PyPetscComm_Get", MPI_Comm, ctypes.py_object)


def _flush_c_stdout():
    """Flush C's stdout (PETSc viewers print with fprintf) so output order matches Python's."""
    try:
        ctypes.CDLL(None).fflush(None)
    except Exception:  # pragma: no cover
        pass


def _copy(ptr, count, dtype):
    """A numpy copy of ``count`` values at a C pointer (an empty array for ``count`` 0)."""
    if count == 0:
        return np.empty(0, dtype=dtype)
    if not ptr:
        raise Error(-1, "svph returned a NULL array")
    return np.ctypeslib.as_array(ptr, shape=(count,)).astype(dtype, copy=True)


class _Handle:
    """A C object owned by Python: ``destroy()`` frees it; context manager and finaliser call it."""

    def destroy(self):
        raise NotImplementedError

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.destroy()

    def __del__(self):
        try:
            self.destroy()
        except Exception:
            pass
