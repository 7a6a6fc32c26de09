"""Benchmark of the Voronoi dual (issues 3, 12): bare CGAL triangulation against the pipeline, for N
random points. 2D (unit square): triangulation + cells + clipping + face list + geometry + DMPlex.
3D (unit cube, rows with "dim": 3): Delaunay_3 + polyhedra + clipping + face geometry + edges + cell
geometry (SVPHVoronoi3DCompute; no DMPlex yet). Runs build/svph_bench_tess once per N and dimension;
prints a table and one JSON line per row (n, t_delaunay_s, t_pipeline_s, ratio, ...). Medians of
--repeat runs (--repeat-1e6 for N >= 1e6).

    make bench-tess                      # 2D and 3D, N = 1e4, 1e5, 1e6
    python3 tests/bench/bench_tess.py --dims 3 --n 10000 100000 --repeat 7
    python3 tests/bench/bench_tess.py --dims 2 --n 10000 40000 --move 0.001 0.01 0.1 0.5   # keep and move vs rebuild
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
    ap.add_argument("--repeat-1e6", type=int, default=3, help="repeats for N >= 1e6")
    ap.add_argument("--dims", type=int, nargs="+", default=[2, 3])
    ap.add_argument("--move", type=float, nargs="+", default=[], metavar="D",
                    help="2D: also time CGAL's move() of every point by up to D/2 mean spacings against a rebuild")
    args = ap.parse_args()
    exe = BUILD / "svph_bench_tess"
    if not exe.exists():
        sys.exit(f"bench_tess: {exe} not built (needs CGAL; run make build)")
    rows, moves = [], []
    for dim in args.dims:
        for n in args.n:
            rep = args.repeat if n < 1_000_000 else args.repeat_1e6
            cmd = [str(exe), "-dim", str(dim), "-n", str(n), "-repeat", str(rep)]
            if dim == 2 and args.move:
                cmd += ["-move", ",".join(map(str, args.move))]
            out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
            for line in out.strip().splitlines():
                if not line.startswith("{"):
                    continue
                r = json.loads(line)
                r.setdefault("dim", 2)
                (moves if "move_spacings" in r else rows).append(r)
    print(f"{'dim':>3} {'N':>9} {'delaunay s':>11} {'pipeline s':>11} {'ratio':>6} {'reuse s':>9} {'ratio':>6} "
          f"{'us/pt pipe':>10}")
    for r in rows:
        reuse = f"{r['t_reuse_s']:>9.4f} {r['ratio_reuse']:>6.2f}" if "t_reuse_s" in r else f"{'-':>9} {'-':>6}"
        print(f"{r['dim']:>3} {r['n']:>9} {r['t_delaunay_s']:>11.4f} {r['t_pipeline_s']:>11.4f} {r['ratio']:>6.2f} "
              f"{reuse} {1e6 * r['t_pipeline_s'] / r['n']:>10.2f}")
    if moves:
        print(f"\n2D: move every point by up to D/2 spacings (CGAL move()) against a rebuild\n{'N':>9} {'D':>7} {'move s':>9} {'rebuild s':>10} {'ratio':>6}")
        for r in moves:
            print(f"{r['n']:>9} {r['move_spacings']:>7g} {r['t_move_s']:>9.4f} {r['t_rebuild_s']:>10.4f} {r['ratio_move']:>6.2f}")
    for r in rows + moves:
        print(json.dumps(r))


if __name__ == "__main__":
    main()
