"""The study tool (python/svph/study.py, `python -m svph.study`): the issue's command on 1 and 2 ranks
(the four files, 2-rank errors equal to the 1-rank ones to round-off, errors falling with n), the order
fit on synthetic data of known order, the resume after a study killed part-way, failed runs recorded
without stopping the study, --compare flagging an injected regression, and the one resolution knob
on every scene. Sod 1D at n 50..400: every run well under a second."""
import csv
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from svph import runner, study

ENV = dict(os.environ, PYTHONPATH=str(runner.ROOT / "python"))
CMD = [sys.executable, "-m", "svph.study", "--options", "options/sod-1d.opts"]
FILES = ("results.csv", "results.json", "convergence.png", "error_vs_time.png")


def rows(d):
    with open(d / "results.csv") as fh:
        return list(csv.DictReader(fh))


def records(d):
    return json.loads((d / "results.json").read_text())["runs"]


@pytest.fixture(scope="module")
def issue_study(tmp_path_factory):
    """The issue's command (n 50 100 200 here), run as a command: (directory, completed process)."""
    d = tmp_path_factory.mktemp("study") / "sod"
    p = subprocess.run([*CMD, "--n", "50", "100", "200", "--methods", "svph", "sph", "--np", "1", "2", "--out", str(d)],
                       capture_output=True, text=True, cwd=runner.ROOT, env=ENV, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return d, p


# ------------------------------------------------------------------------------------------ orders
def test_fit_order_on_synthetic_data():
    n = [25, 50, 100, 200, 400]
    p, C = study.fit_order(n, [3.0 * x ** -1.5 for x in n])
    assert p == pytest.approx(1.5, rel=1e-12) and C == pytest.approx(3.0, rel=1e-12)
    # a known order under a wobble: the least-squares slope of numpy's polyfit, near the order
    wob = [1.05, 0.95, 0.97, 1.04, 1.0]
    e = [0.2 * x ** -0.5 * w for x, w in zip(n, wob)]
    p, _ = study.fit_order(n, e)
    assert p == pytest.approx(-np.polyfit(np.log(n), np.log(e), 1)[0], rel=1e-12) and abs(p - 0.5) < 0.05
    assert study.local_orders(n[:3], [x ** -2.0 for x in n[:3]]) == [None, pytest.approx(2.0), pytest.approx(2.0)]
    # too little data, or unusable values, give no order
    assert study.fit_order([100], [0.1]) == (None, None)
    assert study.fit_order([100, 100], [0.1, 0.2]) == (None, None)
    assert study.fit_order([100, 200, 400], [0.1, None, float("nan")]) == (None, None)
    assert study.fit_order([100, 200, 400], [0.1, 0.0, 0.025])[0] == pytest.approx(1.0)


# ------------------------------------------------------------------------------------------ the command
@pytest.mark.mpi
def test_issue_command_writes_the_four_files(issue_study):
    d, p = issue_study
    for f in FILES:
        assert (d / f).stat().st_size > 1000, f
    for f in FILES[2:]:
        assert (d / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rs = rows(d)
    assert len(rs) == 2 * 3 * 2
    assert list(rs[0])[:16] == list(study.CSV_COLUMNS[:16])
    assert {r["status"] for r in rs} == {"ok"} and {r["error"] for r in rs} == {""}
    assert "diag_contact_pressure_dev_max" in rs[0] and rs[0]["diag_contact_pressure_dev_max"]
    for r in rs:
        assert r["n_option"] == "-svph_problem_n" and int(r["n_particles"]) == int(r["n"])
        assert float(r["wall_s"]) > 0 and float(r["cpu_s"]) > 0 and int(r["steps"]) > 0
    full = records(d)
    assert len(full) == 12 and all(x["report"]["n_ranks"] == x["np"] for x in full.values())
    assert "fitted orders" in p.stdout and "us/p-step" in p.stdout and "12 run(s) made, 0 reused" in p.stdout


@pytest.mark.mpi
def test_two_ranks_give_the_one_rank_errors_and_errors_fall_with_n(issue_study):
    d, _ = issue_study
    by = {(r["method"], int(r["n"]), int(r["np"])): r for r in rows(d)}
    for m in ("svph", "sph"):
        for n in (50, 100, 200):
            for f in ("L1_rho", "L1_v", "L1_P", "L1_eps"):
                one, two = float(by[(m, n, 1)][f]), float(by[(m, n, 2)][f])
                assert abs(two - one) <= 1e-10 * one, (m, n, f, one, two)
        for f in ("L1_rho", "L1_v", "L1_P", "L1_eps"):
            e = [float(by[(m, n, 1)][f]) for n in (50, 100, 200)]
            assert e[0] > e[1] > e[2], (m, f, e)
        # the table's fitted order of L1(rho) is that of the rows
        p, _ = study.fit_order([50, 100, 200], [float(by[(m, n, 1)]["L1_rho"]) for n in (50, 100, 200)])
        assert 0.7 < p < 1.2


# ------------------------------------------------------------------------------------------ resume
def test_resume_after_a_kill_runs_only_the_missing(tmp_path):
    d = tmp_path / "s"
    args = ["--n", "50", "100", "150", "200", "250", "300", "--methods", "svph", "--out", str(d), "--quiet", "--no-plots"]
    proc = subprocess.Popen([*CMD, *args], cwd=runner.ROOT, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and proc.poll() is None:
            try:
                if sum(r["status"] == "ok" for r in records(d).values()) >= 2:
                    break
            except (FileNotFoundError, ValueError, KeyError):
                pass
            time.sleep(0.02)
        os.killpg(proc.pid, signal.SIGKILL)  # the study and its running svph
    finally:
        proc.wait()
    before = records(d)
    done = {k for k, r in before.items() if r["status"] == "ok"}
    assert 2 <= len(done) < 6, "the study must be stopped part-way for this test"
    assert study.main(["--options", "options/sod-1d.opts", *args]) == 0
    st = study.main.study
    every = {study._key(*c) for c in st.cases()}
    assert set(st.executed) == every - done and set(st.reused) == done
    after = records(d)
    assert all(after[k] == before[k] for k in done), "a finished run is not run again"
    assert {r["status"] for r in after.values()} == {"ok"} and len(after) == 6
    assert {after[k]["session"] for k in every - done} == {before[next(iter(done))]["session"] + 1}
    # a failed run is run again, and only it
    rec = json.loads((d / "results.json").read_text())
    key = study._key("svph", "base", 100, 1, 0)
    rec["runs"][key]["status"] = "failed"
    (d / "results.json").write_text(json.dumps(rec))
    assert study.main(["--options", "options/sod-1d.opts", *args]) == 0
    assert study.main.study.executed == [key]
    assert study.main(["--options", "options/sod-1d.opts", *args]) == 0
    assert study.main.study.executed == []


def test_another_scene_in_the_same_directory_is_refused(tmp_path, capsys):
    d = tmp_path / "s"
    assert study.main(["--options", "options/sod-1d.opts", "--n", "50", "--out", str(d), "--quiet", "--no-plots"]) == 0
    with pytest.raises(SystemExit):
        study.main(["--options", "options/noh-planar-1d.opts", "--n", "50", "--out", str(d), "--quiet", "--no-plots"])
    assert "another scene" in capsys.readouterr().err


# ------------------------------------------------------------------------------------------ failures
def test_failed_runs_are_recorded_and_the_study_goes_on(tmp_path, capsys):
    d = tmp_path / "s"
    code = study.main(["--options", "options/sod-1d.opts", "--n", "50", "--methods", "svph", "nosuchmethod",
                       "--set", "ok=-svph_visc_cq 2", "--set", "bad=-svph_visc_cq -1", "--set", "typo=-svph_visc_cqq 2",
                       "--set", "collapse=-svph_dt_min 1", "--out", str(d), "--quiet", "--no-plots"])
    assert code == 0
    out = capsys.readouterr().out
    by = {(r["method"], r["set"]): r for r in rows(d)}
    assert len(by) == 2 * 4
    assert by[("svph", "ok")]["status"] == "ok" and float(by[("svph", "ok")]["L1_rho"]) > 0
    assert by[("svph", "bad")]["status"] == "failed" and by[("svph", "bad")]["L1_rho"] == ""
    assert "-svph_visc_cq -1. must be >= 0" in by[("svph", "bad")]["error"]
    assert "Unknown option -svph_visc_cqq: did you mean -svph_visc_cq?" in by[("svph", "typo")]["error"]
    assert by[("svph", "collapse")]["status"] == "diverged" and "time step collapsed" in by[("svph", "collapse")]["error"]
    assert by[("nosuchmethod", "ok")]["status"] == "failed" and "nosuchmethod" in by[("nosuchmethod", "ok")]["error"]
    assert "did not succeed" in out and "time step collapsed" in out


def test_a_run_over_its_timeout_is_recorded(tmp_path):
    d = tmp_path / "s"
    t0 = time.monotonic()
    assert study.main(["--options", "options/sod-1d.opts", "--n", "50", "200000", "--out", str(d), "--timeout", "4",
                       "--quiet", "--no-plots"]) == 0
    assert time.monotonic() - t0 < 60
    by = {int(r["n"]): r for r in rows(d)}
    assert by[50]["status"] == "ok" and by[200000]["status"] == "timeout" and "timeout after 4 s" in by[200000]["error"]


@pytest.mark.mpi
def test_concurrent_runs_keep_to_the_cores(tmp_path):
    """--jobs 2 on a 2-core budget: the 1-rank runs may overlap each other, a 2-rank run overlaps none;
    the results are those of one run at a time."""
    d = tmp_path / "s"
    assert study.main(["--options", "options/sod-1d.opts", "--n", "50", "60", "70", "--np", "1", "2", "--jobs", "2",
                       "--cores", "2", "--out", str(d), "--quiet", "--no-plots"]) == 0
    recs = list(records(d).values())
    assert len(recs) == 6 and {r["status"] for r in recs} == {"ok"}
    for a in recs:
        for b in recs:
            if a is not b and 2 in (a["np"], b["np"]):
                (a0, a1), (b0, b1) = a["interval"], b["interval"]
                assert a1 <= b0 or b1 <= a0, (a["np"], a["n"], b["np"], b["n"])
    by = {(r["n"], r["np"]): r["report"]["errors"]["rho"]["L1"] for r in recs}
    for n in (50, 60, 70):
        assert by[(n, 2)] == pytest.approx(by[(n, 1)], rel=1e-10)


# ------------------------------------------------------------------------------------------ compare
@pytest.mark.mpi
def test_compare_flags_an_injected_regression(issue_study, tmp_path, capsys):
    d, _ = issue_study
    old, new = tmp_path / "old", tmp_path / "new"
    shutil.copytree(d, old)
    shutil.copytree(d, new)
    rec = json.loads((old / "results.json").read_text())
    for r in rec["runs"].values():
        if r["method"] == "sph" and r["n"] == 100:
            r["report"]["errors"]["P"]["L1"] *= 0.8  # the earlier study was 25 % better: the new one regressed
        if r["method"] == "svph" and r["n"] == 200:
            r["report"]["wall_s"] /= 10.0            # and 10 times faster
    (old / "results.json").write_text(json.dumps(rec))
    base = ["--options", "options/sod-1d.opts", "--n", "50", "100", "200", "--methods", "svph", "sph", "--np", "1", "2",
            "--out", str(new), "--quiet", "--no-plots", "--compare", str(old)]
    assert study.main(base) == 0 and study.main.study.executed == []
    out = capsys.readouterr().out
    flagged = [l for l in out.splitlines() if "REGRESSION" in l]
    assert len(flagged) == 4, out
    assert sum("L1(P) x1.25" in l for l in flagged) == 2 and sum("cost x" in l for l in flagged) == 2
    assert study.main([*base, "--fail-on-regression"]) == 1
    capsys.readouterr()
    # against itself: nothing flagged, exit 0 even with --fail-on-regression
    assert study.main([*base[:-1], str(d), "--fail-on-regression"]) == 0
    assert "REGRESSION" not in capsys.readouterr().out
    rows_, bad = study.compare(study.main.study.records(), old, error_tol=0.3, cost_tol=20.0)
    assert len(rows_) == 12 and bad == []


# ------------------------------------------------------------------------------------------ resolution
SCENES = [("sod-1d.opts", 30, 30), ("noh-planar-1d.opts", 30, 30), ("sod-2d.opts", 40, None),
          ("noh-cyl-2d-paved.opts", 10, None), ("noh-cyl-2d-lattice.opts", 10, None), ("sedov-cyl-2d.opts", 12, 144),
          ("points-2d.opts", 12, 144), ("triple-point-2d.opts", 30, 1300), ("gresho-2d.opts", 12, 144),
          ("kh-2d.opts", 16, 256), ("sod-3d.opts", 20, 180), ("noh-sph-3d.opts", 8, None), ("sedov-sph-3d.opts", 8, 512)]


@pytest.mark.parametrize("opts,n,n_particles", SCENES, ids=[s[0] for s in SCENES])
def test_one_resolution_knob_for_every_scene(tmp_path, opts, n, n_particles):
    """--n (particles along the scene's reference length) reaches every scene through RESOLUTION, and
    the report confirms the resolution the run used; every options file of a 1D/2D/3D scene is listed."""
    probe = runner.run("-ts_max_steps", 0, options_file=opts, cwd=tmp_path, tag="probe", timeout=300).report
    res = study.resolution_for(probe)
    r = runner.run(*res.args(n), "-ts_max_steps", 0, options_file=opts, cwd=tmp_path, tag="n", timeout=300).report
    assert study._same_resolution(res.value(n), res.readback(r))
    if n_particles is not None:
        assert r["n_particles"] == n_particles
    assert r["n_particles"] < probe["n_particles"]  # the files' own resolutions are finer


@pytest.mark.parametrize("dim", [2, 3])
def test_every_scene_file_has_a_knob(tmp_path, dim):
    """Each shipped 2D and 3D options file's problem (the stiff battery's included) maps to a RESOLUTION entry."""
    import glob
    problems = set()
    for f in sorted(glob.glob(str(runner.ROOT / "options" / f"*-{dim}d*.opts"))):
        text = pathlib.Path(f).read_text()
        m = re.search(r"^-svph_problem_type\s+(\S+)", text, re.M)
        if m:
            problems.add(m.group(1))
    keys = {k[0] for k in study.RESOLUTION if k[1] == dim}
    assert problems and problems <= keys, problems - keys


def test_a_scene_without_a_knob_is_named():
    with pytest.raises(ValueError, match="no resolution knob for problem 'gresho' in 3D"):
        study.resolution_for({"problem": "gresho", "dim": 3, "problem_params": {}})


def test_flags_are_checked():
    with pytest.raises(SystemExit):
        study.main(["--options", "options/sod-1d.opts", "--n", "50", "--out", "/nonexistent/x", "--set", "noequals"])
    with pytest.raises(SystemExit):  # more ranks than cores, not told
        study.main(["--options", "options/sod-1d.opts", "--n", "50", "--out", "/nonexistent/x", "--np", str(os.cpu_count() + 1)])
    with pytest.raises(SystemExit):
        study.main(["--options", "options/no-such.opts", "--n", "50", "--out", "/nonexistent/x"])


def test_a_set_for_some_methods_only(tmp_path):
    """--set-methods NAME=M: the set runs with those methods only (the tensor viscosity has no SPH form)."""
    out = tmp_path / "s"
    status = study.main(["--options", "sod-1d.opts", "--n", "40", "--methods", "svph", "sph", "--set", "base=",
                         "--set", "half=-svph_cfl 0.25", "--set-methods", "half=svph", "--out", str(out), "--quiet", "--no-plots"])
    assert status == 0
    keys = sorted(study.main.study.runs)
    assert keys == ["sph|base|40|1|0", "svph|base|40|1|0", "svph|half|40|1|0"], keys
    runs = study.main.study.runs
    assert runs["svph|half|40|1|0"]["report"]["steps"] > 1.5 * runs["svph|base|40|1|0"]["report"]["steps"]
    with pytest.raises(SystemExit):
        study.main(["--options", "sod-1d.opts", "--n", "40", "--set", "a=", "--set-methods", "b=svph", "--out", str(tmp_path / "t")])
    with pytest.raises(SystemExit):
        study.main(["--options", "sod-1d.opts", "--n", "40", "--set", "a=", "--set-methods", "a=asph", "--out", str(tmp_path / "t")])
