"""Example: Santos §VIII's claim that the variable Q of eq. 43 beats the constant Q on a vehicle
tumbling at 10°/s, as a Monte-Carlo sweep from Python, plotted (percentile bands per value).

    PYTHONPATH=build/python python3 python/examples/sweep_process_noise.py --seeds 16 --out out/sweep
"""
import argparse
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import formsim

here = os.path.dirname(os.path.abspath(__file__))
default_scenario = os.path.join(os.environ.get("FORMSIM_SCENARIO_DIR", os.path.join(here, "..", "..", "scenarios")),
                                "mekf-fast-variable-q.toml")
ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--scenario", default=default_scenario)
ap.add_argument("--seeds", type=int, default=16)
ap.add_argument("--jobs", type=int, default=None)
ap.add_argument("--out", default="out/sweep-process-noise")
a = ap.parse_args()

os.makedirs(a.out, exist_ok=True)
fig, ax = plt.subplots(figsize=(8, 4.5))
rms = {}
for value, colour in (("variable", "tab:blue"), ("constant", "tab:red")):
    r = formsim.run(a.scenario, monte_carlo=a.seeds, jobs=a.jobs, out=os.path.join(a.out, value),
                    overrides={"vehicle.1.estimator.process_noise": value})
    rms[value] = np.array([s["vehicles"]["1"]["attitude_est_error_rms_deg"] for s in r.summary["runs"]])
    errors = np.array([np.asarray(run.telemetry["vehicle-1"]["att_est_error_deg"]) for run in r.runs])
    t = np.asarray(r.runs[0].telemetry["vehicle-1"]["t_s"])
    p5, p50, p95 = np.percentile(errors, [5, 50, 95], axis=0)
    ax.fill_between(t, p5, p95, color=colour, alpha=0.25, linewidth=0, label="%s Q: 5-95 %%" % value)
    ax.plot(t, p50, color=colour, linewidth=1.0, label="%s Q: median (RMS %.4f°)" % (value, rms[value].mean()))
ax.set_yscale("log")
ax.set_xlabel("time (s)")
ax.set_ylabel("attitude estimation error (deg)")
ax.set_title("MEKF at 10°/s, %d seeds: variable Q (eq. 43) vs constant Q" % a.seeds)
ax.grid(True, which="both", alpha=0.3)
ax.legend(loc="upper right", fontsize=8)
fig.tight_layout()
png = os.path.join(a.out, "sweep_process_noise.png")
fig.savefig(png, dpi=120)
print("steady-state RMS (deg), mean over %d seeds: variable %.5f, constant %.5f -> %s" %
      (a.seeds, rms["variable"].mean(), rms["constant"].mean(), png))
if not rms["variable"].mean() < rms["constant"].mean():
    raise SystemExit("unexpected: the variable Q does not beat the constant Q")
