"""The README's Python examples run exactly as printed (issue 10).

Every ```python block of README.md is executed, in order, in one fresh interpreter (the system Python,
as the README says), as a reader pasting them one after the other into a session would: a block may use
the names an earlier one defined. The run directory is a temporary one holding a link to options/, so
that the relative paths of the examples resolve and nothing is written into the repository."""
import os
import re
import subprocess
import sys

import pytest

from svph import runner

README = runner.ROOT / "README.md"

DRIVER = r"""
import sys, traceback
blocks = {blocks!r}
ns = {{"__name__": "__main__"}}
for k, code in enumerate(blocks):
    print(f"=== block {{k}}", flush=True)
    try:
        exec(compile(code, f"README.md python block {{k}}", "exec"), ns)
    except BaseException:
        traceback.print_exc()
        print(f"=== block {{k}} failed", flush=True)
        sys.exit(1)
    sys.stdout.flush()
print("=== all blocks ran", flush=True)
"""


def python_blocks():
    return re.findall(r"^```python\n(.*?)^```", README.read_text(), flags=re.S | re.M)


def test_readme_has_python_examples():
    blocks = python_blocks()
    assert len(blocks) >= 4, len(blocks)
    text = "\n".join(blocks)
    for needle in ("svph.Solver(", "s.solve(steps=", "svph.DivergedError", "particles=", "svph.voronoi2d(", "runner import run"):
        assert needle in text, needle


def test_readme_python_examples_run_as_printed(tmp_path):
    (tmp_path / "options").symlink_to(runner.ROOT / "options")
    script = tmp_path / "readme_examples.py"
    script.write_text(DRIVER.format(blocks=python_blocks()))
    env = dict(os.environ, PYTHONPATH=str(runner.ROOT / "python"), SVPH_BUILD_DIR=str(runner.build_dir()),
               OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    p = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0 and "=== all blocks ran" in p.stdout, f"{p.stdout[-4000:]}\n{p.stderr[-4000:]}"
    # what the examples print: the chunked Sod run reaches its final time; the stopped run names where
    assert re.search(r"^t = 0\.2000  step \d+  max rho = 1\.0\d+$", p.stdout, flags=re.M), p.stdout[-3000:]
    m = re.search(r"^(\d+) (0\.0\d+) (\d+)$", p.stdout, flags=re.M)  # e.step, e.t, e.particle
    assert m and int(m.group(1)) > 0 and int(m.group(3)) >= 0, p.stdout[-3000:]
    assert (tmp_path / "cells.vtu").exists()
