"""Checkpoint / restart (issue 11, docs/checkpoint.md).

A run with ``-svph_checkpoint P -svph_checkpoint_interval K`` writes ``P_NNNNNN.h5`` every K steps and at
the end; ``-svph_restart P_NNNNNN.h5`` continues it. On the rank count it was written on, the restarted run
ends bitwise equal to the uninterrupted one (the particle CSV byte for byte, the report's conservation
numbers, errors and counts); on another rank count to round-off (<= 1e-10 relative, as test_mpi.py asks of
N ranks against one).

What the bitwise check needs (measured by dropping one piece from the restore, then the restarted run
against the uninterrupted one, max relative difference of the particle fields): without TS svph's
previous mid-step rates (the cheap predictor of svph) 7.7e-7 on Sod 1D and 1.3e-3 on the cylindrical
Noh lattice; without the committed ideal H of SPH (-svph_sph_hupdate idealh) 2.6e-5 / 6.7e-3, of ASPH
2.6e-5 / 0.1. Each of those scenes is below, so each piece is checked. Without the wall-image reach of
each particle (one rank, 2D SVPH: SVPHWallReachActive()) the first update after the restart images more
particles, which changes the order of the sums (round-off: the Sod 2D and Sedov scenes fail). The runs are small (Sod 1D 200,
Sod 2D 100 x 4 to t 0.03, Noh lattice nr 10 to t 0.2)."""
import os
import pathlib
import signal
import subprocess
import time

import numpy as np
import pytest

from svph import runner
from svph.runner import max_rel_diff

IDEALH = ("-svph_method_type", "sph", "-svph_sph_hupdate", "idealh")
N200 = ("-svph_problem_n", 200)
SOD2D = ("-svph_riemann_nx", 100, "-svph_riemann_ny", 4, "-ts_max_time", 0.03)
NOH = ("-svph_noh_nr", 10, "-ts_max_time", 0.2)
SEDOV = ("-svph_sedov_nx", 16, "-ts_max_steps", 50)
# scene: (options file, extra options, K: checkpoint interval; the restart is from step K)
SCENES = {
    "sod1d-svph": ("sod-1d.opts", N200, 150),
    "sod1d-sph": ("sod-1d.opts", N200 + IDEALH, 80),
    "sod1d-asph": ("sod-1d.opts", N200 + ("-svph_method_type", "asph"), 80),
    "sod2d-svph": ("sod-2d.opts", SOD2D, 10),
    "sod2d-sph": ("sod-2d.opts", SOD2D + IDEALH, 6),
    "noh-svph": ("noh-cyl-2d-lattice.opts", NOH, 7),
    "sedov-svph": ("sedov-cyl-2d.opts", SEDOV, 25),  # the wall-image reach of each particle (one rank)
    "noh-sph": ("noh-cyl-2d-lattice.opts", NOH + IDEALH, 7),
    "noh-asph": ("noh-cyl-2d-lattice.opts", NOH + ("-svph_method_type", "asph"), 7),
}
SAME = ("conservation", "errors", "steps", "t_final", "h_bound_activations", "wall_reflections", "domain_retries", "diagnostics", "tessellation")


def mpi(np_):
    return pytest.mark.mpi if np_ > 1 else ()


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """full(scene, np): the uninterrupted run with checkpoints; restart(scene, np_full, np): from step K."""
    cache, d = {}, tmp_path_factory.mktemp("ckpt")

    def full(scene, np_):
        key = ("full", scene, np_)
        if key not in cache:
            opts, args, k = SCENES[scene]
            tag = f"{scene}-np{np_}"
            cache[key] = runner.run(*args, "-svph_checkpoint", d / tag, "-svph_checkpoint_interval", k,
                                    options_file=opts, np=np_, cwd=d, tag=tag, csv=True)
        return cache[key]

    def restart(scene, np_full, np_):
        key = ("restart", scene, np_full, np_)
        if key not in cache:
            full(scene, np_full)
            opts, args, k = SCENES[scene]
            ck = d / f"{scene}-np{np_full}_{k:06d}.h5"
            cache[key] = runner.run(*args, "-svph_restart", ck, options_file=opts, np=np_, cwd=d,
                                    tag=f"{scene}-np{np_full}-re{np_}", csv=True)
        return cache[key]

    full.dir = d
    return full, restart


