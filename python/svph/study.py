"""Convergence and cost studies: one scene, several resolutions, methods, option sets and rank counts,
repeated; the fitted orders, the error-against-run-time (Pareto) view, and a comparison with an
earlier study. Built on :mod:`svph.runner` (every run is the ``svph`` executable).

Command::

    PYTHONPATH=python /usr/bin/python3 -m svph.study --options options/sod-1d.opts --n 100 200 400 \\
        --methods svph sph --np 1 2 --out DIR [--set NAME="-opt v -opt v" ...] [--repeat K] [--jobs J]
        [--timeout S] [--compare OLD_DIR [--fail-on-regression]]

Writes ``DIR/results.csv`` (one row per run), ``DIR/results.json`` (the study's parameters and every
run's full JSON report), ``DIR/convergence.png`` (L1 errors against the resolution, log-log, the
fitted orders in the legends) and ``DIR/error_vs_time.png`` (L1(rho) against the solve's wall time,
log-log, with the Pareto front), and prints the table with the fitted orders and the cost per
particle-step. A second call with the same ``--out`` runs only what is missing or failed; a failed
run (bad option, divergence, timeout) is recorded with its message and the study goes on.

One resolution knob for every scene
-----------------------------------
``--n`` is the number of particles along the scene's reference length; :data:`RESOLUTION` maps it
to each problem's own option, chosen from a zero-step probe run of the scene (the report's
``problem``, ``dim`` and ``problem_params.geometry``), and every row records the option used
(``n_option``), its meaning (``n_meaning``) and the particle count of the run (``n_particles``). The
problems' own options keep their meanings (``-svph_problem_n`` is still the particle count in 1D,
the ring count of the cylindrical Noh, ...).

Times
-----
``wall_s`` is the report's solve time (``TSSolve``; the slowest rank's), ``particle_steps_per_s``
the report's ``n_particles * steps / wall_s``; ``cpu_s`` is the CPU time of the whole process (all
its ranks, start-up and set-up included) and ``process_s`` its elapsed time. With ``--repeat K``
every run is made K times (rows ``repeat`` 0..K-1) and the table, the plots and ``--compare`` use
the medians of the times (the errors of the repeats are the same). At most ``--jobs`` runs at once
and never more ranks at once than cores (``--oversubscribe`` lifts that); concurrent runs share the
cores, so keep ``--jobs 1`` (the default) when the times matter.
"""

import argparse
import collections
import concurrent.futures
import csv
import datetime
import hashlib
import json
import math
import os
import pathlib
import re
import shlex
import statistics
import subprocess
import sys
import threading
import time

from . import runner

__all__ = ["RESOLUTION", "Resolution", "resolution_for", "fit_order", "local_orders", "Study", "compare", "main",
           "ERROR_FIELDS", "CSV_COLUMNS"]

ERROR_FIELDS = ("rho", "v", "P", "eps")
"""The fields whose L1 errors (``errors.<f>.L1`` of the report) the study records, fits and plots."""

CSV_COLUMNS = ("method", "set", "n", "np", "repeat", "steps", "wall_s", "cpu_s", "particle_steps_per_s",
               "L1_rho", "L1_v", "L1_P", "L1_eps", "energy_rel", "status", "error",
               "n_option", "n_meaning", "n_particles", "process_s", "us_per_particle_step", "t_final")
"""The fixed columns of ``results.csv``; the scene's diagnostics follow as ``diag_<name>`` (scalars only;
lists and nested values are in ``results.json``)."""


# ----------------------------------------------------------------------------------- resolution
class Resolution:
    """How ``--n`` (particles along the scene's reference length) sets one scene's resolution.

    :arg option: the problem's option that receives the value.
    :arg meaning: what ``n`` counts, for the rows and the plot's axis label.
    :arg value: ``n -> str``, the option's value.
    :arg readback: ``report -> number``, the resolution the run actually used, from its report
        (checked against ``value(n)``: a scene that ignores the option is a failed run, not a silent one).
    """

    def __init__(self, option, meaning, value=str, readback=None):
        self.option, self.meaning, self.value, self.readback = option, meaning, value, readback

    def args(self, n):
        return [self.option, self.value(n)]


def _param(name):
    return lambda r: (r.get("problem_params") or {}).get(name)


