"""The runs behind README's "Headline numbers" table: each row's scene for each method, with the
report members the row quotes (errors against the exact solution, diagnostics, steps, wall time).

    make headline [HEADLINE="sod-1d gresho-2d"]
    PYTHONPATH=python $(PYTHON) tests/bench/headline.py [ROW ...] [--jobs 1] [--out out/headline.jsonl]

($(PYTHON): the interpreter that has petsc4py, the Makefile's PYTHON.) Prints one markdown row per run and
appends the reports to --out. Errors, steps and diagnostics are exact; the wall times need a quiet
machine (one run at a time). The studies rows (orders, error at equal run time) come from `make studies`,
the cost rows from `make bench-2d` / `make bench-tess` / `make bench-mpi`. Rows: """
import argparse
import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
from svph.runner import run  # noqa: E402

SPH = ("-svph_method_type", "sph")
# row: (options file, extra options, {method label: options}, the report members the row quotes)
ROWS = {
    "sod-1d": ("sod-1d.opts", (), {"svph": (), "sph": SPH},
               ["errors.rho.L1", "conservation.energy_rel", "steps", "wall_s"]),
    "noh-planar-1d": ("noh-planar-1d.opts", (), {"svph": (), "sph": SPH},
                      ["diagnostics.plateau_mean", "diagnostics.shock_position", "errors.rho.L1", "steps"]),
    "sod-talk-1d": ("sod-talk-1d.opts", (), {"svph": (), "sph": SPH}, ["diagnostics.contact_pressure_dev_max"]),
    "sod-2d": ("sod-2d.opts", (), {"svph": (), "sph": SPH}, ["errors.rho.L1", "steps", "wall_s"]),
    "noh-cyl-2d-paved": ("noh-cyl-2d-paved.opts", (), {"svph tensor": ("-svph_visc_type", "tensor"), "svph": (), "sph": SPH},
                         ["diagnostics.shock_radius", "diagnostics.plateau_mean", "diagnostics.shock_radius_sector_spread",
                          "errors.rho.L1", "steps", "wall_s"]),
    "sedov-cyl-2d": ("sedov-cyl-2d.opts", (), {"svph": (), "sph": SPH},
                     ["diagnostics.peak_radius", "errors.rho.L1", "steps", "wall_s"]),
    "triple-point-2d": ("triple-point-2d.opts", (), {"svph": (), "sph": SPH},
                        ["diagnostics.interface_overlap", "steps", "wall_s"]),
    "leblanc-1d": ("leblanc-1d.opts", (), {"svph": (), "svph adiabatic": ("-svph_energy_split", "adiabatic"), "sph": SPH},
                   ["errors.rho.L1", "steps"]),
    "vacuum-1d": ("vacuum-1d.opts", (), {"svph": (), "sph": SPH}, ["errors.rho.L1"]),
    "toro2-1d": ("toro2-1d.opts", (), {"svph": (), "sph": SPH}, ["errors.rho.L1"]),
    "toro3-1d": ("toro3-1d.opts", (), {"svph": (), "sph": SPH}, ["errors.rho.L1"]),
    "sedov-planar-point-1d": ("sedov-planar-point-1d.opts", (), {"svph": (), "sph": SPH}, ["errors.rho.L1"]),
    "sedov-cyl-point-2d": ("sedov-cyl-point-2d.opts", (), {"svph": (), "sph": SPH}, ["errors.rho.L1", "steps"]),
    "gresho-2d": ("gresho-2d.opts", ("-svph_gresho_nx", 30), {"svph": (), "sph": SPH, "asph": ("-svph_method_type", "asph")},
                  ["diagnostics.L1_vphi", "steps", "wall_s"]),
}
__doc__ += ", ".join(ROWS) + "."


def member(rep, path):
    v = rep
    for k in path.split("."):
        if not isinstance(v, dict) or k not in v:
            return None
        v = v[k]
    return v


def fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    return "—" if v is None else str(v)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("rows", nargs="*", default=list(ROWS), help="rows to run (default all)")
    ap.add_argument("--out", default=str(ROOT / "out" / "headline.jsonl"), help="every run's report, one JSON line")
    ap.add_argument("--timeout", type=float, default=1800)
    a = ap.parse_args(argv)
    for name in a.rows:
        if name not in ROWS:
            ap.error(f"no row {name!r}: {', '.join(ROWS)}")
    out = pathlib.Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    print("| scene | method | quoted members | outcome |")
    print("|---|---|---|---|")
    status = 0
    with out.open("a") as log:
        for name in a.rows:
            opts, extra, methods, members = ROWS[name]
            for label, mopts in methods.items():
                r = run(*extra, *mopts, options_file=opts, check=False, timeout=a.timeout, tag=f"{name}-{label}")
                rep = r.report or {}
                ok = r.returncode == 0 and bool(rep)
                status |= not ok
                vals = ", ".join(f"{m.split('.')[-1] if m.startswith('diag') else m} {fmt(member(rep, m))}" for m in members)
                print(f"| {name} | {label} | {vals} | {'t_final' if ok else 'failed: ' + (r.stderr or '').strip()[-200:]} |", flush=True)
                log.write(json.dumps({"row": name, "method": label, "options": [opts, *map(str, extra), *map(str, mopts)],
                                      "returncode": r.returncode, "report": rep}) + "\n")
    return status


if __name__ == "__main__":
    sys.exit(main())
