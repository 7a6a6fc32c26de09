"""A run advanced in chunks from Python (``Solver.solve(t_final=None, steps=None)``, SVPHSolveTo()) and the
typed error of a run that stops (``svph.DivergedError``), issue 10.

Chunks by steps continue the uninterrupted run bitwise (the TS's previous rates, the growth limit and
the stall guard's history carry over; the particles are handed back to the swarm between chunks and
reopened); a chunk ending on a time cuts one step to land on it exactly, and the rest of the run then
differs from the uninterrupted one by that one step's truncation error (measured on Sod 1D at t 0.1 of
0.2: positions 4.1e-9 apart at 400 particles, the same 675 steps; 200 particles: 340 steps for 339). The report after each chunk scores the state reached
and adds up the chunks' wall times and events; the run's final outputs are written once, at its end."""
import json
import re

import numpy as np
import pytest

import svph
from svph import runner

FIELDS = ("x", "v", "rho", "eps", "P", "h")


def sod(n=200, **extra):
    opts = svph.parse_options_file(str(runner.ROOT / "options" / "sod-1d.opts"))
    opts["svph_problem_n"] = n
    opts.update(extra)
    return opts


def fields(s):
    return {k: s.field(k).copy() for k in FIELDS}


@pytest.mark.parametrize("method", ["svph", "sph"])
def test_chunks_by_steps_are_bitwise_the_uninterrupted_run(method):
    opts = sod(svph_method_type=method)
    with svph.Solver(opts) as s:
        s.solve()
        ref, rref = fields(s), s.report()
    times = []
    with svph.Solver(opts) as s:
        assert s.time == 0.0 and s.steps == 0 and s.t_final == pytest.approx(0.2)
        while s.time < s.t_final:
            s.solve(steps=57)
            times.append((s.steps, s.time))
            r = s.report()
            assert r["steps"] == s.steps and r["t_final"] == pytest.approx(s.time, rel=1e-9)
        got, rep = fields(s), s.report()
    assert [k for k, _ in times[:-1]] == [57 * (i + 1) for i in range(len(times) - 1)]
    assert times[-1] == (rref["steps"], pytest.approx(0.2, abs=0))
    for k in FIELDS:
        assert np.array_equal(got[k], ref[k]), (k, np.abs(got[k] - ref[k]).max())
    assert rep["errors"] == rref["errors"] and rep["steps"] == rref["steps"]
    # the timings are the run's (all chunks), not the last chunk's: the same force evaluations
    assert rep["event_counts"]["SVPHForce"] == rref["event_counts"]["SVPHForce"]
    assert rref["event_counts"]["SVPHForce"] == 2 * rref["steps"] + 1  # midpoint predictor (both methods' default)
    assert rep["wall_s"] > 0


def test_chunk_by_time_lands_on_it():
    opts = sod()
    with svph.Solver(opts) as s:
        s.solve()
        ref, nref = fields(s), s.steps
    with svph.Solver(opts) as s:
        s.solve(t_final=0.1)
        assert s.time == 0.1 and 0 < s.steps < nref
        mid = s.report()
        assert mid["t_final"] == 0.1 and mid["errors"]["rho"]["L1"] > 0  # scored against the exact solution at t = 0.1
        s.solve()
        assert s.time == pytest.approx(0.2, abs=0) and s.steps in (nref, nref + 1)  # measured: 340 for 339
        got = fields(s)
    # the next chunk grows from the cut step's vote: at most one step more, the difference of one cut step
    assert np.abs(got["x"] - ref["x"]).max() < 1e-7
    assert 0 < np.abs(got["x"] - ref["x"]).max()  # it is not the same run


def test_errors_at_each_chunk_track_the_exact_solution():
    """The report of a chunk scores the state at its own time: a Sod tube's L1(rho) grows as the waves
    spread (each reported time is the chunk's)."""
    with svph.Solver(sod()) as s:
        errs = []
        for t in (0.05, 0.1, 0.15, 0.2):
            s.solve(t_final=t)
            r = s.report()
            assert r["t_final"] == pytest.approx(t, abs=1e-15)
            errs.append(r["errors"]["rho"]["L1"])
    assert errs == sorted(errs) and errs[0] > 0


def test_final_outputs_written_at_the_end_only(tmp_path):
    out = tmp_path / "report.json"
    with svph.Solver(sod(svph_report_json=str(out))) as s:
        s.solve(steps=10)
        assert not out.exists()
        s.solve()
        assert out.exists()
        assert json.loads(out.read_text())["steps"] == s.steps


