#!/usr/bin/python3
"""Strong scaling on MPI ranks: 2D cylindrical Noh (lattice), svph and sph, 1 -> 2 ranks (docs/scaling.md).

Runs the ``svph`` executable through ``svph.runner.run`` on ``options/noh-cyl-2d-lattice.opts`` at
``-svph_noh_nr`` 226 and 452 (about (pi/4) nr^2 = 40 100 and 160 500 particles; the report's
``n_particles`` is printed) for a fixed number of steps (``-ts_max_steps 20``; ``-ts_max_time 100``
replaces the options file's 0.6 so that the step count ends every run, and every run is checked to
have taken exactly that many steps), on each rank count of ``--ranks`` (``mpiexec -n P
--oversubscribe`` for P > 1). The repeats are outermost and the rank counts innermost, so each case
runs 1, 2, 1, 2, ... and load drift on the shared machine hits every rank count alike; every number
printed is a median over the ``--repeats``.

Times: ``solve`` is the report's ``wall_s`` (TSSolve on rank 0, no start-up, set-up or report);
``proc`` is the wall time of the whole process (``mpiexec`` launch and set-up included, the
runner's ``Result.wall_s``). Speedup S_P = t_1 / t_P, parallel efficiency E_P = t_1 / (P t_P).

Per-phase shares of the solve time, from ``report["timings"]`` (seconds per log event, the maximum
over the ranks; ``--timings mean`` takes ``report["timings_mean"]``). PETSc event times are
inclusive of the events nested in them, and the groups below are chosen, from the nesting in
``src/``, so that no second is counted twice:

* ``tess``  the Voronoi tessellation: ``SVPHVorBuild`` (it holds ``SVPHVorCGAL`` and ``SVPHVorPlex``,
            which are not added again; it sits inside ``SVPHStateUpdate``);
* ``halo``  the ghost layer: ``SVPHGhosts``, which holds the boundary images, the halo build
            (``SVPHHalo``: the gather of the rank and block boxes, the box tests, the two-sided
            set-up of the star forest) and the field refreshes (``SVPHGhostsRefresh``: one SF broadcast per
            field of the field table, logged as ``SVPHHaloExchange``) -- ``SVPHHalo`` and that part of
            ``SVPHHaloExchange`` are therefore not added again;
* ``face``  the face (svph) or pair (sph) sums: ``SVPHFacePressure + SVPHViscosity + SVPHForce +
            SVPHEnergy + SVPHDensity`` (``SVPHViscosity`` is logged with zero length: the viscosity
            is timed inside the face / pair loops). These events hold their own star-forest reduces
            of the partners' reactions and the energy update's two broadcasts (``SVPHHaloExchange``
            nested in them), and, for sph, the neighbour queries (``SVPHNeighbors``);
* ``migr``  ``SVPHMigrate`` (after each accepted step, before the end-of-step state update, in no
            other event: particles moved to their owners, rebalancing; not logged on one rank);
* ``dt``    ``SVPHTimestep`` (the CFL vote and its global ``MPI_Allreduce``);
* ``other`` the rest of the solve time: smoothing scales, EOS, neighbour bin builds, svph's
            completeness test of the cells on N ranks (in ``SVPHStateUpdate``, in no other event),
            the reaction reduces of the svph right-hand side (between ``SVPHFacePressure`` and
            ``SVPHForce``, in no event), the integrator.

``exch`` (after the bar) is all of ``SVPHHaloExchange`` (star-forest broadcasts and reduces,
wherever they are nested) and ``hbuild`` is ``SVPHHalo``; both overlap the groups above (shown for
the communication cost, not added). ``SVPHStateUpdate`` (holds ghosts, tessellation, smoothing, EOS,
bin builds) is not used. The event times cover the whole run -- the set-up's state updates and the
report's final scoring (sph tessellates only there) included, about 1/20 of a 20-step run -- so the
shares are of ``wall_s``, or of the summed groups when that is larger (``other`` is then 0; the
maxima over the ranks of different events can also come from different ranks).

Parallel columns from ``report["parallel"]``: particles and halo ghosts per rank (min / mean / max),
``halo_fraction`` (all halo ghosts / all local particles), ``imbalance`` (max / mean - 1 of the
particles per rank at the end) and its maximum over the run, migrations and rebalances. The halo
model table gives ``halo / sqrt(n)`` (mean halo ghosts per rank over the square root of the mean
particles per rank: the constant of docs/scaling.md), the star-forest operations per step
(``SVPHHaloExchange`` count / steps) and the exchange time per ghost and operation. Every key the
report lacks prints as ``n/a``.

Usage::

    /usr/bin/python3 tests/bench/bench_mpi.py [--nr 226 452] [--methods svph sph] [--ranks 1 2]
                                              [--steps 20] [--repeats 3] [--quick] [--json FILE]
                                              [--timings max|mean] [--build-dir DIR] [--timeout S]
                                              [-- extra PETSc options]

``--quick``: nr 40, 1 repeat (a smoke run of a few seconds, for tests). ``--json FILE`` writes the
medians per case and every run's raw numbers (times, timings, parallel section, event counts).
"""
import argparse
import json
import math
import pathlib
import statistics
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
from svph import runner  # noqa: E402

