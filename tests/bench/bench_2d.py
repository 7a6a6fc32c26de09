#!/usr/bin/python3
"""2D hydro benchmark: particle-steps per second and where the time goes, SVPH and SPH.

Runs the ``svph`` executable (not a test) on the points scene, a uniform gas at rest on random points
in a periodic box (``-svph_problem_type points -svph_points_bc periodic -svph_points_distribution
random``), for every method and N, a fixed number of steps (``-ts_max_steps``), ``--repeat`` times
each, and prints one row per (N, method, build): the steps, the median solve wall time (the report's
``wall_s``: TSSolve only), the median particle-steps per second, and the share of the wall time in

* ``tess``   the Voronoi dual (``SVPHVorBuild``),
* ``search`` the neighbour search (``SVPHNeighbors``: bin builds and queries),
* ``face``   face pressure, face or pair forces, density sums and the energy update
             (``SVPHFacePressure + SVPHForce + SVPHDensity + SVPHEnergy``, less the searches and the
             viscosity nested in them; the bin builds, which sit in the state update, are subtracted
             here too, a ~1 % effect),
* ``visc``   the viscosity (``SVPHViscosity``; since the per-pair and per-face viscosity events were
             dropped, for their cost, the viscosity is timed inside its loop and shows under ``face``,
             and this column is ~0 except for older builds),
* ``rest``   everything else (ghosts, smoothing, EOS, time step, integrator, ...),

all read from the JSON report (``-svph_report_json``: ``wall_s``, ``particle_steps_per_s``,
``timings``). The event timings cover the whole run, so they include the set-up's state update and
the final scoring (SPH tessellates only there, outside the solve): the shares are of ``wall_s``, or
of the logged total when that is larger (``rest`` is then 0). Shares are medians over the repeats.

Several ``--build-dir`` (``LABEL=DIR`` or ``DIR``) are run interleaved, so that their rows, printed
side by side, see the same machine load. Note: before the 2D neighbour-search rework the
``SVPHNeighbors`` event timed only the bin builds, so an old build's queries show under ``face``.

Usage::

    /usr/bin/python3 tests/bench/bench_2d.py [--n 2500 10000 40000] [--methods svph sph] [--steps 10]
                                             [--repeat 3] [--build-dir [LABEL=]DIR ...] [--json]
                                             [-- extra PETSc options]
"""
import argparse
import json
import os
import pathlib
import statistics
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
from svph import runner  # noqa: E402
SCENE = ["-svph_problem_type", "points", "-svph_points_bc", "periodic", "-svph_points_distribution", "random"]


def run_once(exe, method, n, steps, extra, workdir):
    """One run of the executable (``svph.runner.run``: exit status 0, a report without NaN, no unused
    option); returns its report dict."""
    try:
        r = runner.run(*SCENE, "-svph_method_type", method, "-svph_problem_n", n, "-ts_max_steps", steps, *extra,
                       cwd=workdir, tag="report", build=pathlib.Path(exe).parent, timeout=None, env=build_env(exe))
    except runner.RunError as e:
        sys.stderr.write(f"bench_2d: {e}\n")
        raise SystemExit(1)
    return r.report


def shares(r):
    """Fractions per column (see the module docstring) of wall_s, or of the logged total if larger."""
    t, wall = r["timings"], r["wall_s"]
    g = lambda k: t.get(k, 0.0)
    tess, search, visc = g("SVPHVorBuild"), g("SVPHNeighbors"), g("SVPHViscosity")
    face = max(0.0, g("SVPHFacePressure") + g("SVPHForce") + g("SVPHDensity") + g("SVPHEnergy") - visc - search)
    rest = max(0.0, wall - tess - search - visc - face)
    total = tess + search + visc + face + rest
    return {k: (v / total if total > 0 else 0.0) for k, v in
            {"tess": tess, "search": search, "face": face, "visc": visc, "rest": rest}.items()}