RESOLUTION = {
    ("riemann", 1, None): Resolution("-svph_problem_n", "particles on [xmin, xmax]", readback=lambda r: r["n_particles"]),
    ("riemann", 2, None): Resolution("-svph_riemann_nx", "lattice columns along x",
                                     readback=_param("nx")),
    ("noh", 1, "planar"): Resolution("-svph_problem_n", "particles on [0, 1]", readback=lambda r: r["n_particles"]),
    ("noh", 2, "cylindrical"): Resolution("-svph_noh_nr", "particles along the radius, dr = R/n",
                                          readback=_param("nr")),
    ("sedov", 1, "planar"): Resolution("-svph_sedov_nx", "particles along [0, 1] (nx)", readback=_param("nx")),
    ("sedov", 2, "cylindrical"): Resolution("-svph_sedov_nx", "particles along a side (n x n lattice)",
                                            readback=_param("nx")),
    ("points", 1, None): Resolution("-svph_problem_n", "points on the line", readback=_param("n")),
    ("points", 2, None): Resolution("-svph_problem_n", "points along a side (n^2 points in all)", value=lambda n: str(n * n),
                                    readback=_param("n")),
    ("gresho", 2, None): Resolution("-svph_gresho_nx", "particles along a side (n x n lattice)", readback=_param("nx")),
    ("kh", 2, None): Resolution("-svph_kh_nx", "particles along a side (n x n lattice, n a multiple of 4)",
                                readback=_param("nx")),
    ("triplepoint", 2, None): Resolution("-svph_triplepoint_refine", "particles across the height 3 (60 at refine 1)",
                                         value=lambda n: repr(n / 60.0), readback=_param("refine")),
    ("riemann", 3, None): Resolution("-svph_riemann_nx", "lattice columns along x (the slab: n x ny x ny)",
                                     readback=_param("nx")),
    ("noh", 3, "spherical"): Resolution("-svph_noh_nr", "lattice cells along the radius of the ball octant, dr = R/n",
                                        readback=_param("nr")),
    ("sedov", 3, "spherical"): Resolution("-svph_sedov_nx", "particles along a side (n^3 lattice of the octant)",
                                          readback=_param("nx")),
}
"""The one table of the study's resolution knob: ``(problem, dim, geometry) -> Resolution``
(``geometry`` is ``problem_params.geometry`` where the problem has several, else ``None``). ``--n``
is always the number of particles along the scene's reference length, so a study refines any scene
without knowing its internals."""


def resolution_for(report):
    """The :class:`Resolution` of the scene a (probe) report describes; ValueError if none."""
    geom = (report.get("problem_params") or {}).get("geometry")
    for key in ((report["problem"], report["dim"], geom), (report["problem"], report["dim"], None)):
        if key in RESOLUTION:
            return RESOLUTION[key]
    raise ValueError(f"the study has no resolution knob for problem {report['problem']!r} in {report['dim']}D"
                     f"{f' ({geom})' if geom else ''}: add it to svph.study.RESOLUTION")


def _same_resolution(expected, got):
    try:
        return got is not None and math.isclose(float(expected), float(got), rel_tol=1e-9)
    except (TypeError, ValueError):
        return False


# ----------------------------------------------------------------------------------- orders
def fit_order(n, err):
    """The convergence order by least squares: ``err ~ C n^-p`` fitted in log-log.

    :arg n: resolutions (> 0); :arg err: errors (> 0; non-finite or non-positive pairs are dropped).
    :returns: ``(p, C)``, or ``(None, None)`` with fewer than two usable points or a single ``n``.
    """
    pts = [(math.log(a), math.log(b)) for a, b in zip(n, err)
           if a and b and a > 0 and b > 0 and math.isfinite(a) and math.isfinite(b)]
    if len(pts) < 2:
        return None, None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None, None
    slope = sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx
    return -slope, math.exp(my - slope * mx)


def local_orders(n, err):
    """The orders between successive resolutions, ``log(e_prev / e) / log(n / n_prev)`` (None where
    undefined); the first entry is None."""
    out = [None]
    for k in range(1, len(n)):
        a, b = err[k - 1], err[k]
        out.append(math.log(a / b) / math.log(n[k] / n[k - 1]) if a and b and a > 0 and b > 0 and n[k] != n[k - 1] else None)
    return out


# ----------------------------------------------------------------------------------- the study
def _median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def _key(method, set_name, n, np_, rep):
    return f"{method}|{set_name}|{n}|{np_}|{rep}"


def _classify(message):
    """``diverged`` for a run that stopped (time step collapse, domain error, TS divergence), else ``failed``."""
    return "diverged" if re.search(r"collaps|diverg|TS stopped|domain|NaN|not converged", message or "", re.I) else "failed"


def _first_line(text, limit=400):
    for line in (text or "").splitlines():
        if line.strip():
            return line.strip()[:limit]
    return ""


def _row(rec):
    """The CSV row of a run record."""
    rep = rec.get("report") if rec.get("status") == "ok" else None
    row = {k: rec.get(k) for k in ("method", "set", "n", "np", "repeat", "status", "error", "n_option", "n_meaning")}
    row["process_s"], row["cpu_s"] = rec.get("process_s"), rec.get("cpu_s")
    if rep:
        errs = rep.get("errors") or {}
        row.update(steps=rep["steps"], wall_s=rep["wall_s"], particle_steps_per_s=rep["particle_steps_per_s"],
                   n_particles=rep["n_particles"], t_final=rep["t_final"],
                   energy_rel=(rep.get("conservation") or {}).get("energy_rel"),
                   us_per_particle_step=1e6 / rep["particle_steps_per_s"] if rep["particle_steps_per_s"] else None)
        for f in ERROR_FIELDS:
            row[f"L1_{f}"] = (errs.get(f) or {}).get("L1")
        for k, v in (rep.get("diagnostics") or {}).items():
            if isinstance(v, (int, float, bool)) or v is None:
                row[f"diag_{k}"] = v
    return row


