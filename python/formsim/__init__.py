"""formsim from Python: run a scenario, load a finished run, the space-environment toolbox.

    import formsim
    r = formsim.run("scenarios/mekf-vectors.toml", seed=3)
    r.summary["telemetry_sha256"]          # the hash `formsim run ... --seed 3 --inprocess` writes
    r.telemetry["vehicle-1"]["att_est_error_deg"]
    mc = formsim.run("scenarios/mekf-vectors.toml", monte_carlo=16, jobs=2,
                     overrides={"vehicle.1.estimator.drift": "false"})
    formsim.load("out/mekf")               # a run written by `formsim run`
    formsim.env.sun(utc="2006-04-02T00:00:00", model="almanac", frame="mod")

run() goes through the same C++ functions as `formsim run --inprocess` (the _formsim extension),
so the numbers are the CLI's bit for bit. Telemetry tables are dicts of NumPy arrays, one per
column, or pandas DataFrames when pandas is importable (array('d') columns without NumPy).
"""
import array
import csv
import json
import os
import tempfile

try:
    import numpy as np
except ImportError:  # an interpreter without NumPy (e.g. not Debian's): columns as array('d')
    np = None

from . import _formsim
from . import env

__all__ = ["run", "load", "Run", "env"]


class Run:
    """A finished run: `summary` (dict, summary.json), `telemetry` (name -> table), `out_dir`;
    for a Monte Carlo set `runs` holds one Run per seed."""

    def __init__(self, out_dir, summary, telemetry, runs=None):
        self.out_dir = out_dir
        self.summary = summary
        self.telemetry = telemetry
        self.runs = runs or []

    def __repr__(self):
        return "formsim.Run(%r, %d tables, %d runs)" % (self.out_dir, len(self.telemetry), len(self.runs))


def _read_table(path):
    """A telemetry CSV as {column: float64 array} (a DataFrame with pandas; array('d') without NumPy)."""
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        if np is None:
            cols = [array.array("d") for _ in header]
            for row in rows:
                for c, v in zip(cols, row):
                    c.append(float(v))
            return dict(zip(header, cols))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        data = np.zeros((0, len(header)))
    try:
        import pandas  # optional
        return pandas.DataFrame(data, columns=header)
    except ImportError:
        return {name: data[:, i] for i, name in enumerate(header)}


def load(out_dir):
    """A run folder written by `formsim run` or formsim.run: summary.json and telemetry/*.csv;
    for a Monte Carlo folder also each seed's run (in `runs`)."""
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    telemetry = {}
    tdir = os.path.join(out_dir, "telemetry")
    if os.path.isdir(tdir):
        for name in sorted(os.listdir(tdir)):
            if name.endswith(".csv"):
                telemetry[name[:-4]] = _read_table(os.path.join(tdir, name))
    runs = []
    if "runs" in summary:
        for sub in sorted(os.listdir(out_dir)):
            path = os.path.join(out_dir, sub)
            if sub.startswith(("seed-", "sweep-")) and os.path.isdir(path):
                if sub.startswith("sweep-"):
                    runs.extend(load(os.path.join(path, s)) for s in sorted(os.listdir(path)) if s.startswith("seed-"))
                else:
                    runs.append(load(path))
    return Run(out_dir, summary, telemetry, runs)


def run(scenario, seed=None, overrides=None, monte_carlo=1, jobs=None, out=None):
    """Runs `scenario` (a TOML file) in this process and returns a Run.

    seed: the scenario's unless given. overrides: {dotted key: value} as `--set KEY=VALUE`
    (values are TOML text or Python numbers/bools/strings). monte_carlo: seeds seed, seed+1, ...
    (1: one run). jobs: threads for a Monte Carlo set (default: the cores). out: the output folder
    (default: a new temporary folder). A bad scenario or override raises ValueError.
    """
    if monte_carlo < 1:
        raise ValueError("monte_carlo: must be >= 1, got %r" % (monte_carlo,))
    if seed is not None and (not isinstance(seed, int) or seed < 0):
        raise ValueError("seed: must be an integer >= 0, got %r" % (seed,))
    text = {}
    for k, v in (overrides or {}).items():
        text[str(k)] = ("true" if v else "false") if isinstance(v, bool) else repr(v) if isinstance(v, (int, float)) else str(v)
    out_dir = out or tempfile.mkdtemp(prefix="formsim-")
    os.makedirs(out_dir, exist_ok=True)
    _formsim.run(str(scenario), seed, text, 0 if monte_carlo == 1 else monte_carlo, jobs, out_dir)
    return load(out_dir)
