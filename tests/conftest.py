"""Shared fixtures. Every test that runs the svph executable goes through svph.runner.run (the one
runner of tests, benchmarks and studies): exit status 0, a report without NaN/Inf and no unused
(misspelt) option, unless the test asks for check=False and asserts on the outcome itself."""
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))

from svph import runner  # noqa: E402

BUILD = runner.build_dir()
EXE = runner.executable()


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: long studies, excluded from the quick CI subset")
    config.addinivalue_line("markers", "mpi: runs under mpiexec")


@pytest.fixture
def run_svph(tmp_path):
    """run_svph(opts_file or None, *extra, check=True, csv=False, np=1, allow_unused=()) -> runner.Result"""
    count = [0]

    def _run(opts=None, *extra, **kw):
        count[0] += 1
        kw.setdefault("tag", f"run{count[0]}")
        return runner.run(*extra, options_file=opts, cwd=tmp_path, **kw)

    return _run


@pytest.fixture(scope="module")
def module_runs(tmp_path_factory):
    """module_runs(*args, options_file=..., csv=...) -> runner.Result, each distinct run once per module."""
    cache, d = {}, tmp_path_factory.mktemp("runs")

    def _run(*args, **kw):
        key = (tuple(map(str, args)), tuple(sorted((k, str(v)) for k, v in kw.items())))
        if key not in cache:
            kw.setdefault("tag", f"r{len(cache)}")
            cache[key] = runner.run(*args, cwd=d, **kw)
        return cache[key]

    return _run


def _plex_as_petsc_builds_it(dm):
    """Assert that the supports and the depth strata of the solver's plex dm (built in bulk by
    SVPHTessPlexFromStrata()) are what PETSc's own DMPlexSymmetrize() and DMPlexStratify() give for the
    same cones: a fresh plex is given dm's chart and cones, symmetrised and stratified by PETSc, and
    every point's support (in order) and every depth stratum are compared."""
    from petsc4py import PETSc

    p0, p1 = dm.getChart()
    ref = PETSc.DMPlex().create(comm=PETSc.COMM_SELF)
    try:
        ref.setDimension(dm.getDimension())
        ref.setChart(p0, p1)
        for p in range(p0, p1):
            ref.setConeSize(p, dm.getConeSize(p))
        ref.setUp()
        for p in range(p0, p1):
            if dm.getConeSize(p):
                ref.setCone(p, dm.getCone(p), dm.getConeOrientation(p))
        ref.symmetrize()
        ref.stratify()
        assert dm.getDepth() == ref.getDepth() == dm.getDimension()
        for d in range(ref.getDepth() + 1):
            assert dm.getDepthStratum(d) == ref.getDepthStratum(d), d
            assert dm.getHeightStratum(d) == ref.getHeightStratum(d), d
        bad = [p for p in range(p0, p1) if list(dm.getSupport(p)) != list(ref.getSupport(p))]
        assert not bad, f"{len(bad)} points with supports other than DMPlexSymmetrize()'s, the first {bad[0]}: {list(dm.getSupport(bad[0]))} vs {list(ref.getSupport(bad[0]))}"
        assert dm.getMaxSizes() == ref.getMaxSizes()
    finally:
        ref.destroy()


@pytest.fixture
def plex_as_petsc_builds_it():
    """plex_as_petsc_builds_it(dm): the bulk-built plex's supports and depth strata equal PETSc's."""
    return _plex_as_petsc_builds_it
