#!/usr/bin/python3
"""2D Noh benchmark: particle-steps per second and time shares of svph, sph and asph (README "Performance (2D)").

Runs the ``svph`` executable on the cylindrical Noh scene (``options/noh-cyl-2d-lattice.opts``, or
``--scene paved``) at ``-svph_noh_nr`` 56, 113, 226 (lattice: about (pi/4) nr^2 = 2 460, 10 030,
40 100 particles; the report's ``n_particles`` is printed), a fixed number of steps
(``-ts_max_steps``), ``--repeat`` times, the methods (and builds) alternated innermost so that they
see the same machine load, and prints one row per (nr, method, build): particles, steps, the median
solve wall time (the report's ``wall_s``, TSSolve only), the median particle-steps per second, the
cost per particle-step in microseconds, the ratio of that cost to sph's (same nr and build), and the
median shares of the wall time in

* ``tess``   the Voronoi tessellation (``SVPHVorBuild``, which holds ``SVPHVorCGAL``/``SVPHVorPlex``),
* ``search`` the neighbour search (``SVPHNeighbors``: bin builds and queries, wherever they are nested),
* ``face``   the face (svph) or pair (sph, asph) sums: face pressure with its viscosity, forces and
             accelerations, the density sums and the energy update
             (``SVPHFacePressure + SVPHForce + SVPHDensity + SVPHEnergy``, inclusive of the viscosity
             nested in them, less ``SVPHNeighbors``; the bin builds, outside these events, are
             subtracted too, a ~1 % effect),
* ``rest``   everything else (smoothing / ideal H, ghosts, EOS, time step, integrator, ...).

The event timings cover the whole run (set-up state update and final scoring included: sph and asph
tessellate only there, for the report's Voronoi diagnostics), so the shares are of ``wall_s`` or of
the logged total when that is larger (``rest`` is then 0).

On a shared machine the wall time includes the waits for a core: ``cpu us`` is the solve's estimated
CPU time per particle-step (``wall_s`` times the CPU share, user + system over elapsed from the
child's ``wait4`` rusage via ``svph.runner``, of the run beyond a 0-step run of the same case), a steadier measure of the cost
when other jobs run; ``/sph`` after it is its ratio.

``--full`` adds the reference run: 50 x 50 lattice to t = 0.6 (the options file as is), median wall
time (TSSolve) and ``errors.rho.L1`` per method.

Usage::

    /usr/bin/python3 tests/bench/bench_noh2d.py [--nr 56 113 226] [--methods svph sph asph] [--steps 40]
                                                [--repeat 3] [--scene lattice|paved] [--full]
                                                [--build-dir [LABEL=]DIR ...] [--json FILE] [-- extra options]

A DIR may be a saved copy of an older build (its ``svph`` and ``libsvph.so``): each run puts its own DIR
first on LD_LIBRARY_PATH (``bench_2d.build_env``), e.g. before / after a change::

    cp build/svph build/libsvph.so /tmp/before/    # before the change; then make build
    /usr/bin/python3 tests/bench/bench_noh2d.py --nr 113 226 --methods svph sph --steps 30 \
        --build-dir before=/tmp/before --build-dir after=build
"""
import argparse
import json
import os
import pathlib
import statistics
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
sys.path.insert(0, str(ROOT / "python"))
from svph import runner  # noqa: E402
from bench_2d import build_env, parse_build, shares  # noqa: E402  (one definition of the time shares and of --build-dir)