OPTIONS = "noh-cyl-2d-lattice.opts"
MAX_TIME = 100.0  # far beyond any 20-step run (t ~ 0.05 at nr 40): the step count ends the run
# the groups of the module docstring: disjoint given the event nesting in src/
GROUPS = {
    "tess": ("SVPHVorBuild",),
    "halo": ("SVPHGhosts",),
    "face": ("SVPHFacePressure", "SVPHViscosity", "SVPHForce", "SVPHEnergy", "SVPHDensity"),
    "migr": ("SVPHMigrate",),
    "dt": ("SVPHTimestep",),
}
OVERLAP = {"exch": "SVPHHaloExchange", "hbuild": "SVPHHalo"}  # shown, not added
PHASES = (*GROUPS, "other")


def phase_seconds(report, which="timings"):
    """Seconds per group (None where an event of the group is missing from the report), 'other', the
    overlapping columns, and the base the shares are taken of: max(wall_s, sum of the groups)."""
    t = report.get(which) or {}
    sec = {}
    for g, evs in GROUPS.items():
        sec[g] = sum(t[e] for e in evs) if all(e in t for e in evs) else None
    known = sum(v for v in sec.values() if v is not None)
    base = max(report["wall_s"], known)
    sec["other"] = base - known
    for k, e in OVERLAP.items():
        sec[k] = t.get(e)
    return sec, base


def shares(report, which="timings"):
    sec, base = phase_seconds(report, which)
    return {k: (None if v is None else (v / base if base > 0 else 0.0)) for k, v in sec.items()}


def med(values):
    """Median of the values that are not None (None if there are none)."""
    v = [x for x in values if x is not None]
    return statistics.median(v) if v else None


def get(d, *keys):
    """d[k0][k1]... or None when a key is missing."""
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def fmt(x, spec, width):
    return f"{'n/a':>{width}}" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:>{width}{spec}}"


def pct(x, width=6):
    return f"{'n/a':>{width}}" if x is None else f"{100 * x:>{width - 1}.1f}%"


def run_case(nr, method, np_, steps, extra, workdir, tag, build, timeout):
    res = runner.run("-svph_method_type", method, "-svph_noh_nr", nr, "-ts_max_steps", steps, "-ts_max_time", MAX_TIME,
                     *extra, options_file=OPTIONS, np=np_, cwd=workdir, tag=tag, build=build, timeout=timeout)
    r = res.report
    if r["steps"] != steps or r["n_ranks"] != np_:
        raise runner.RunError(f"expected {steps} steps on {np_} ranks, the report has {r['steps']} steps on "
                              f"{r['n_ranks']} ranks (t_final {r['t_final']})\n{res!r}")
    return {"nr": nr, "method": method, "np": np_, "n_particles": r["n_particles"], "steps": r["steps"],
            "t_final": r["t_final"], "solve_s": r["wall_s"], "process_s": res.wall_s,
            "timings": r.get("timings"), "timings_mean": r.get("timings_mean"),
            "event_counts": r.get("event_counts"), "parallel": r.get("parallel")}, r


def model_row(run):
    """The halo-model numbers of one run (None where the report lacks them)."""
    par = run["parallel"] or {}
    n = get(par, "particles_per_rank", "mean")
    h = get(par, "halo_per_rank", "mean")
    cnt = get(run, "event_counts", "SVPHHaloExchange")
    tex = get(run, "timings_mean", "SVPHHaloExchange")  # the mean rank's time, for the mean rank's halo
    if tex is None:
        tex = get(run, "timings", "SVPHHaloExchange")
    ops = cnt / run["steps"] if cnt is not None else None
    return {"n_per_rank": n, "halo_per_rank": h, "halo_over_sqrt_n": h / math.sqrt(n) if n and h is not None else None,
            "sf_ops_per_step": ops,
            "us_per_ghost_op": 1e6 * tex / (cnt * h) if tex is not None and cnt and h else None}


