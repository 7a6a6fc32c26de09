"""The Kelvin-Helmholtz shear layer (options/kh-2d.opts, McNally et al. 2012): the seeded mode's amplitude
against time for each method, from one run per method advanced in chunks (svph.Solver.solve(t_final=...)),
with the run's wall time; a figure and a JSON of the curves.

    PYTHONPATH=python $(PYTHON) tests/bench/kh_growth.py [--nx 64] [--methods svph sph asph]
        [--runs svph:64 sph:64 sph:128] [--t-final 1.5] [--dt-out 0.05] [--out docs/kh-growth.png]
        [--reuse docs/kh-growth.json]

Prints, per method: the amplitude at each output time, the e-folding rate of the early growth (a
least-squares fit of ln M over the times where M is between 1.5x and 5x its start), the peak amplitude
and its time, the mixed-mass fraction at the end, steps and wall time."""
import argparse
import json
import math
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import svph  # noqa: E402


def growth(method, nx, t_final, dt_out, extra=None):
    opts = svph.parse_options_file(str(ROOT / "options" / "kh-2d.opts"))
    opts.update({"svph_method_type": method, "svph_kh_nx": nx, "ts_max_time": t_final})
    opts.update(extra or {})
    ts, amp, mixed = [], [], []
    wall0 = time.perf_counter()
    with svph.Solver(opts) as s:
        r = None
        for k in range(int(round(t_final / dt_out)) + 1):
            if k:
                s.solve(t_final=min(k * dt_out, t_final))
            else:
                s.solve(steps=0)
            r = s.report()
            d = r["diagnostics"]
            ts.append(s.time)
            amp.append(d["mode_amplitude"])
            mixed.append(d["mixed_mass_fraction"])
        steps, wall = s.steps, r["wall_s"]
    return {"method": method, "nx": nx, "t": ts, "amplitude": amp, "mixed": mixed, "steps": steps, "wall_s": wall,
            "process_s": time.perf_counter() - wall0, "sheet_growth_rate": r["diagnostics"]["sheet_growth_rate"]}


def early_rate(run):
    t, a = np.array(run["t"]), np.array(run["amplitude"])
    sel = (a > 1.5 * a[0]) & (a < 5 * a[0]) & (np.maximum.accumulate(a) == a)
    if sel.sum() < 2:
        return float("nan")
    return float(np.polyfit(t[sel], np.log(a[sel]), 1)[0])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--nx", type=int, nargs="+", default=[64])
    ap.add_argument("--methods", nargs="+", default=["svph", "sph", "asph"])
    ap.add_argument("--runs", nargs="+", default=None, metavar="METHOD:NX",
                    help="explicit runs (e.g. svph:64 sph:64 sph:128) instead of --methods x --nx")
    ap.add_argument("--reuse", default=None, help="a JSON written by an earlier call: its runs are kept, not rerun")
    ap.add_argument("--t-final", type=float, default=1.5)
    ap.add_argument("--dt-out", type=float, default=0.05)
    ap.add_argument("--out", default=None, help="figure (PNG); the curves go to the same name with .json")
    a = ap.parse_args(argv)
    runs = []
    todo = [(r.split(":")[0], int(r.split(":")[1])) for r in a.runs] if a.runs else [(m, nx) for nx in a.nx for m in a.methods]
    old = {(r["method"], r["nx"]): r for r in json.loads(pathlib.Path(a.reuse).read_text())} if a.reuse else {}
    for m, nx in todo:
        run = old.get((m, nx))
        if run is None:
            run = growth(m, nx, a.t_final, a.dt_out)
            run["early_rate"] = early_rate(run)
            k = int(np.argmax(run["amplitude"]))
            run["peak"], run["t_peak"] = run["amplitude"][k], run["t"][k]
        runs.append(run)
        print(f"{m:5s} nx {nx:4d}: steps {run['steps']:6d}  wall {run['wall_s']:8.2f} s  early e-folding rate "
              f"{run['early_rate']:.3f} (sheet {run['sheet_growth_rate']:.3f})  peak M {run['peak']:.4f} at t = "
              f"{run['t_peak']:.2f}  M(t_final) {run['amplitude'][-1]:.4f}  mixed {run['mixed'][-1]:.4f}", flush=True)
        print("      M(t): " + " ".join(f"{t:.2f}:{v:.4f}" for t, v in zip(run["t"], run["amplitude"])), flush=True)
    if a.out:
        out = pathlib.Path(a.out)
        out.with_suffix(".json").write_text(json.dumps(runs, indent=1))
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
        for run in runs:
            lab = f"{run['method']} {run['nx']}$^2$ ({run['wall_s']:.0f} s)"
            ax[0].semilogy(run["t"], run["amplitude"], marker=".", label=lab)
            ax[1].plot(run["t"], run["mixed"], marker=".", label=lab)
        t = np.linspace(0, a.t_final, 50)
        a0 = runs[0]["amplitude"][0]
        ax[0].semilogy(t, a0 * np.exp(runs[0]["sheet_growth_rate"] * t), "k:", label="vortex sheet, $e^{\\sigma t}$ (upper bound)")
        ax[0].set_ylim(a0 / 2, 1.0)
        ax[0].set_xlabel("t")
        ax[0].set_ylabel("mode amplitude M (McNally et al. 2012 eq. 13)")
        ax[1].set_xlabel("t")
        ax[1].set_ylabel("mixed mass fraction")
        for x in ax:
            x.grid(alpha=0.3)
            x.legend(fontsize=8)
        fig.suptitle("Kelvin-Helmholtz shear layer (options/kh-2d.opts)")
        fig.tight_layout()
        fig.savefig(out, dpi=110)
        print(f"wrote {out} and {out.with_suffix('.json')}")


if __name__ == "__main__":
    main()
