#!/usr/bin/python3
"""The talk's 2D interpolation comparison: SPH vs SVPH vs SVPH with the linear RK correction.

Reproduces the "constant / linear / quadratic field errors" plots of Owen's Multimat 2013 talk
(method.md 10.1, Spheral's ``testSVPHInterpolation-2d.py``) on the ``points`` scene: the talk's
20 x 20 random set (400 unique points on the 2^16 x 2^16 grid of the unit square, masses 1/400,
rho 1, n_h 2, cubic B-spline, cells clipped at the square, no ghosts; drawn with PETSc's rand48
stream, so the construction of the talk's script but not its exact points). At every particle:

* **SPH**: f_i = sum_j (m_j/rho_j) f_j [W(x_i - x_j, h_i) + W(x_i - x_j, h_j)] / 2, self included
  (gather-scatter average, Spheral ``smoothFields``), computed here in numpy (:func:`sph_estimate`);
* **SVPH**: the point interpolant of method.md 4.5 without the correction,
  ``Solver.interpolate(f, rk=False)`` (src/hydro/interpolate.c), and its gradient;
* **SVPH+RK**: the same with the linear reproducing-kernel correction, ``interpolate(f, rk=True)``.

The fields are f = A + Bx + Cy + Dxy + Ex^2 + Fy^2 with (A..F) = (1, 0.5, 2, 1.5, 0.25, 1):
"constant" f = A, "linear" A + Bx + Cy, "quadratic" the full form.

**Smoothing scales.** All three estimates use the solver's smoothing scale, the scalar mesh H of
2D SVPH: h_i = n_h sqrt(V_i) with V_i the clipped Voronoi cell (method.md 2.5), field ``"h"``. The
talk's script instead iterated the neighbour-based ASPH ideal H (method.md 8.3) and used that H for
all three estimates. The difference matters most for SPH: its weights m_j/rho_j = 1/400 ignore the
actual point density, and on random points a cluster of small Voronoi cells gives small h_i, so
the gather kernel W(x_ij, h_i) weighs the clustered neighbours (1/400 each) with the large
amplitude W(0)/h_i^2 (the self term alone reaches 0.9). With the mesh h the SPH error is therefore
O(1), its largest values at clusters, not only at the boundary; the SVPH estimates are normalised
by sum V_j W_j and do not see this.

Usage::

    /usr/bin/python3 tests/bench/interp_talk.py                  # N = 400 table + docs/interp-*.png
    /usr/bin/python3 tests/bench/interp_talk.py --n 1600 10000   # also tables for larger random sets
    /usr/bin/python3 tests/bench/interp_talk.py --no-plots --distribution jittered --n 1600
    /usr/bin/python3 tests/bench/interp_talk.py --no-plots --sph-ideal-h         # + "SPH, ideal h" rows

The tables (stdout, Markdown for README.md) give max |f_hat - f| and the mean |f_hat - f| (L1 per
particle) per field and method, and the max error of the SVPH(+RK) gradient; ``--sph-ideal-h``
adds SPH with the neighbour-based scalar ideal h of method.md 8.3 (:func:`sph_ideal_h`), the
nearest to the talk's H that this script has. Progress goes to stderr. Run from the
repository root with PYTHONPATH=python (or the svph wrapper installed) and SVPH_BUILD_DIR set if
the build is not in ``build/``.
"""
import argparse
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
if str(ROOT / "python") not in sys.path:
    sys.path.insert(0, str(ROOT / "python"))
import svph  # noqa: E402

#: the talk's scene (method.md 10.1); ``svph_problem_n`` and the distribution are varied for larger sets
TALK_OPTIONS = {
    "svph_problem_type": "points",
    "svph_points_distribution": "quantised",
    "svph_problem_n": 400,
    "svph_nperh": 2.0,
    "svph_kernel_type": "cubic",
    "svph_points_bc": "open",
}
#: the coefficients (A, B, C, D, E, F) of f = A + Bx + Cy + Dxy + Ex^2 + Fy^2
COEF = (1.0, 0.5, 2.0, 1.5, 0.25, 1.0)
FIELDS = ("constant", "linear", "quadratic")
METHODS = ("SPH", "SVPH", "SVPH+RK")
#: the domain (the unit square): the distance to its boundary locates the boundary errors
DOMAIN = ((0.0, 0.0), (1.0, 1.0))

CUBIC_KAPPA = 2.0
CUBIC_SIGMA_2D = 10.0 / (7.0 * np.pi)


def scene_options(n=400, distribution="quantised", **extra):
    """The options of the talk's scene with ``n`` points of ``distribution`` (quantised, random,
    jittered, lattice; the lattices need a perfect square ``n``) and any ``extra`` options."""
    return dict(TALK_OPTIONS, svph_problem_n=int(n), svph_points_distribution=distribution, **extra)


