#!/usr/bin/python3
"""The talk's 2D figures and the relaxation experiment, from runs of the ``svph`` executable.

Figures (PNGs written to ``--docs``, default ``docs/``):

* ``noh-cyl-maps.png``    cylindrical Noh (50 x 50, t = 0.6) density maps: the Voronoi cells filled by rho,
                          rows paved / lattice, columns SVPH scalar (MG) / SVPH tensor / SPH (MG).
* ``noh-cyl-radial.png``  the same runs as rho(r) scatter plots against the exact Noh solution
                          (rho = 16 for r < t/3, 1 + t/r outside, gamma 5/3); report numbers in the titles.
* ``noh-cyl-relax.png``   the relaxation experiment: lattice SVPH (scalar MG viscosity) with centroidal
                          relaxation -svph_fcentroidal 0.005 vs 0, the cells near the origin coloured by the
                          cell irregularity |c - x| / sqrt(V) (c the cell centroid, x its generator, V its area).
* ``triple-point.png``    the triple point (options/triple-point-2d.opts; SPH and SVPH with the file's f_c = 0.005,
                          t = 3.5 and 7): the cells filled by log10 rho and by material. A run that stops early
                          (a domain error: failure.json) is shown at the last tenth before its stop.
* ``triple-point-relax.png`` the relaxation experiment on the triple point: SVPH with f_c = 0 vs 0.005, the cells
                          coloured by |c - x| / sqrt(V) around the roll-up at t = 3.5 and at the right wall at
                          t = 4.6 (just before the f_c = 0 run stops, particle 1591 circled); the runs to 7 say
                          how far each setting gets.

Every run is cached in ``--out`` (the JSON report, the particle CSV and the final Voronoi VTU), so a second
call only redraws; ``--force`` reruns. At most ``--jobs`` (default 2) runs at a time. A table of all the
numbers is printed at the end (and written as ``--out``/numbers.json).

    SVPH_BUILD_DIR=b /usr/bin/python3 tests/bench/talk_figures.py --out out/talk2d [--only noh relax triple triple-relax]
"""
import argparse
import concurrent.futures
import json
import os
import pathlib
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import meshio  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
from svph import runner  # noqa: E402

T_NOH, GAMMA = 0.6, 5.0 / 3.0


# ----------------------------------------------------------------------------------------------- runs
class Run:
    """One svph run: options file + extra options, cached under out/name."""

    def __init__(self, name, opts, extra=(), label=None, allow_fail=False):
        self.name, self.opts, self.extra, self.label = name, opts, list(extra), label or name
        self.allow_fail = allow_fail  # a run that may stop early: its failure (failure.json) is its result

    def files(self, out):
        d = pathlib.Path(out) / self.name
        return d, d / "run.json", d / "run.csv", d / "cells"  # (svph.runner's TAG.json / TAG.csv, tag "run")

    def done(self, out):
        d, rep, csv, _ = self.files(out)
        if self.allow_fail and (d / "failure.json").exists():
            return True
        return rep.exists() and csv.exists() and self.final_vtu(out) is not None

    def failure(self, out):
        """None, or {rc, t, step, message} of a run that stopped (allow_fail)."""
        f = self.files(out)[0] / "failure.json"
        return json.loads(f.read_text()) if f.exists() else None

    def final_vtu(self, out):
        d = self.files(out)[0]
        v = sorted(d.glob("cells_*.vtu"))
        return v[-1] if v else None

    def execute(self, exe, out, force=False):
        d, rep, csv, prefix = self.files(out)
        if self.done(out) and not force:
            return f"{self.name}: cached"
        d.mkdir(parents=True, exist_ok=True)
        for f in [*d.glob("cells_*.vtu"), d / "failure.json"]:
            f.unlink(missing_ok=True)
        t0 = time.time()
        r = runner.run(*self.extra, "-svph_voronoi_vtu", prefix, options_file=ROOT / "options" / self.opts, cwd=d, tag="run",
                       csv=True, check=False, build=pathlib.Path(exe).parent, timeout=None)
        (d / "log.txt").write_text(" ".join(r.cmd) + "\n" + r.stdout + "\n" + r.stderr)
        try:
            runner.check_result(r)
        except runner.RunError:
            if self.allow_fail:
                fail = parse_failure(r.stdout + "\n" + r.stderr)
                fail.update(rc=r.returncode, wall_s=r.wall_s)
                (d / "failure.json").write_text(json.dumps(fail, indent=1))
                return f"{self.name}: stopped at t = {fail.get('t')} after {r.wall_s:.0f} s: {fail.get('message')}"
            return f"{self.name}: FAILED (rc {r.returncode}), see {d / 'log.txt'}"
        return f"{self.name}: ran in {time.time() - t0:.0f} s"

    # results
    def report(self, out):
        return json.loads(self.files(out)[1].read_text())

    def particles(self, out):
        return np.atleast_1d(np.genfromtxt(self.files(out)[2], delimiter=",", names=True))

    def cells(self, out):
        """(polygons list, cell data dict) of the final VTU (the cells in file order)."""
        m = meshio.read(self.final_vtu(out))
        polys = []
        for block in m.cells:
            polys.extend(m.points[np.asarray(c), :2] for c in block.data)
        data = {k: np.concatenate(v) for k, v in m.cell_data.items()}
        return polys, data