TWO_RANKS = ("sod1d-svph", "sod1d-sph", "sod2d-svph", "noh-svph", "noh-sph", "noh-asph")  # the 2-rank subset (CI time)


@pytest.mark.parametrize("scene,np_", [(s, 1) for s in SCENES] + [pytest.param(s, 2, marks=pytest.mark.mpi) for s in TWO_RANKS])
def test_restart_bitwise(runs, scene, np_):
    """Restarted from step K on the same rank count: the same final particles byte for byte and the same
    report (conservation numbers with the booked boundary work and impulse, errors, counts)."""
    full, restart = runs
    a, b = full(scene, np_), restart(scene, np_, np_)
    k = SCENES[scene][2]
    assert a.report["steps"] > k + 2  # steps remain after the restart
    assert a.csv.read_text() == b.csv.read_text()
    for key in SAME:
        assert a.report.get(key) == b.report.get(key), key
    if np_ > 1:  # the layout is restored: the same migrations, before and after the checkpoint
        assert a.report["parallel"]["migrations"] == b.report["parallel"]["migrations"]
    assert b.report["restarted_from"].endswith(f"{scene}-np{np_}_{k:06d}.h5") and b.report["restart_step"] == k
    written = [pathlib.Path(f).name for f in a.report["checkpoints"]]
    steps = a.report["steps"]
    assert written == [f"{scene}-np{np_}_{s:06d}.h5" for s in range(k, steps + 1, k)] + ([f"{scene}-np{np_}_{steps:06d}.h5"] if steps % k else [])
    assert a.report["restarted_from"] is None and b.report["checkpoints"] == []


@pytest.mark.mpi
@pytest.mark.parametrize("np_full,np_", [(1, 2), (2, 1)])
@pytest.mark.parametrize("scene", ["sod1d-svph", "sod1d-sph", "sod2d-svph", "noh-svph", "noh-sph"])
def test_restart_other_rank_count(runs, scene, np_full, np_):
    """Written on one rank count, restarted on the other: the answer of the uninterrupted run to round-off
    (the particles are redistributed by the partition; measured <= 2.1e-12) and conservation as on one rank."""
    full, restart = runs
    a, b = full(scene, np_full), restart(scene, np_full, np_)
    assert b.report["n_ranks"] == np_ and b.report["steps"] == a.report["steps"]
    assert max_rel_diff(a, b) <= 1e-10
    c = b.report["conservation"]
    assert c["mass_rel"] <= 1e-14 and c["energy_rel"] <= 1e-13 and c["momentum_abs"] <= 1e-13
    for k in ("boundary_work", "energy0"):
        assert c[k] == pytest.approx(a.report["conservation"][k], rel=1e-10, abs=1e-15)


def test_checkpoint_holds_the_step(run_svph, tmp_path):
    """The file of step K holds the state of a run stopped after K steps (-ts_max_steps K) bit for bit, in id
    order, with the run's attributes and options."""
    h5py = pytest.importorskip("h5py")
    full = run_svph("sod-2d.opts", *SOD2D, "-svph_checkpoint", tmp_path / "c", "-svph_checkpoint_interval", 10)
    r = run_svph("sod-2d.opts", *SOD2D, "-ts_max_steps", 10, csv=True)
    for f in full.report["checkpoints"]:  # every file of the run records its options
        with h5py.File(f, "r") as g:
            o = g["svph"].attrs["options"]
            assert "-svph_riemann_nx 100" in (o.decode() if isinstance(o, bytes) else str(o)), f
    stop = r.particles()
    with h5py.File(tmp_path / "c_000010.h5", "r") as f:
        a = f["svph"].attrs
        s = lambda k: a[k].decode() if isinstance(a[k], bytes) else str(a[k])  # noqa: E731
        assert s("format") == "svph-checkpoint" and s("problem") == "riemann" and s("method") == "svph"
        assert int(a["dim"]) == 2 and int(a["step"]) == 10 and int(a["n_ranks"]) == 1 and int(a["n_particles"]) == len(stop)
        assert "-svph_riemann_nx 100" in s("options") and s("svph_version")
        assert float(a["time"]) == pytest.approx(r.report["t_final"], rel=1e-9) and r.report["steps"] == 10
        # the stall guard's reference, the run's first step: sod-2d caps it at -svph_dt_initial 1e-4
        assert int(a["format_version"]) == 2 and float(a["dt_ref"]) == pytest.approx(1e-4, rel=1e-12)
        p = f["particles"]
        assert np.array_equal(p["id"][:], stop["id"])
        for name, col in (("x", 0), ("x", 1), ("v", 0), ("v", 1)):
            assert np.array_equal(p[name][:, col], stop[["x", "y"][col] if name == "x" else ["vx", "vy"][col]])
        for name in ("rho", "P", "eps", "m", "vol", "h"):
            assert np.array_equal(p[name][:], stop[name]), name
        assert p["history"].shape[0] == len(stop) and p["H"].shape == (len(stop), 4)