def field_values(name, x):
    """The test field ``name`` and its exact gradient at the points ``x`` (n, 2)."""
    A, B, C, D, E, F = COEF
    X, Y = x[:, 0], x[:, 1]
    if name == "constant":
        return np.full(len(x), A), np.zeros_like(x)
    if name == "linear":
        return A + B * X + C * Y, np.column_stack([np.full(len(x), B), np.full(len(x), C)])
    if name == "quadratic":
        f = A + B * X + C * Y + D * X * Y + E * X * X + F * Y * Y
        return f, np.column_stack([B + D * Y + 2 * E * X, C + D * X + 2 * F * Y])
    raise ValueError(f"unknown field {name!r}: one of {FIELDS}")


def cubic_profile(q):
    """The 2D cubic B-spline w(q) and dw/dq for unit h (support q < 2, integral over the plane 1):
    the same profile as ``svph.kernel("cubic").evaluate(2, q)``; W(r, h) = w(r/h) / h^2."""
    q = np.asarray(q, dtype=float)
    inner, outer = q < 1.0, (q >= 1.0) & (q < 2.0)
    w = np.where(inner, 1.0 - 1.5 * q * q + 0.75 * q ** 3, np.where(outer, 0.25 * (2.0 - q) ** 3, 0.0))
    dw = np.where(inner, -3.0 * q + 2.25 * q * q, np.where(outer, -0.75 * (2.0 - q) ** 2, 0.0))
    return CUBIC_SIGMA_2D * w, CUBIC_SIGMA_2D * dw


def pairs_within(x, radius, chunk=512):
    """All ordered pairs (i, j), self pairs included, with |x_i - x_j| < radius, found by rows of
    ``chunk`` points at a time (O(N^2) work, O(chunk N) memory: fine to ~10^4 points).

    :returns: ``(i, j, r)``: index arrays and the distances.
    """
    n = len(x)
    I, J, R = [], [], []
    for s in range(0, n, chunk):
        e = min(n, s + chunk)
        d2 = (x[s:e, None, 0] - x[None, :, 0]) ** 2 + (x[s:e, None, 1] - x[None, :, 1]) ** 2
        ii, jj = np.nonzero(d2 < radius * radius)
        I.append(ii + s)
        J.append(jj)
        R.append(np.sqrt(d2[ii, jj]))
    return np.concatenate(I), np.concatenate(J), np.concatenate(R)


def sph_estimate(x, h, m, rho, f, profile=cubic_profile, kappa=CUBIC_KAPPA):
    """The SPH estimate f_i = sum_j (m_j/rho_j) f_j [W(x_ij, h_i) + W(x_ij, h_j)] / 2, self included,
    with W(r, h) = w(r/h)/h^2 in 2D (the gather-scatter average of method.md 10.1).

    :arg x: positions (n, 2); ``h``, ``m``, ``rho``, ``f``: per particle (n,). Here ``h`` is the
        solver's scalar mesh h (n_h sqrt(V_i)); the talk used the ASPH ideal H.
    """
    i, j, r = pairs_within(x, kappa * float(np.max(h)))
    Wi = profile(r / h[i])[0] / h[i] ** 2
    Wj = profile(r / h[j])[0] / h[j] ** 2
    return np.bincount(i, weights=(m / rho * f)[j] * 0.5 * (Wi + Wj), minlength=len(x))


def _lattice_psi(n, profile=cubic_profile, kappa=CUBIC_KAPPA):
    """sqrt(sum |w'(|eta|)|) over the 2D lattice of spacing 1/n in eta, origin excluded, for each n."""
    out = []
    for nn in np.atleast_1d(n):
        k = int(np.ceil(kappa * nn)) + 1
        a = np.arange(-k, k + 1) / nn
        q = np.hypot(*np.meshgrid(a, a)).ravel()
        q = q[(q > 0) & (q < kappa)]
        out.append(np.sqrt(np.abs(profile(q)[1]).sum()))
    return np.array(out)


