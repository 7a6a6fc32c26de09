"""Tests of the Python layer (python/svph/: capi, options, comm, kernels, solver, domain, tessellation):
options handling, errors, the Solver life cycle and accessors, the petsc4py objects, the prototypes
of the C functions called, per-run report timings, and a short Noh run checked against its diagnostics."""
import os
import pathlib
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import svph
from svph import PETSc

ROOT = pathlib.Path(__file__).resolve().parents[2]
NOH = {"svph_problem_type": "noh", "svph_problem_n": 100, "svph_nperh": 1.25, "svph_xsvph": 1,
       "svph_visc_eps2": 1e-2, "svph_visc_cq": 1.0}
SMALL_SOD = {"svph_problem_type": "riemann", "svph_problem_n": 40}


def _python(code, *args):
    """Run ``code`` in a fresh /usr/bin/python3 with the svph path, return the CompletedProcess."""
    env = dict(os.environ, PYTHONPATH=str(ROOT / "python"), OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code), *args], capture_output=True,
                          text=True, env=env, timeout=300)


# ------------------------------------------------------------------ options
def test_flatten_options():
    flat = svph.flatten_options({"svph": {"visc": {"cq": 1.5, "type": "mg"}, "xsvph": True},
                                 "-ts_max_time": 0.1, "svph_problem_n": 10, "svph_flag": None,
                                 "svph_off": False, "svph_list": [1, 2]})
    assert flat == {"svph_visc_cq": "1.5", "svph_visc_type": "mg", "svph_xsvph": "1",
                    "ts_max_time": "0.1", "svph_problem_n": "10", "svph_flag": None,
                    "svph_off": "0", "svph_list": "1,2"}


def test_parse_options_file(tmp_path):
    f = tmp_path / "a.opts"
    f.write_text("# comment\n-svph_problem_type riemann   # trailing\n-svph_xsvph\n"
                 "-svph_riemann_v_l -0.5 -svph_cfl 0.25\n\n-svph_cfl 0.3\n-options_file b.opts\n")
    (tmp_path / "b.opts").write_text("-svph_problem_n 12\n")
    assert svph.parse_options_file(str(f)) == {"svph_problem_type": "riemann", "svph_xsvph": None,
                                               "svph_riemann_v_l": "-0.5", "svph_cfl": "0.3",
                                               "svph_problem_n": "12"}


def test_parse_repository_options_files():
    for path in sorted((ROOT / "options").glob("*.opts")):
        opts = svph.parse_options_file(str(path))
        assert opts["svph_problem_type"] in svph.registered("problem"), path
        assert all(not k.startswith("-") for k in opts)


def test_options_are_removed_after_setup():
    before = PETSc.Options().getAll()
    with svph.Solver(dict(SMALL_SOD, svph_problem_n=17)) as s:
        assert s.n_local == 17
        assert PETSc.Options().getAll() == before
    with svph.Solver(SMALL_SOD) as s:
        assert s.n_local == 40
    assert PETSc.Options().getAll() == before


def test_options_removed_after_failure():
    before = PETSc.Options().getAll()
    with pytest.raises(svph.Error):
        svph.Solver({"svph_problem_type": "riemann", "svph_cfl": 5.0})
    assert PETSc.Options().getAll() == before


def test_existing_option_wins():
    db = PETSc.Options()
    db.setValue("svph_problem_n", 23)
    try:
        with svph.Solver(dict(SMALL_SOD, svph_problem_n=31)) as s:
            assert s.n_local == 23
        assert db.getInt("svph_problem_n") == 23  # not removed: the solver did not insert it
    finally:
        db.delValue("svph_problem_n")


def test_command_line_wins():
    r = _python("""
        import svph
        with svph.Solver({"svph_problem_type": "riemann", "svph_problem_n": 10}) as s:
            print("n_local", s.n_local)
        """, "-svph_problem_n", "12")
    assert r.returncode == 0, r.stderr
    assert "n_local 12" in r.stdout


def test_prefix():
    with svph.Solver({"svph_problem_type": "riemann", "svph_problem_n": 16, "ts_max_time": 0.01},
                     prefix="pre_") as s:
        assert s.n_local == 16
        assert s.ts.getOptionsPrefix() == "pre_"
        assert s.ts.getMaxTime() == pytest.approx(0.01)
        s.solve()
        assert s.report()["t_final"] == pytest.approx(0.01)