def parse_failure(text):
    """The PETSc error of a run that stopped: the first error message line, its step and t."""
    import re
    msg = None
    for line in text.splitlines():
        if "time step collapsed" in line or ("PETSC ERROR" in line and msg is None and re.search(r"ERROR: [A-Z]", line)
                                             and "-----" not in line and "See https" not in line):
            msg = line.split("PETSC ERROR:", 1)[-1].strip()
            if "time step collapsed" in line:
                break
    out = {"message": msg}
    if msg:
        m = re.search(r"at step (\d+), t = ([0-9.eE+-]+)", msg)
        if m:
            out.update(step=int(m.group(1)), t=float(m.group(2)))
    return out


def run_all(runs, exe, out, jobs, force):
    todo = [r for r in runs if force or not r.done(out)]
    for r in runs:
        if r not in todo:
            print(f"  {r.name}: cached", flush=True)
    if not todo:
        return
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as ex:
        for msg in ex.map(lambda r: r.execute(exe, out, force), todo):
            print("  " + msg, flush=True)


# ------------------------------------------------------------------------------------------ geometry
def polygon_area_centroid(p):
    x, y = p[:, 0], p[:, 1]
    xs, ys = np.roll(x, -1), np.roll(y, -1)
    cr = x * ys - xs * y
    a = 0.5 * cr.sum()
    if abs(a) < 1e-300:
        return 0.0, p.mean(axis=0)
    return abs(a), np.array([((x + xs) * cr).sum(), ((y + ys) * cr).sum()]) / (6.0 * a)


def irregularity(polys, gen):
    """Per cell |centroid - generator| / sqrt(area)."""
    out = np.empty(len(polys))
    for k, p in enumerate(polys):
        a, c = polygon_area_centroid(p)
        out[k] = np.linalg.norm(c - gen[k]) / np.sqrt(a) if a > 0 else np.nan
    return out


def noh_exact(r, t=T_NOH):
    return np.where(r < t / 3.0, ((GAMMA + 1) / (GAMMA - 1)) ** 2, 1.0 + t / np.maximum(r, 1e-12))


def numbers(run, out):
    rep = run.report(out)
    g = rep.get("diagnostics", {})
    row = {"run": run.name, "n": rep.get("n_particles"), "wall_s": rep.get("wall_s"),
           "shock_radius": g.get("shock_radius"), "plateau_mean": g.get("plateau_mean"),
           "plateau_std_over_mean": g.get("plateau_std_over_mean"),
           "sector_spread": g.get("shock_radius_sector_spread"),
           "L1_rho": rep.get("errors", {}).get("rho", {}).get("L1")}
    return row


def fmt(v, f="{:.4g}"):
    return "-" if v is None else (f.format(v) if isinstance(v, float) else str(v))


def savefig(fig, path, dpi, colors=256):
    """PNG through a 256-colour palette (the cell maps are 3-4 times smaller than as RGBA)."""
    import io

    from PIL import Image
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="png")
    plt.close(fig)
    buf.seek(0)
    Image.open(buf).convert("RGB").quantize(colors=colors, method=Image.Quantize.MEDIANCUT).save(path, optimize=True)
    print(f"  wrote {path} ({path.stat().st_size / 1024:.0f} kB)")


def draw_cells(ax, polys, value, cmap, norm, lw=0.15, edge="k"):
    pc = PolyCollection(polys, array=value, cmap=cmap, norm=norm, edgecolors=edge, linewidths=lw)
    ax.add_collection(pc)
    return pc