def sph_ideal_h(x, h0, nperh, hmin=1e-4, hmax=10.0, tol=1e-4, maxit=100, profile=cubic_profile,
                kappa=CUBIC_KAPPA):
    """The neighbour-based scalar SPH ideal h of method.md 8.3 (Spheral's SPHSmoothingScale, no
    ghosts, one material), iterated from ``h0`` to a relative change below ``tol``: the zeroth
    moment psi_i = sqrt(sum_{j != i} |w'(|x_ij|/h_i)|) is converted to an effective n_i by the lattice
    table, s = clamp(n_h/n_i, 1/4, 4), a = 0.4(1 + s^2) (s < 1) or 0.4(1 + 1/s^3), and
    h <- clamp(h(1 - a + a s), hmin, hmax). The talk iterated the tensor (ASPH) version of this; the
    scalar one is a diagnostic here (``--sph-ideal-h``), not what the solver uses.

    :returns: ``(h, iterations)``.
    """
    ntab = np.linspace(0.25, 4.0 * nperh, 800)
    ptab = _lattice_psi(ntab, profile, kappa)  # increasing in n
    h = np.array(h0, dtype=float)
    for it in range(1, maxit + 1):
        i, j, r = pairs_within(x, kappa * float(h.max()))
        keep = i != j
        i, j, r = i[keep], j[keep], r[keep]
        psi = np.sqrt(np.bincount(i, weights=np.abs(profile(r / h[i])[1]), minlength=len(x)))
        n_i = np.interp(psi, ptab, ntab)
        s = np.clip(nperh / np.maximum(n_i, 1e-30), 0.25, 4.0)
        a = np.where(s < 1.0, 0.4 * (1.0 + s * s), 0.4 * (1.0 + 1.0 / s ** 3))
        hnew = np.clip(h * (1.0 - a + a * s), hmin, hmax)
        change = np.max(np.abs(hnew / h - 1.0))
        h = hnew
        if change < tol:
            break
    return h, it


def boundary_distance(x):
    """Distance of the points (n, 2) to the boundary of the unit square."""
    lo, hi = np.asarray(DOMAIN[0]), np.asarray(DOMAIN[1])
    return np.minimum(x - lo, hi - x).min(axis=1)


def estimates(solver, name):
    """The three estimates of field ``name`` on the particles of ``solver``.

    :returns: a dict with ``f`` and ``grad`` (exact), ``fhat`` ({method: (n,)}) and ``ghat``
        ({"SVPH": (n, 2), "SVPH+RK": (n, 2)}).
    """
    x, h, m, rho = (solver.field(k) for k in ("x", "h", "m", "rho"))
    f, grad = field_values(name, x)
    out = {"f": f, "grad": grad, "fhat": {}, "ghat": {}}
    out["fhat"]["SPH"] = sph_estimate(x, h, m, rho, f)
    for method, rk in (("SVPH", False), ("SVPH+RK", True)):
        out["fhat"][method], out["ghat"][method] = solver.interpolate(f, rk=rk)
    return out


def error_rows(solver, ideal_h_nperh=None):
    """One row per (field, method): max and mean |f_hat - f|, max |grad_hat - grad| (None for SPH),
    and the per-particle errors (for the plots). With ``ideal_h_nperh`` (n_h), a row
    "SPH, ideal h" follows each SPH row: SPH with :func:`sph_ideal_h` instead of the mesh h."""
    rows = []
    if ideal_h_nperh is not None:
        x, h, m, rho = (solver.field(k) for k in ("x", "h", "m", "rho"))
        hid, _ = sph_ideal_h(x, h, ideal_h_nperh)
    for name in FIELDS:
        est = estimates(solver, name)
        if ideal_h_nperh is not None:
            est["fhat"]["SPH, ideal h"] = sph_estimate(x, hid, m, rho, est["f"])
        for method in est["fhat"]:
            err = np.abs(est["fhat"][method] - est["f"])
            gerr = None
            if method in est["ghat"]:
                gerr = float(np.max(np.linalg.norm(est["ghat"][method] - est["grad"], axis=1)))
            rows.append({"field": name, "method": method, "max": float(err.max()),
                         "mean": float(err.mean()), "grad_max": gerr, "err": err})
    return rows


def _fmt(v):
    if v is None:
        return "—"
    return "0" if v == 0.0 else f"{v:.2e}"


def markdown_table(rows, caption):
    """The rows as a Markdown table headed by ``caption``."""
    lines = [caption, "",
             "| field | method | max \\|f̂ − f\\| | mean \\|f̂ − f\\| | max \\|∇f̂ − ∇f\\| |",
             "|---|---|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['field']} | {r['method']} | {_fmt(r['max'])} | {_fmt(r['mean'])} | {_fmt(r['grad_max'])} |")
    return "\n".join(lines)