def summarize(runs, ranks, which):
    """Medians per (nr, method, np) and the speedups against np = 1."""
    cases = {}
    for r in runs:
        cases.setdefault((r["nr"], r["method"], r["np"]), []).append(r)
    rows = {}
    for (nr, m, np_), rs in cases.items():
        sh = [shares({"wall_s": r["solve_s"], which: r[which]}, which) for r in rs]
        md = [model_row(r) for r in rs]
        rows[(nr, m, np_)] = {
            "nr": nr, "method": m, "np": np_, "n_particles": rs[-1]["n_particles"], "steps": rs[-1]["steps"],
            "repeats": len(rs), "solve_s": med(r["solve_s"] for r in rs), "process_s": med(r["process_s"] for r in rs),
            "shares": {k: med(s[k] for s in sh) for k in (*PHASES, *OVERLAP)},
            "parallel": rs[-1]["parallel"],  # the partition does not depend on the load: the last run's
            "model": {k: med(d[k] for d in md) for k in md[0]}}
    for (nr, m, np_), row in rows.items():
        one = rows.get((nr, m, 1))
        for key in ("solve_s", "process_s"):
            t1, tp = (one or {}).get(key), row[key]
            s = t1 / tp if t1 and tp else None
            row[key.replace("_s", "_speedup")] = s
            row[key.replace("_s", "_efficiency")] = s / np_ if s is not None else None
    order = [(nr, m, p) for nr, m, p in sorted(rows, key=lambda k: (k[0], k[1] != "svph", k[1], ranks.index(k[2])))]
    return [rows[k] for k in order]