# ----------------------------------------------------------------------------------------------- Noh
NOH_GRID = [  # (row label, options file), (column label, extra options)
    [("paved", "noh-cyl-2d-paved.opts"), ("lattice", "noh-cyl-2d-lattice.opts")],
    [("SVPH scalar", ["-svph_visc_type", "mg"]), ("SVPH tensor", ["-svph_visc_type", "tensor"]),
     ("SPH", ["-svph_method_type", "sph"])],
]


def noh_runs():
    runs = {}
    for seed, opts in NOH_GRID[0]:
        for col, extra in NOH_GRID[1]:
            name = f"noh-{seed}-{col.lower().replace(' ', '-')}"
            runs[(seed, col)] = Run(name, opts, extra, f"{col}, {seed}")
    return runs


def noh_figures(runs, out, docs, dpi):
    rows, cols = [s for s, _ in NOH_GRID[0]], [c for c, _ in NOH_GRID[1]]
    table = []
    # maps
    fig, axs = plt.subplots(len(rows), len(cols), figsize=(7.2, 5.0), layout="constrained", squeeze=False)
    norm = plt.Normalize(0.0, 18.0)
    for i, seed in enumerate(rows):
        for j, col in enumerate(cols):
            ax, r = axs[i, j], runs[(seed, col)]
            if not r.done(out):
                ax.set_axis_off(); ax.set_title(f"{r.label}: missing", fontsize=7)
                continue
            polys, data = r.cells(out)
            pc = draw_cells(ax, polys, data["rho"], "viridis", norm, lw=0)
            n = numbers(r, out)
            ax.set_xlim(0, 0.42); ax.set_ylim(0, 0.42); ax.set_aspect("equal")
            ax.set_title(f"{r.label}\nr_s {fmt(n['shock_radius'])}, spread {fmt(n['sector_spread'], '{:.2g}')}", fontsize=7)
            ax.tick_params(labelsize=6)
            th = np.linspace(0, np.pi / 2, 60)
            ax.plot(0.2 * np.cos(th), 0.2 * np.sin(th), "w--", lw=0.5)
    cb = fig.colorbar(pc, ax=axs, shrink=0.6)
    cb.set_label("density", fontsize=7); cb.ax.tick_params(labelsize=6)
    fig.suptitle(f"Cylindrical Noh, 50 x 50, t = {T_NOH}: Voronoi cells filled by rho (dashed: exact r_s = 0.2)", fontsize=8)
    savefig(fig, docs / "noh-cyl-maps.png", dpi)
    # radial
    fig, axs = plt.subplots(len(rows), len(cols), figsize=(7.6, 4.6), layout="constrained", squeeze=False, sharex=True, sharey=True)
    rr, sc = np.linspace(1e-3, 0.42, 400), None
    for i, seed in enumerate(rows):
        for j, col in enumerate(cols):
            ax, r = axs[i, j], runs[(seed, col)]
            if not r.done(out):
                ax.set_title(f"{r.label}: missing", fontsize=7)
                continue
            p = r.particles(out)
            rad = np.hypot(p["x"], p["y"])
            o = np.random.default_rng(0).permutation(len(rad))  # no angle drawn on top of the others
            sc = ax.scatter(rad[o], p["rho"][o], s=1.5, c=np.degrees(np.arctan2(p["y"], p["x"]))[o], cmap="coolwarm", vmin=0, vmax=90,
                            linewidths=0, alpha=0.7)
            ax.plot(rr, noh_exact(rr), "k-", lw=0.8)
            n = numbers(r, out)
            n.update(regularity(r, out)[3])
            table.append(n)
            ax.set_title(f"{r.label}: plateau {fmt(n['plateau_mean'], '{:.3g}')} ({fmt(n['plateau_std_over_mean'], '{:.2g}')}),\n"
                         f"L1 {fmt(n['L1_rho'], '{:.3g}')}, r_s {fmt(n['shock_radius'], '{:.4f}')}", fontsize=7)
            ax.set_xlim(0, 0.42); ax.set_ylim(0, 20)
            ax.tick_params(labelsize=6)
            if i == len(rows) - 1:
                ax.set_xlabel("r", fontsize=7)
            if j == 0:
                ax.set_ylabel("rho", fontsize=7)
    if sc is not None:
        cb = fig.colorbar(sc, ax=axs, shrink=0.6)
        cb.set_label("polar angle (deg)", fontsize=7); cb.ax.tick_params(labelsize=6)
    fig.suptitle(f"Cylindrical Noh, 50 x 50, t = {T_NOH}: rho(r) of every particle (coloured by angle), exact solution (black)", fontsize=8)
    savefig(fig, docs / "noh-cyl-radial.png", dpi)
    return table


