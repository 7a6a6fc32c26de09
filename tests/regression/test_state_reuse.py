"""-svph_state_reuse (SVPHEvaluateRates(), docs/timestep.md): the midpoint predictor's rates at t^n reuse the
end-of-step update of the previous step instead of tessellating the same positions again."""
import pytest


def _tess(r):
    return r.report["event_counts"]["SVPHVorBuild"]


@pytest.mark.parametrize("opts,extra", [("sod-1d.opts", ("-ts_max_steps", 40)),
                                        ("sedov-cyl-2d.opts", ("-svph_sedov_nx", 16, "-ts_max_steps", 12))])
def test_reuse_is_bitwise_and_saves_a_tessellation_per_step(run_svph, opts, extra):
    """Without void generators the state update is idempotent: the particles are byte for byte those of the
    run that always updates, and each step tessellates twice instead of three times."""
    on = run_svph(opts, *extra, csv=True)
    off = run_svph(opts, *extra, "-svph_state_reuse", 0, csv=True)
    assert on.csv.read_text() == off.csv.read_text()
    n = on.report["steps"]
    assert on.report["state_reuses"] >= n and off.report["state_reuses"] == 0
    assert _tess(off) - _tess(on) == on.report["state_reuses"], (_tess(off), _tess(on))


def test_reuse_with_voids_gives_the_same_errors(run_svph):
    """With voids the rates at t^n see the cells the end-of-step density came from (not a tessellation whose
    voids were placed with the newer smoothing tensors): not bitwise, but the same errors to 6 digits. Measured
    at 15 rings, 30 steps: L1(rho) 1.3865415 vs 1.3865424, L1(v) 0.22164849 vs 0.22164850, positions within
    1.3e-5 (the outer, void-facing particles; the inner ones within 1e-11); on the full 50-ring run L1(rho)
    0.4339218 vs 0.4339223. Energy stays exact with the reuse."""
    extra = ("-svph_noh_nr", 15, "-ts_max_steps", 30)
    on = run_svph("noh-cyl-2d-paved.opts", *extra, csv=True)
    off = run_svph("noh-cyl-2d-paved.opts", *extra, "-svph_state_reuse", 0, csv=True)
    assert on.report["state_reuses"] >= 30 and _tess(off) > _tess(on)
    for k in ("rho", "v"):
        assert on.report["errors"][k]["L1"] == pytest.approx(off.report["errors"][k]["L1"], rel=1e-6), k
    assert on.csv.read_text() != off.csv.read_text()  # the voids do see the other tensors
    assert on.report["conservation"]["energy_rel"] <= 1e-13
