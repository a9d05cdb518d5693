#!/usr/bin/env python3
"""Plots of a formsim run, from its telemetry CSV files (like the figures of Santos).

usage: plot_run.py [--jobs J] [--wait] OUT_DIR

--jobs J draws the figures in up to J processes (forked after the imports; default 1). --wait
imports and warms up first, then waits for a line "go" on standard input before reading OUT_DIR
(formsim run starts it while the seeds run, so the interpreter's start-up is not on the critical
path; end of input instead of "go": the run failed, nothing is drawn, exit 0).

A Monte-Carlo (or sweep) output, OUT_DIR/seed-*/telemetry (OUT_DIR/<value>/seed-*/ for a sweep),
gets overlays instead: OUT_DIR/plots/monte-carlo-*.png, every seed's trace thin with the 5/50/95 %
envelope over the seeds, per vehicle (estimation, pointing, rate-estimation error) and for
formations the max pairwise angle.

Reads OUT_DIR/telemetry/vehicle-<id>.csv (and OUT_DIR/telemetry/formation.csv when present) and
writes PNG files to OUT_DIR/plots/: estimation error, pointing error, rate-estimation error (with
the raw gyro error dashed), per vehicle the wheel speeds and torques, thruster torques and gyro
drift (estimate and truth), per MEKF vehicle the estimation error of each axis inside the filter's
±3σ envelope (from att_sigma_*/drift_sigma_*), and for formations the pairwise angles,
relative-attitude errors and target errors. Column names: scenarios/README.md ("Output"). Log axes for errors and pairwise angles (values
<= 0 are not drawn: no floor), coordinator phase changes marked, series decimated to about
MAX_POINTS points keeping each bucket's largest magnitude (a 6000 s run plots fast, in little memory).
"""
import argparse
import csv
import glob
import io
import multiprocessing
import os
import sys
import traceback

import matplotlib

matplotlib.use("Agg")  # headless: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


MAX_POINTS = 4000  # per series: a 6000 s run at 10 Hz is 60 000 rows


# Columns the plots draw (or derive from): the others are not parsed (a third of the time of a read).
PLOTTED = ("t_s", "q_true_", "q_est_", "drift_", "wheel_", "thruster_", "att_est_error_deg", "pointing_error_deg",
           "rate_est_error_deg_s", "gyro_error_deg_s", "att_sigma_", "srp_", "drag_", "dipole_", "angle_",
           "relerr_", "max_pairwise", "target_error_")