class Study:
    """A study: its parameters, its directory and its run records (see the module notes).

    :arg options: the scene's options file.
    :arg n: resolutions (:data:`RESOLUTION`); :arg methods: ``-svph_method_type`` values;
    :arg sets: ``{name: "-opt v -opt v"}`` option sets (default one set ``base`` without options);
    :arg np: rank counts; :arg repeat: runs per case; :arg out: the study directory;
    :arg jobs: concurrent runs; :arg timeout: seconds per run; :arg cores: the rank budget at once
        (default ``os.cpu_count()``); :arg oversubscribe: allow more ranks at once than cores;
    :arg build: the build directory (default :func:`svph.runner.build_dir`); :arg extra: options
        added to every run.
    """

    def __init__(self, options, n, methods, out, sets=None, np=(1,), repeat=1, jobs=1, timeout=900, cores=None,
                 oversubscribe=False, build=None, extra=(), progress=True, set_methods=None):
        self.options = pathlib.Path(runner._options_file(options)).resolve()
        if not self.options.exists():
            raise ValueError(f"--options {options}: no such options file")
        self.n = sorted(set(int(x) for x in n))
        self.methods = list(dict.fromkeys(methods))
        self.sets = dict(sets or {"base": ""})
        self.set_methods = {k: list(v) for k, v in (set_methods or {}).items()}  # set -> the methods it applies to (default all)
        for k, v in self.set_methods.items():
            if k not in self.sets:
                raise ValueError(f"--set-methods {k}=...: no --set named {k!r}")
            if set(v) - set(self.methods):
                raise ValueError(f"--set-methods {k}={','.join(v)}: {sorted(set(v) - set(self.methods))} not among --methods")
        self.np = sorted(set(int(x) for x in np))
        self.repeat, self.jobs, self.timeout = int(repeat), int(jobs), timeout
        self.cores = int(cores or os.cpu_count() or 1)
        self.oversubscribe, self.build, self.extra = oversubscribe, build, [str(a) for a in extra]
        self.out = pathlib.Path(out)
        self.progress = progress
        if not self.n or min(self.n) < 1:
            raise ValueError("--n: give resolutions >= 1")
        if self.repeat < 1 or self.jobs < 1 or min(self.np) < 1:
            raise ValueError("--repeat, --jobs and --np must be >= 1")
        if max(self.np) > self.cores and not oversubscribe:
            raise ValueError(f"--np {max(self.np)} is more ranks than the {self.cores} cores: pass --oversubscribe to allow it")
        self.runs = {}        # key -> record
        self.executed = []    # keys run by this call
        self.reused = []      # keys taken from an earlier call
        self.session = 1
        self.scene = {}       # set name -> probe record
        self._lock = threading.Lock()        # the records
        self._save_lock = threading.Lock()   # the files (concurrent runs finish at once)

    # ---------------------------------------------------------------- persistence
    def _meta(self):
        return {"options": str(self.options), "options_sha1": hashlib.sha1(self.options.read_bytes()).hexdigest(),
                "n": self.n, "methods": self.methods, "sets": self.sets, "set_methods": self.set_methods, "np": self.np, "repeat": self.repeat,
                "extra": self.extra, "session": self.session, "scene": self.scene,
                "executable": str(runner.executable(self.build))}

    def load(self):
        """Read an earlier call's records from ``out/results.json`` (the resume)."""
        path = self.out / "results.json"
        if not path.exists():
            return
        old = json.loads(path.read_text())
        meta = old.get("study", {})
        if meta.get("options_sha1") and meta["options_sha1"] != self._meta()["options_sha1"]:
            raise ValueError(f"{self.out} holds a study of another scene ({meta.get('options')}, changed or different "
                             f"options file): use another --out")
        self.session = int(meta.get("session", 0)) + 1
        self.runs = {k: r for k, r in old.get("runs", {}).items()}
        self.scene = {s: sc for s, sc in (meta.get("scene") or {}).items() if s in self.sets and not sc.get("error")}

    def save(self):
        """Write ``results.json`` and ``results.csv`` (atomically: a study killed part-way keeps what it ran)."""
        with self._save_lock:
            self._save()

    def _save(self):
        self.out.mkdir(parents=True, exist_ok=True)
        with self._lock:
            runs = dict(self.runs)
        data = {"study": self._meta(), "runs": runs}
        tmp = self.out / "results.json.tmp"
        tmp.write_text(json.dumps(data, indent=1) + "\n")
        os.replace(tmp, self.out / "results.json")
        rows = [_row(r) for r in self._ordered(runs.values())]
        extra = list(dict.fromkeys(k for r in rows for k in r if k not in CSV_COLUMNS))
        tmp = self.out / "results.csv.tmp"
        with open(tmp, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=[*CSV_COLUMNS, *extra], extrasaction="ignore")
            w.writeheader()
            for r in rows:
                w.writerow({k: ("" if v is None else v) for k, v in r.items()})
        os.replace(tmp, self.out / "results.csv")

    def _ordered(self, recs):
        m = {x: i for i, x in enumerate(self.methods)}
        s = {x: i for i, x in enumerate(self.sets)}
        return sorted(recs, key=lambda r: (m.get(r["method"], 99), s.get(r["set"], 99), r["np"], r["n"], r["repeat"]))

    # ---------------------------------------------------------------- running
    def cases(self):
        """Every run of the study as ``(method, set, n, np, repeat)``; repeats outermost, so that load
        drift on a shared machine hits every case alike."""
        return [(m, s, n, p, k) for k in range(self.repeat) for m in self.methods for s in self.sets
                if m in self.set_methods.get(s, self.methods) for n in self.n for p in self.np]

    def todo(self):
        """The cases without an ``ok`` record of the same options (missing, failed or changed)."""
        out = []
        for m, s, n, p, k in self.cases():
            rec = self.runs.get(_key(m, s, n, p, k))
            if rec is None or rec.get("status") != "ok" or rec.get("set_args") != self.sets[s] or rec.get("extra", []) != self.extra:
                out.append((m, s, n, p, k))
        return out

    def probe(self, set_name):
        """The scene of one option set from a zero-step run: problem, dim, geometry, its resolution knob."""
        args = shlex.split(self.sets[set_name])
        try:
            r = runner.run(*args, *self.extra, "-ts_max_steps", 0, options_file=self.options, cwd=self.out / "probe" / set_name,
                           tag="probe", timeout=self.timeout, build=self.build, mpiexec_args=self._mpiexec_args(), check=False)
        except subprocess.TimeoutExpired as e:
            rec = {"error": self._message(e), "status": "timeout"}
        else:
            try:
                runner.check_result(r)
                res = resolution_for(r.report)
                rec = {"problem": r.report["problem"], "dim": r.report["dim"],
                       "geometry": (r.report.get("problem_params") or {}).get("geometry"),
                       "n_option": res.option, "n_meaning": res.meaning, "error": None}
            except (runner.RunError, ValueError) as e:
                rec = {"error": r.error_detail or self._message(e), "status": "failed"}
        self.scene[set_name] = rec
        return rec

    def _mpiexec_args(self):
        # mpiexec refuses more ranks than cores unless told: the study's own budget is the guard
        return ("--oversubscribe",)

    @staticmethod
    def _message(e):
        if isinstance(e, subprocess.TimeoutExpired):
            return f"timeout after {e.timeout:g} s"
        text = str(e)
        m = re.search(r"exited with status \d+: (.+)", text)
        if m and m.group(1).strip():
            return m.group(1).strip()[:400]
        return _first_line(text)

    def run_case(self, case):
        """Run one case; returns its record (status ``ok``, ``failed``, ``diverged`` or ``timeout``)."""
        m, s, n, p, k = case
        sc = self.scene[s]
        rec = {"method": m, "set": s, "n": n, "np": p, "repeat": k, "set_args": self.sets[s], "extra": self.extra,
               "session": self.session, "n_option": sc.get("n_option"), "n_meaning": sc.get("n_meaning"),
               "started": datetime.datetime.now().isoformat(timespec="seconds")}
        if sc.get("error"):
            rec.update(status=sc["status"], error=f"set-up of the scene: {sc['error']}")
            return rec
        res = resolution_for({"problem": sc["problem"], "dim": sc["dim"], "problem_params": {"geometry": sc["geometry"]}})
        args = ["-svph_method_type", m, *shlex.split(self.sets[s]), *self.extra, *res.args(n)]
        rec["args"] = args
        d = self.out / "runs" / f"{m}-{s}-n{n}-np{p}-r{k}"
        try:
            r = runner.run(*args, options_file=self.options, np=p, cwd=d, tag="run", timeout=self.timeout, build=self.build,
                           mpiexec_args=self._mpiexec_args(), check=False)
        except subprocess.TimeoutExpired as e:
            rec.update(status="timeout", error=self._message(e), process_s=float(e.timeout))
            return rec
        rec.update(process_s=r.wall_s, cpu_s=r.cpu_s, report=r.report)
        try:
            runner.check_result(r)
        except runner.RunError as e:
            msg = r.error_detail or self._message(e)
            rec.update(status=_classify(msg) if r.returncode != 0 else "failed", error=msg)
            return rec
        got = res.readback(r.report) if res.readback else None
        if res.readback and not _same_resolution(res.value(n), got):
            rec.update(status="failed", error=f"{res.option} {res.value(n)} was not applied: the report says {got}")
            return rec
        rec.update(status="ok", error=None)
        return rec

    def execute(self):
        """Run what :meth:`todo` lists (at most ``jobs`` at once, at most ``cores`` ranks at once unless
        ``oversubscribe``), saving after every run. Returns the keys run."""
        self.out.mkdir(parents=True, exist_ok=True)
        self.load()
        todo = self.todo()
        self.reused = [_key(*c) for c in self.cases() if c not in todo]
        for s in self.sets:  # the scene of every set with runs to make (the others' is in results.json)
            if s not in self.scene or any(c[1] == s for c in todo):
                self.probe(s)
        self.save()
        budget = threading.Condition()
        in_use = [0]
        cap = self.cores if not self.oversubscribe else max(self.cores, self.jobs * max(self.np))
        done, t0, total = [0], time.perf_counter(), len(todo)

        def work(case):
            p = case[3]
            with budget:
                budget.wait_for(lambda: in_use[0] + p <= cap or in_use[0] == 0)
                in_use[0] += p
            t_start = time.time()
            try:
                rec = self.run_case(case)
            finally:
                with budget:
                    in_use[0] -= p
                    budget.notify_all()
            rec["interval"] = [t_start, time.time()]  # wall-clock span of the run (with its rank budget held)
            key = _key(*case)
            with self._lock:
                self.runs[key] = rec
                self.executed.append(key)
                done[0] += 1
                k = done[0]
            self.save()
            if self.progress:
                el = time.perf_counter() - t0
                eta = el / k * (total - k)
                rep = rec.get("report") if rec["status"] == "ok" else None
                what = (f"L1(rho) {((rep.get('errors') or {}).get('rho') or {}).get('L1')}, solve {rep['wall_s']:.3g} s"
                        if rep else rec.get("error"))
                sys.stderr.write(f"[{k}/{total}, ETA {eta:.0f} s] {case[0]} {case[1]} n {case[2]} np {case[3]} "
                                 f"repeat {case[4]}: {rec['status']}: {what}\n")
                sys.stderr.flush()
            return rec

        if todo:
            with concurrent.futures.ThreadPoolExecutor(max_workers=self.jobs) as ex:
                list(ex.map(work, todo))
        return list(self.executed)

    # ---------------------------------------------------------------- results
    def series(self):
        """Per (method, set, np): the medians over the repeats per n, from the ``ok`` records of this
        study's cases: ``{(m, s, p): [{n, n_particles, steps, wall_s, cpu_s, us_per_particle_step, L1_*}]}``."""
        return summarize(self.records(), self.methods, list(self.sets), self.np, self.n)

    def report_text(self):
        return format_table(self.series(), self.records(), self.scene)

    def records(self):
        """This study's records (of its cases), in the study's order."""
        keys = {_key(*c) for c in self.cases()}
        return self._ordered([r for k, r in self.runs.items() if k in keys])


