"""Bad input (issue 11): every case stops with a non-zero exit status (an error code, not a signal), within
the timeout (no hang), without a report, and with a short message that names the option, value or file;
the command line prints it in two lines (the full PETSc trace is one option away, -svph_error_trace).

The cases are grouped as the issue lists them: option values (NaN, +-inf, negative, zero, out of range,
non-numeric), misspelt names, unknown types, malformed options files, states that are not physical,
outputs that cannot be written (refused before the run computes), and an error in the middle of a run
(the files written before it stay valid). More cases live beside the code they test: the points
problem's domains (tests/unit/test_points.py), the 1D scenes' options (tests/regression/test_1d_scenes.py),
the MPI ones (tests/regression/test_mpi.py)."""
import re
import subprocess

import pytest

from svph import runner

SOD = "sod-1d.opts"
SEDOV = "sedov-cyl-2d.opts"
NOH2 = "noh-cyl-2d-lattice.opts"

# (options file, arguments, the error line must contain this)
CASES = {
    # option values
    "cfl-nan": (SOD, ("-svph_cfl", "nan"), "-svph_cfl nan: the value must be a finite number"),
    "cfl-inf": (SOD, ("-svph_cfl", "inf"), "-svph_cfl inf: the value must be a finite number"),
    "cfl-minus-inf": (SOD, ("-svph_cfl", "-inf"), "-svph_cfl -inf: the value must be a finite number"),
    "cfl-overflow": (SOD, ("-svph_cfl", "1e400"), "-svph_cfl 1e400: the value must be a finite number"),
    "cfl-negative": (SOD, ("-svph_cfl", "-1"), "must be in (0, 2]"),
    "cfl-zero": (SOD, ("-svph_cfl", "0"), "must be in (0, 2]"),
    "cfl-too-large": (SOD, ("-svph_cfl", "3"), "must be in (0, 2]"),
    "cfl-text": (SOD, ("-svph_cfl", "abc"), "Input string abc has no numeric value"),
    "cfl-empty": (SOD, ("-svph_cfl", ""), "-svph_cfl needs a value (none was given: the default would be used silently)"),
    "cfl-value-forgotten": (SOD, ("-svph_cfl", "-svph_nperh", "2"), "-svph_cfl needs a value"),
    "nperh-inf": (SOD, ("-svph_nperh", "inf"), "-svph_nperh inf: the value must be a finite number"),
    "nperh-zero": (SOD, ("-svph_nperh", "0"), "-svph_nperh 0"),
    "n-zero": (SOD, ("-svph_problem_n", "0"), "-svph_problem_n 0: a scene needs at least 2 particles"),
    "n-negative": (SOD, ("-svph_problem_n", "-5"), "-svph_problem_n -5: a scene needs at least 2 particles"),
    "n-fraction": (SOD, ("-svph_problem_n", "1.5"), "Input string 1.5 has no integer value"),
    "gamma-one": (SOD, ("-svph_eos_gamma", "1"), "the ideal-gas gamma must be a finite number > 1"),
    "gamma-nan": (SOD, ("-svph_eos_gamma", "nan"), "-svph_eos_gamma nan: the value must be a finite number"),
    "hmin-above-hmax": (SOD, ("-svph_hmin", "2"), "must satisfy 0 < hmin < hmax"),
    "visc-cq-negative": (SOD, ("-svph_visc_cq", "-1"), "-svph_visc_cq -1"),
    "dt-initial-negative": (SOD, ("-svph_dt_initial", "-1"), "-svph_dt_initial -1"),
    "max-time-negative": (SOD, ("-ts_max_time", "-1"), "-ts_max_time -1"),
    "max-time-nan": (SOD, ("-ts_max_time", "nan"), "-ts_max_time nan: the value must be a finite number"),
    "diaphragm-outside": (SOD, ("-svph_riemann_x0", "1.5"), "-svph_riemann_x0 1.5"),
    "domain-inverted": (SOD, ("-svph_riemann_xmin", "2"), "must be below -svph_riemann_xmax"),
    "noh-rings-negative": (NOH2, ("-svph_noh_nr", "-1"), "-svph_noh_nr -1 must be in [2, 1e5]"),
    "sedov-nx-zero": (SEDOV, ("-svph_sedov_nx", "0"), "-svph_sedov_nx 0 must be in [2, 1e5]"),
    "halo-skin-negative": (SOD, ("-svph_halo_skin", "-1"), "-svph_halo_skin -1"),
    "migrate-fraction-one": (SOD, ("-svph_migrate_fraction", "1"), "-svph_migrate_fraction 1"),
    # misspelt names (refused before anything is computed, with the closest names)
    "misspelt-cfl": (SOD, ("-svph_cfll", "0.3"), "Unknown option -svph_cfll: did you mean -svph_cfl?"),
    "misspelt-energy": (SEDOV, ("-svph_sedov_enrgy", "1"), "Unknown option -svph_sedov_enrgy: did you mean -svph_sedov_energy?"),
    "invented-name": (SOD, ("-svph_riemann_eps_r", "1"), "Unknown option -svph_riemann_eps_r"),
    # unknown types: the message lists what is registered
    "method-type": (SOD, ("-svph_method_type", "sphh"), 'Unknown method type "sphh" (-svph_method_type); registered: svph, sph, asph'),
    "kernel-type": (SOD, ("-svph_kernel_type", "gauss"), 'Unknown kernel type "gauss" (-svph_kernel_type); registered: cubic, quintic, wendlandc4'),
    "visc-type": (SOD, ("-svph_visc_type", "vnr"), 'Unknown viscosity type "vnr" (-svph_visc_type); registered: none, talk, mg, tensor'),
    "eos-type": (SOD, ("-svph_eos_type", "stiffened"), 'Unknown EOS type "stiffened" (-svph_eos_type); registered: ideal'),
    "problem-type": (SOD, ("-svph_problem_type", "rayleigh-taylor"), 'Unknown problem type "rayleigh-taylor" (-svph_problem_type); registered: riemann, noh, points, sedov, gresho, kh, triplepoint'),
    "enum-value": (SOD, ("-svph_density_update", "sum"), "Unknown option sum for -svph_density_update"),
    "ts-type": (SOD, ("-ts_type", "rk9"), "rk9"),
    # states that are not physical
    "density-negative": (SOD, ("-svph_riemann_rho_l", "-1"), "-svph_riemann_rho_l -1"),
    "density-zero": (SOD, ("-svph_riemann_rho_r", "0"), "-svph_riemann_rho_r 0"),
    "pressure-negative": (SOD, ("-svph_riemann_p_r", "-0.1"), "-svph_riemann_p_r -0.1"),
    "sedov-energy-negative": (SEDOV, ("-svph_sedov_energy", "-1"), "-svph_sedov_energy -1"),
    "sedov-density-zero": (SEDOV, ("-svph_sedov_rho0", "0"), "-svph_sedov_rho0 0"),
    # outputs that cannot be written: refused before the run computes
    "report-dir": (SOD, ("-svph_report_json", "/nonexistent-dir/r.json"), "-svph_report_json /nonexistent-dir/r.json: cannot write into the directory /nonexistent-dir"),
    "csv-dir": (SOD, ("-svph_particles_view", "ascii:/nonexistent-dir/p.csv:ascii_csv"), "-svph_particles_view /nonexistent-dir/p.csv: cannot write into the directory"),
    "hdf5-dir": (SOD, ("-svph_particles_view", "hdf5:/nonexistent-dir/p.h5"), "-svph_particles_view /nonexistent-dir/p.h5: cannot write into the directory"),
    "vtu-dir": ("sod-2d.opts", ("-svph_voronoi_vtu", "/nonexistent-dir/v"), "-svph_voronoi_vtu /nonexistent-dir/v: cannot write into the directory"),
}


