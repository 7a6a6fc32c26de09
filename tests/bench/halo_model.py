#!/usr/bin/python3
"""Halo sizes of the Morton partition without running svph: the box tests of the halo build against
the particle-level test they stand for (docs/scaling.md, the weak-scaling model).

Lays out the particles of the lattice scenes (``quarter-disk``: the cell centres of an nr x nr
lattice of [0, 1]^2 with r < 1, as ``options/noh-cyl-2d-lattice.opts`` seeds them; ``square``: the
whole lattice), cuts them into P contiguous ranges of equal count along the Morton curve over
[0, 1]^2 (31 bits per axis, x first: the key of src/particles/partition.c), and counts for every rank
the ghosts it receives from the other ranks with a ghost reach R = ``--reach`` lattice spacings:

* ``box``: the halo build up to 47787a7 -- every other rank's particle, and its mirror images in
  the walls x = 0 and y = 0 (quarter disk) within R of them, that lies in this rank's bounding box
  widened by R;
* ``blocks``: the halo build since 958902d (src/particles/halo.c, RankBoxes()) -- the same test
  against the tight boxes of the rank's particles in each block of a Morton grid of 2^L x 2^L
  blocks, 4^L >= 64 P (about 64 boxes per rank), each widened by R (here one R for all; the code
  widens each box by the largest per-particle reach in it);
* ``particle``: only those within R of one of this rank's particles (what the kernel supports and
  the Voronoi neighbours need), with the number of ranks they come from.

Printed per (nr, P): particles per rank n, and for each test the mean and max ghosts per rank and
the halo fraction (ghosts / particles over all ranks); for the particle test also halo / sqrt(n),
c = halo / (sqrt(n) R/dx) and the neighbour ranks; for all ranks and for the interior ranks (whose
widened box stays inside the domain), if any. The particles do not move (the lattice at t = 0).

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
    level = 0
    while 4**level < 64 * P:
        level += 1
    block = morton(x, y) >> np.uint64(2 * (31 - level))
    rows = []
    for q, idx in enumerate(ranges):
        px, py = x[idx], y[idx]
        lo, hi = (px.min() - R, py.min() - R), (px.max() + R, py.max() + R)
        inbox = (gx >= lo[0]) & (gx <= hi[0]) & (gy >= lo[1]) & (gy <= hi[1]) & (gown != q)
        cx, cy = gx[inbox], gy[inbox]
        inblk = np.zeros(len(cx), dtype=bool)
        for b in np.unique(block[idx]):
            sel = idx[block[idx] == b]
            bx, by = x[sel], y[sel]
            inblk |= (cx >= bx.min() - R) & (cx <= bx.max() + R) & (cy >= by.min() - R) & (cy <= by.max() + R)
        d, _ = cKDTree(np.c_[px, py]).query(np.c_[cx, cy], distance_upper_bound=R)
        near = np.isfinite(d)
        inside = lo[0] > 0 and lo[1] > 0 and (hi[0] ** 2 + hi[1] ** 2 < 1 if walls else hi[0] < 1 and hi[1] < 1)
        rows.append({"n": len(idx), "box": int(inbox.sum()), "blocks": int(inblk.sum()), "particle": int(near.sum()),
                     "neighbours": len(set(gown[inbox][near].tolist())), "interior": inside})
    return n, rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--nr", type=int, nargs="+", default=[113, 226, 452])
    parser.add_argument("--ranks", type=int, nargs="+", default=[2, 3, 4])
    parser.add_argument("--reach", type=float, default=6.66, help="ghost reach R in lattice spacings (svph 6.6-8.4, sph 3.1-4)")
    parser.add_argument("--domain", choices=["quarter-disk", "square"], default="quarter-disk")
    args = parser.parse_args(argv)
    print(f"Morton ranges of the {args.domain} lattice, R = {args.reach:g} spacings: ghosts per rank by the rank's bounding "
          "box (box), per-block boxes (blocks) and the particle-level test (particle): mean, max, fraction")
    print(f"{'nr':>5} {'P':>4} {'ranks':>12} {'n/rank':>7} | {'box':>7} {'max':>7} {'frac':>6} | {'blocks':>7} {'max':>7} {'frac':>6} | "
          f"{'particle':>8} {'max':>6} {'frac':>6} {'/sqrt n':>7} {'c':>5} {'nbrs':>5}")
    out = []
    for nr in args.nr:
        for P in args.ranks:
            n, rows = halos(nr, P, args.reach, args.domain)
            for label, sel in (("all", rows), ("interior", [r for r in rows if r["interior"]])):
                if not sel or (label == "interior" and len(sel) == len(rows)):
                    continue
                nm = np.mean([r["n"] for r in sel])
                ntot = sum(r["n"] for r in sel)
                row = {"nr": nr, "P": P, "ranks": label, "n_ranks_counted": len(sel), "n_per_rank": nm}
                line = f"{nr:>5} {P:>4} {label + f'({len(sel)})':>12} {nm:>7.0f} |"
                for k in ("box", "blocks", "particle"):
                    v = np.array([r[k] for r in sel])
                    row.update({f"{k}_mean": v.mean(), f"{k}_max": int(v.max()), f"{k}_fraction": v.sum() / ntot})
                    line += f" {v.mean():>{8 if k == 'particle' else 7}.0f} {v.max():>{6 if k == 'particle' else 7}} {v.sum() / ntot:>6.3f}" + (" |" if k != "particle" else "")
                row["c"] = row["particle_mean"] / np.sqrt(nm) / args.reach
                row["neighbour_ranks"] = np.mean([r["neighbours"] for r in sel])
                out.append(row)
                print(line + f" {row['particle_mean'] / np.sqrt(nm):>7.1f} {row['c']:>5.2f} {row['neighbour_ranks']:>5.1f}", flush=True)
    return out


if __name__ == "__main__":
    main()