def read(path, max_points=MAX_POINTS, keep=PLOTTED):
    """The columns of a telemetry CSV whose names start with one of `keep` (NumPy's C reader),
    decimated to at most about max_points rows: each kept point is the row-bucket's value of largest
    magnitude (so error peaks and saturations stay visible), its time the bucket's first."""
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    use = [i for i, c in enumerate(header) if c.startswith(keep)]
    header = [header[i] for i in use]
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, usecols=use)
    header, data = with_estimation_errors(header, data)  # before decimation: a row's quaternions together
    n = data.shape[0]
    stride = max(1, -(-n // max_points))
    if stride > 1:
        m = n // stride * stride
        head = data[:m].reshape(-1, stride, data.shape[1])
        mag = np.where(np.isnan(head), -1.0, np.abs(head))
        pick = np.take_along_axis(head, mag.argmax(axis=1)[:, None, :], axis=1)[:, 0, :]
        pick[:, 0] = head[:, 0, 0]  # t_s: the bucket's first time
        data = np.vstack([pick, data[m:]]) if m < n else pick
    return header, {name: data[:, i] for i, name in enumerate(header)}


def load(job):
    """One read for parallel_map: ("table", path, max_points, keep) is read(path, max_points, keep);
    ("phases", telemetry folder) is phase_changes(folder)."""
    if job[0] == "phases":
        return phase_changes(job[1])
    return read(job[1], job[2], keep=job[3])


def parallel_map(function, items, jobs):
    """[function(item) for item in items], in up to `jobs` forked processes: parsing the CSV files is
    most of a long run's plot time, and what comes back (decimated tables) is small to pickle."""
    jobs = min(jobs, len(items))
    if jobs <= 1:
        return [function(item) for item in items]
    with multiprocessing.get_context("fork").Pool(jobs) as pool:
        return pool.map(function, items, chunksize=1)


def compose(p, q):
    """p ⊗ q row by row, vector part first, A(p ⊗ q) = A(p) A(q) (Shuster; sim/ and DESIGN.md)."""
    pv, p4, qv, q4 = p[:, :3], p[:, 3:], q[:, :3], q[:, 3:]
    return np.hstack([p4 * qv + q4 * pv - np.cross(pv, qv), p4 * q4 - np.sum(pv * qv, axis=1, keepdims=True)])


def with_estimation_errors(header, data):
    """Appends att_err_{x,y,z}_deg, the MEKF's error vector a (body axes) of q_true = δq(a) ⊗ q_est,
    δq(a) = [a/2, 1]/‖·‖, so a = 2 δq_v/δq_4 with δq = q_true ⊗ q_est⁻¹; and drift_err_{x,y,z}_rad_s
    = drift_est − drift_true. These are what att_sigma_* and drift_sigma_* are the 1σ of."""
    if not all(f"q_{w}_{i}" in header for w in ("true", "est") for i in range(1, 5)):
        return header, data
    col = {n: i for i, n in enumerate(header)}
    qt = data[:, [col[f"q_true_{i}"] for i in range(1, 5)]]
    qe = data[:, [col[f"q_est_{i}"] for i in range(1, 5)]] * np.array([-1.0, -1.0, -1.0, 1.0])
    d = compose(qt, qe)
    with np.errstate(invalid="ignore", divide="ignore"):
        a = np.degrees(2.0 * d[:, :3] / d[:, 3:])
    extra, names = [a], [f"att_err_{x}_deg" for x in "xyz"]
    if all(f"drift_{w}_{x}_rad_s" in header for w in ("est", "true") for x in "xyz"):
        extra.append(np.column_stack([data[:, col[f"drift_est_{x}_rad_s"]] - data[:, col[f"drift_true_{x}_rad_s"]]
                                      for x in "xyz"]))
        names += [f"drift_err_{x}_rad_s" for x in "xyz"]
    return header + names, np.hstack([data] + extra)


def sigma_envelopes(plots, vid, cols):
    """Per axis the MEKF's estimation error with its ±3σ envelope (att_sigma_*, drift_sigma_*), for a
    vehicle whose MEKF ran; a symmetric-log axis, linear within the smallest 3σ: the error spans
    decades between a large initial error and the steady state."""
    groups = [("att_err_{}_deg", "att_sigma_{}_deg", "attitude error a [deg]", "a: q_true = δq(a) ⊗ q_est"),
              ("drift_err_{}_rad_s", "drift_sigma_{}_rad_s", "drift error [rad/s]", "estimate − truth")]
    groups = [g for g in groups if all(g[0].format(x) in cols and g[1].format(x) in cols for x in "xyz")
              and np.any(np.isfinite(cols[g[1].format("x")]))]
    if not groups:
        return
    fig, axes = plt.subplots(3, len(groups), figsize=(5.5 * len(groups), 7), squeeze=False, sharex=True)
    t = cols["t_s"]
    for j, (err, sig, label, what) in enumerate(groups):
        for i, x in enumerate("xyz"):
            ax = axes[i][j]
            s3 = 3.0 * np.abs(cols[sig.format(x)])
            ax.fill_between(t, -s3, s3, color="C0", alpha=0.25, lw=0, label="±3σ (filter covariance)")
            ax.plot(t, cols[err.format(x)], lw=0.7, color="k", label=f"error ({what})")
            floor = np.nanmin(s3[s3 > 0]) if np.any(s3 > 0) else 1.0
            ax.set_yscale("symlog", linthresh=floor)
            ax.set_ylabel(f"{label}, body {x}", fontsize=8)
            ax.grid(True, alpha=0.3)
        axes[0][j].legend(fontsize=7, loc="upper right")
        axes[-1][j].set_xlabel("time [s]")
    fig.suptitle(f"vehicle {vid}: MEKF estimation error and its ±3σ", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(plots, f"vehicle-{vid}-estimation-3sigma.png"), dpi=110)
    plt.close(fig)


def readable(column):
    """A legend for a telemetry column: wheel_speed_rpm_2 -> "wheel 2", thruster_torque_x_nm -> "body x"."""
    for prefix in ("wheel_speed_rpm_", "wheel_torque_nm_"):
        if column.startswith(prefix):
            return "wheel " + column[len(prefix):]
    for axis in ("x", "y", "z"):
        if "_%s_" % axis in column:
            return "body " + axis
    return column


def positive(values):
    """For a log axis: zeros and negatives are not drawn (no artificial floor)."""
    v = np.asarray(values, dtype=float)
    return np.where(v > 0.0, v, np.nan)


def robust_log_bottom(ax, series):
    """A log axis starts at the data's 0.5th percentile / 2 when a few samples lie more than a decade
    below it (e.g. a pointing error of 1e-14 deg on the first tick, where the target is the initial
    attitude): thousands of samples would otherwise be squeezed into the top of the axis. The samples
    left below are counted in a note on the axes, not hidden."""
    v = np.concatenate([np.asarray(x, dtype=float).ravel() for x in series]) if series else np.array([])
    v = v[np.isfinite(v) & (v > 0.0)]
    if v.size < 100:
        return
    lo = np.percentile(v, 0.5)
    if v.min() >= lo / 10.0:
        return
    bottom = lo / 2.0
    below = int(np.count_nonzero(v < bottom))
    ax.set_ylim(bottom=bottom)
    ax.text(0.01, 0.01, f"{below} sample{'s' if below != 1 else ''} below the axis (down to {v.min():.1e})",
            transform=ax.transAxes, fontsize=7, color="0.3", va="bottom")


def phase_changes(tel):
    """Times at which the coordinator's phase changes (formations), for event marks."""
    path = os.path.join(tel, "coordinator.csv")
    if not os.path.exists(path):
        return []
    marks = []
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        if "phase" not in header:
            return []
        it, ip = header.index("t_s"), header.index("phase")
        last = None
        for r in reader:
            if r[ip] != last and last is not None:
                marks.append(float(r[it]))
            last = r[ip]
    return marks


def mark_events(ax, marks):
    for i, t in enumerate(marks[:50]):
        ax.axvline(t, color="0.4", lw=0.6, ls=":", label="coordinator phase change" if i == 0 else None)


def plot_columns(ax, t, cols, names, labels=None, log=False):
    for i, n in enumerate(names):
        ax.plot(t, positive(cols[n]) if log else cols[n], lw=0.8, label=(labels[i] if labels else n))
    if log:
        ax.set_yscale("log")
        robust_log_bottom(ax, [cols[n] for n in names])
    ax.grid(True, alpha=0.3)
    if len(names) > 1:
        ax.legend(fontsize=7)


MC_METRICS = (("att_est_error_deg", "attitude estimation error [deg]"), ("pointing_error_deg", "pointing error to target [deg]"),
              ("rate_est_error_deg_s", "rate estimation error [deg/s]"))
MC_POINTS = 600  # per seed and series: 64 seeds x 3 vehicles stay small


def monte_carlo_runs(out):
    """The seed folders of a Monte-Carlo (or sweep) output: {group: [seed folder, ...]}, a group per
    folder that holds seed-*/telemetry (OUT itself, or each sweep value's folder under it)."""
    groups = {}
    for root in [out] + sorted(glob.glob(os.path.join(out, "*", ""))):
        seeds = sorted(glob.glob(os.path.join(root, "seed-*", "telemetry")), key=lambda p: int(p.split(os.sep)[-2][5:]))
        if seeds:
            groups[os.path.relpath(root, out)] = [os.path.dirname(p) for p in seeds]
    return groups


def monte_carlo_plots(out, groups, jobs=1):
    """The figures to draw, one task each: per group, vehicle and metric every seed's trace thin, and
    the 5/50/95 % envelope over the seeds at each decimated point (each seed decimated on the same row
    buckets, its value the bucket's largest magnitude, so the envelope is that of the per-bucket
    peaks); log axis."""
    plots = os.path.join(out, "plots")
    os.makedirs(plots, exist_ok=True)
    tasks = []
    for group, seeds in groups.items():
        tag = "" if group == "." else group.replace(os.sep, "_") + "-"
        traces = {}  # (file, column) -> (t, [values per seed])
        reads = []
        for seed in seeds:
            files = sorted(glob.glob(os.path.join(seed, "telemetry", "vehicle-*.csv")))
            formation = os.path.join(seed, "telemetry", "formation.csv")
            for path in files + ([formation] if os.path.exists(formation) else []):
                name = os.path.basename(path)[:-4]
                want = ("t_s",) + (("max_pairwise_angle_deg",) if name == "formation" else tuple(m for m, _ in MC_METRICS))
                reads.append((name, want, ("table", path, MC_POINTS, want)))
        for (name, want, _), (_, cols) in zip(reads, parallel_map(load, [r[2] for r in reads], jobs)):
            for c in want[1:]:
                if c in cols and np.any(np.isfinite(cols[c])):
                    t, runs = traces.setdefault((name, c), (cols["t_s"], []))
                    if len(cols[c]) == len(t):  # a vehicle lost early in one seed: left out of the envelope
                        runs.append(cols[c])
        labels = dict(MC_METRICS, max_pairwise_angle_deg="max pairwise angle [deg]")
        for (name, c), (t, runs) in sorted(traces.items()):
            tasks.append(lambda group=group, tag=tag, name=name, c=c, t=t, runs=runs, label=labels[c]:
                         monte_carlo_figure(plots, group, tag, name, c, t, runs, label))
    return tasks


def percentiles_of_positive(v, qs):
    """Per column of v (seeds x points), the percentiles qs of its positive values, with NumPy's
    default linear interpolation (= np.nanpercentile of v with the others set to NaN, which loops
    over the columns in Python: 10x slower); NaN where a column has none."""
    x = np.sort(np.where(v > 0, v, np.inf), axis=0)  # the others sort last
    n = np.count_nonzero(np.isfinite(x), axis=0)
    cols = np.arange(x.shape[1])
    out = []
    for q in qs:
        pos = (np.maximum(n, 1) - 1) * (q / 100.0)
        lo = np.floor(pos).astype(int)
        hi = np.minimum(lo + 1, np.maximum(n - 1, 0))
        a, b = x[lo, cols], x[hi, cols]
        with np.errstate(invalid="ignore"):
            val = np.where(hi > lo, a + (b - a) * (pos - lo), a)
        out.append(np.where(n > 0, val, np.nan))
    return out


def monte_carlo_figure(plots, group, tag, name, c, t, runs, label):
    """One overlay: every seed thin, the 5/50/95 % envelope over the seeds, log axis."""
    v = np.array(runs)
    fig, ax = plt.subplots(figsize=(8, 4))
    for r in v:
        ax.plot(t, positive(r), lw=0.3, color="0.6", alpha=0.6)
    p5, p50, p95 = percentiles_of_positive(v, (5, 50, 95))
    ax.fill_between(t, p5, p95, color="C0", alpha=0.3, lw=0, label="5–95 % of the seeds")
    ax.plot(t, p50, color="C0", lw=1.2, label="median")
    ax.plot([], [], lw=0.3, color="0.6", label=f"{len(v)} seeds")
    ax.set_yscale("log")
    ax.set_xlabel("time [s]")
    who = "formation" if name == "formation" else "vehicle " + name[len("vehicle-"):]
    ax.set_ylabel(label)
    ax.set_title(f"{who}{' (' + group + ')' if tag else ''}: Monte Carlo", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(plots, f"monte-carlo-{tag}{name}-{c.replace('_deg_s', '').replace('_deg', '')}.png"), dpi=110)
    plt.close(fig)


def draw_all(tasks, jobs):
    """Runs the tasks (each draws and saves one figure) in up to `jobs` processes, forked after the
    imports and the reads so that they share them: the figures are independent, and the Agg backend
    holds no threads. Returns 0, or 1 if a figure failed (its traceback on stderr)."""
    jobs = max(1, min(jobs, len(tasks)))
    sys.stdout.flush()
    sys.stderr.flush()
    children = []
    for k in range(1, jobs):
        pid = os.fork()
        if pid == 0:
            code = 0
            try:
                for task in tasks[k::jobs]:
                    task()
            except BaseException:  # noqa: B902 - reported, and the child's status says so
                traceback.print_exc()
                code = 1
            sys.stderr.flush()
            os._exit(code)
        children.append(pid)
    failed = False
    try:
        for task in tasks[0::jobs]:
            task()
    except Exception:
        traceback.print_exc()
        failed = True
    for pid in children:
        _, status = os.waitpid(pid, 0)
        failed = failed or status != 0
    return 1 if failed else 0


def warm_up():
    """Draws a throw-away log-axis figure in memory: the first figure of a process pays for loading
    fonts and the tick-label (mathtext) machinery, about 0.15 s, and each decade's label 10^k is
    parsed once per process (matplotlib caches it): here while the run still runs."""
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot([0.0, 1.0], [1e-15, 1e4], label="a")
    ax.set_yscale("log")
    ax.set_title("warm-up")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(io.BytesIO(), format="png", dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(prog="plot_run.py", description=__doc__.strip().splitlines()[0])
    parser.add_argument("out", metavar="OUT_DIR")
    parser.add_argument("--jobs", type=int, default=1, help="processes that draw the figures (default 1)")
    parser.add_argument("--wait", action="store_true", help='wait for "go" on standard input before reading OUT_DIR')
    args = parser.parse_args()
    if args.jobs < 1:
        parser.error("--jobs: must be at least 1")
    if args.wait:
        warm_up()
        if sys.stdin.readline().strip() != "go":
            return 0  # the run did not finish: nothing to draw
    out = args.out
    tel = os.path.join(out, "telemetry")
    if not os.path.isdir(tel):
        groups = monte_carlo_runs(out)
        if groups:
            return draw_all(monte_carlo_plots(out, groups, args.jobs), args.jobs)
    plots = os.path.join(out, "plots")
    os.makedirs(plots, exist_ok=True)
    vehicles = sorted(glob.glob(os.path.join(tel, "vehicle-*.csv")))
    if not vehicles:
        print(f"plot_run.py: no telemetry in {tel}", file=sys.stderr)
        return 1
    formation = os.path.join(tel, "formation.csv")
    has_formation = os.path.exists(formation)
    loaded = parallel_map(load, [("table", p, MAX_POINTS, PLOTTED) for p in vehicles] + [("phases", tel)] +
                          ([("table", formation, MAX_POINTS, PLOTTED)] if has_formation else []), args.jobs)
    data = {os.path.basename(p)[len("vehicle-"):-len(".csv")]: loaded[i][1] for i, p in enumerate(vehicles)}
    marks = loaded[len(vehicles)]
    tasks = []

    # (file, column, y label, log scale, dashed comparison column)
    figures = [
        ("estimation_error", "att_est_error_deg", "attitude estimation error [deg]", True, None),
        ("pointing_error", "pointing_error_deg", "pointing error to target [deg]", True, None),
        ("rate_estimation_error", "rate_est_error_deg_s", "rate estimation error [deg/s] (dashed: raw gyro)", True,
         "gyro_error_deg_s"),
    ]

    def error_figure(name, column, ylabel, log, dashed):
        fig, ax = plt.subplots(figsize=(8, 4))
        drawn = []
        for vid, cols in data.items():
            if column in cols:
                values = positive(cols[column]) if log else cols[column]
                drawn.append(values)
                line, = ax.plot(cols["t_s"], values, lw=0.8, label=f"vehicle {vid}")
                if dashed and dashed in cols:
                    ref = positive(cols[dashed]) if log else cols[dashed]
                    ax.plot(cols["t_s"], ref, "--", lw=0.6, color=line.get_color(), alpha=0.7)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        if log:
            ax.set_yscale("log")
            robust_log_bottom(ax, drawn)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(plots, f"{name}.png"), dpi=110)
        plt.close(fig)

    for f in figures:
        tasks.append(lambda f=f: error_figure(*f))

    def moving(cols, names):
        # a panel only for quantities that are not identically zero (and not all NaN)
        return [n for n in names if np.any(np.nan_to_num(np.asarray(cols[n])) != 0.0)]

    def actuators_figure(vid, cols):
        wheels = moving(cols, [c for c in cols if c.startswith("wheel_speed_rpm_")])
        wheel_torques = moving(cols, [c for c in cols if c.startswith("wheel_torque_nm_")])
        thrusters = moving(cols, [c for c in cols if c.startswith("thruster_torque_")])
        drift = [c for c in cols if c.startswith("drift_est_")]
        if not moving(cols, drift + [c.replace("_est_", "_true_") for c in drift if c.replace("_est_", "_true_") in cols]):
            drift = []
        panels = [p for p in (wheels, wheel_torques, thrusters, drift) if p]
        if not panels:
            return
        fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels)), squeeze=False)
        row = 0
        for names, label in ((wheels, "wheel speed [rpm]"), (wheel_torques, "wheel torque [N·m]"),
                             (thrusters, "thruster torque [N·m]")):
            if names:
                plot_columns(axes[row][0], cols["t_s"], cols, names, [readable(n) for n in names])
                axes[row][0].set_ylabel(label)
                row += 1
        if drift:
            plot_columns(axes[row][0], cols["t_s"], cols, drift, ["estimate " + readable(n) for n in drift])
            truth = [c.replace("_est_", "_true_") for c in drift]
            for c in truth:
                if c in cols:
                    axes[row][0].plot(cols["t_s"], cols[c], "k--", lw=0.6)
            axes[row][0].set_ylabel("gyro drift [rad/s] (dashed: truth)")
        axes[-1][0].set_xlabel("time [s]")
        fig.tight_layout()
        fig.savefig(os.path.join(plots, f"vehicle-{vid}-actuators.png"), dpi=110)
        plt.close(fig)

    def disturbances_figure(vid, cols):  # opt-in [vehicle.disturbances]: |τ| of each environment torque
        torques = [c for c in ("srp_torque_nm", "drag_torque_nm", "dipole_torque_nm") if c in cols]
        if not torques:
            return
        fig, ax = plt.subplots(figsize=(8, 4))
        for c in torques:  # zero (SRP in the umbra) drawn at the floor of the log axis
            ax.plot(cols["t_s"], [max(v, 1e-12) for v in cols[c]], lw=0.8, label=c.replace("_torque_nm", ""))
        ax.set_yscale("log")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("disturbance torque |τ| [N·m]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(plots, f"vehicle-{vid}-disturbances.png"), dpi=110)
        plt.close(fig)

    def magnetic_figure(vid, cols):  # opt-in [vehicle.magnetorquers]: body rate, dipole, field
        if "dipole_x_a_m2" not in cols:
            return
        fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
        t = cols["t_s"]
        rate = np.degrees(np.sqrt(cols["w_true_x_rad_s"] ** 2 + cols["w_true_y_rad_s"] ** 2 + cols["w_true_z_rad_s"] ** 2))
        axes[0].plot(t, positive(rate), lw=0.8, label="|ω| (truth)")
        axes[0].axhline(0.1, color="k", ls="--", lw=0.6, label="0.1°/s (detumbled)")
        below = np.nonzero(rate >= 0.1)[0]
        if below.size and below[-1] + 1 < rate.size:  # the last time above the threshold
            axes[0].axvline(t[below[-1] + 1], color="r", ls=":", lw=0.8, label="detumbled at %.0f s" % t[below[-1] + 1])
        axes[0].set_yscale("log")
        axes[0].set_ylabel("body rate [deg/s]")
        axes[0].legend(fontsize=7)
        plot_columns(axes[1], t, cols, ["dipole_%s_a_m2" % a for a in "xyz"], ["m " + a for a in "xyz"])
        axes[1].set_ylabel("magnetorquer dipole [A·m²]")
        field = [c for c in ("b_meas_x_nt", "b_meas_y_nt", "b_meas_z_nt") if c in cols]
        if field:
            plot_columns(axes[2], t, cols, field, ["B " + c[7] for c in field])
            axes[2].set_ylabel("magnetometer [nT]")
        axes[-1].set_xlabel("time [s]")
        for ax in axes:
            ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(plots, f"vehicle-{vid}-magnetic.png"), dpi=110)
        plt.close(fig)

    for vid, cols in data.items():  # the opt-in figures only where their columns are
        magnetic = [magnetic_figure] if "dipole_x_a_m2" in cols else []
        disturbances = [disturbances_figure] if any(c.endswith("_torque_nm") and c[:3] in ("srp", "dra", "dip") for c in cols) else []
        for figure in [actuators_figure, lambda v, c: sigma_envelopes(plots, v, c)] + disturbances + magnetic:
            tasks.append(lambda figure=figure, vid=vid, cols=cols: figure(vid, cols))

    def formation_figure(cols, marks, prefix, ylabel, name, names):
        fig, ax = plt.subplots(figsize=(8, 4))
        # pairwise angles span 177° -> 0.005°: a log axis like the errors
        labels = ["vehicles " + n[len(prefix):].replace("_deg", "").replace("_", "-") if prefix != "target_error_"
                  else "vehicle " + n[len(prefix):].replace("_deg", "") for n in names]
        plot_columns(ax, cols["t_s"], cols, names, labels, log=True)
        mark_events(ax, marks)
        ax.legend(fontsize=7)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        fig.tight_layout()
        fig.savefig(os.path.join(plots, f"{name}.png"), dpi=110)
        plt.close(fig)

    if has_formation:
        cols = loaded[-1][1]
        for prefix, ylabel, name in (("angle_", "pairwise angle [deg]", "pairwise_angles"),
                                     ("relerr_", "relative attitude error [deg]", "relative_attitude_error"),
                                     ("target_error_", "true attitude to commanded target [deg]", "target_error")):
            names = [c for c in cols if c.startswith(prefix) and not np.all(np.isnan(cols[c]))]
            if names:
                tasks.append(lambda f=(cols, marks, prefix, ylabel, name, names): formation_figure(*f))
    return draw_all(tasks, args.jobs)


if __name__ == "__main__":
    status = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)  # every figure is saved and closed: skip the interpreter's teardown (0.1 s of matplotlib)
