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