def run_once(exe, opts, method, nr, steps, extra, workdir, check=True):
    """One run (``svph.runner.run``); returns its report dict with the process's ``cpu_s`` (user +
    system) and ``elapsed_s``. steps None: run to the options file's final time. check False: a failed
    run returns {"error": its PETSc error message, "elapsed_s": ...} instead of exiting."""
    args = ["-svph_method_type", method, "-svph_noh_nr", nr, *extra]
    if steps is not None:
        args += ["-ts_max_steps", steps]
    r = runner.run(*args, options_file=opts, cwd=workdir, tag="report", build=pathlib.Path(exe).parent, timeout=None,
                   check=False, env=build_env(exe))
    try:
        runner.check_result(r)
    except runner.RunError as e:
        if not check:
            return {"error": r.error_detail or f"rc {r.returncode}", "elapsed_s": r.wall_s}
        sys.stderr.write(f"bench_noh2d: {e}\n")
        raise SystemExit(1)
    rep = dict(r.report)
    rep["cpu_s"], rep["elapsed_s"] = r.cpu_s, r.wall_s
    return rep


def cpu_solve(r, r0):
    """The solve's CPU time: wall_s times the CPU share (user + system over elapsed) of the process
    beyond that of the same case run for 0 steps (start-up, set-up, report), which discounts the
    waits for a core on a shared machine."""
    dc, de = r["cpu_s"] - r0["cpu_s"], r["elapsed_s"] - r0["elapsed_s"]
    share = min(1.0, max(0.0, dc / de)) if de > 0 else 1.0
    return r["wall_s"] * share, share


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--nr", type=int, nargs="+", default=[56, 113, 226], help="values of -svph_noh_nr")
    parser.add_argument("--methods", nargs="+", default=["svph", "sph", "asph"], help="values of -svph_method_type")
    parser.add_argument("--steps", type=int, default=40, help="-ts_max_steps of every rate run")
    parser.add_argument("--repeat", type=int, default=3, help="runs per case; medians are reported")
    parser.add_argument("--scene", choices=["lattice", "paved"], default="lattice")
    parser.add_argument("--full", action="store_true", help="also the 50 x 50 lattice run to t = 0.6 (wall, L1 rho)")
    parser.add_argument("--build-dir", action="append", default=None,
                        help="[LABEL=]DIR holding svph; repeat to compare builds (default: $SVPH_BUILD_DIR or build/)")
    parser.add_argument("--json", metavar="FILE", help="also write the rows (and full runs) as JSON to FILE")
    parser.add_argument("extra", nargs="*", help="extra PETSc options, after --")
    args = parser.parse_args(argv)
    if args.repeat < 1 or args.steps < 1:
        parser.error("--repeat and --steps must be >= 1")
    builds = [parse_build(b) for b in (args.build_dir or [os.environ.get("SVPH_BUILD_DIR", str(ROOT / "build"))])]
    for label, exe in builds:
        if not exe.exists():
            parser.error(f"{exe} does not exist: run `make build`")
    opts = ROOT / "options" / f"noh-cyl-2d-{args.scene}.opts"

    cases = [(nr, m) for nr in sorted(args.nr) for m in args.methods]
    reports = {(nr, m, label): [] for nr, m in cases for label, _ in builds}
    full = {(m, label): [] for m in args.methods for label, _ in builds} if args.full else {}
    with tempfile.TemporaryDirectory(prefix="bench_noh2d-") as work:
        # repeats outermost, methods and builds innermost: all see the same load drift
        for _ in range(args.repeat):
            for nr, m in cases:
                for label, exe in builds:
                    r0 = run_once(exe, opts, m, nr, 0, args.extra, work)
                    r = run_once(exe, opts, m, nr, args.steps, args.extra, work)
                    r["cpu_solve_s"], r["cpu_share"] = cpu_solve(r, r0)
                    reports[(nr, m, label)].append(r)
                    sys.stderr.write(f"bench_noh2d: nr {nr} {m} {label}: {r['wall_s']:.3f} s\n")
            for (m, label), lst in full.items():
                exe = dict(builds)[label]
                r = run_once(exe, ROOT / "options" / "noh-cyl-2d-lattice.opts", m, 50, None, args.extra, work, check=False)
                lst.append(r)
                sys.stderr.write(f"bench_noh2d: full 50x50 {m} {label}: {r.get('wall_s', r['elapsed_s']):.3f} s {r.get('error', '')}\n")

    rows = []
    out = {"scene": args.scene, "steps": args.steps, "repeat": args.repeat, "rows": rows, "full": []}
    for nr, m in cases:
        for label, _ in builds:
            rs = reports[(nr, m, label)]
            sh = [shares(r) for r in rs]
            rate = statistics.median(r["particle_steps_per_s"] for r in rs)
            cpu_us = statistics.median(1e6 * r["cpu_solve_s"] / (r["n_particles"] * r["steps"]) for r in rs)
            rows.append({"nr": nr, "n_particles": rs[-1]["n_particles"], "method": m, "build": label, "steps": rs[-1]["steps"],
                         "wall_s": statistics.median(r["wall_s"] for r in rs), "particle_steps_per_s": rate,
                         "us_per_particle_step": 1e6 / rate if rate > 0 else float("nan"), "cpu_us_per_particle_step": cpu_us,
                         "cpu_share": statistics.median(r["cpu_share"] for r in rs),
                         "shares": {k: statistics.median(s[k] for s in sh) for k in sh[0]}})
    for key in ("us_per_particle_step", "cpu_us_per_particle_step"):
        ref = {(r["nr"], r["build"]): r[key] for r in rows if r["method"] == "sph"}
        for r in rows:
            r[key.replace("us_per_particle_step", "ratio_to_sph")] = r[key] / ref[(r["nr"], r["build"])] if (r["nr"], r["build"]) in ref else None

    wl = max(5, max(len(label) for label, _ in builds))
    print(f"2D cylindrical Noh ({args.scene}), {args.steps} steps, median of {args.repeat} runs; shares of the solve time")
    print(f"{'N':>6} {'method':<6} {'build':<{wl}} {'steps':>5} {'wall s':>8} {'p-steps/s':>10} {'us/p-step':>9} {'/sph':>5} "
          f"{'cpu us':>7} {'/sph':>5} {'tess':>6} {'search':>6} {'face':>6} {'rest':>6}")
    fr = lambda x: "" if x is None else f"{x:.2f}"
    for r in rows:
        s = r["shares"]
        print(f"{r['n_particles']:>6} {r['method']:<6} {r['build']:<{wl}} {r['steps']:>5} {r['wall_s']:>8.3f} "
              f"{r['particle_steps_per_s']:>10.4g} {r['us_per_particle_step']:>9.2f} {fr(r['ratio_to_sph']):>5} "
              f"{r['cpu_us_per_particle_step']:>7.2f} {fr(r['cpu_ratio_to_sph']):>5} "
              + " ".join(f"{100 * s[k]:>5.1f}%" for k in ("tess", "search", "face", "rest")), flush=True)
    if full:
        print(f"50 x 50 lattice to t = 0.6, median of {args.repeat} runs")
        print(f"{'method':<6} {'build':<{wl}} {'N':>6} {'steps':>5} {'wall s':>8} {'L1(rho)':>8}")
        for (m, label), rs in full.items():
            ok = [r for r in rs if "error" not in r]
            if not ok:  # e.g. the final scoring's tessellation fails on a particle pushed through a wall
                f = {"method": m, "build": label, "error": rs[-1]["error"], "elapsed_s": statistics.median(r["elapsed_s"] for r in rs)}
                out["full"].append(f)
                print(f"{m:<6} {label:<{wl}} failed after {f['elapsed_s']:.1f} s elapsed: {f['error']}")
                continue
            f = {"method": m, "build": label, "n_particles": ok[-1]["n_particles"], "steps": ok[-1]["steps"],
                 "wall_s": statistics.median(r["wall_s"] for r in ok), "rho_L1": ok[-1]["errors"]["rho"]["L1"]}
            out["full"].append(f)
            print(f"{m:<6} {label:<{wl}} {f['n_particles']:>6} {f['steps']:>5} {f['wall_s']:>8.2f} {f['rho_L1']:>8.4f}")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(out, indent=1) + "\n")
    return out


if __name__ == "__main__":
    main()
