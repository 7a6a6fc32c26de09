"""The report's memory block (issue 13): the peak resident set of the process, and the heap the scene
holds per local particle at the end (the heap in use less the heap before the set-up, the largest
rank's). Measured: Sod 1D 767 B/particle at 1e4 particles, 755 at 1e5; the 2D Noh lattice 2330 B at
7857, 2289 at 31 417 (2 ranks: 2721, the halo's share); 2522 B at 7857 since the void rule serves 2D and
3D (issue 12: its face list, 150 B, and the plex orientations, 30 B, are kept across steps); 3082 B since
the face-stencil cache is on by default (+1030 B: the density sum's stencils, kept for the rates) and the 2D
plex is built only on demand (-540 B: no step reads it); 3133 B with the file's n_h 1.0 (3143 at 1.25, the
buffers' growth steps: the smaller stencils do not show)."""
import pytest

from svph import runner


@pytest.mark.parametrize("opts,args,lo,hi", [
    ("sod-1d.opts", ("-svph_problem_n", 100000), 600, 900),
    ("noh-cyl-2d-lattice.opts", ("-svph_noh_nr", 100), 2500, 3300),
])
def test_memory_per_particle(tmp_path, opts, args, lo, hi):
    r = runner.run(*args, "-ts_max_steps", 3, options_file=opts, cwd=tmp_path)
    m = r.report["memory"]
    assert lo <= m["bytes_per_particle"] <= hi, m
    assert m["peak_bytes"] > m["bytes_per_particle"] * r.report["n_particles"], m