def print_tables(rows, ranks, args):
    configs = []
    for r in rows:
        if (r["nr"], r["method"]) not in configs:
            configs.append((r["nr"], r["method"]))
    by = {(r["nr"], r["method"], r["np"]): r for r in rows}
    rep = rows[0]["repeats"] if rows else 0
    more = [p for p in ranks if p != 1]
    print(f"Strong scaling, 2D cylindrical Noh (lattice), {args.steps} steps, ranks {' '.join(map(str, ranks))} "
          f"alternated, median of {rep}; solve = report wall_s (TSSolve), proc = whole process")
    head = f"{'N':>7} {'method':<6} {'t1 solve':>9}"
    for p in more:
        head += f" {f't{p} solve':>9} {f'S{p}':>5} {f'E{p}':>5}"
    head += f" {'t1 proc':>8}"
    for p in more:
        head += f" {f't{p} proc':>8} {f'S{p}':>5} {f'E{p}':>5}"
    print(head)
    for nr, m in configs:
        r1 = by.get((nr, m, 1), {})
        any_row = next(by[(nr, m, p)] for p in ranks if (nr, m, p) in by)
        line = f"{any_row['n_particles']:>7} {m:<6} {fmt(r1.get('solve_s'), '.3f', 9)}"
        for p in more:
            rp = by.get((nr, m, p), {})
            line += f" {fmt(rp.get('solve_s'), '.3f', 9)} {fmt(rp.get('solve_speedup'), '.2f', 5)} {fmt(rp.get('solve_efficiency'), '.2f', 5)}"
        line += f" {fmt(r1.get('process_s'), '.2f', 8)}"
        for p in more:
            rp = by.get((nr, m, p), {})
            line += f" {fmt(rp.get('process_s'), '.2f', 8)} {fmt(rp.get('process_speedup'), '.2f', 5)} {fmt(rp.get('process_efficiency'), '.2f', 5)}"
        print(line)

    print(f"\nShares of the solve time (report timings, {args.timings} over ranks; exch and hbuild overlap the groups)")
    print(f"{'N':>7} {'method':<6} {'P':>2} " + " ".join(f"{k:>6}" for k in PHASES) + " | " + " ".join(f"{k:>6}" for k in OVERLAP))
    for r in rows:
        s = r["shares"]
        print(f"{r['n_particles']:>7} {r['method']:<6} {r['np']:>2} " + " ".join(pct(s[k]) for k in PHASES) + " | "
              + " ".join(pct(s[k]) for k in OVERLAP))

    par_rows = [r for r in rows if r["np"] > 1]
    if par_rows:
        print("\nPartition and halo (report parallel section, last run): n and halo per rank min/mean/max")
        print(f"{'N':>7} {'method':<6} {'P':>2} {'n/rank min/mean/max':>24} {'halo/rank min/mean/max':>24} {'halo frac':>9} "
              f"{'imbal':>6} {'imb max':>7} {'migr':>5} {'moved':>7} {'rebal':>5}")
        for r in par_rows:
            p = r["parallel"] or {}
            def mmm(key):
                v = [get(p, key, k) for k in ("min", "mean", "max")]
                return "n/a" if all(x is None for x in v) else "/".join("n/a" if x is None else f"{x:.0f}" for x in v)
            print(f"{r['n_particles']:>7} {r['method']:<6} {r['np']:>2} {mmm('particles_per_rank'):>24} {mmm('halo_per_rank'):>24} "
                  f"{fmt(p.get('halo_fraction'), '.3f', 9)} {fmt(p.get('imbalance'), '.3f', 6)} {fmt(p.get('imbalance_max'), '.3f', 7)} "
                  f"{fmt(p.get('migrations'), 'd', 5)} {fmt(p.get('migrated_particles'), 'd', 7)} {fmt(p.get('rebalances'), 'd', 5)}")
        print("\nHalo model (docs/scaling.md): halo ghosts per rank against sqrt(particles per rank), exchange cost")
        print(f"{'N':>7} {'method':<6} {'P':>2} {'n/rank':>8} {'halo/rank':>9} {'halo/sqrt(n)':>12} {'SF ops/step':>11} {'us/ghost-op':>11}")
        for r in par_rows:
            d = r["model"]
            print(f"{r['n_particles']:>7} {r['method']:<6} {r['np']:>2} {fmt(d['n_per_rank'], '.0f', 8)} {fmt(d['halo_per_rank'], '.0f', 9)} "
                  f"{fmt(d['halo_over_sqrt_n'], '.2f', 12)} {fmt(d['sf_ops_per_step'], '.1f', 11)} {fmt(d['us_per_ghost_op'], '.3f', 11)}")
    sys.stdout.flush()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--nr", type=int, nargs="+", default=None, help="values of -svph_noh_nr (default 226 452; --quick: 40)")
    parser.add_argument("--methods", nargs="+", default=["svph", "sph"], help="values of -svph_method_type")
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2], help="MPI rank counts, alternated in this order")
    parser.add_argument("--steps", type=int, default=20, help="-ts_max_steps of every run")
    parser.add_argument("--repeats", type=int, default=None, help="runs per case, medians reported (default 3; --quick: 1)")
    parser.add_argument("--quick", action="store_true", help="smoke run: nr 40, 1 repeat")
    parser.add_argument("--timings", choices=["max", "mean"], default="max",
                        help="shares from report timings (max over ranks) or timings_mean")
    parser.add_argument("--build-dir", default=None, help="directory holding svph (default: $SVPH_BUILD_DIR or build/)")
    parser.add_argument("--timeout", type=float, default=1800, help="seconds allowed per run")
    parser.add_argument("--json", metavar="FILE", help="also write the medians and every run as JSON to FILE")
    parser.add_argument("extra", nargs="*", help="extra PETSc options, after --")
    args = parser.parse_args(argv)
    nrs = args.nr or ([40] if args.quick else [226, 452])
    repeats = args.repeats or (1 if args.quick else 3)
    if repeats < 1 or args.steps < 1 or any(p < 1 for p in args.ranks) or len(set(args.ranks)) != len(args.ranks):
        parser.error("--repeats and --steps must be >= 1, --ranks distinct and >= 1")
    build = str(pathlib.Path(args.build_dir).resolve()) if args.build_dir else None  # the runs start in a temporary directory
    exe = runner.executable(build)
    if not exe.exists():
        parser.error(f"{exe} does not exist: run `make build`")
    which = "timings" if args.timings == "max" else "timings_mean"

    runs = []
    with tempfile.TemporaryDirectory(prefix="bench_mpi-") as work:
        # repeats outermost, rank counts innermost: 1, 2, 1, 2, ... for every case
        for k in range(repeats):
            for nr in sorted(nrs):
                for m in args.methods:
                    for p in args.ranks:
                        try:
                            run, _ = run_case(nr, m, p, args.steps, args.extra, work, f"nr{nr}-{m}-np{p}", build, args.timeout)
                        except runner.RunError as e:
                            sys.stderr.write(f"bench_mpi: nr {nr} {m} on {p} ranks failed:\n{e}\n")
                            raise SystemExit(1)
                        run["repeat"] = k
                        runs.append(run)
                        sys.stderr.write(f"bench_mpi: repeat {k + 1}/{repeats} nr {nr} {m} np {p}: solve {run['solve_s']:.3f} s, "
                                         f"process {run['process_s']:.2f} s\n")
    rows = summarize(runs, args.ranks, which)
    print_tables(rows, args.ranks, args)
    out = {"scene": OPTIONS, "steps": args.steps, "repeats": repeats, "ranks": args.ranks, "methods": args.methods,
           "nr": sorted(nrs), "timings": args.timings, "extra": args.extra, "rows": rows, "runs": runs}
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(out, indent=1) + "\n")
    return out


if __name__ == "__main__":
    main()