def summarize(records, methods=None, sets=None, nps=None, ns=None):
    """Medians over the repeats of the ``ok`` records per (method, set, np) and n (see :meth:`Study.series`)."""
    groups = collections.defaultdict(list)
    for r in records:
        if r.get("status") != "ok":
            continue
        if (methods and r["method"] not in methods) or (sets and r["set"] not in sets) or (nps and r["np"] not in nps) \
                or (ns and r["n"] not in ns):
            continue
        groups[(r["method"], r["set"], r["np"], r["n"])].append(_row(r))
    rank = lambda seq, x: seq.index(x) if seq and x in seq else len(seq or ())  # noqa: E731  (the study's order)
    order = sorted(groups, key=lambda k: (rank(methods, k[0]), k[0], rank(sets, k[1]), k[1], k[2], k[3]))
    out = {}
    for m, s, p, n in order:
        rows = groups[(m, s, p, n)]
        pt = {"n": n, "repeats": len(rows), "n_particles": rows[0]["n_particles"], "steps": rows[0]["steps"]}
        for k in ("wall_s", "cpu_s", "process_s", "particle_steps_per_s", "us_per_particle_step"):
            pt[k] = _median([x.get(k) for x in rows])
        for f in ERROR_FIELDS:
            pt[f"L1_{f}"] = rows[0].get(f"L1_{f}")
        pt["energy_rel"] = rows[0].get("energy_rel")
        out.setdefault((m, s, p), []).append(pt)
    return out


