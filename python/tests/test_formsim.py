"""The Python module against the CLI: formsim.run gives the telemetry hash `formsim run
--inprocess` writes (same seed, same overrides), load() reads what the CLI wrote, Monte Carlo
returns one run per seed with the CLI's per-seed hashes, bad input raises ValueError, and env
returns the CLI's JSON.  Usage: test_formsim.py FORMSIM_EXECUTABLE SCENARIO_DIR"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

import formsim

exe, scenarios = sys.argv[1], sys.argv[2]
mekf = os.path.join(scenarios, "mekf-vectors.toml")
tmp = tempfile.mkdtemp(prefix="formsim-pytest-")
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def cli(*args):
    out = os.path.join(tmp, "cli-%d" % len(os.listdir(tmp)))
    subprocess.run([exe, "run", mekf, "--inprocess", "--no-plots", "-q", "--out", out, *args], check=True, stdout=subprocess.DEVNULL)
    return out


# The acceptance line: seed 3, the hash the CLI writes.
r = formsim.run(mekf, seed=3)
c = formsim.load(cli("--seed", "3"))
check(r.summary["telemetry_sha256"] == c.summary["telemetry_sha256"], "run(seed=3) hash == CLI --seed 3 hash")
check(r.summary["seed"] == 3, "seed recorded")
v1 = r.telemetry["vehicle-1"]
check(len(v1["t_s"]) == 3000 and np.all(np.diff(v1["t_s"]) > 0), "telemetry vehicle-1: 3000 rows, increasing t_s")
check(np.array_equal(np.asarray(v1["att_est_error_deg"]), np.asarray(c.telemetry["vehicle-1"]["att_est_error_deg"])),
      "telemetry columns equal to the CLI's")

# Overrides as --set.
o = formsim.run(mekf, seed=4, overrides={"duration_s": 80, "steady_state_start_s": 20})
c = formsim.load(cli("--seed", "4", "--set", "duration_s=80", "--set", "steady_state_start_s=20"))
check(o.summary["telemetry_sha256"] == c.summary["telemetry_sha256"] and o.summary["steps"] == 800, "overrides == --set")

# Monte Carlo: per-seed hashes as the CLI's with other jobs.
mc = formsim.run(mekf, seed=10, monte_carlo=4, jobs=2)
c = formsim.load(cli("--seed", "10", "--monte-carlo", "4", "--jobs", "1"))
h = lambda s: [x["telemetry_sha256"] for x in s["runs"]]
check(h(mc.summary) == h(c.summary) and len(set(h(mc.summary))) == 4, "monte_carlo=4 per-seed hashes == CLI's")
check(len(mc.runs) == 4 and "p95" in json.dumps(mc.summary["monte_carlo"]), "monte carlo: 4 runs loaded, percentiles")

# Bad input.
for bad, kw in [("unknown key", {"overrides": {"duraton_s": 5}}), ("monte_carlo 0", {"monte_carlo": 0}),
                ("negative seed", {"seed": -1})]:
    try:
        formsim.run(mekf, **kw)
        check(False, "ValueError for " + bad)
    except ValueError as e:
        check(True, "ValueError for %s: %s" % (bad, str(e).splitlines()[0]))
try:
    formsim.run(os.path.join(tmp, "missing.toml"))
    check(False, "ValueError for a missing file")
except ValueError as e:
    check("no such scenario file" in str(e), "ValueError for a missing file")

# env: the CLI's code in process, so the CLI's JSON bit for bit (floats compared exactly) for
# every toolbox command; Nguyen §4.2 almanac Sun against Vallado's worked example ≈ [0.977195,
# 0.192444, 0.083431] (DESIGN.md seed errata) as an independent figure.
def cli_env(*args):
    return json.loads(subprocess.run([exe, "env"] + list(args), capture_output=True, text=True, check=True).stdout)


s = formsim.env.sun(utc="2006-04-02T00:00:00", model="almanac", frame="mod")
check(s == cli_env("sun", "--utc", "2006-04-02T00:00:00", "--model", "almanac", "--frame", "mod")
      and abs(s["unit"][0] - 0.977195) < 1e-3, "env.sun == formsim env sun")
cases = [
    ("sun (precise)", formsim.env.sun(utc="2024-06-21T12:00:00"), ["sun", "--utc", "2024-06-21T12:00:00"]),
    ("moon", formsim.env.moon(utc="2006-04-02T00:00:00"), ["moon", "--utc", "2006-04-02T00:00:00"]),
    ("moon (almanac)", formsim.env.moon(utc="2006-04-02T00:00:00", model="almanac"),
     ["moon", "--utc", "2006-04-02T00:00:00", "--model", "almanac"]),
    ("igrf", formsim.env.igrf(year=2025.5, lat=45, lon=-75.5, height_km=400),
     ["igrf", "--year", "2025.5", "--lat", "45", "--lon", "-75.5", "--height-km", "400"]),
    ("time", formsim.env.time(utc="2022-03-24T12:02:00", dut1=-0.1),
     ["time", "--utc", "2022-03-24T12:02:00", "--dut1", "-0.1"]),
    ("eclipse", formsim.env.eclipse(utc="2022-03-20T12:00:00", r_eci_km=[-7000, 0, 0]),
     ["eclipse", "--utc", "2022-03-20T12:00:00", "--r-eci-km=-7000,0,0"]),
]
for name, py, args in cases:
    check(py == cli_env(*args), "env.%s == formsim env %s" % (name, " ".join(args)))
check(formsim.env.eclipse(utc="2022-03-20T12:00:00", r_eci_km=[-7000, 0, 0])["in_shadow"] in (True, False), "env.eclipse has in_shadow")
for bad, call in (("igrf year 1800", lambda: formsim.env.igrf(year=1800, lat=0, lon=0, height_km=0)),
                  ("sun without utc", lambda: formsim.env.sun()),
                  ("unknown option", lambda: formsim.env.moon(utc="2006-04-02T00:00:00", colour="red"))):
    try:
        call()
        check(False, "env: ValueError for " + bad)
    except ValueError as e:
        check(len(str(e)) > 0, "env: ValueError for %s: %s" % (bad, str(e).splitlines()[0]))

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