def test_options_and_help(run_svph):
    h = run_svph(None, "-help", check=False).stdout
    for opt in ("-svph_checkpoint ", "-svph_checkpoint_interval", "-svph_restart"):
        assert opt in h, opt
    r = run_svph("sod-1d.opts", "-svph_checkpoint_interval", -1, check=False)
    assert r.returncode != 0 and "-svph_checkpoint_interval -1 must be >= 0" in r.stderr


def test_checkpoint_directory_checked_first(run_svph):
    """A checkpoint prefix in a missing directory stops the run before its first step."""
    r = run_svph("sod-1d.opts", "-svph_checkpoint", "no/such/dir/c", "-ts_monitor", check=False)
    assert r.returncode != 0 and r.returncode < 128 and r.report is None
    assert "-svph_checkpoint no/such/dir/c: cannot write into the directory no/such/dir" in r.stderr
    assert " 1 TS dt" not in r.stdout


# ------------------------------------------------------------------ atomic writes
def test_stale_tmp_and_failed_write(run_svph, tmp_path):
    """A stale PREFIX_NNNNNN.h5.tmp (a crash while writing) is overwritten and renamed; a write that fails
    (the .tmp cannot be created) stops the run with an error naming the file and leaves every existing
    checkpoint as it was: the previous one restarts, the one of the same step keeps its bytes."""
    sod = ("sod-1d.opts", "-ts_max_steps", 300)
    pre = tmp_path / "c"
    (tmp_path / "c_000100.h5.tmp").write_text("half-written garbage")
    run_svph(*sod, "-svph_checkpoint", pre, "-svph_checkpoint_interval", 100)
    assert not (tmp_path / "c_000100.h5.tmp").exists()
    assert sorted(p.name for p in tmp_path.glob("c_*")) == ["c_000100.h5", "c_000200.h5", "c_000300.h5"]
    before = (tmp_path / "c_000200.h5").read_bytes()
    (tmp_path / "c_000200.h5.tmp").mkdir()  # the next write of step 200 cannot create its .tmp
    r = run_svph(*sod, "-svph_checkpoint", pre, "-svph_checkpoint_interval", 100, check=False)
    assert r.returncode != 0 and r.returncode < 128
    assert "Cannot write the checkpoint" in r.stderr and "c_000200.h5.tmp" in r.stderr
    assert (tmp_path / "c_000200.h5").read_bytes() == before
    ref = run_svph(*sod, csv=True)
    re = run_svph(*sod, "-svph_restart", tmp_path / "c_000100.h5", csv=True)
    assert re.csv.read_text() == ref.csv.read_text()


# ------------------------------------------------------------------ signals
def _children(pid):
    """The processes whose parent is pid (the ranks under mpiexec)."""
    kids = []
    for d in pathlib.Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                kids.append(int(d.name))
    return kids