def plot_field(solver, rows, name, path, floor=1e-16, decades=6.0, dpi=80):
    """One PNG for field ``name``: a row of three panels (SPH, SVPH, SVPH+RK), the particles coloured
    by log10 |error| on a colour scale shared by the panels (at most ``decades`` wide below the
    largest error; smaller errors, e.g. round-off, take the lowest colour; exact zeros count as
    ``floor``), the Voronoi cells drawn faintly, the max error in the titles."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    x = solver.field("x")
    verts, cells = solver.cell_polygons()
    polys = [verts[c] for c in cells]
    sel = [r for r in rows if r["field"] == name and r["method"] in METHODS]
    logs = {r["method"]: np.log10(np.maximum(r["err"], floor)) for r in sel}
    vmax = max(v.max() for v in logs.values())
    vmin = min(v.min() for v in logs.values())
    vmax = max(vmax, vmin + 1.0)
    extend = "neither"
    if vmin < vmax - decades:  # keep the structure of the larger errors visible; round-off saturates
        vmin, extend = vmax - decades, "min"
    fig, axes = plt.subplots(1, 3, figsize=(11.0, 3.9), constrained_layout=True)
    for ax, r in zip(axes, sel):
        ax.add_collection(PolyCollection(polys, facecolors="none", edgecolors="0.8", linewidths=0.4))
        sc = ax.scatter(x[:, 0], x[:, 1], c=logs[r["method"]], s=16, cmap="viridis", vmin=vmin, vmax=vmax,
                        edgecolors="none")
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_aspect("equal")
        ax.set_xticks([0, 0.5, 1])
        ax.set_yticks([0, 0.5, 1])
        exact = " (exact)" if r["max"] == 0.0 else ""
        ax.set_title(f"{r['method']}: max |err| = {_fmt(r['max'])}{exact}", fontsize=10)
    cb = fig.colorbar(sc, ax=list(axes), shrink=0.9, extend=extend)
    cb.set_label("log10 |error|")
    fig.suptitle(f"{name} field, N = {len(x)} random points, n_h = {solver_nperh(solver)}, cubic B-spline, mesh h",
                 fontsize=11)
    _save_png(fig, path, dpi)
    plt.close(fig)


def _save_png(fig, path, dpi):
    """Save ``fig`` as a PNG, reduced to a 256-colour palette when Pillow is there (about 4x smaller)."""
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    try:
        from PIL import Image
    except ImportError:
        pathlib.Path(path).write_bytes(buf.getvalue())
        return
    buf.seek(0)
    with Image.open(buf) as im:
        im.convert("RGB").quantize(colors=256, method=Image.Quantize.FASTOCTREE,
                                   dither=Image.Dither.NONE).save(path, optimize=True)


def solver_nperh(solver):
    """n_h as recovered from the solver's h = n_h sqrt(V) (for the figure titles)."""
    h, vol = solver.field("h"), solver.field("vol")
    return f"{np.median(h / np.sqrt(vol)):.3g}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, nargs="*", default=[], help="also tabulate larger sets of these sizes")
    ap.add_argument("--distribution", default="random", choices=["random", "quantised", "jittered", "lattice"],
                    help="distribution of the larger sets (default random; lattices need a square N)")
    ap.add_argument("--seed", type=int, help="-svph_points_seed (default: the scene's, the talk's 14892042)")
    ap.add_argument("--outdir", default=str(ROOT / "docs"), help="where the PNGs go (default docs/)")
    ap.add_argument("--no-plots", action="store_true", help="only print the tables")
    ap.add_argument("--sph-ideal-h", action="store_true",
                    help="add a row 'SPH, ideal h': SPH with the iterated neighbour-based scalar ideal h "
                         "(method.md 8.3; closer to the talk's ASPH H) instead of the mesh h")
    args = ap.parse_args(argv)
    extra = {} if args.seed is None else {"svph_points_seed": args.seed}
    nperh = TALK_OPTIONS["svph_nperh"] if args.sph_ideal_h else None

    t0 = time.perf_counter()
    with svph.Solver(scene_options(**extra)) as s:
        rows = error_rows(s, nperh)
        print(markdown_table(rows, f"N = {s.n_local}: the talk's 20 x 20 quantised random set, n_h = 2, cubic "
                                   "B-spline, mesh h = n_h sqrt(V) for all three estimates"))
        if not args.no_plots:
            out = pathlib.Path(args.outdir)
            out.mkdir(parents=True, exist_ok=True)
            for name in FIELDS:
                path = out / f"interp-{name}.png"
                plot_field(s, rows, name, path)
                print(f"wrote {path} ({path.stat().st_size // 1024} kB)", file=sys.stderr)
    for n in args.n:
        with svph.Solver(scene_options(n, args.distribution, **extra)) as s:
            print()
            print(markdown_table(error_rows(s, nperh), f"N = {s.n_local}: {args.distribution} points, n_h = 2, cubic "
                                                "B-spline, mesh h"))
    print(f"({time.perf_counter() - t0:.1f} s)", file=sys.stderr)


if __name__ == "__main__":
    main()
