"""The SVPH time-step length scales side by side (docs/timestep.md): each scene run with svph for each
-svph_dt_length (and cfl, and TS svph predictor) of the matrix, and with sph, one JSON line per run:
steps, wall time, L1 errors, the scene's diagnostics, the candidates that set the votes, or the error
that stopped the run.

    SVPH_BUILD_DIR=build /usr/bin/python3 tests/bench/dt_lengths.py [--scenes sod-1d ...] [--out runs.jsonl]
        [--variants spheral:0.5 face:0.5 face:0.75:midpoint sph:0.5]

A variant is LENGTH:CFL[:PREDICTOR] (svph) or sph:CFL / asph:CFL; --table FILE.jsonl prints the
markdown table of a finished run file.
"""
import argparse
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python"))
from svph.runner import run  # noqa: E402

SCENES = {  # scene: (options file, extra options)
    "sod-1d": ("sod-1d.opts", ()),
    "noh-planar-1d": ("noh-planar-1d.opts", ()),
    "sod-2d": ("sod-2d.opts", ()),
    "noh-cyl-2d-paved": ("noh-cyl-2d-paved.opts", ()),
    "noh-cyl-2d-lattice": ("noh-cyl-2d-lattice.opts", ()),
    "sedov-cyl-2d": ("sedov-cyl-2d.opts", ()),
    "gresho-2d": ("gresho-2d.opts", ()),
    "triple-point-quick": ("triple-point-2d.opts", ("-svph_triplepoint_refine", 0.5, "-ts_max_time", 1)),
}
DEFAULT_VARIANTS = ["spheral:0.5", "volume:0.5", "face:0.5", "inradius:0.5", "h:0.5", "signal:0.5", "face:0.35",
                    "face:0.5:midpoint", "face:0.75:midpoint", "sph:0.5"]
# the scene's figures of merit, printed in the table when the report has them
DIAG = ["shock_position", "plateau_mean", "plateau_std_over_mean", "shock_radius", "shock_radius_sector_spread",
        "peak_radius", "L1_vphi", "x_contact", "shock_x_top", "shock_x_bottom"]


def variant_args(v):
    f = v.split(":")
    if f[0] in ("sph", "asph"):
        return ("-svph_method_type", f[0], "-svph_cfl", f[1])
    args = ("-svph_method_type", "svph", "-svph_dt_length", f[0], "-svph_cfl", f[1])
    if len(f) > 2:
        args += ("-ts_svph_predictor", f[2])
    return args


def one(scene, v, timeout):
    opts, extra = SCENES.get(scene, (f"{scene}.opts", ()))  # any options/<scene>.opts (the stiff battery)
    r = run(*extra, *variant_args(v), options_file=opts, check=False, timeout=timeout, tag="dt")
    row = {"scene": scene, "variant": v}
    if r.returncode == 0 and r.report:
        rep = r.report
        e = rep["errors"]
        row.update(steps=rep["steps"], wall_s=rep["wall_s"], energy_rel=rep["conservation"]["energy_rel"],
                   L1_rho=e["rho"]["L1"] if e.get("rho") else None, L1_v=e["v"]["L1"] if e.get("v") else None,
                   time_step=rep.get("time_step"), retries=rep["domain_retries"],
                   diagnostics={k: x for k, x in (rep.get("diagnostics") or {}).items() if isinstance(x, (int, float))})
    else:
        row["error"] = r.error_message[:300]
    return row


def fmt(x, spec=".3g"):
    return "" if x is None else format(x, spec)


def table(rows):
    print("| scene | variant | steps | wall s | L1(rho) | L1(v) | figures of merit | votes set by | outcome |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if "error" in r:
            print(f"| {r['scene']} | {r['variant']} | | | | | | | stopped: {r['error'][:120]} |")
            continue
        d = r["diagnostics"]
        fom = ", ".join(f"{k} {d[k]:.4g}" for k in DIAG if k in d)
        lim = ", ".join(f"{k} {n}" for k, n in (r["time_step"] or {}).get("limited_by", {}).items() if n)
        print(f"| {r['scene']} | {r['variant']} | {r['steps']} | {r['wall_s']:.2f} | {fmt(r['L1_rho'], '.4g')} "
              f"| {fmt(r['L1_v'], '.4g')} | {fom} | {lim} | t_final{', %d retries' % r['retries'] if r['retries'] else ''} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", nargs="*", default=list(SCENES), help="names of SCENES or of any options/NAME.opts")
    ap.add_argument("--variants", nargs="*", default=DEFAULT_VARIANTS)
    ap.add_argument("--out", default=None, help="append one JSON line per run to this file")
    ap.add_argument("--table", default=None, help="print the table of a run file and stop")
    ap.add_argument("--timeout", type=float, default=1800)
    a = ap.parse_args()
    if a.table:
        table([json.loads(x) for x in open(a.table) if x.strip()])
        return
    rows = []
    for sc in a.scenes:
        for v in a.variants:
            row = one(sc, v, a.timeout)
            rows.append(row)
            if a.out:
                with open(a.out, "a") as f:
                    f.write(json.dumps(row) + "\n")
            print(json.dumps(row), flush=True)
    table(rows)


if __name__ == "__main__":
    main()