def build_env(exe):
    """The environment of a run of the build holding exe: its own directory first on LD_LIBRARY_PATH, so
    that a saved copy of an older build (its ``svph`` and ``libsvph.so`` side by side, e.g.
    ``cp build/svph build/libsvph.so /tmp/before/``) runs its own library rather than the one its
    RUNPATH names (the build directory it was linked in)."""
    d = str(pathlib.Path(exe).parent)
    return {"LD_LIBRARY_PATH": os.pathsep.join([d] + [p for p in os.environ.get("LD_LIBRARY_PATH", "").split(os.pathsep) if p])}


def parse_build(spec):
    label, _, path = spec.rpartition("=")
    path = pathlib.Path(path).resolve()
    return (label or path.name), path / "svph"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, nargs="+", default=[2500, 10000, 40000], help="particle counts")
    parser.add_argument("--methods", nargs="+", default=["svph", "sph"], help="values of -svph_method_type")
    parser.add_argument("--steps", type=int, default=10, help="-ts_max_steps of every run")
    parser.add_argument("--repeat", type=int, default=3, help="runs per (N, method, build); medians are reported")
    parser.add_argument("--build-dir", action="append", default=None,
                        help="[LABEL=]DIR holding svph; repeat to compare builds (default: $SVPH_BUILD_DIR or build/)")
    parser.add_argument("--json", action="store_true", help="print one JSON line per row instead of the table")
    parser.add_argument("extra", nargs="*", help="extra PETSc options, after --")
    args = parser.parse_args(argv)
    if args.repeat < 1 or args.steps < 1:
        parser.error("--repeat and --steps must be >= 1")
    builds = [parse_build(b) for b in (args.build_dir or [os.environ.get("SVPH_BUILD_DIR", str(ROOT / "build"))])]
    for label, exe in builds:
        if not exe.exists():
            parser.error(f"{exe} does not exist: run `make build`")

    cases = [(n, m) for n in sorted(args.n) for m in args.methods]
    reports = {(n, m, label): [] for n, m in cases for label, _ in builds}
    with tempfile.TemporaryDirectory(prefix="bench_2d-") as work:
        # repeats outermost and builds innermost: every build sees the same load drift
        for _ in range(args.repeat):
            for n, m in cases:
                for label, exe in builds:
                    reports[(n, m, label)].append(run_once(exe, m, n, args.steps, args.extra, work))
                    sys.stderr.write(f"bench_2d: N {n} {m} {label}: {reports[(n, m, label)][-1]['wall_s']:.3f} s\n")

    rows = []
    wl = max(5, max(len(label) for label, _ in builds))
    if not args.json:
        print(f"points scene (random, periodic), {args.steps} steps, median of {args.repeat} runs; time shares: see the docstring")
        print(f"{'N':>6} {'method':<6} {'build':<{wl}} {'steps':>5} {'wall s':>8} {'p-steps/s':>10} "
              f"{'tess':>6} {'search':>6} {'face':>6} {'visc':>6} {'rest':>6}")
    for n, m in cases:
        for label, _ in builds:
            rs = reports[(n, m, label)]
            sh = [shares(r) for r in rs]
            row = {"n": n, "method": m, "build": label, "steps": rs[-1]["steps"],
                   "wall_s": statistics.median(r["wall_s"] for r in rs),
                   "particle_steps_per_s": statistics.median(r["particle_steps_per_s"] for r in rs),
                   "shares": {k: statistics.median(s[k] for s in sh) for k in sh[0]}, "repeat": args.repeat}
            rows.append(row)
            if args.json:
                print(json.dumps(row), flush=True)
            else:
                s = row["shares"]
                print(f"{n:>6} {m:<6} {label:<{wl}} {row['steps']:>5} {row['wall_s']:>8.3f} {row['particle_steps_per_s']:>10.4g} "
                      + " ".join(f"{100 * s[k]:>5.1f}%" for k in ("tess", "search", "face", "visc", "rest")), flush=True)
    return rows


if __name__ == "__main__":
    main()
