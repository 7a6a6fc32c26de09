"""The stiff/extreme battery (docs/stiff.md): each options/<scene>.opts for svph and sph (and svph
without the contact limiter), one table row per run: L1(rho), L1(eps) against the exact solution,
steps, wall time, energy drift, or the error that stopped the run.

    SVPH_BUILD_DIR=build /usr/bin/python3 tests/bench/stiff_battery.py [--only toro1-1d ...] [--np 1]
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python"))
from svph.runner import run  # noqa: E402

SCENES = ["toro1-1d", "toro2-1d", "toro3-1d", "toro4-1d", "toro5-1d", "vacuum-1d", "leblanc-1d", "leblanc-em-1d",
          "wc-blast-1d", "noh-planar-1000-1d", "sedov-planar-point-1d", "sedov-cyl-point-2d", "blast-2d"]
AS_IT_WAS = ("-svph_contact_limiter", 0, "-svph_void_gap_ratio", 0, "-svph_visc_opening", -1, "-svph_energy_split_cap", 0, "-ts_svph_positive_predictor", "false")  # before docs/stiff.md
VARIANTS = {"svph": (), "svph, as it was": AS_IT_WAS, "sph": ("-svph_method_type", "sph")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", default=SCENES)
    ap.add_argument("--timeout", type=float, default=900)
    ap.add_argument("--all", action="store_true", help="also the 2D scenes as they were (slow)")
    a = ap.parse_args()
    print("| scene | method | L1(rho) | L1(eps) | steps | wall s | energy drift | outcome |")
    print("|---|---|---|---|---|---|---|---|")
    two_d = {"sedov-cyl-point-2d", "blast-2d"}
    for sc in a.only:
        for name, extra in VARIANTS.items():
            if sc in two_d and name == "svph, as it was" and not a.all:
                continue
            r = run(*extra, options_file=f"{sc}.opts", check=False, timeout=a.timeout, tag=sc)
            if r.returncode == 0 and r.report:
                rep = r.report
                e, d = rep["errors"], rep.get("diagnostics") or {}
                l1 = (f"{e['rho']['L1']:.3e} | {e['eps']['L1']:.3e}" if e["rho"] else
                      f"peak {d.get('density_peak', 0):.3f} at x = {d.get('density_peak_x', 0):.4f} | ")
                print(f"| {sc} | {name} | {l1} | {rep['steps']} | {rep['wall_s']:.2f} "
                      f"| {rep['conservation']['energy_rel']:.1e} | t_final |", flush=True)
            else:
                print(f"| {sc} | {name} | | | | | | stopped: {r.error_message[:160]} |", flush=True)


if __name__ == "__main__":
    main()