def first_error(stderr):
    lines = [ln.split("PETSC ERROR:", 1)[1].strip() for ln in stderr.splitlines() if "PETSC ERROR:" in ln]
    return lines


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input(tmp_path, name):
    opts, args, needle = CASES[name]
    # the report of a refused run is not written (the report-dir case asks for its own)
    report = "-svph_report_json" not in args
    r = runner.run(*args, options_file=opts, cwd=tmp_path, report=report, check=False, timeout=120)
    assert 0 < r.returncode < 128, r  # an error code, not a crash signal
    assert r.report is None
    lines = first_error(r.stderr)
    assert lines and needle in lines[0], (needle, r.stderr[-3000:])
    # two lines: what, and where (with the option that prints the whole trace)
    assert len(lines) == 2 and "-svph_error_trace" in lines[1], r.stderr[-3000:]
    assert "Configure options" not in r.stderr and "Option left" not in r.stderr


def test_error_trace_option(tmp_path):
    """-svph_error_trace gives PETSc's full trace (configure options and every level) instead."""
    r = runner.run("-svph_cfl", 3, "-svph_error_trace", options_file=SOD, cwd=tmp_path, check=False, timeout=120)
    assert r.returncode != 0 and "Configure options" in r.stderr and "#1 SVPHSetFromOptions()" in r.stderr