# ---------------------------------------------------------------------------------------- relaxation
RELAX_F = 0.005           # the talk's value
RELAX_FS = (0.0, RELAX_F, 0.05)  # and a 10x stronger one, to see the trend


def relax_runs():
    """Lattice SVPH, scalar (MG) and tensor viscosity, f_c = 0 and RELAX_F. f_c = 0 is the file default: the same
    runs as the Noh grid's lattice SVPH scalar / tensor (shared cache)."""
    runs = {}
    for visc, vname in (("mg", "scalar"), ("tensor", "tensor")):
        runs[(vname, 0.0)] = Run(f"noh-lattice-svph-{vname}", "noh-cyl-2d-lattice.opts", ["-svph_visc_type", visc],
                                 f"SVPH {vname}, lattice, f_c = 0")
        for f in RELAX_FS[1:]:
            runs[(vname, f)] = Run(f"relax-lattice-svph-{vname}-fc{f:g}", "noh-cyl-2d-lattice.opts",
                                   ["-svph_visc_type", visc, "-svph_fcentroidal", f], f"SVPH {vname}, lattice, f_c = {f:g}")
    return runs


def regularity(run, out, rs=0.2):
    """Cell irregularity |c - x| / sqrt(V): mean over all cells, inside r_s (post-shock) and outside, and the
    mean over the initial cells (irr0: the seeding's own, e.g. ring segments' centroids lie outside their
    generators)."""
    first = sorted(run.files(out)[0].glob("cells_*.vtu"))[0]
    m0 = meshio.read(first)
    p0 = [m0.points[np.asarray(c), :2] for b in m0.cells for c in b.data]
    g0 = np.concatenate(m0.cell_data["x"])[:, :2]
    irr0 = float(np.nanmean(irregularity(p0, g0)))
    polys, data = run.cells(out)
    gen = data["x"][:, :2]
    irr = irregularity(polys, gen)
    rad = np.hypot(gen[:, 0], gen[:, 1])
    inner = rad < rs
    return polys, gen, irr, {"irr0": irr0, "irr_mean": float(np.nanmean(irr)), "irr_inner": float(np.nanmean(irr[inner])),
                             "irr_outer": float(np.nanmean(irr[~inner])), "irr_max": float(np.nanmax(irr))}


def relax_figure(runs, out, docs, dpi):
    viscs = sorted({v for v, _ in runs}, key=lambda v: v != "scalar")
    fs = sorted({f for _, f in runs})
    fig, axs = plt.subplots(len(viscs), len(fs), figsize=(2.55 * len(fs) + 0.6, 2.75 * len(viscs) + 0.3), layout="constrained", squeeze=False)
    norm = plt.Normalize(0.0, 0.25)
    table, pc = [], None
    for i, v in enumerate(viscs):
        for j, f in enumerate(fs):
            ax, r = axs[i, j], runs[(v, f)]
            if not r.done(out):
                ax.set_axis_off(); ax.set_title(f"{r.label}: missing", fontsize=7)
                continue
            polys, gen, irr, reg = regularity(r, out)
            n = numbers(r, out); n["run"] = r.name if f else r.name + " (f_c 0)"; n.update(reg); table.append(n)
            pc = draw_cells(ax, polys, irr, "magma_r", norm, lw=0.2)
            ax.plot(gen[:, 0], gen[:, 1], "o", ms=0.6, mew=0, color="k")
            ax.set_xlim(0, 0.3); ax.set_ylim(0, 0.3); ax.set_aspect("equal")
            th = np.linspace(0, np.pi / 2, 60)
            ax.plot(0.2 * np.cos(th), 0.2 * np.sin(th), "c--", lw=0.6)
            ax.set_title(f"{r.label}\n|c-x|/sqrt(V) {reg['irr_mean']:.4f} (r<r_s {reg['irr_inner']:.4f})\n"
                         f"r_s {fmt(n['shock_radius'], '{:.4f}')}, plateau {fmt(n['plateau_mean'], '{:.3g}')} "
                         f"({fmt(n['plateau_std_over_mean'], '{:.2g}')}), spread {fmt(n['sector_spread'], '{:.2g}')}", fontsize=6)
            ax.tick_params(labelsize=6)
    if pc is not None:
        cb = fig.colorbar(pc, ax=axs, shrink=0.6)
        cb.set_label("|centroid - generator| / sqrt(V)", fontsize=7); cb.ax.tick_params(labelsize=6)
    fig.suptitle(f"Centroidal relaxation, lattice Noh SVPH, t = {T_NOH}: cells near the origin (dashed: r = 0.2)", fontsize=8)
    savefig(fig, docs / "noh-cyl-relax.png", 0.9 * dpi, colors=64)
    return table


