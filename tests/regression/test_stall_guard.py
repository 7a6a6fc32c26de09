"""The stall guard (src/interface/stall.c) and the bounded step retries of TS svph (docs/stiff.md).

A run whose step falls -svph_dt_stall_factor (1e4) below its first step, or whose mean step over the
last 128 steps projects more than -svph_stall_steps (1e7) steps to the final time, stops with an
error naming the particle that limits dt (id, rank, position), its candidates and its state; a step
rejected -ts_svph_max_rejections (10) times stops naming the rejected particle and its rank.

The published LeBlanc tube with equal spacing (docs/stiff.md) without the contact limiter and the 1D
gap rule and with viscosity on separating faces (-svph_contact_limiter 0 -svph_void_gap_ratio 0
-svph_visc_opening -1: the method as it was) stalls at t = 0.0124: the first light particles,
pushed by the dense side's interpolated face pressure, run ahead at 4-5 (exact 0.62), the cold
particle 133 between two hot ones keeps going negative in the compatible update and every step is
halved; the guard stops it within seconds. With the limiter (the default) it finishes; a deliberately
small step bound plants the same stop on the fixed run."""
import pytest

LEBLANC = ("-svph_riemann_preset", "custom", "-svph_riemann_rho_l", 1, "-svph_riemann_p_l", 0.0666666666666667,
           "-svph_riemann_rho_r", 1e-3, "-svph_riemann_p_r", 6.666666666666667e-11, "-svph_riemann_xmin", 0,
           "-svph_riemann_xmax", 9, "-svph_riemann_x0", 3, "-svph_eos_gamma", 1.6666666666666667,
           "-ts_max_time", 6, "-svph_riemann_equal_mass", 0)
# the method as it was (docs/stiff.md), with its time step (Spheral's l = V^{1/nu}/2 and cheap predictor, docs/timestep.md)
OLD = ("-svph_contact_limiter", 0, "-svph_void_gap_ratio", 0, "-svph_visc_opening", -1, "-svph_energy_split_cap", 0, "-ts_svph_positive_predictor", "false", "-svph_dt_length", "spheral")


def test_leblanc_unlimited_stops_on_progress(run_svph):
    """Measured: stops at step 392, t = 0.012398 (mean dt 5.9e-7 over 128 steps: 1.0e7 more steps
    needed), limited by particle 134 (sound speed candidate 9.4e-4), 396 domain retries, the last one
    on particle 133 (u < 0). The run takes ~1 s; the timeout turns a hang into a failure."""
    r = run_svph("sod-1d.opts", *LEBLANC, *OLD, check=False, timeout=120)
    msg = r.error_message
    assert r.returncode != 0, msg
    assert "SVPH stall guard: the run crawls" in msg and "-svph_stall_steps" in msg, msg
    assert "limited by particle 134 (rank 0) at x = 3.06" in msg and "sound speed candidate" in msg, msg
    for part in ("its state: rho = ", ", P = ", ", eps = ", ", v = ", ", h = ", ", V = ", "cell size l = "):
        assert part in msg, (part, msg)
    assert "domain retries" in msg and "last domain error: rank 0: particle 133" in msg, msg
    assert r.wall_s < 60, r.wall_s


def test_leblanc_unlimited_stops_on_collapse(run_svph):
    """Without the progress test the step-collapse test fires: measured at step 4729, t = 0.01254,
    dt 6.3e-9 = first step 1e-4 / 1.6e4."""
    r = run_svph("sod-1d.opts", *LEBLANC, *OLD, "-svph_stall_steps", 0, check=False, timeout=120)
    msg = r.error_message
    assert r.returncode != 0, msg
    assert "the time step fell to" in msg and "below the run's first step 0.0001 (-svph_dt_stall_factor" in msg, msg
    assert "limited by particle 134 (rank 0)" in msg, msg


def test_planted_stall_on_the_fixed_run(run_svph):
    """The fixed LeBlanc run takes 3975 steps (measured): a bound of 1000 projected steps must stop it
    early, naming a particle (planted: passes whether or not the method stalls)."""
    r = run_svph("sod-1d.opts", *LEBLANC, "-svph_stall_steps", 1000, check=False, timeout=120)
    msg = r.error_message
    assert r.returncode != 0, msg
    assert "the run crawls at step 128" in msg and "(-svph_stall_steps 1000.)" in msg, msg
    assert "limited by particle " in msg and "(rank 0)" in msg, msg


def test_sod_planted_step_bound(run_svph):
    """Sod takes 339 steps (675 with Spheral's step, docs/timestep.md): a bound of 250 stops it at step 128."""
    r = run_svph("sod-1d.opts", "-svph_stall_steps", 250, check=False, timeout=60)
    assert r.returncode != 0 and "the run crawls at step 128" in r.error_message, r.error_message


@pytest.mark.parametrize("method", ["svph", "sph"])
def test_rejections_bounded(run_svph, method):
    """Planar Noh at cfl 1.5 has steps rejected for u < 0 (test_stiff_1d); with at most one rejection
    allowed per step the run stops, naming the particle and its rank."""
    r = run_svph("noh-planar-1d.opts", "-svph_method_type", method, "-svph_cfl", 1.5, "-ts_svph_max_rejections", 1,
                 check=False, timeout=60)
    msg = r.error_message
    assert r.returncode != 0, msg
    assert "rejected 1 times (-ts_svph_max_rejections)" in msg and "rank 0: particle " in msg and "has u = -" in msg, msg


def test_guard_options_checked(run_svph):
    for opt, val in (("-svph_dt_stall_factor", 0.5), ("-svph_stall_steps", -1), ("-ts_svph_max_rejections", 0)):
        r = run_svph("sod-1d.opts", opt, val, check=False, timeout=60)
        assert r.returncode != 0 and opt in r.stderr, (opt, r.error_message)


def test_defaults_do_not_fire(run_svph):
    """The shipped scenes stay far from the bounds (the quick suite runs them all with the guard on)."""
    r = run_svph("noh-planar-1d.opts", "-svph_cfl", 1.5)
    assert r.report["domain_retries"] > 10


@pytest.mark.mpi
def test_leblanc_unlimited_two_ranks(run_svph):
    """On 2 ranks (random partition, so that the limiting particle is on rank 1) every rank stops with
    the one-rank message, naming the rank."""
    r = run_svph("sod-1d.opts", *LEBLANC, *OLD, "-svph_partition", "random", np=2,
                 check=False, timeout=120)
    msg = r.error_message
    assert r.returncode != 0, msg
    assert "SVPH stall guard: the run crawls at step 392" in msg and "limited by particle 134 (rank 1)" in msg, msg