def orders(series):
    """``{(m, s, p): {field: p}}``: the fitted order of every series and error field."""
    return {key: {f: fit_order([x["n"] for x in pts], [x[f"L1_{f}"] for x in pts])[0] for f in ERROR_FIELDS}
            for key, pts in series.items()}


def _fmt(x, spec=".3e", width=9):
    return f"{'-':>{width}}" if x is None else f"{x:>{width}{spec}}"


def format_table(series, records, scene=None):
    """The printed table: per series and n the medians, L1 errors and local orders of L1(rho); then the
    fitted orders and the mean cost per particle-step of every series; then the failed runs."""
    lines = []
    if scene:
        for s, sc in scene.items():
            if sc.get("problem"):
                lines.append(f"scene ({s}): {sc['problem']} {sc['dim']}D{' ' + sc['geometry'] if sc.get('geometry') else ''}; "
                             f"n = {sc['n_meaning']} ({sc['n_option']})")
    hdr = (f"{'method':<6} {'set':<8} {'np':>2} {'n':>6} {'N':>7} {'steps':>6} {'wall s':>8} {'us/p-step':>9} "
           f"{'L1(rho)':>9} {'order':>5} {'L1(v)':>9} {'L1(P)':>9} {'L1(eps)':>9}")
    lines.append(hdr)
    for (m, s, p), pts in series.items():
        lo = local_orders([x["n"] for x in pts], [x["L1_rho"] for x in pts])
        for x, o in zip(pts, lo):
            lines.append(f"{m:<6} {s:<8} {p:>2} {x['n']:>6} {x['n_particles']:>7} {x['steps']:>6} {_fmt(x['wall_s'], '.4f', 8)} "
                         f"{_fmt(x['us_per_particle_step'], '.3f')} {_fmt(x['L1_rho'])} {_fmt(o, '.2f', 5)} "
                         f"{_fmt(x['L1_v'])} {_fmt(x['L1_P'])} {_fmt(x['L1_eps'])}")
    lines.append("")
    lines.append("fitted orders (L1 ~ n^-p, least squares over n) and cost per particle-step (mean over n: solve wall "
                 "time / (N steps); core-us = ranks x us)")
    lines.append(f"{'method':<6} {'set':<8} {'np':>2} {'p(rho)':>6} {'p(v)':>6} {'p(P)':>6} {'p(eps)':>6} {'us/p-step':>9} {'core-us':>8}")
    for (m, s, p), o in orders(series).items():
        us = [x["us_per_particle_step"] for x in series[(m, s, p)] if x["us_per_particle_step"]]
        mu = sum(us) / len(us) if us else None
        lines.append(f"{m:<6} {s:<8} {p:>2} " + " ".join(_fmt(o[f], '.2f', 6) for f in ERROR_FIELDS)
                     + f" {_fmt(mu, '.3f')} {_fmt(mu * p if mu else None, '.3f', 8)}")
    bad = [r for r in records if r.get("status") != "ok"]
    if bad:
        lines.append("")
        lines.append(f"{len(bad)} run(s) did not succeed:")
        for r in sorted(bad, key=lambda r: (r["method"], r["set"], r["n"], r["np"], r["repeat"])):
            lines.append(f"  {r['method']} {r['set']} n {r['n']} np {r['np']} repeat {r['repeat']}: {r['status']}: {r.get('error')}")
    return "\n".join(lines)