# -------------------------------------------------------------------------------------- triple point
TRIPLE_OPTS = "triple-point-2d.opts"
TRIPLE_TIMES = (3.5, 7.0)
TRIPLE_METHODS = ("sph", "svph")
TRIPLE_SNAP = 3.5          # -svph_triplepoint_snapshot_time of the runs to t = 7 (the diagnostics at 3.5 in them)
TRIPLE_FC = (0.0, 0.005)   # the relaxation experiment (0.005 is the file's value)
TRIPLE_WIN = ((1.5, 4.5), (0.6, 2.6))  # the window around the triple point / roll-up at t = 3.5 (irregularity)
TRIPLE_WALL_T = 4.6        # just before the f_c = 0 run stops (t = 4.63): the cells at the right wall
TRIPLE_WALL_WIN = ((6.0, 7.0), (0.8, 2.0))
TRIPLE_WALL_ID = 1591      # the top-gas particle that crosses the right wall with f_c = 0 (options file header)
TRIPLE_DIAG = ["shock_x_top", "shock_x_bottom", "bottom_ymax", "top_ymin", "interface_overlap", "left_xmax",
               "rho_min", "rho_max", "energy_drift_rel"]


def triple_runs():
    """One run per (method, time): the file's scene (SVPH with its f_c = 0.005) with -svph_method_type and
    -ts_max_time; the runs to 7 also record the diagnostics at TRIPLE_SNAP."""
    def extra(m, t):
        return ["-svph_method_type", m, "-ts_max_time", t, *(["-svph_triplepoint_snapshot_time", TRIPLE_SNAP] if t > TRIPLE_SNAP else [])]
    return {(m, t): Run(f"triple-{m}-t{t:g}", TRIPLE_OPTS, extra(m, t), f"{m.upper()}, t = {t:g}", allow_fail=True)
            for m in TRIPLE_METHODS for t in TRIPLE_TIMES}


def triple_fallbacks(runs, out):
    """For a run that stopped early (failure.json): the same run to the last tenth before its stop, so that the
    figure shows the latest state it reaches. {key: Run}."""
    fb = {}
    for key, r in runs.items():
        fail = r.failure(out) if r.done(out) else None
        if fail is None or fail.get("t") is None:
            continue
        t = np.floor(10.0 * fail["t"] - 1e-9) / 10.0
        m = key[0]
        fb[key] = Run(f"triple-{m}-t{t:g}", TRIPLE_OPTS, ["-svph_method_type", m, "-ts_max_time", t],
                      f"{m.upper()}, t = {t:g} (stops at {fail['t']:g})")
    return fb


def triple_relax_runs():
    """SVPH with f_c = 0 and 0.005 to 3.5 and to 7 (the f_c = 0.005 runs are the figure's SVPH runs). The f_c = 0
    run to 7 may stop early (the file header: t = 4.62): that is a result, recorded in failure.json."""
    tr = triple_runs()
    runs = {}
    for f in TRIPLE_FC:
        for t in TRIPLE_TIMES:
            if f == 0.005:
                runs[(f, t)] = tr[("svph", t)]
            else:
                e = ["-svph_fcentroidal", f, "-ts_max_time", t, *(["-svph_triplepoint_snapshot_time", TRIPLE_SNAP] if t > TRIPLE_SNAP else [])]
                runs[(f, t)] = Run(f"triple-svph-fc{f:g}-t{t:g}", TRIPLE_OPTS, e, f"SVPH f_c = {f:g}, t = {t:g}", allow_fail=True)
        runs[(f, TRIPLE_WALL_T)] = Run(f"triple-svph-fc{f:g}-t{TRIPLE_WALL_T:g}", TRIPLE_OPTS,
                                       ["-svph_fcentroidal", f, "-ts_max_time", TRIPLE_WALL_T], f"SVPH f_c = {f:g}, t = {TRIPLE_WALL_T:g}",
                                       allow_fail=True)
    return runs


def triple_available():
    return (ROOT / "options" / TRIPLE_OPTS).exists()