@pytest.mark.parametrize("np_", [pytest.param(1), pytest.param(2, marks=pytest.mark.mpi)])
def test_sigterm_writes_a_checkpoint_that_restarts(tmp_path, np_):
    """SIGTERM during a long run (Sod 1D with 4000 particles; on 2 ranks to one rank only): the run stops
    after the step in progress with a non-zero status and a message naming the checkpoint of that step; the
    checkpoint restarts to the uninterrupted answer, bitwise."""
    opts = runner.ROOT / "options" / "sod-1d.opts"
    base = ("-options_file", str(opts), "-svph_problem_n", "4000")
    cmd = [str(runner.executable()), *base, "-svph_checkpoint", str(tmp_path / "s"), "-svph_checkpoint_interval", "20"]
    if np_ > 1:
        cmd = ["mpiexec", "-n", str(np_), "--oversubscribe", *cmd]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while not (tmp_path / "s_000020.h5").exists():
        assert proc.poll() is None and time.time() - t0 < 120, proc.communicate()
        time.sleep(0.02)
    target = proc.pid if np_ == 1 else _children(proc.pid)[-1]
    os.kill(target, signal.SIGTERM)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode != 0 and proc.returncode < 128 and proc.returncode > 0, (proc.returncode, err[-3000:])
    line = next(ln for ln in err.splitlines() if "stopped by signal" in ln)
    assert "SIGTERM" in line and "-svph_restart" in line
    step = int(line.split("after step ")[1].split()[0])
    ck = tmp_path / f"s_{step:06d}.h5"
    assert ck.exists() and step >= 20 and not list(tmp_path.glob("*.tmp"))
    more = ("-ts_max_steps", step + 30)
    ref = runner.run(*base[2:], *more, options_file=opts, np=np_, cwd=tmp_path, tag="ref", csv=True)
    re = runner.run(*base[2:], *more, "-svph_restart", ck, options_file=opts, np=np_, cwd=tmp_path, tag="re", csv=True)
    assert re.report["steps"] == ref.report["steps"] == step + 30
    assert re.csv.read_text() == ref.csv.read_text()
    assert re.report["conservation"] == ref.report["conservation"]


