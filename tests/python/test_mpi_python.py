"""The Python layer on N ranks (issue 9): `mpiexec -n 2 python3 script.py` with
svph.Solver(..., comm=MPI.COMM_WORLD). Each test writes a small script, runs it under mpiexec (2 ranks,
oversubscribed) and checks what rank 0 wrote: the gathered fields agree with the one-rank Python run by
id, the local parts partition the particles, the report is the same on every rank, a sub-communicator
gives independent one-rank solvers, and an error on one rank is raised on every rank (or ends the job)
instead of hanging.

Measured (max relative difference, 1 vs 2 ranks, by id, each field against its own scale): x, v, rho,
P, eps 2.8e-16 (noh-paved) and 3.8e-15 (sod2d); cell volumes and centroids, interpolant and its gradient
<= 2.7e-15."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from svph import runner

pytestmark = pytest.mark.mpi

SCENES = {  # short runs of test_mpi.py's scenes: void generators (noh-paved), periodic images from another rank (sod2d)
    "noh-paved": ("noh-cyl-2d-paved.opts", {"svph_noh_nr": 12, "ts_max_steps": 20}),
    "sod2d": ("sod-2d.opts", {"svph_riemann_nx": 60, "ts_max_steps": 10}),
}
FIELDS = ("x", "v", "rho", "P", "eps")

PRELUDE = """
import json, sys
import numpy as np
from mpi4py import MPI
import svph
from svph import PETSc

world = MPI.COMM_WORLD
opts_file, extra, out = sys.argv[1], json.loads(sys.argv[2]), sys.argv[3]
opts = svph.parse_options_file(opts_file)
opts.update(extra)
FIELDS = ("x", "v", "rho", "P", "eps")
"""

SCENE = PRELUDE + """
with svph.Solver(opts, comm=world) as s:
    s.solve()
    local = {k: s.field(k) for k in FIELDS + ("id",)}
    glob = {k: s.field(k, gather=True) for k in FIELDS + ("id",)}
    on_last = s.field("rho", gather=True, root=world.size - 1)
    vol, cen = s.cell_geometry(gather=True)
    fhat, grad = s.interpolate(lambda x: 1 + 0.5 * x[:, 0] + 2 * x[:, 1], rk=True)
    fhat, grad = s.gather(fhat), s.gather(grad)
    info = dict(rank=world.rank, size=s.size, n_local=s.n_local, n_global=s.n_global, ids=local["id"].tolist(),
                lengths={k: len(v) for k, v in local.items()}, report=json.dumps(s.report(), sort_keys=True),
                n_faces=len(s.faces()["a"]), stats=s.tessellation_stats(), total=s.tessellation_stats(total=True),
                on_last=None if on_last is None else len(on_last))
infos = world.gather(info, root=0)
if world.rank == 0:
    np.savez(out + ".npz", vol=vol, cen=cen, fhat=fhat, grad=grad, **glob)
    with open(out + ".json", "w") as fh:
        json.dump(infos, fh)