def triple_regularity(run, out):
    """Cell irregularity |c - x|/sqrt(V) of the final cells: mean over all, per material, and in TRIPLE_WIN."""
    polys, data = run.cells(out)
    gen = data["x"][:, :2]
    irr = irregularity(polys, gen)
    mat = data["mat"]
    (x0, x1), (y0, y1) = TRIPLE_WIN
    win = (gen[:, 0] > x0) & (gen[:, 0] < x1) & (gen[:, 1] > y0) & (gen[:, 1] < y1)
    reg = {"irr_mean": float(np.nanmean(irr)), "irr_win": float(np.nanmean(irr[win])), "irr_max": float(np.nanmax(irr))}
    for k in range(3):
        reg[f"irr_mat{k}"] = float(np.nanmean(irr[mat == k]))
    # how close the generators come to the walls: the smallest gap, and that gap over sqrt(V) of its cell
    # (a square cell at a wall has 0.5), and the gap of TRIPLE_WALL_ID to the right wall
    gap = np.minimum.reduce([gen[:, 0], 7.0 - gen[:, 0], gen[:, 1], 3.0 - gen[:, 1]])
    area = np.array([polygon_area_centroid(p)[0] for p in polys])
    rel = gap / np.sqrt(area)
    reg.update(wall_gap_min=float(gap.min()), wall_gap_rel_min=float(np.nanmin(rel)))
    pid = data.get("id")
    if pid is not None and np.any(pid == TRIPLE_WALL_ID):
        q = int(np.flatnonzero(pid == TRIPLE_WALL_ID)[0])
        reg.update(p1591_gap=float(7.0 - gen[q, 0]), p1591_y=float(gen[q, 1]), p1591_gap_rel=float(rel[q]))
    return polys, gen, irr, reg


def triple_numbers(run, out):
    """Row of the table: t reached (or the failure), wall time, the diagnostics at the end and at the snapshot."""
    row = {"run": run.name}
    fail = run.failure(out)
    if fail is not None:
        row.update(status="stopped", t_end=fail.get("t"), step_end=fail.get("step"), message=fail.get("message"))
        return row
    rep = run.report(out)
    g = rep.get("diagnostics", {})
    row.update(status="ok", n=rep.get("n_particles"), wall_s=rep.get("wall_s"), t_end=rep.get("time", rep.get("t_final")),
               steps=rep.get("steps"))
    row.update({k: g.get(k) for k in TRIPLE_DIAG})
    snap = g.get("snapshot")
    if snap:
        row.update({"snap_t": snap.get("t"), **{f"snap_{k}": snap.get(k) for k in TRIPLE_DIAG}})
    return row


def triple_figure(runs, out, docs, dpi):
    """Density (log10) and material maps of the cells: rows SPH rho, SVPH rho, SPH material, SVPH material;
    columns the times (one colour scale for every density panel)."""
    from matplotlib.colors import ListedColormap
    fig, axs = plt.subplots(2 * len(TRIPLE_METHODS), len(TRIPLE_TIMES), figsize=(7.4, 6.6), layout="constrained", squeeze=False)
    table, pr, pm = [], None, None
    norm = plt.Normalize(np.log10(0.02), np.log10(5.0))
    mcmap = ListedColormap(["#d62728", "#1f77b4", "#bcbd22"])
    for i, m in enumerate(TRIPLE_METHODS):
        for k, t in enumerate(TRIPLE_TIMES):
            r = runs[(m, t)]
            a_rho, a_mat = axs[i, k], axs[len(TRIPLE_METHODS) + i, k]
            if r.done(out) and r.failure(out) is not None:
                table.append(triple_numbers(r, out))
                r = triple_fallbacks({(m, t): r}, out).get((m, t), r)
            if not r.done(out) or r.failure(out) is not None:
                for a in (a_rho, a_mat):
                    a.set_axis_off(); a.set_title(f"{r.label}: missing", fontsize=7)
                continue
            polys, data = r.cells(out)
            n = triple_numbers(r, out)
            if m == "svph":
                n.update(triple_regularity(r, out)[3])
            table.append(n)
            lrho = np.log10(data["rho"])
            pr = draw_cells(a_rho, polys, lrho, "viridis", norm, lw=0.3, edge="face")
            pm = draw_cells(a_mat, polys, data["mat"].astype(float), mcmap, plt.Normalize(-0.5, 2.5), lw=0.3, edge="face")
            for a, what in ((a_rho, f"log10 rho (rho {data['density'].min():.3g}-{data['density'].max():.3g})"),
                            (a_mat, f"material, overlap {fmt(n.get('interface_overlap'), '{:.2f}')}")):
                a.set_xlim(0, 7); a.set_ylim(0, 3); a.set_aspect("equal")
                a.set_title(f"{r.label}: {what}", fontsize=7); a.tick_params(labelsize=6)
    if pr is not None:
        cb = fig.colorbar(pr, ax=axs[:len(TRIPLE_METHODS), :], shrink=0.8, aspect=25)
        cb.set_label("log10 rho", fontsize=7); cb.ax.tick_params(labelsize=6)
        cb = fig.colorbar(pm, ax=axs[len(TRIPLE_METHODS):, :], shrink=0.8, aspect=25, ticks=[0, 1, 2])
        cb.ax.set_yticklabels(["0 left", "1 top", "2 bottom"], fontsize=6)
    fig.suptitle("Triple point (5200 particles), Voronoi cells: log10 rho (rows 1-2) and material (rows 3-4), SPH and SVPH (f_c = 0.005)", fontsize=8)
    savefig(fig, docs / "triple-point.png", 0.95 * dpi, colors=96)
    return table


