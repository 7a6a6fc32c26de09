"""The strong-scaling benchmark script (tests/bench/bench_mpi.py, `make bench-mpi`) runs end to end:
--quick (2D Noh lattice at nr 40, svph and sph, 1 and 2 ranks, one repeat, ~5 s) prints its tables
and writes its JSON. Timings are not checked (the machine is shared); the phase groups are checked
to be disjoint shares that add up to the whole."""
import importlib.util
import json
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def load_bench():
    spec = importlib.util.spec_from_file_location("bench_mpi", ROOT / "tests" / "bench" / "bench_mpi.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.mpi
def test_quick_run_prints_tables_and_json(tmp_path, capsys):
    bench = load_bench()
    out = bench.main(["--quick", "--json", str(tmp_path / "b.json")])
    text = capsys.readouterr().out
    for title in ("Strong scaling", "Shares of the solve time", "Partition and halo", "Halo model"):
        assert title in text, text
    assert len([l for l in text.splitlines() if l.split()[:2] in (["1256", "svph"], ["1256", "sph"])]) == 2 + 4 + 2 + 2, text
    data = json.loads((tmp_path / "b.json").read_text())
    assert data["nr"] == [40] and data["repeats"] == 1 and data["ranks"] == [1, 2]
    assert {(r["method"], r["np"]) for r in data["runs"]} == {("svph", 1), ("svph", 2), ("sph", 1), ("sph", 2)}
    for r in data["runs"]:
        assert r["steps"] == 20 and r["n_particles"] == 1256 and r["t_final"] < bench.MAX_TIME
        assert r["solve_s"] > 0 and r["process_s"] >= r["solve_s"]
    for row in out["rows"]:
        s = [row["shares"][k] for k in bench.PHASES if row["shares"][k] is not None]
        assert all(x >= 0 for x in s) and sum(s) == pytest.approx(1.0)
        if row["np"] == 2:
            assert row["solve_speedup"] is not None and row["solve_efficiency"] == pytest.approx(row["solve_speedup"] / 2)


def test_missing_keys_print_na(capsys):
    """A report without the parallel section or a timing key still gives every table, with n/a."""
    bench = load_bench()
    run = {"nr": 40, "method": "svph", "np": 2, "n_particles": 100, "steps": 2, "t_final": 0.01, "solve_s": 1.0,
           "process_s": 1.5, "timings": {"SVPHVorBuild": 0.5}, "timings_mean": None, "event_counts": None, "parallel": None}
    one = dict(run, np=1, solve_s=1.8, process_s=2.0)
    rows = bench.summarize([one, run], [1, 2], "timings")
    assert rows[1]["solve_speedup"] == pytest.approx(1.8) and rows[1]["shares"]["halo"] is None
    assert rows[1]["shares"]["tess"] == pytest.approx(0.5) and rows[1]["shares"]["other"] == pytest.approx(0.5)

    class Args:
        steps, timings = 2, "max"

    bench.print_tables(rows, [1, 2], Args)
    text = capsys.readouterr().out
    assert "n/a" in text and "1.80" in text
