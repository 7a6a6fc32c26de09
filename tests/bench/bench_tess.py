"""Benchmark of the 2D Voronoi dual (issue 3): bare CGAL triangulation against the full pipeline
(triangulation + cells + clipping + face list + geometry + DMPlex) for N random points in the unit
square. Runs build/svph_bench_tess once per N; prints a table and one JSON line per N
(n, t_delaunay_s, t_pipeline_s, ratio, ...). Medians of --repeat runs.

    make bench-tess                      # N = 1e4, 1e5, 1e6
    python3 tests/bench/bench_tess.py --n 10000 100000 --repeat 7
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("SVPH_BUILD_DIR", ROOT / "build"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    exe = BUILD / "svph_bench_tess"
    if not exe.exists():
        sys.exit(f"bench_tess: {exe} not built (needs CGAL; run make build)")
    rows = []
    for n in args.n:
        out = subprocess.run([str(exe), "-n", str(n), "-repeat", str(args.repeat)], check=True,
                             capture_output=True, text=True).stdout
        rows.append(json.loads(out.strip().splitlines()[-1]))
    print(f"{'N':>9} {'delaunay s':>11} {'pipeline s':>11} {'ratio':>6} {'reuse s':>9} {'ratio':>6} "
          f"{'us/pt pipe':>10}")
    for r in rows:
        print(f"{r['n']:>9} {r['t_delaunay_s']:>11.4f} {r['t_pipeline_s']:>11.4f} {r['ratio']:>6.2f} "
              f"{r['t_reuse_s']:>9.4f} {r['ratio_reuse']:>6.2f} {1e6 * r['t_pipeline_s'] / r['n']:>10.2f}")
    for r in rows:
        print(json.dumps(r))


if __name__ == "__main__":
    main()