# ------------------------------------------------------------------ errors
def test_error_carries_code_and_message():
    with pytest.raises(svph.Error) as info:
        svph.Solver({"svph_problem_type": "riemann", "svph_nperh": -1.0})
    e = info.value
    assert e.code == 63  # PETSC_ERR_ARG_OUTOFRANGE
    assert "-svph_nperh" in e.message
    assert e.function == "SVPHSetFromOptions"
    assert "out of range" in str(e).lower()


def test_unknown_family_raises():
    with pytest.raises(svph.Error, match="family"):
        svph.registered("nonsense")


def test_errors_do_not_print_or_abort():
    """Under petsc4py's error handler a failing C call just returns its code: no traceback on
    stderr, the process continues."""
    r = _python("""
        import svph
        try:
            svph.kernel("nope")
        except svph.Error as e:
            print("caught", e.code)
        print("alive")
        """)
    assert r.returncode == 0, r.stderr
    assert "caught 86" in r.stdout and "alive" in r.stdout
    assert "PETSC ERROR" not in r.stderr


def test_unknown_field_raises():
    with svph.Solver(SMALL_SOD) as s:
        with pytest.raises(svph.Error, match="Unknown particle field"):
            s.field("nope")


def test_report_before_solve_raises():
    with svph.Solver(SMALL_SOD) as s:
        with pytest.raises(svph.Error, match="SVPHSolve"):
            s.report()


# ------------------------------------------------------------------ registries
@pytest.mark.parametrize("family,names", [("kernel", {"cubic", "quintic", "wendlandc4"}),
                                          ("eos", {"ideal"}), ("visc", {"none", "talk", "mg"}),
                                          ("method", {"svph", "sph"}), ("problem", {"riemann", "noh"})])
def test_registered(family, names):
    assert names <= set(svph.registered(family))


# ------------------------------------------------------------------ solver
def test_life_cycle():
    s = svph.Solver(SMALL_SOD)
    assert s.handle != 0
    s.destroy()
    s.destroy()
    assert s.handle == 0
    with pytest.raises(ValueError):
        s.solve()
    assert "destroyed" in repr(s)


def test_fields_and_geometry():
    with svph.Solver(SMALL_SOD) as s:
        n = s.n_local
        for name in ["x", "v", "m", "eps", "rho", "P", "cs", "vol", "h", "id", "mat"]:
            a = s.field(name)
            assert a.shape == (n,) and np.all(np.isfinite(a)), name
        assert np.all(s.field("rho") > 0) and np.all(s.field("h") > 0)
        np.testing.assert_allclose(s.field("P"), 0.4 * s.field("rho") * s.field("eps"), rtol=1e-12)
        a = s.field("x")
        a[:] = -1.0  # a copy
        assert np.all(s.field("x") > 0)
        vol, cen = s.cell_geometry()
        assert vol.shape == (n,) and cen.shape == (n, 1)
        f = s.faces()
        assert set(f) == {"a", "b", "area", "point", "tag"}
        nf = len(f["a"])
        assert f["b"].shape == (nf,) and f["area"].shape == (nf, 1) and f["point"].shape == (nf, 1)
        assert np.all(f["tag"] == -1)  # 1D: no clip-polygon sides
        assert f["a"].dtype == np.dtype(PETSc.IntType)


def test_petsc_objects():
    s = svph.Solver(SMALL_SOD)
    ts, swarm, plex = s.ts, s.swarm, s.tessellation
    assert isinstance(ts, PETSc.TS) and ts.getType() == "svph"
    assert isinstance(swarm, PETSc.DMSwarm) and swarm.getLocalSize() == 40
    assert isinstance(plex, PETSc.DMPlex)
    # the swarm owns the fields, named as everywhere else; the solver gave them back before returning it
    ours = s.field("x")
    swarm = s.swarm
    x = swarm.getField("x")
    try:
        np.testing.assert_array_equal(np.asarray(x).ravel(), ours)
        with pytest.raises(svph.Error, match="being accessed|already active"):  # held by the user: a clear error
            s.field("rho")
    finally:
        swarm.restoreField("x")
    assert swarm.getLocalSize() == 40  # exactly the local particles, no ghosts
    np.testing.assert_array_equal(s.field("x"), ours)
    assert list(svph.field_names())[:9] == ["id", "x", "v", "rho", "P", "eps", "m", "vol", "h"]
    refs = ts.getRefCount()
    assert refs >= 2  # the solver's and ours
    del ts, swarm, plex
    s.destroy()


def test_view(capfd):
    with svph.Solver(SMALL_SOD) as s:
        s.view()
    out = capfd.readouterr().out
    assert "Problem: riemann" in out and "TS type: svph" in out