"""


def mpirun(tmp_path, code, *args, np_=2, timeout=180, env=None, check=True):
    """Run ``code`` as a script under ``mpiexec -n np_`` (this Python, the repository's svph, the build of
    runner.build_dir()); return the CompletedProcess (with ``.wall_s``)."""
    script = tmp_path / f"script_{abs(hash(code)) % 10**8}.py"
    script.write_text(textwrap.dedent(code))  # (PRELUDE-based scripts are not indented: unchanged)
    e = dict(os.environ, PYTHONPATH=str(runner.ROOT / "python"), SVPH_BUILD_DIR=str(runner.build_dir()),
             OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", **(env or {}))
    cmd = ["mpiexec", "-n", str(np_), "--oversubscribe", sys.executable, str(script), *map(str, args)]
    t0 = time.perf_counter()
    # its own process group: a hung job is ended whole (mpiexec and its ranks), not just mpiexec
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path, env=e,
                          start_new_session=True) as p:
        try:
            out, err = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGTERM)
            try:
                p.communicate(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.communicate()
            raise AssertionError(f"{' '.join(cmd)} did not end within {timeout} s (a hang)") from None
    proc = subprocess.CompletedProcess(cmd, p.returncode, out, err)
    proc.wall_s = time.perf_counter() - t0
    if check:
        assert proc.returncode == 0, f"{' '.join(cmd)}: status {proc.returncode}\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    return proc


@pytest.fixture(scope="module")
def scene_runs(tmp_path_factory):
    """scene_runs(scene, np_) -> (npz arrays of rank 0, list of every rank's info), each run once per module."""
    cache, d = {}, tmp_path_factory.mktemp("mpipy")

    def _run(scene, np_):
        if (scene, np_) not in cache:
            opts, extra = SCENES[scene]
            out = d / f"{scene}-{np_}"
            mpirun(d, SCENE, runner.ROOT / "options" / opts, json.dumps(extra), out, np_=np_)
            with open(f"{out}.json") as fh:
                cache[scene, np_] = (dict(np.load(f"{out}.npz")), json.load(fh))
        return cache[scene, np_]

    return _run


def max_rel_diff(a, b, keys=FIELDS):
    """The largest difference of the arrays ``a[k]`` and ``b[k]`` (rows by id) relative to the scale of each."""
    return max(np.abs(a[k] - b[k]).max() / max(np.abs(a[k]).max(), 1e-300) for k in keys)


@pytest.mark.parametrize("scene", list(SCENES))
def test_gathered_fields_match_one_rank(scene_runs, scene):
    """field(name, gather=True) on 2 ranks is the 1-rank run's field, ordered by id; so are the gathered
    cell geometry and the (collective) interpolant."""
    (one, info1), (two, info2) = scene_runs(scene, 1), scene_runs(scene, 2)
    n = info1[0]["n_global"]
    assert np.array_equal(one["id"], np.arange(n)) and np.array_equal(two["id"], np.arange(n))
    assert two["x"].shape == one["x"].shape == (n, 2)
    diff = max_rel_diff(one, two)
    assert diff <= 1e-10, diff
    assert max_rel_diff(one, two, ("vol", "cen", "fhat", "grad")) <= 1e-10
    r1, r2 = json.loads(info1[0]["report"]), json.loads(info2[0]["report"])
    assert (r1["n_ranks"], r2["n_ranks"]) == (1, 2) and r1["steps"] == r2["steps"] and r2["n_particles"] == n
    assert r2["errors"]["rho"]["L1"] == pytest.approx(r1["errors"]["rho"]["L1"], rel=1e-9)


@pytest.mark.parametrize("scene", list(SCENES))
def test_local_parts_partition_the_particles(scene_runs, scene):
    """Each rank holds a nonempty part: the local lengths add up to n_global, the ids are disjoint and
    cover 0..n-1; every local field has n_local rows; gather(root=1) gives the array on rank 1 only."""
    _, info = scene_runs(scene, 2)
    n = info[0]["n_global"]
    assert [i["rank"] for i in info] == [0, 1] and all(i["size"] == 2 and i["n_global"] == n for i in info)
    assert all(i["n_local"] > 0 for i in info) and sum(i["n_local"] for i in info) == n
    ids = [set(i["ids"]) for i in info]
    assert not ids[0] & ids[1] and ids[0] | ids[1] == set(range(n))
    for i in info:
        assert set(i["lengths"].values()) == {i["n_local"]}, i["lengths"]
    assert [i["on_last"] for i in info] == [None, n]


@pytest.mark.parametrize("scene", list(SCENES))
def test_report_and_tessellation_counts(scene_runs, scene):
    """report() is the same dict on both ranks (timings included: the slowest rank's); each rank's faces
    are its own, a face between the ranks listed once, so the local face counts and volumes add up to
    the report's (and to tessellation_stats(total=True))."""
    _, info = scene_runs(scene, 2)
    assert info[0]["report"] == info[1]["report"]
    tess = json.loads(info[0]["report"])["tessellation"]
    assert sum(i["n_faces"] for i in info) == tess["n_faces"]
    assert sum(i["stats"]["n_faces"] for i in info) == tess["n_faces"]
    assert sum(i["stats"]["volume"] for i in info) == pytest.approx(tess["volume"], rel=1e-12)
    for i in info:
        assert i["total"]["n_faces"] == tess["n_faces"] and i["total"]["n_open_faces"] == tess["n_open_faces"]
        assert i["total"]["volume"] == pytest.approx(tess["volume"], rel=1e-12)


def test_sub_communicators_are_one_rank_solvers(scene_runs, tmp_path):
    """COMM_WORLD.Split into singletons: each rank runs its own one-rank solver (rank 0 through the mpi4py
    communicator, rank 1 through a petsc4py Comm of it) and gets the one-rank answer."""
    code = PRELUDE + textwrap.dedent("""
    sub = world.Split(world.rank, 0)
    comm = sub if world.rank == 0 else PETSc.Comm(sub)
    with svph.Solver(opts, comm=comm) as s:
        s.solve()
        glob = {k: s.field(k, gather=True) for k in FIELDS + ("id",)}
        info = dict(size=s.size, n_ranks=s.report()["n_ranks"], n_local=s.n_local, n_global=s.n_global)
    np.savez(f"{out}-{world.rank}.npz", **glob)
    with open(f"{out}-{world.rank}.json", "w") as fh:
        json.dump(info, fh)
    """)
    opts, extra = SCENES["noh-paved"]
    mpirun(tmp_path, code, runner.ROOT / "options" / opts, json.dumps(extra), tmp_path / "sub")
    one, info1 = scene_runs("noh-paved", 1)
    n = info1[0]["n_global"]
    for r in (0, 1):
        info = json.loads((tmp_path / f"sub-{r}.json").read_text())
        assert info == {"size": 1, "n_ranks": 1, "n_local": n, "n_global": n}
        mine = dict(np.load(tmp_path / f"sub-{r}.npz"))
        assert np.array_equal(mine["id"], np.arange(n))
        assert max_rel_diff(one, mine) <= 1e-10


def test_run_under_mpiexec(scene_runs, tmp_path):
    """svph.run(options_file, **options) under mpiexec (PETSC_COMM_WORLD by default) returns the same
    global report on every rank."""
    code = """
    import json, sys
    from mpi4py import MPI
    import svph
    report = svph.run(sys.argv[1], **json.loads(sys.argv[2]))
    reports = MPI.COMM_WORLD.gather(json.dumps(report, sort_keys=True), root=0)
    if MPI.COMM_WORLD.rank == 0:
        with open(sys.argv[3], "w") as fh:
            json.dump(reports, fh)
    """
    opts, extra = SCENES["sod2d"]
    mpirun(tmp_path, code, runner.ROOT / "options" / opts, json.dumps(extra), tmp_path / "run.json")
    reports = json.loads((tmp_path / "run.json").read_text())
    assert len(reports) == 2 and reports[0] == reports[1]
    r, ref = json.loads(reports[0]), json.loads(scene_runs("sod2d", 1)[1][0]["report"])
    assert r["n_ranks"] == 2 and r["n_particles"] == ref["n_particles"] and r["steps"] == ref["steps"]
    for f in ("rho", "v", "P", "eps"):
        assert r["errors"][f]["L1"] == pytest.approx(ref["errors"][f]["L1"], rel=1e-9)


def test_chunked_solve_on_two_ranks(tmp_path):
    """Solver.solve(steps=k) on 2 ranks (particles migrate between chunks' steps: the noh-paved scene)
    continues bitwise as the uninterrupted 2-rank run, and a stop time lands on every rank."""
    code = PRELUDE + """
opts["ts_max_steps"] = 24
with svph.Solver(opts, comm=world) as s:
    s.solve()
    ref = {k: s.field(k, gather=True) for k in FIELDS}
with svph.Solver(opts, comm=world) as s:
    while s.steps < 24:
        s.solve(steps=5)
    got = {k: s.field(k, gather=True) for k in FIELDS}
    rep = s.report()
with svph.Solver(opts, comm=world) as s:
    s.solve(t_final=0.01)
    t = world.allgather(s.time)
same = all(np.array_equal(ref[k], got[k]) for k in FIELDS)
if world.rank == 0:
    with open(out + ".json", "w") as fh:
        json.dump({"same": same, "steps": rep["steps"], "t": t, "migrations": rep["parallel"]["migrations"]}, fh)
"""
    opts, extra = SCENES["noh-paved"]
    extra = {k: v for k, v in extra.items() if k != "ts_max_steps"}
    mpirun(tmp_path, code, runner.ROOT / "options" / opts, json.dumps(extra), tmp_path / "chunks")
    info = json.loads((tmp_path / "chunks.json").read_text())
    assert info["same"] and info["steps"] == 24 and info["t"] == [0.01, 0.01], info
    assert info["migrations"] > 0  # measured 12: chunk boundaries fall between migrating steps


def test_error_on_one_rank_is_raised_on_every_rank(tmp_path):
    """A bad option value on rank 1 only (-svph_cfl 5), a wrong array on rank 1 only (interpolate) and a
    bad name on both ranks: every rank raises (svph.Error, or the failing rank's own exception), with the
    failing rank's message, and the ranks stay in step: a good solver runs afterwards."""
    code = """
    import json, sys
    import numpy as np
    from mpi4py import MPI
    import svph
    from svph import PETSc

    world = MPI.COMM_WORLD
    SOD = {"svph_problem_type": "riemann", "svph_problem_n": 40}
    seen = []

    def record(what, e):
        seen.append(dict(what=what, type=type(e).__name__, text=str(e), rank=getattr(e, "rank", None),
                         ranks=getattr(e, "ranks", None)))

    try:
        svph.Solver(dict(SOD, svph_cfl=5.0 if world.rank == 1 else 0.3), comm=PETSc.COMM_WORLD)
    except Exception as e:
        record("option", e)
    with svph.Solver(SOD, comm=world) as s:
        try:
            s.interpolate(np.zeros(s.n_local + world.rank))
        except Exception as e:
            record("interpolate", e)
        try:
            s.field("nope", gather=True)
        except Exception as e:
            record("field", e)
        s.solve()
        seen.append(dict(what="solved", n_ranks=s.report()["n_ranks"]))
    seen = world.gather(seen, root=0)
    if world.rank == 0:
        with open(sys.argv[1], "w") as fh:
            json.dump(seen, fh)
    """
    proc = mpirun(tmp_path, code, tmp_path / "errors.json", timeout=120)
    assert proc.wall_s < 100
    seen = json.loads((tmp_path / "errors.json").read_text())
    for rank, events in enumerate(seen):
        ev = {e["what"]: e for e in events}
        assert list(ev) == ["option", "interpolate", "field", "solved"], events
        assert ev["option"]["type"] == "Error" and "-svph_cfl 5" in ev["option"]["text"]
        assert ev["option"]["rank"] == 1 and ev["option"]["ranks"] == [1]
        assert ev["interpolate"]["type"] == ("ValueError" if rank == 1 else "Error")
        assert "values for" in ev["interpolate"]["text"]
        assert ev["field"]["type"] == "Error" and 'Unknown particle field "nope"' in ev["field"]["text"]
        assert ev["field"]["ranks"] == [0, 1] and ev["field"]["rank"] == rank
        assert ev["solved"]["n_ranks"] == 2


def test_error_inside_a_collective_ends_the_job(tmp_path):
    """A particle leaving through an open side fails on the rank that owns it, inside SVPHSolve, while
    the other rank waits for it in a collective call: the failing rank prints its error and aborts the
    job after SVPH_MPI_ERROR_TIMEOUT seconds (2 here): a nonzero status, never a hang."""
    code = """
    from mpi4py import MPI
    import svph
    s = svph.Solver({"svph_problem_type": "points", "svph_problem_n": 400, "svph_points_bc": "open", "ts_max_steps": 20},
                    comm=MPI.COMM_WORLD)
    s.solve()
    print("not reached", flush=True)
    """
    proc = mpirun(tmp_path, code, timeout=120, env={"SVPH_MPI_ERROR_TIMEOUT": "2"}, check=False)
    assert proc.returncode != 0 and "not reached" not in proc.stdout
    assert "Particle 331 at (" in proc.stderr and "lies outside the domain" in proc.stderr, proc.stderr[-3000:]
    assert "MPI_Abort" in proc.stderr and proc.wall_s < 60
