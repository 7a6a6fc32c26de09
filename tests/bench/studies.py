"""The measured studies of README's "Studies" section and docs/studies.md, each one `python -m svph.study`
call: run them all (or those named) and copy their plots into docs/.

    make studies [STUDIES="sod-1d gresho-2d"]
    PYTHONPATH=python $(PYTHON) tests/bench/studies.py [NAME ...] [--out out/studies] [--no-copy]

($(PYTHON): the interpreter that has petsc4py, the Makefile's PYTHON.) Run on a quiet machine: the
times are the point.
A study directory is resumed: a second call runs only what is missing. Names: """
import argparse
import pathlib
import shutil
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
from svph import study  # noqa: E402

STUDIES = {
    "sod-1d": ["--options", "sod-1d.opts", "--n", "100", "200", "400", "800", "1600", "3200", "6400", "--methods", "svph",
               "sph", "--np", "1", "2"],
    "noh-cyl-2d-lattice": ["--options", "noh-cyl-2d-lattice.opts", "--n", "25", "35", "50", "70", "100", "--methods", "svph",
                           "sph", "--set", "scalar=", "--set", "tensor=-svph_visc_type tensor", "--set-methods", "tensor=svph",
                           "--repeat", "3"],
    "noh-cyl-2d-paved": ["--options", "noh-cyl-2d-paved.opts", "--n", "25", "35", "50", "70", "--methods", "svph", "sph"],
    "sedov-cyl-2d": ["--options", "sedov-cyl-2d.opts", "--n", "20", "30", "40", "60", "--methods", "svph", "sph"],
    "sod-2d": ["--options", "sod-2d.opts", "--n", "50", "100", "200", "--methods", "svph", "sph"],
    "gresho-2d": ["--options", "gresho-2d.opts", "--n", "20", "30", "40", "60", "--methods", "svph", "sph",
                  "--pareto-field", "v"],
    "noh-sph-3d": ["--options", "noh-sph-3d.opts", "--n", "10", "15", "20", "30", "--methods", "svph", "sph"],
}
__doc__ += ", ".join(STUDIES) + "."


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("names", nargs="*", default=list(STUDIES), help="studies to run (default all)")
    ap.add_argument("--out", default=str(ROOT / "out" / "studies"))
    ap.add_argument("--no-copy", action="store_true", help="do not copy the plots into docs/")
    a = ap.parse_args(argv)
    for name in a.names:
        if name not in STUDIES:
            ap.error(f"no study {name!r}: {', '.join(STUDIES)}")
    status = 0
    for name in a.names:
        out = pathlib.Path(a.out) / name
        print(f"=== {name}: python -m svph.study {' '.join(STUDIES[name])} --out {out}", flush=True)
        status |= study.main([*STUDIES[name], "--out", str(out), "--quiet"])
        if not a.no_copy:
            for png in ("convergence.png", "error_vs_time.png"):
                shutil.copy(out / png, ROOT / "docs" / f"studies-{name}-{png.replace('_', '-')}")
    return status


if __name__ == "__main__":
    sys.exit(main())