def triple_relax_figure(runs, out, docs, dpi):
    """SVPH cells coloured by |c - x|/sqrt(V), f_c = 0 vs 0.005 (columns): row 1 around the roll-up at t = 3.5,
    row 2 at the right wall at TRIPLE_WALL_T (TRIPLE_WALL_ID circled); the table rows of every run (how far
    the runs to 7 get)."""
    fig, axs = plt.subplots(2, len(TRIPLE_FC), figsize=(3.3 * len(TRIPLE_FC) + 0.5, 5.6), layout="constrained", squeeze=False)
    norm = plt.Normalize(0.0, 0.3)
    table, pc = [], None
    colors = ((0, "tab:red"), (1, "tab:blue"), (2, "tab:olive"))
    for j, f in enumerate(TRIPLE_FC):
        for t in (*TRIPLE_TIMES, TRIPLE_WALL_T):
            r = runs[(f, t)]
            if not r.done(out):
                continue
            n = triple_numbers(r, out)
            n["run"] = f"{r.name} (f_c {f:g})"
            if t in (TRIPLE_SNAP, TRIPLE_WALL_T) and n["status"] == "ok":
                polys, gen, irr, reg = triple_regularity(r, out)
                n.update(reg)
                ax = axs[0 if t == TRIPLE_SNAP else 1, j]
                data = r.cells(out)[1]
                pc = draw_cells(ax, polys, irr, "magma_r", norm, lw=0.15)
                for k, c in colors:
                    sel = data["mat"] == k
                    ax.plot(gen[sel, 0], gen[sel, 1], "o", ms=0.8, mew=0, color=c)
                (x0, x1), (y0, y1) = TRIPLE_WIN if t == TRIPLE_SNAP else TRIPLE_WALL_WIN
                ax.set_xlim(x0, x1); ax.set_ylim(y0, y1); ax.set_aspect("equal")
                if t == TRIPLE_SNAP:
                    ax.set_title(f"f_c = {f:g}, t = {t:g}: |c-x|/sqrt(V) {reg['irr_mean']:.4f} all, {reg['irr_win']:.4f} here\n"
                                 f"overlap {fmt(n.get('interface_overlap'), '{:.3f}')}, shock x top {fmt(n.get('shock_x_top'), '{:.2f}')}, "
                                 f"bottom {fmt(n.get('shock_x_bottom'), '{:.2f}')}", fontsize=6.5)
                else:
                    if "p1591_gap" in reg:
                        q = int(np.flatnonzero(data["id"] == TRIPLE_WALL_ID)[0])
                        ax.plot(gen[q, 0], gen[q, 1], "o", ms=10, mfc="none", mec="lime", mew=1.5, clip_on=False, zorder=5)
                    ax.set_title(f"f_c = {f:g}, t = {t:g}: particle {TRIPLE_WALL_ID} (circled) at "
                                 f"7 - {fmt(reg.get('p1591_gap'), '{:.2g}')}\nmin wall gap/sqrt(V) "
                                 f"{reg['wall_gap_rel_min']:.3g}; |c-x|/sqrt(V) {reg['irr_mean']:.4f} all", fontsize=6.5)
                ax.tick_params(labelsize=6)
            table.append(n)
    for j, f in enumerate(TRIPLE_FC):
        r7 = runs[(f, TRIPLE_TIMES[-1])]
        fail = r7.failure(out) if r7.done(out) else None
        msg = f"the run to 7 stops at t = {fail.get('t')}" if fail is not None else ("the run to 7 reaches 7" if r7.done(out) else None)
        if msg:
            axs[0, j].text(0.02, 0.02, msg, transform=axs[0, j].transAxes, fontsize=6, color="k", bbox=dict(fc="w", ec="none", alpha=0.8))
    for a in axs.flat:
        if not a.collections:
            a.set_axis_off()
    if pc is not None:
        cb = fig.colorbar(pc, ax=axs, shrink=0.6)
        cb.set_label("|centroid - generator| / sqrt(V)", fontsize=7); cb.ax.tick_params(labelsize=6)
    fig.suptitle("Centroidal relaxation, SVPH triple point: cells coloured by irregularity (dots: generators by material)", fontsize=7.5)
    savefig(fig, docs / "triple-point-relax.png", dpi, colors=96)
    return table