# ------------------------------------------------------------------ bad checkpoint files
@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """A good checkpoint of Sod 1D (step 100) and the bad files made from it."""
    d = tmp_path_factory.mktemp("bad")
    runner.run("-svph_checkpoint", d / "g", "-svph_checkpoint_interval", 100, "-ts_max_steps", 100, options_file="sod-1d.opts", cwd=d)
    runner.run("-ts_max_steps", 1, "-svph_particles_view", f"hdf5:{d / 'view.h5'}", options_file="sod-1d.opts", cwd=d)
    g = (d / "g_000100.h5").read_bytes()
    (d / "text.h5").write_text("not an HDF5 file\n")
    (d / "empty.h5").write_bytes(b"")
    (d / "trunc.h5").write_bytes(g[: len(g) // 2])
    h5py = pytest.importorskip("h5py")
    with h5py.File(d / "g_000100.h5", "r") as f:
        rho = f["particles/rho"][:]
    key = rho[:4].astype("<f8").tobytes()
    i = g.find(key)
    assert i > 0
    bad = bytearray(g)
    bad[i + 80:i + 88] = np.array([rho[10] * (1 + 2**-50)], "<f8").tobytes()  # one density, one bit off
    (d / "corrupt.h5").write_bytes(bytes(bad))
    return d


BAD = {
    "missing": ("nosuch.h5", "Checkpoint {f} (-svph_restart) cannot be read: No such file"),
    "text": ("text.h5", "Checkpoint {f} (-svph_restart) is not an HDF5 file"),
    "empty": ("empty.h5", "Checkpoint {f} (-svph_restart) is not an HDF5 file"),
    "truncated": ("trunc.h5", "Checkpoint {f} (-svph_restart) cannot be read: truncated or corrupt file?"),
    "corrupt": ("corrupt.h5", "Checkpoint {f} is corrupt: its checksum"),
    "foreign": ("view.h5", "{f} (-svph_restart) is an HDF5 file but not an svph checkpoint"),
}


@pytest.mark.parametrize("case,np_", [(c, 1) for c in BAD] + [pytest.param(c, 2, marks=pytest.mark.mpi) for c in ("missing", "truncated", "corrupt", "foreign")])
def test_bad_checkpoint_file(good, case, np_):
    """Each bad file gives one clear error naming it, a non-zero status, no signal and no hang (2 ranks: every
    rank reads the file, the lowest failing rank's message is raised on all)."""
    name, msg = BAD[case]
    f = good / name
    r = runner.run("-svph_restart", f, options_file="sod-1d.opts", np=np_, cwd=good, tag=f"{case}{np_}", check=False, timeout=120)
    assert r.returncode != 0 and r.returncode < 128, r
    assert msg.format(f=f) in r.stderr, r.stderr[:3000]
    assert "HDF5-DIAG" not in r.stderr and r.report is None


INCOMPATIBLE = {  # case: (options file, extra options, what the error says)
    "problem": ("noh-planar-1d.opts", (), "another problem (-svph_problem_type): riemann in the checkpoint, noh in this run"),
    "dimension": ("sod-2d.opts", (), "written by a run in dimension 1; this run is in dimension 2"),
    "method": ("sod-1d.opts", ("-svph_method_type", "sph"), "another method (-svph_method_type): svph in the checkpoint, sph in this run"),
    "kernel": ("sod-1d.opts", ("-svph_kernel_type", "cubic"), "another kernel (-svph_kernel_type): quintic in the checkpoint, cubic in this run"),
    "viscosity": ("sod-1d.opts", ("-svph_visc_type", "mg"), "another viscosity (-svph_visc_type): talk in the checkpoint, mg in this run"),
    "particles": ("sod-1d.opts", ("-svph_problem_n", 200), "holds 400 particles; the scene of this run has 200"),
    "eos": ("sod-1d.opts", ("-svph_eos_gamma", 1.6), "-svph_eos_gamma not given in the checkpoint's run, \"1.6\" in this run"),
    "option": ("sod-1d.opts", ("-svph_nperh", 1.5), "-svph_nperh \"1.0\" in the checkpoint's run, \"1.5\" in this run"),
}


@pytest.mark.parametrize("case", INCOMPATIBLE)
def test_incompatible_checkpoint(good, case):
    """A checkpoint of another run is refused, saying what differs with both values."""
    opts, extra, msg = INCOMPATIBLE[case]
    r = runner.run("-svph_restart", good / "g_000100.h5", *extra, options_file=opts, cwd=good, tag=case, check=False)
    assert r.returncode != 0 and r.returncode < 128
    assert f"Checkpoint {good / 'g_000100.h5'}" in r.stderr and msg in r.stderr, r.stderr[:3000]


@pytest.mark.mpi
def test_incompatible_checkpoint_two_ranks(good):
    r = runner.run("-svph_restart", good / "g_000100.h5", "-svph_nperh", 1.5, options_file="sod-1d.opts", np=2, cwd=good, tag="opt2", check=False, timeout=120)
    assert r.returncode != 0 and r.returncode < 128 and "-svph_nperh \"1.0\" in the checkpoint's run" in r.stderr


def test_free_options_at_restart(good):
    """Outputs, the final time and the layout may change: a restart with another final time, a report, a
    particle file, -svph_view and -ts_monitor runs (and equals the uninterrupted run to that time)."""
    opts = ("-ts_max_time", 0.1, "-ts_monitor", "-svph_view")
    ref = runner.run(*opts[:2], options_file="sod-1d.opts", cwd=good, tag="ref01", csv=True)
    r = runner.run("-svph_restart", good / "g_000100.h5", *opts, options_file="sod-1d.opts", cwd=good, tag="free", csv=True)
    assert r.report["t_final"] == pytest.approx(0.1, rel=1e-12) and r.report["steps"] > 100
    assert r.csv.read_text() == ref.csv.read_text()


def test_problem_state_restored(run_svph, tmp_path):
    """What a problem records during the run is in the checkpoint: the triple point's diagnostics snapshot
    (-svph_triplepoint_snapshot_time 0.3, taken at step 16 of 19) survives a restart from step 17, so the
    restarted run reports the uninterrupted run's snapshot, not one of its own restart state."""
    tp = ("triple-point-2d.opts", "-svph_triplepoint_refine", 0.5, "-ts_max_time", 0.45, "-svph_triplepoint_snapshot_time", 0.3)
    a = run_svph(*tp, "-svph_checkpoint", tmp_path / "tp", "-svph_checkpoint_interval", 17, csv=True)
    snap = a.report["diagnostics"]["snapshot"]
    assert snap["step"] < 17 < a.report["steps"]
    b = run_svph(*tp, "-svph_restart", tmp_path / "tp_000017.h5", csv=True)
    assert b.report["diagnostics"] == a.report["diagnostics"] and b.csv.read_text() == a.csv.read_text()
