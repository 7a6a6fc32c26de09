#!/usr/bin/python3
"""Halo sizes of the Morton partition without running svph: the box test of the halo build against
the particle-level test it stands for (docs/scaling.md, the weak-scaling model).

Lays out the particles of the lattice scenes (``quarter-disk``: the cell centres of an nr x nr
lattice of [0, 1]^2 with r < 1, as ``options/noh-cyl-2d-lattice.opts`` seeds them; ``square``: the
whole lattice), cuts them into P contiguous ranges of equal count along the Morton curve over
[0, 1]^2 (31 bits per axis, x first: the key of src/particles/partition.c), and counts for every rank
the ghosts it receives from the other ranks with a ghost reach R = ``--reach`` lattice spacings:

* ``box``: what src/particles/halo.c does -- every other rank's particle, and its mirror images in
  the walls x = 0 and y = 0 (quarter disk) within R of them, that lies in this rank's bounding box
  widened by R;
* ``particle``: only those within R of one of this rank's particles (what the kernel supports and
  the Voronoi neighbours need), with the number of ranks they come from.

Printed per (nr, P): particles per rank n, mean and max ghosts per rank, the halo fraction (ghosts /
particles over all ranks), halo / sqrt(n) and c = halo / (sqrt(n) R/dx), for all ranks and for the
interior ranks (whose widened box stays inside the domain), if any. The particles do not move (the
lattice at t = 0); measured runs after 20 steps have ~10 % more ghosts (docs/scaling.md).

Usage::

    /usr/bin/python3 tests/bench/halo_model.py [--nr 113 226 452] [--ranks 2 3 4] [--reach 6.66]
                                               [--domain quarter-disk|square]
"""
import argparse

import numpy as np
from scipy.spatial import cKDTree


def morton(x, y, bits=31):
    ix = (np.clip(x, 0.0, 1.0 - 2.0**-52) * (1 << bits)).astype(np.uint64)
    iy = (np.clip(y, 0.0, 1.0 - 2.0**-52) * (1 << bits)).astype(np.uint64)
    key = np.zeros(ix.shape, dtype=np.uint64)
    one = np.uint64(1)
    for b in range(bits - 1, -1, -1):
        key = (key << one) | ((ix >> np.uint64(b)) & one)
        key = (key << one) | ((iy >> np.uint64(b)) & one)
    return key


def lattice(nr, domain):
    c = (np.arange(nr) + 0.5) / nr
    x, y = (a.ravel() for a in np.meshgrid(c, c, indexing="ij"))
    if domain == "quarter-disk":
        keep = x * x + y * y < 1.0
        x, y = x[keep], y[keep]
    return x, y


def with_images(x, y, R, walls):
    """The points and their mirror images in the walls x = 0 and y = 0 within R (corners: both)."""
    if not walls:
        return x, y
    a, b = x < R, y < R
    return (np.concatenate([x, -x[a], x[b], -x[a & b]]), np.concatenate([y, y[a], -y[b], -y[a & b]]))


def halos(nr, P, reach, domain):
    x, y = lattice(nr, domain)
    n = len(x)
    R = reach / nr
    ranges = np.array_split(np.argsort(morton(x, y), kind="stable"), P)
    owner = np.empty(n, dtype=int)
    for q, idx in enumerate(ranges):
        owner[idx] = q
    walls = domain == "quarter-disk"
    gx, gy = with_images(x, y, R, walls)
    gown = np.concatenate([owner, *(owner[m] for m in ((x < R), (y < R), (x < R) & (y < R)))]) if walls else owner
    rows = []
    for q, idx in enumerate(ranges):
        px, py = x[idx], y[idx]
        lo, hi = (px.min() - R, py.min() - R), (px.max() + R, py.max() + R)
        inbox = (gx >= lo[0]) & (gx <= hi[0]) & (gy >= lo[1]) & (gy <= hi[1]) & (gown != q)
        d, _ = cKDTree(np.c_[px, py]).query(np.c_[gx[inbox], gy[inbox]], distance_upper_bound=R)
        near = np.isfinite(d)
        inside = lo[0] > 0 and lo[1] > 0 and (hi[0] ** 2 + hi[1] ** 2 < 1 if walls else hi[0] < 1 and hi[1] < 1)
        rows.append({"n": len(idx), "box": int(inbox.sum()), "particle": int(near.sum()),
                     "neighbours": len(set(gown[inbox][near].tolist())), "interior": inside})
    return n, rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--nr", type=int, nargs="+", default=[113, 226, 452])
    parser.add_argument("--ranks", type=int, nargs="+", default=[2, 3, 4])
    parser.add_argument("--reach", type=float, default=6.66, help="ghost reach R in lattice spacings (svph 6.6-8.4, sph 3.1-4)")
    parser.add_argument("--domain", choices=["quarter-disk", "square"], default="quarter-disk")
    args = parser.parse_args(argv)
    print(f"Morton ranges of the {args.domain} lattice, R = {args.reach:g} spacings: ghosts per rank, box test (halo.c) "
          "vs particle-level test")
    print(f"{'nr':>5} {'P':>4} {'ranks':>8} {'n/rank':>8} | {'box mean':>8} {'max':>7} {'frac':>6} {'/sqrt n':>7} | "
          f"{'part mean':>9} {'max':>7} {'frac':>6} {'/sqrt n':>7} {'c':>5} {'nbrs':>5}")
    out = []
    for nr in args.nr:
        for P in args.ranks:
            n, rows = halos(nr, P, args.reach, args.domain)
            for label, sel in (("all", rows), ("interior", [r for r in rows if r["interior"]])):
                if not sel or (label == "interior" and len(sel) == len(rows)):
                    continue
                nm = np.mean([r["n"] for r in sel])
                b, pl = np.array([r["box"] for r in sel]), np.array([r["particle"] for r in sel])
                nb = np.mean([r["neighbours"] for r in sel])
                row = {"nr": nr, "P": P, "ranks": label, "n_ranks_counted": len(sel), "n_per_rank": nm,
                       "box_mean": b.mean(), "box_max": int(b.max()), "box_fraction": b.sum() / sum(r["n"] for r in sel),
                       "particle_mean": pl.mean(), "particle_max": int(pl.max()),
                       "particle_fraction": pl.sum() / sum(r["n"] for r in sel),
                       "c": pl.mean() / np.sqrt(nm) / args.reach, "neighbour_ranks": nb}
                out.append(row)
                print(f"{nr:>5} {P:>4} {label + f'({len(sel)})':>8} {nm:>8.0f} | {b.mean():>8.0f} {b.max():>7} {row['box_fraction']:>6.3f} "
                      f"{b.mean() / np.sqrt(nm):>7.1f} | {pl.mean():>9.0f} {pl.max():>7} {row['particle_fraction']:>6.3f} "
                      f"{pl.mean() / np.sqrt(nm):>7.1f} {row['c']:>5.2f} {nb:>5.1f}", flush=True)
    return out


if __name__ == "__main__":
    main()