def test_a_later_stop_time_extends_the_run():
    with svph.Solver(sod()) as s:
        s.solve()
        n = s.steps
        rho = s.field("rho")
        s.solve()  # at the end already: nothing to do (the fields stay readable, unchanged)
        assert s.steps == n and np.array_equal(s.field("rho"), rho)
        s.solve(t_final=0.22)
        assert s.time == 0.22 and s.t_final == 0.22 and s.steps > n


@pytest.mark.parametrize("kw, text", [({"t_final": float("nan")}, "finite"), ({"steps": -2}, ">= 0"),
                                      ({"t_final": -1.0}, "before the current time")])
def test_bad_chunk_arguments(kw, text):
    with svph.Solver(sod()) as s:
        s.solve(steps=3)
        with pytest.raises(svph.Error, match=re.escape(text)) as e:
            s.solve(**kw)
        assert not isinstance(e.value, svph.DivergedError)
        s.solve(steps=1)  # the run goes on
        assert s.steps == 4


LEBLANC = {"svph_riemann_preset": "custom", "svph_riemann_rho_l": 1, "svph_riemann_p_l": 0.0666666666666667,
           "svph_riemann_rho_r": 1e-3, "svph_riemann_p_r": 6.666666666666667e-11, "svph_riemann_xmin": 0,
           "svph_riemann_xmax": 9, "svph_riemann_x0": 3, "svph_eos_gamma": 1.6666666666666667, "ts_max_time": 6,
           "svph_riemann_equal_mass": 0,
           # the method before docs/stiff.md's fixes: the stall guard stops it (tests/regression/test_stall_guard.py)
           "svph_contact_limiter": 0, "svph_void_gap_ratio": 0, "svph_visc_opening": -1, "svph_energy_split_cap": 0,
           "ts_svph_positive_predictor": "false"}


def test_diverged_error_carries_particle_time_and_step():
    opts = svph.parse_options_file(str(runner.ROOT / "options" / "sod-1d.opts"))
    opts.update(LEBLANC)
    with svph.Solver(opts) as s:
        with pytest.raises(svph.DivergedError) as e:
            s.solve()
        err = e.value
        # the stall guard names the step, time and limiting particle (measured: particle 134, step 392,
        # t = 0.012398; test_stall_guard.py): the exception carries the same three
        m = re.search(r"at step (\d+), t = ([0-9.e+-]+):.*limited by particle (\d+) \(rank 0\)", err.message)
        assert "stall guard" in err.message and m, err.message
        assert (err.step, err.particle) == (int(m.group(1)), int(m.group(3))) and err.t == pytest.approx(float(m.group(2)), rel=1e-5)
        assert err.step == s.steps > 0 and err.t == s.time > 0
        assert f"particle {err.particle})" in str(err) and isinstance(err, svph.Error)
        assert s.report()["steps"] == err.step  # the report up to that point
        with pytest.raises(svph.Error, match="cannot continue"):
            s.solve(steps=1)


def test_diverged_error_of_rejected_steps_names_the_rejected_particle():
    """Planar Noh at cfl 1.5 with one rejection allowed stops on a particle with u < 0; the error's
    particle is the one its message names."""
    opts = svph.parse_options_file(str(runner.ROOT / "options" / "noh-planar-1d.opts"))
    opts.update({"svph_cfl": 1.5, "ts_svph_max_rejections": 1})
    with svph.Solver(opts) as s:
        with pytest.raises(svph.DivergedError) as e:
            s.solve()
    m = re.search(r"rank 0: particle (\d+) at x = \S+ has u = -", e.value.message)
    assert m, e.value.message
    assert e.value.particle == int(m.group(1)) and e.value.step > 0 and e.value.t > 0


def test_bad_input_is_not_a_divergence():
    with pytest.raises(svph.Error) as e:
        svph.Solver(sod(svph_cfl=-1))
    assert not isinstance(e.value, svph.DivergedError)


@pytest.mark.parametrize("np_", [1, pytest.param(2, marks=pytest.mark.mpi)])
def test_a_stopped_run_keeps_its_report_and_particles(run_svph, np_):
    """The executable: a run the stall guard stops exits non-zero with the error, and has written the
    report and the particles of the state it reached (nothing computed before the error is lost)."""
    args = [a for k, v in LEBLANC.items() for a in (f"-{k}", v)]
    r = run_svph("sod-1d.opts", *args, np=np_, check=False, csv=True, timeout=120)
    assert r.returncode != 0 and "SVPH stall guard" in r.error_message, r.error_message
    m = re.search(r"at step (\d+), t = ([0-9.e+-]+):", r.error_message)
    assert r.report is not None and r.report["steps"] == int(m.group(1)), r.report_text
    assert r.report["t_final"] == pytest.approx(float(m.group(2)), rel=1e-5) and r.report["n_ranks"] == np_
    assert len(r.particles()) == 400