# ----------------------------------------------------------------------------------- plots
_FIELD_LABEL = {"rho": r"$L_1(\rho)$", "v": r"$L_1(v)$", "P": r"$L_1(P)$", "eps": r"$L_1(\varepsilon)$"}
_FIELD_UNIT = {"rho": "mass / {vol}", "v": "length / time", "P": "force / {area}", "eps": "energy / mass"}
_VOL = {1: ("length", "1"), 2: ("area", "length"), 3: ("volume", "area")}  # 1D: force per point, 2D per length


def _series_label(m, s, nsets):
    return m if nsets <= 1 else f"{m} [{s}]"


def plot(series, out, scene=None, title=None, field="rho"):
    """Write ``out/convergence.png`` and ``out/error_vs_time.png`` from :meth:`Study.series`.

    convergence: one panel per error field, L1 against n (log-log); one line per (method, set) at the
    fewest ranks, its fitted order in the legend and a dotted line of the fit; the other rank counts as
    open markers on it (their errors are the same to round-off). error_vs_time: L1(rho) against the
    solve's wall time (median of the repeats), one line per (method, set, np), points labelled by n,
    the Pareto front (the runs no other run beats in both error and time) in grey.
    """
    import matplotlib
    import matplotlib.ticker
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = pathlib.Path(out)
    sc = next((v for v in (scene or {}).values() if v.get("problem")), {})
    what = (f"{title} ({sc['problem']} {sc['dim']}D)" if title and sc.get("problem") else title) or \
        (f"{sc['problem']} {sc['dim']}D" if sc.get("problem") else "")
    xlabel = f"resolution n\n({sc['n_meaning']}; {sc['n_option']})" if sc.get("n_meaning") else "resolution n"
    all_n = sorted({x["n"] for pts in series.values() for x in pts})
    keys = list(series)
    sets = list(dict.fromkeys(k[1] for k in keys))
    lines = list(dict.fromkeys((k[0], k[1]) for k in keys))
    colors = {ms: f"C{i % 10}" for i, ms in enumerate(lines)}
    nps = sorted(set(k[2] for k in keys))
    markers = {p: mk for p, mk in zip(nps, "osD^vP*X")}
    has_err = any(x.get("L1_rho") for pts in series.values() for x in pts)

    fig, axes = plt.subplots(2, 2, figsize=(10, 8), layout="constrained")
    for ax, f in zip(axes.flat, ERROR_FIELDS):
        for (m, s) in lines:
            mine = sorted((k for k in keys if k[:2] == (m, s)), key=lambda k: k[2])
            base = mine[0]
            pts = [x for x in series[base] if x.get(f"L1_{f}")]
            if not pts:
                continue
            n = [x["n"] for x in pts]
            e = [x[f"L1_{f}"] for x in pts]
            p, C = fit_order(n, e)
            lab = _series_label(m, s, len(sets)) + (f" ({base[2]} rank{'s' if base[2] > 1 else ''})" if len(nps) > 1 else "")
            lab += f": order {p:.2f}" if p is not None else ""
            ax.loglog(n, e, marker=markers[base[2]], color=colors[(m, s)], label=lab)
            if p is not None:
                ax.loglog(n, [C * x ** -p for x in n], ls=":", color=colors[(m, s)], lw=1)
            for k in mine[1:]:
                q = [x for x in series[k] if x.get(f"L1_{f}")]
                ax.loglog([x["n"] for x in q], [x[f"L1_{f}"] for x in q], ls="none", marker=markers[k[2]], mfc="none",
                          ms=11, color=colors[(m, s)], label=f"{_series_label(m, s, len(sets))} ({k[2]} ranks)")
        if not has_err:
            ax.text(0.5, 0.5, "no exact solution:\nno errors to plot", ha="center", va="center", transform=ax.transAxes)
        ax.set_xlabel(xlabel)
        vol, area = _VOL.get(sc.get("dim"), ("volume", "area"))
        unit = _FIELD_UNIT[f].format(vol=vol, area=area).replace("force / 1", "force")
        ax.set_ylabel(f"{_FIELD_LABEL[f]} error ({unit}, code units)")
        if all_n:  # the study's n as the ticks, as plain numbers
            ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
            ax.set_xticks(all_n, [str(n) for n in all_n])
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.suptitle(f"{what}: L1 error against the resolution (dotted: least-squares fit, error ~ n^-order)")
    fig.savefig(out / "convergence.png", dpi=90)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 6), layout="constrained")
    allpts = []
    for k in keys:
        m, s, p = k
        pts = [x for x in series[k] if x.get(f"L1_{field}") and x.get("wall_s")]
        if not pts:
            continue
        ax.loglog([x["wall_s"] for x in pts], [x[f"L1_{field}"] for x in pts], marker=markers[p], color=colors[(m, s)],
                  ls="-" if p == nps[0] else "--",
                  label=f"{_series_label(m, s, len(sets))}, {p} rank{'s' if p > 1 else ''}")
        for x in pts:
            ax.annotate(f"{x['n']}", (x["wall_s"], x[f"L1_{field}"]), textcoords="offset points", xytext=(4, 4), fontsize=7,
                        color=colors[(m, s)])
            allpts.append((x["wall_s"], x[f"L1_{field}"]))
    if allpts:
        front, best = [], math.inf
        for t, e in sorted(allpts):
            if e < best * (1 - 1e-9):  # (a rank count's round-off is no improvement)
                front.append((t, e))
                best = e
        ax.step([t for t, _ in front], [e for _, e in front], where="post", color="0.5", lw=4, alpha=0.35, zorder=0,
                label="Pareto front (no run is faster and more accurate)")
    else:
        ax.text(0.5, 0.5, "no exact solution:\nno errors to plot", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel("solve wall time per run [s] (TSSolve, median of the repeats)")
    ax.set_ylabel(f"{_FIELD_LABEL[field]} error (code units)")
    ax.set_title(f"{what}: error against run time (labels: n)")
    ax.grid(True, which="both", alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    fig.savefig(out / "error_vs_time.png", dpi=90)
    plt.close(fig)


# ----------------------------------------------------------------------------------- compare
def compare(new_runs, old_dir, error_tol=0.01, cost_tol=0.5):
    """Error and cost ratios (new / old) per case against an earlier study's ``results.json``.

    :arg new_runs: the records of this study; :arg old_dir: the earlier study's directory.
    :kwarg error_tol: an L1 error (any field) more than ``1 + error_tol`` times the old one is a regression.
    :kwarg cost_tol: a median solve time more than ``1 + cost_tol`` times the old one is a regression.
    :returns: ``(rows, regressions)``: one dict per case in both studies (method, set, n, np,
        ``ratio_<field>``, ``ratio_wall``, ``flags``), and the list of flagged rows. A case ``ok``
        before and not now is a regression too.
    """
    old = json.loads((pathlib.Path(old_dir) / "results.json").read_text())["runs"].values()
    so, sn = summarize(old), summarize(new_runs)
    idx = lambda ser: {(k[0], k[1], k[2], x["n"]): x for k, pts in ser.items() for x in pts}  # noqa: E731
    io, inew = idx(so), idx(sn)
    rows, bad = [], []
    new_cases = {(r["method"], r["set"], r["np"], r["n"]): None for r in new_runs}  # in the study's order
    for case in [c for c in new_cases if c in io]:
        o = io[case]
        x = inew.get(case)
        row = {"method": case[0], "set": case[1], "np": case[2], "n": case[3], "flags": []}
        if x is None:
            row["flags"].append("failed now (ok before)")
        else:
            for f in ERROR_FIELDS:
                a, b = x.get(f"L1_{f}"), o.get(f"L1_{f}")
                row[f"ratio_{f}"] = a / b if a is not None and b else None
                if row[f"ratio_{f}"] is not None and row[f"ratio_{f}"] > 1 + error_tol:
                    row["flags"].append(f"L1({f}) x{row[f'ratio_{f}']:.3g}")
            row["ratio_wall"] = x["wall_s"] / o["wall_s"] if x.get("wall_s") and o.get("wall_s") else None
            if row["ratio_wall"] is not None and row["ratio_wall"] > 1 + cost_tol:
                row["flags"].append(f"cost x{row['ratio_wall']:.3g}")
        rows.append(row)
        if row["flags"]:
            bad.append(row)
    return rows, bad


def format_compare(rows, old_dir, error_tol, cost_tol):
    lines = [f"compared with {old_dir} (ratios new / old; regression: error > x{1 + error_tol:g}, cost > x{1 + cost_tol:g})",
             f"{'method':<6} {'set':<8} {'np':>2} {'n':>6} {'rho':>7} {'v':>7} {'P':>7} {'eps':>7} {'wall':>7}  flags"]
    for r in rows:
        lines.append(f"{r['method']:<6} {r['set']:<8} {r['np']:>2} {r['n']:>6} "
                     + " ".join(_fmt(r.get(f"ratio_{f}"), '.4f', 7) for f in ERROR_FIELDS)
                     + f" {_fmt(r.get('ratio_wall'), '.3f', 7)}  {'REGRESSION: ' + ', '.join(r['flags']) if r['flags'] else ''}")
    if not rows:
        lines.append("  (no case in common)")
    return "\n".join(lines)


# ----------------------------------------------------------------------------------- command line
def _parse_set(text):
    name, sep, opts = text.partition("=")
    if not sep or not name or not re.fullmatch(r"[A-Za-z0-9_.+-]+", name):
        raise argparse.ArgumentTypeError(f"--set {text!r}: give NAME=\"-opt v -opt v\" (NAME: letters, digits, _.+-)")
    return name, opts


def _parse_set_methods(text):
    name, eq, methods = text.partition("=")
    if not eq or not name or not methods:
        raise argparse.ArgumentTypeError(f"--set-methods {text!r}: write NAME=M1,M2")
    return name, [m for m in methods.split(",") if m]


def parser():
    p = argparse.ArgumentParser(prog="python -m svph.study", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="See docs/studies.md for the files and how to read them.")
    p.add_argument("--options", required=True, help="the scene's options file (a path, or a name in options/)")
    p.add_argument("--n", type=int, nargs="+", required=True, help="resolutions: particles along the scene's reference length")
    p.add_argument("--methods", nargs="+", default=["svph"], help="values of -svph_method_type (default svph)")
    p.add_argument("--set", action="append", type=_parse_set, default=[], metavar='NAME="-opt v ..."',
                   help="a named option set (repeatable); default one set 'base' without options")
    p.add_argument("--set-methods", action="append", type=_parse_set_methods, default=[], metavar="NAME=M1,M2",
                   help="run the set NAME with these methods only (e.g. a viscosity only SVPH has); repeatable")
    p.add_argument("--np", type=int, nargs="+", default=[1], help="rank counts (mpiexec -n for > 1)")
    p.add_argument("--repeat", type=int, default=1, help="runs per case; the times are medians (default 1)")
    p.add_argument("--jobs", type=int, default=1, help="concurrent runs (default 1; never more ranks at once than cores)")
    p.add_argument("--cores", type=int, default=None, help=f"the rank budget at once (default the cores, {os.cpu_count()})")
    p.add_argument("--oversubscribe", action="store_true", help="allow more ranks at once than --cores")
    p.add_argument("--timeout", type=float, default=900.0, help="seconds per run before it is killed (default 900)")
    p.add_argument("--out", required=True, help="the study directory (resumed if it holds an earlier call)")
    p.add_argument("--compare", metavar="OLD_DIR", help="print error and cost ratios against an earlier study")
    p.add_argument("--error-tolerance", type=float, default=0.01,
                   help="--compare: an L1 error above (1 + tol) x the old one is a regression (default 0.01)")
    p.add_argument("--cost-tolerance", type=float, default=0.5,
                   help="--compare: a median solve time above (1 + tol) x the old one is a regression (default 0.5)")
    p.add_argument("--fail-on-regression", action="store_true", help="exit with status 1 when --compare flags a regression")
    p.add_argument("--build-dir", default=None, help="the build holding svph (default $SVPH_BUILD_DIR or build/)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.add_argument("--no-plots", action="store_true", help="do not (re)draw the two PNGs (they take ~2 s)")
    p.add_argument("--pareto-field", choices=ERROR_FIELDS, default="rho",
                   help="the L1 error of error_vs_time.png (default rho; e.g. v for a shear flow)")
    p.add_argument("extra", nargs="*", help="options added to every run, after --")
    return p


def main(argv=None):
    """The command (see the module notes). Returns the exit status; the :class:`Study` is ``main.study``."""
    args = parser().parse_args(argv)
    sets = dict(args.set) if args.set else None
    if args.set and len(sets) != len(args.set):
        parser().error("--set: a NAME given twice")
    try:
        st = Study(args.options, args.n, args.methods, args.out, sets=sets, np=args.np, repeat=args.repeat, jobs=args.jobs,
                   timeout=args.timeout, cores=args.cores, oversubscribe=args.oversubscribe, build=args.build_dir,
                   extra=args.extra, progress=not args.quiet, set_methods=dict(args.set_methods))
    except ValueError as e:
        parser().error(str(e))
    if not runner.executable(st.build).exists():
        parser().error(f"{runner.executable(st.build)} does not exist: run `make build`")
    main.study = st
    if args.compare and not (pathlib.Path(args.compare) / "results.json").exists():
        parser().error(f"--compare {args.compare}: no results.json there (not a study directory)")
    try:
        st.execute()
    except ValueError as e:
        parser().error(str(e))
    st.save()
    ser = st.series()
    if not args.no_plots:
        plot(ser, st.out, st.scene, title=st.options.stem, field=args.pareto_field)
    print(st.report_text())
    print(f"\n{len(st.executed)} run(s) made, {len(st.reused)} reused from {st.out}; wrote results.csv, results.json"
          + ("" if args.no_plots else ", convergence.png, error_vs_time.png"))
    status = 0
    if args.compare:
        rows, bad = compare(st.records(), args.compare, args.error_tolerance, args.cost_tolerance)
        print()
        print(format_compare(rows, args.compare, args.error_tolerance, args.cost_tolerance))
        if bad:
            print(f"{len(bad)} regression(s)")
            if args.fail_on_regression:
                status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