# ---------------------------------------------------------------------------------------------- main
def print_table(rows):
    keys = ["run", "n", "wall_s", "shock_radius", "plateau_mean", "plateau_std_over_mean", "sector_spread", "L1_rho",
            "irr0", "irr_mean", "irr_inner", "irr_outer",
            "status", "t_end", "steps", "shock_x_top", "shock_x_bottom", "bottom_ymax", "top_ymin", "interface_overlap",
            "left_xmax", "rho_min", "rho_max", "energy_drift_rel", "irr_win", "irr_mat0", "irr_mat1", "irr_mat2",
            "snap_t", "snap_shock_x_top", "snap_shock_x_bottom", "snap_interface_overlap", "wall_gap_min",
            "wall_gap_rel_min", "p1591_gap", "p1591_y"]
    keys = [k for k in keys if any(k in r for r in rows)]
    w = [max(len(k), *(len(fmt(r.get(k))) for r in rows)) for k in keys]
    print("  ".join(k.ljust(n) for k, n in zip(keys, w)))
    for r in rows:
        print("  ".join(fmt(r.get(k)).ljust(n) for k, n in zip(keys, w)))
    for r in rows:
        if r.get("message"):
            print(f"{r['run']}: {r['message']}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="work directory for the runs (cached)")
    ap.add_argument("--docs", default=str(ROOT / "docs"), help="where the PNGs go (default docs/)")
    ap.add_argument("--build-dir", default=os.environ.get("SVPH_BUILD_DIR", str(ROOT / "b")))
    ap.add_argument("--only", nargs="*", default=["noh", "relax", "triple", "triple-relax"], choices=["noh", "relax", "triple", "triple-relax"])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--dpi", type=int, default=110)
    ap.add_argument("--force", action="store_true", help="rerun even if cached")
    ap.add_argument("--no-run", action="store_true", help="only draw from what is cached")
    args = ap.parse_args(argv)
    exe = pathlib.Path(args.build_dir) / "svph"
    out, docs = pathlib.Path(args.out), pathlib.Path(args.docs)
    out.mkdir(parents=True, exist_ok=True); docs.mkdir(parents=True, exist_ok=True)

    plan = {}
    if "noh" in args.only:
        plan["noh"] = noh_runs()
    if "relax" in args.only:
        plan["relax"] = relax_runs()
    if "triple" in args.only:
        if triple_available():
            plan["triple"] = triple_runs()
        else:
            print(f"talk_figures: options/{TRIPLE_OPTS} is missing: the triple point figure is skipped")
    if "triple-relax" in args.only and triple_available():
        plan["triple-relax"] = triple_relax_runs()
    if not args.no_run:
        allruns = list({r.name: r for d in plan.values() for r in d.values()}.values())
        print(f"talk_figures: {len(allruns)} runs in {out} (exe {exe})")
        run_all(allruns, exe, out, args.jobs, args.force)

    if "triple" in plan and not args.no_run:
        fb = triple_fallbacks(plan["triple"], out)
        if fb:
            print(f"talk_figures: {len(fb)} triple-point runs stopped early; their states before the stop:")
            run_all(list(fb.values()), exe, out, args.jobs, args.force)
    table = []
    if "noh" in plan:
        table += noh_figures(plan["noh"], out, docs, args.dpi)
    if "relax" in plan:
        table += relax_figure(plan["relax"], out, docs, args.dpi)
    if "triple" in plan:
        table += triple_figure(plan["triple"], out, docs, args.dpi)
    if "triple-relax" in plan:
        table += triple_relax_figure(plan["triple-relax"], out, docs, args.dpi)
    if table:
        print()
        print_table(table)
    (out / "numbers.json").write_text(json.dumps(table, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
