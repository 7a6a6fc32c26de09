#!/usr/bin/python3
"""Draw a Voronoi dual written by svph (``-svph_voronoi_vtu PREFIX`` or ``Solver.write_vtu``) as a PNG.

2D: every cell is a polygon (matplotlib PolyCollection) coloured by a cell field, the particles (the
Voronoi generators, the file's "x" cell data, or the x,y columns of a particles CSV) as dots.
1D: every cell is the bar [x_left, x_right] x [0, field], the particles as dots at (x, field).

    /usr/bin/python3 tests/bench/plot_voronoi.py pts_000000.vtu -o docs/voronoi.png
    /usr/bin/python3 tests/bench/plot_voronoi.py sod_000003.vtu --field pressure -o sod.png
    /usr/bin/python3 tests/bench/plot_voronoi.py pts_000002.vtu --csv final.csv --field vol -o v.png

Vector fields (velocity, position) are drawn by magnitude. Run with the system Python (meshio 7,
matplotlib).
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import meshio  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402


def load(path):
    """Points, the cells as index arrays in file order, and the cell data concatenated to match."""
    m = meshio.read(path)
    cells, kinds = [], set()
    for block in m.cells:
        kinds.add(block.type)
        cells.extend(np.asarray(c) for c in block.data)
    data = {k: np.concatenate(v) for k, v in m.cell_data.items()}
    time = float(m.field_data["TimeValue"][0]) if "TimeValue" in m.field_data else None
    return m.points, cells, kinds, data, time


def particle_positions(args, data, dim):
    """The particle of every cell, in cell order: from the CSV (matched by particle id) or the file."""
    if args.csv:
        csv = np.atleast_1d(np.genfromtxt(args.csv, delimiter=",", names=True))
        xy = np.column_stack([csv["x"]] + ([csv["y"]] if dim == 2 else []))
        if "id" not in data:
            raise SystemExit("plot_voronoi: the file has no 'id' cell data to match the CSV rows")
        row = {int(i): k for k, i in enumerate(csv["id"])}
        try:
            return xy[[row[int(i)] for i in data["id"]]]
        except KeyError as e:
            raise SystemExit(f"plot_voronoi: particle {e} of the file is not in {args.csv}") from None
    if "x" in data:
        return data["x"][:, :dim]
    raise SystemExit("plot_voronoi: the file has no 'x' cell data; give --csv")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("vtu", help="a .vtu file written by svph")
    ap.add_argument("-o", "--output", required=True, help="the PNG to write")
    ap.add_argument("--field", default="rho", help="cell field for the colours (a particle field name: rho, P, eps, vol, v, ...; default: rho)")
    ap.add_argument("--csv", help="particles CSV (-svph_particles_view ascii:FILE.csv:ascii_csv) for the dots")
    ap.add_argument("--cmap", default="viridis")
    ap.add_argument("--size", type=float, default=5.0, help="figure width in inches (default 5)")
    ap.add_argument("--dpi", type=int, default=100)
    ap.add_argument("--title", help="plot title (default: file, field and time)")
    ap.add_argument("--no-dots", action="store_true", help="do not draw the particles")
    args = ap.parse_args(argv)

    points, cells, kinds, data, time = load(args.vtu)
    if args.field not in data:
        raise SystemExit(f"plot_voronoi: no cell field {args.field!r} in {args.vtu} (have: {', '.join(sorted(data))})")
    value = data[args.field]
    label = args.field
    if value.ndim > 1:
        value = np.linalg.norm(value, axis=1)
        label = f"|{args.field}|"
    value = value.astype(float)
    dim = 1 if kinds == {"line"} else 2
    if kinds - {"line", "polygon", "triangle", "quad"}:
        raise SystemExit(f"plot_voronoi: unexpected cell types {sorted(kinds)}")
    xy = particle_positions(args, data, dim)
    norm = plt.Normalize(value.min(), value.max()) if value.max() > value.min() else plt.Normalize(value.min() - 0.5, value.max() + 0.5)

    if dim == 2:
        polys = [points[c, :2] for c in cells]
        lo, hi = points[:, :2].min(axis=0), points[:, :2].max(axis=0)
        aspect = (hi[1] - lo[1]) / max(hi[0] - lo[0], 1e-300)
        fig, ax = plt.subplots(figsize=(args.size * 1.2, args.size * min(max(aspect, 0.3), 3.0)), layout="constrained")
        pc = PolyCollection(polys, array=value, cmap=args.cmap, norm=norm, edgecolors="k", linewidths=0.35)
        ax.add_collection(pc)
        if not args.no_dots:
            ax.plot(xy[:, 0], xy[:, 1], "o", color="k", markersize=1.3, markeredgewidth=0)
        pad = 0.01 * max(hi - lo)
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
    else:
        x0 = np.array([points[c[0], 0] for c in cells])
        x1 = np.array([points[c[1], 0] for c in cells])
        bars = [np.array([[a, 0.0], [b, 0.0], [b, v], [a, v]]) for a, b, v in zip(x0, x1, value)]
        fig, ax = plt.subplots(figsize=(args.size * 1.4, args.size * 0.7), layout="constrained")
        pc = PolyCollection(bars, array=value, cmap=args.cmap, norm=norm, edgecolors="k", linewidths=0.3)
        ax.add_collection(pc)
        if not args.no_dots:
            ax.plot(xy[:, 0], value, ".", color="k", markersize=3)
        ax.set_xlim(x0.min(), x1.max())
        top = value.max()
        ax.set_ylim(min(0.0, value.min()) * 1.05, top * 1.05 if top > 0 else 1.0)
        ax.set_xlabel("x")
        ax.set_ylabel(label)
    fig.colorbar(pc, ax=ax, label=label, shrink=0.9)
    title = args.title
    if title is None:
        title = f"{args.vtu.rsplit('/', 1)[-1]}: {len(cells)} cells, {label}" + (f", t = {time:.4g}" if time is not None else "")
    ax.set_title(title, fontsize=9)
    fig.savefig(args.output, dpi=args.dpi, pil_kwargs={"optimize": True})
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