OPTIONS_FILES = {
    "no-dash": (b"svph_cfl 0.3\n", "Unknown first token in options file"),
    "extra-token": (b"-svph_cfl 0.3 0.4\n", "extra token 0.4"),
    "binary": (b"\x00\x01\x02-svph_cfl 0.3\n", "is not a text file (a NUL byte at offset 0)"),
    "value-missing": (b"-svph_method_type\n", "-svph_method_type needs a value"),
    "misspelt-inside": (b"-svph_problem_type riemann\n-svph_nperhh 2\n", "Unknown option -svph_nperhh: did you mean -svph_nperh?"),
}


@pytest.mark.parametrize("name", list(OPTIONS_FILES))
def test_malformed_options_file(tmp_path, name):
    text, needle = OPTIONS_FILES[name]
    f = tmp_path / f"{name}.opts"
    f.write_bytes(text)
    r = runner.run(options_file=f, cwd=tmp_path, check=False, timeout=120)
    assert 0 < r.returncode < 128 and r.report is None, r
    lines = first_error(r.stderr)
    assert lines and needle in lines[0], (needle, r.stderr[-3000:])
    assert "Configure options" not in r.stderr


@pytest.mark.parametrize("path,needle", [("missing.opts", "Unable to open options file"), ("adir", "is a directory")])
def test_options_file_not_readable(tmp_path, path, needle):
    (tmp_path / "adir").mkdir()
    p = subprocess.run([str(runner.executable()), "-options_file", str(tmp_path / path)], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert 0 < p.returncode < 128, p
    lines = first_error(p.stderr)
    assert lines and needle in lines[0] and str(tmp_path / path) in lines[0], p.stderr
    assert "Configure options" not in p.stderr


def test_files_before_an_error_stay_valid(tmp_path):
    """A particle leaves through an open side at step 2: the run stops with the particle's id and
    position, and the Voronoi files written before (steps 0 and 1) are whole VTU files and the .pvd
    collection lists them."""
    meshio = pytest.importorskip("meshio")
    r = runner.run("-svph_problem_type", "points", "-svph_problem_n", 400, "-svph_points_bc", "open", "-ts_max_steps", 40,
                   "-svph_dt_length", "spheral",  # Spheral's step: the particle leaves at step 2 (docs/timestep.md)
                   "-svph_voronoi_vtu", tmp_path / "v", "-svph_voronoi_vtu_interval", 1, cwd=tmp_path, check=False, timeout=120)
    assert 0 < r.returncode < 128 and r.report is None
    assert re.search(r"Particle \d+ at \(", r.stderr) and "lies outside the domain" in r.stderr, r.stderr[-2000:]
    files = sorted(tmp_path.glob("v_*.vtu"))
    assert len(files) >= 2, files
    for f in files:
        m = meshio.read(f)
        assert len(m.cells) > 0 and m.cell_data["rho"][0].size > 0
    pvd = (tmp_path / "v.pvd").read_text()
    assert all(f.name in pvd for f in files) and pvd.rstrip().endswith("</VTKFile>")
