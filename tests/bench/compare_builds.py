#!/usr/bin/python3
"""Bit-for-bit comparison of two builds on the shipped scenes (issue 13: every speed-up is checked for results).

Runs each case below with the ``svph`` of ``--before`` and of ``--after`` (each with its own directory first
on LD_LIBRARY_PATH, so that a saved copy ``cp build/svph build/libsvph.so DIR/`` runs its own library),
writes the final particles as 17-digit CSV (``-svph_particles_view ascii:F:ascii_csv``) and the JSON report,
and prints per case whether the CSV files are byte-identical and the reports equal (timings, rates, memory
and event counts left out). A case that fails in both builds passes if the first error line is the same.
Options only the after build knows (``--after-only -svph_stencil_cache``) are dropped from its before run.
Exit status 1 if any case differs.

Usage::

    cp build/svph build/libsvph.so /tmp/before/    # before the change; then make build
    /usr/bin/python3 tests/bench/compare_builds.py --before /tmp/before [--after build] [--cases noh-lat sedov]
"""
import argparse
import filecmp
import json
import os
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
CASES = [  # name, options file, extra options
    ("noh-lat", "noh-cyl-2d-lattice.opts", ["-ts_max_steps", "60"]),
    ("noh-lat-tensor", "noh-cyl-2d-lattice.opts", ["-ts_max_steps", "40", "-svph_visc_type", "tensor"]),
    ("noh-lat-talk", "noh-cyl-2d-lattice.opts", ["-ts_max_steps", "30", "-svph_visc_type", "talk"]),
    ("noh-paved20", "noh-cyl-2d-paved.opts", ["-svph_noh_nr", "20"]),
    ("noh-paved-tensor", "noh-cyl-2d-paved.opts", ["-svph_noh_nr", "30", "-ts_max_steps", "60", "-svph_visc_type", "tensor"]),
    ("sod-2d", "sod-2d.opts", ["-ts_max_steps", "40"]),
    ("gresho", "gresho-2d.opts", ["-ts_max_steps", "20"]),
    ("sedov", "sedov-cyl-2d.opts", ["-ts_max_steps", "40"]),
    ("sedov-pt", "sedov-cyl-point-2d.opts", ["-ts_max_steps", "40"]),
    ("triple", "triple-point-2d.opts", ["-ts_max_steps", "20"]),
    ("kh", "kh-2d.opts", ["-ts_max_steps", "10"]),
    ("blast", "blast-2d.opts", ["-ts_max_steps", "20"]),
    ("points", "points-2d.opts", []),  # the t = 0 set (the file does not step: its open sides let particles leave)
    ("sedov-nocache", "sedov-cyl-2d.opts", ["-ts_max_steps", "40", "-svph_stencil_cache", "0"]),
    ("triple-nocache", "triple-point-2d.opts", ["-ts_max_steps", "20", "-svph_stencil_cache", "0"]),
    ("noh-paved-nocache", "noh-cyl-2d-paved.opts", ["-svph_noh_nr", "20", "-svph_stencil_cache", "0"]),
    ("noh-sph", "noh-cyl-2d-lattice.opts", ["-ts_max_steps", "40", "-svph_method_type", "sph"]),
    ("noh-asph", "noh-cyl-2d-lattice.opts", ["-ts_max_steps", "40", "-svph_method_type", "asph"]),
    ("sod-1d", "sod-1d.opts", []),
    ("noh-3d", "noh-sph-3d.opts", ["-svph_noh_nr", "10", "-ts_max_steps", "15"]),
    ("sod-3d", "sod-3d.opts", ["-svph_riemann_nx", "40", "-ts_max_steps", "10"]),
    ("sedov-3d", "sedov-sph-3d.opts", ["-svph_sedov_nx", "10", "-ts_max_steps", "10"]),
    ("noh-3d-sph", "noh-sph-3d.opts", ["-svph_noh_nr", "10", "-ts_max_steps", "15", "-svph_method_type", "sph"]),
]
VOLATILE = ("wall_s", "timings", "timings_mean", "event_counts", "particle_steps_per_s", "memory")


def strip(opts, names):
    """opts without each option in names and its value"""
    out, skip = [], False
    for a in opts:
        if skip:
            skip = False
        elif a in names:
            skip = True
        else:
            out.append(a)
    return out


def run(build, opts, extra, work, tag):
    csv, rep = work / f"{tag}.csv", work / f"{tag}.json"
    for f in (csv, rep):
        f.unlink(missing_ok=True)
    cmd = [str(build / "svph"), "-options_file", str(ROOT / "options" / opts), *extra,
           "-svph_particles_view", f"ascii:{csv}:ascii_csv", "-svph_report_json", str(rep), "-options_left", "0"]
    env = dict(os.environ, LD_LIBRARY_PATH=os.pathsep.join([str(build), os.environ.get("LD_LIBRARY_PATH", "")]).rstrip(os.pathsep),
               OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=work)
    report = json.loads(rep.read_text()) if rep.exists() else None
    if report:
        for k in VOLATILE:
            report.pop(k, None)
    return r.returncode, (r.stderr.splitlines() or [""])[0], csv, report


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--before", required=True, help="directory with the before build's svph and libsvph.so")
    ap.add_argument("--after", default=str(ROOT / "build"), help="the after build (default: build/)")
    ap.add_argument("--cases", nargs="+", help="a subset of: " + " ".join(c[0] for c in CASES))
    ap.add_argument("--after-only", nargs="*", default=["-svph_stencil_cache"], help="options the before build does not know")
    args = ap.parse_args(argv)
    before, after = pathlib.Path(args.before).resolve(), pathlib.Path(args.after).resolve()
    bad = 0
    with tempfile.TemporaryDirectory(prefix="compare_builds-") as tmp:
        work = pathlib.Path(tmp)
        for name, opts, extra in CASES:
            if args.cases and name not in args.cases:
                continue
            rb = run(before, opts, strip(extra, args.after_only), work, f"{name}-before")
            ra = run(after, opts, extra, work, f"{name}-after")
            if rb[0] or ra[0]:
                same = rb[0] == ra[0] and rb[1] == ra[1]
                print(f"{name:18s} both fail, same error: {same}: {ra[1][:120]}", flush=True)
            else:
                csv_same, rep_same = filecmp.cmp(rb[2], ra[2], shallow=False), rb[3] == ra[3]
                same = csv_same and rep_same
                print(f"{name:18s} particles {'identical' if csv_same else 'DIFFERENT'}, report {'identical' if rep_same else 'DIFFERENT'}", flush=True)
                if not rep_same:
                    for k in sorted(set(rb[3]) | set(ra[3])):
                        if rb[3].get(k) != ra[3].get(k):
                            print(f"    {k}: {str(rb[3].get(k))[:200]} | {str(ra[3].get(k))[:200]}")
            bad += not same
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
