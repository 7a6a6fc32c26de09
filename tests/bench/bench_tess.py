"""Benchmark of the Voronoi dual (issues 3, 12): bare CGAL triangulation against the pipeline, for N
random points (open sides). 2D (unit square) and 3D (unit cube): SVPHTessBuild (cells + clipping + face
list + geometry: what a time step pays) and SVPHTessGetPlex after it (the DMPlex from scratch: what an
output step pays on top); 3D also the tessellator alone (SVPHVoronoi3DCompute). Runs
build/svph_bench_tess once per N and dimension; prints a table and one JSON line per row (dim, n,
t_delaunay_s, t_build_s, t_plex_s, t_pipeline_s = build + plex, ratio_build, ratio = pipeline /
delaunay, t_reuse_s, faces_per_cell, ...). Medians of --repeat runs (--repeat-1e6 for N >= 1e6).

    make bench-tess                      # 2D and 3D at N = 1e4, 1e5, 1e6
    python3 tests/bench/bench_tess.py --dims 3 --n-3d 10000 100000 --repeat 7 --cpu-time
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
    ap.add_argument("--n", type=int, nargs="+", default=[10_000, 100_000, 1_000_000], help="N of the 2D rows")
    ap.add_argument("--n-3d", type=int, nargs="+", default=[10_000, 100_000, 1_000_000], help="N of the 3D rows (10^6: 7.1 GB, about 70 s CPU per repeat)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--repeat-1e6", type=int, default=3, help="repeats for N >= 1e6")
    ap.add_argument("--dims", type=int, nargs="+", default=[2, 3])
    ap.add_argument("--cpu-time", action="store_true", help="time the process's CPU time, not the wall clock (a shared machine)")
    ap.add_argument("--move", type=float, nargs="+", default=[], metavar="D",
                    help="2D: also time CGAL's move() of every point by up to D/2 mean spacings against a rebuild")
    args = ap.parse_args()
    exe = BUILD / "svph_bench_tess"
    if not exe.exists():
        sys.exit(f"bench_tess: {exe} not built (needs CGAL; run make build)")
    rows, moves = [], []
    for dim in args.dims:
        for n in (args.n if dim == 2 else args.n_3d):
            rep = args.repeat if n < 1_000_000 else args.repeat_1e6
            cmd = [str(exe), "-dim", str(dim), "-n", str(n), "-repeat", str(rep)]
            if args.cpu_time:
                cmd += ["-cpu_time"]
            if dim == 2 and args.move:
                cmd += ["-move", ",".join(map(str, args.move))]
            out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
            for line in out.strip().splitlines():
                if not line.startswith("{"):
                    continue
                r = json.loads(line)
                (moves if "move_spacings" in r else rows).append(r)
    print(f"{'dim':>3} {'N':>9} {'delaunay s':>11} {'cells s':>9} {'build s':>9} {'build+plex s':>12} {'build/D':>8} "
          f"{'(build+plex)/D':>14} {'reuse s':>9} {'faces/cell':>10} {'us/pt':>7}")
    print(f"(medians of --repeat; {'CPU time' if args.cpu_time else 'wall clock'}; D = the bare CGAL Delaunay)")
    for r in rows:
        cells = f"{r['t_cells_s']:>9.4f}" if "t_cells_s" in r else f"{'-':>9}"
        print(f"{r['dim']:>3} {r['n']:>9} {r['t_delaunay_s']:>11.4f} {cells} {r['t_build_s']:>9.4f} "
              f"{r['t_pipeline_s']:>12.4f} {r['ratio_build']:>8.2f} {r['ratio']:>14.2f} {r['t_reuse_s']:>9.4f} "
              f"{r['faces_per_cell']:>10.2f} {1e6 * r['t_pipeline_s'] / r['n']:>7.2f}")
    if moves:
        print(f"\n2D: move every point by up to D/2 spacings (CGAL move()) against a rebuild\n{'N':>9} {'D':>7} {'move s':>9} {'rebuild s':>10} {'ratio':>6}")
        for r in moves:
            print(f"{r['n']:>9} {r['move_spacings']:>7g} {r['t_move_s']:>9.4f} {r['t_rebuild_s']:>10.4f} {r['ratio_move']:>6.2f}")
    for r in rows + moves:
        print(json.dumps(r))


if __name__ == "__main__":
    main()