def test_noh_run():
    """The brief's Noh run: the shock is near x = t/3 = 0.2 and the plateau density near 4."""
    with svph.Solver(NOH) as s:
        s.solve()
        r = s.report()
        assert r["problem"] == "noh" and r["method"] == "svph" and r["n_particles"] == 100
        assert r["t_final"] == pytest.approx(0.6)
        d = r["diagnostics"]
        assert d["shock_position"] == pytest.approx(d["shock_position_exact"], abs=0.02)
        assert d["plateau_mean"] == pytest.approx(d["plateau_exact"], rel=0.03)
        assert r["conservation"]["energy_exact"] is True
        assert r["conservation"]["energy_rel"] < 1e-12
        assert r["conservation"]["mass_rel"] < 1e-14
        assert sum(r["timings"].values()) > 0.0, "logging is on: the event timings are filled"
        assert r["event_counts"]["SVPHStateUpdate"] > 0
        assert s.ts.getTime() == pytest.approx(0.6)
        assert s.field("rho").max() > 3.0


def test_run_options_file():
    r = svph.run(str(ROOT / "options" / "sod-1d.opts"), svph_problem_n=100, svph_method_type="sph")
    assert r["method"] == "sph" and r["n_particles"] == 100 and r["problem"] == "riemann"
    assert r["errors"]["rho"]["L1"] < 1.3 * 1.180e-2  # measured 1.180e-2 (the executable gives the same; N 50: 1.9e-2)
    assert PETSc.Options().getAll().get("svph_problem_n") is None


def test_each_solve_reports_its_own_timings():
    """Two solvers one after the other in one process: the second report gives its own run's event
    counts and seconds (the same run: the same counts, about the same time), not the process's totals
    since logging began (which would double both)."""
    opts = svph.parse_options_file(str(ROOT / "options" / "sod-1d.opts"))
    opts["svph_problem_n"] = 200
    reps = []
    for _ in range(3):
        with svph.Solver(opts) as s:
            s.solve()
            reps.append(s.report())
    first, later = reps[0], reps[1:]
    # 345 for 172 steps: the midpoint predictor of the default -svph_dt_length (rates at t^n and mid-step),
    # and the rates of the first vote (docs/timestep.md)
    assert first["event_counts"]["SVPHForce"] == 2 * first["steps"] + 1
    for r in [first] + later:
        assert r["event_counts"] == first["event_counts"]
        # each run's state updates fit in its own solve (plus set-up and scoring): an accumulated report
        # would hold 2 and 3 runs' worth against one run's wall time. (Not a ratio between runs: a loaded
        # machine makes two runs' times differ by 2x, which failed CI once.)
        assert r["timings"]["SVPHStateUpdate"] <= 1.5 * r["wall_s"] + 0.05, (r["timings"]["SVPHStateUpdate"], r["wall_s"])


# ------------------------------------------------------------------ prototypes
def test_every_c_function_called_has_a_prototype():
    """Every C function the package and the tests call through ctypes (``_call(name, ...)``,
    ``lib.<name>``) has its argument types in svph.capi.PROTOTYPES, every prototype names a function of
    the library, and an undeclared name is refused."""
    import re
    called = set()
    for path in (ROOT / "python" / "svph").glob("*.py"):  # every C function name quoted in the package
        called |= set(re.findall(r"""["']((?:SVPH|TS|DM)[A-Z][A-Za-z0-9]*|Petsc[A-Z][a-z]+[A-Z]\w*)["']""", path.read_text()))
    for path in (ROOT / "tests").rglob("*.py"):
        text = path.read_text()
        called |= set(re.findall(r"""\b_call\(\s*["']([A-Za-z_]\w*)["']""", text))
        called |= set(re.findall(r"\blib\.([A-Z]\w*)", text))
    assert {"SVPHSolve", "SVPHView", "SVPHGetTS", "SVPHDomainGetBox", "SVPHKernelEvaluate", "DMPlexCheckSymmetry"} <= called
    missing = sorted(called - set(svph.capi.PROTOTYPES))
    assert not missing, f"called without a prototype: {missing}"
    assert svph.capi._missing == []
    for name, argtypes in svph.capi.PROTOTYPES.items():
        f = getattr(svph.lib, name)
        assert f.argtypes == argtypes and f.restype is svph.capi.ctypes.c_int, name
    bogus = "SVPH" + "NoSuchThing"  # (spelt so that the scan above does not find it)
    with pytest.raises(svph.Error, match=f"{bogus} has no prototype"):
        svph._call(bogus)
