#!/usr/bin/env python3
"""Plots of a formsim run, from its telemetry CSV files (like the figures of Santos).

usage: plot_run.py OUT_DIR

Reads OUT_DIR/telemetry/vehicle-<id>.csv (and OUT_DIR/telemetry/formation.csv when present) and
writes PNG files to OUT_DIR/plots/: estimation error, pointing error, rate-estimation error (with
the raw gyro error dashed), per vehicle the wheel speeds and torques, thruster torques and gyro
drift (estimate and truth), and for formations the pairwise angles, relative-attitude errors and
target errors. Column names: scenarios/README.md ("Output").
"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless: no display needed
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    cols = {name: [float(r[i]) for r in data] for i, name in enumerate(header)}
    return header, cols


def plot_columns(ax, t, cols, names, labels=None, log=False):
    for i, n in enumerate(names):
        ax.plot(t, cols[n], lw=0.8, label=(labels[i] if labels else n))
    if log:
        ax.set_yscale("log")
    ax.grid(True, alpha=0.3)
    if len(names) > 1:
        ax.legend(fontsize=7)


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out = sys.argv[1]
    tel = os.path.join(out, "telemetry")
    plots = os.path.join(out, "plots")
    os.makedirs(plots, exist_ok=True)
    vehicles = sorted(glob.glob(os.path.join(tel, "vehicle-*.csv")))
    if not vehicles:
        print(f"plot_run.py: no telemetry in {tel}", file=sys.stderr)
        return 1
    data = {}
    for path in vehicles:
        vid = os.path.basename(path)[len("vehicle-"):-len(".csv")]
        data[vid] = read(path)[1]

    # (file, column, y label, log scale, dashed comparison column)
    figures = [
        ("estimation_error", "att_est_error_deg", "attitude estimation error [deg]", True, None),
        ("pointing_error", "pointing_error_deg", "pointing error to target [deg]", True, None),
        ("rate_estimation_error", "rate_est_error_deg_s", "rate estimation error [deg/s] (dashed: raw gyro)", True,
         "gyro_error_deg_s"),
    ]
    for name, column, ylabel, log, dashed in figures:
        fig, ax = plt.subplots(figsize=(8, 4))
        for vid, cols in data.items():
            if column in cols:
                values = [max(v, 1e-12) for v in cols[column]] if log else cols[column]
                line, = ax.plot(cols["t_s"], values, lw=0.8, label=f"vehicle {vid}")
                if dashed and dashed in cols:
                    ref = [max(v, 1e-12) for v in cols[dashed]] if log else cols[dashed]
                    ax.plot(cols["t_s"], ref, "--", lw=0.6, color=line.get_color(), alpha=0.7)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        if log:
            ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(plots, f"{name}.png"), dpi=110)
        plt.close(fig)

    def moving(cols, names):
        # a panel only for quantities that are not identically zero (and not all NaN)
        return [n for n in names if any(v != 0.0 and v == v for v in cols[n])]

    for vid, cols in data.items():
        wheels = moving(cols, [c for c in cols if c.startswith("wheel_speed_rpm_")])
        wheel_torques = moving(cols, [c for c in cols if c.startswith("wheel_torque_nm_")])
        thrusters = moving(cols, [c for c in cols if c.startswith("thruster_torque_")])
        drift = [c for c in cols if c.startswith("drift_est_")]
        if not moving(cols, drift + [c.replace("_est_", "_true_") for c in drift if c.replace("_est_", "_true_") in cols]):
            drift = []
        panels = [p for p in (wheels, wheel_torques, thrusters, drift) if p]
        if not panels:
            continue
        fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels)), squeeze=False)
        row = 0
        for names, label in ((wheels, "wheel speed [rpm]"), (wheel_torques, "wheel torque [N·m]"),
                             (thrusters, "thruster torque [N·m]")):
            if names:
                plot_columns(axes[row][0], cols["t_s"], cols, names)
                axes[row][0].set_ylabel(label)
                row += 1
        if drift:
            plot_columns(axes[row][0], cols["t_s"], cols, drift)
            truth = [c.replace("_est_", "_true_") for c in drift]
            for c in truth:
                if c in cols:
                    axes[row][0].plot(cols["t_s"], cols[c], "k--", lw=0.6)
            axes[row][0].set_ylabel("gyro drift [rad/s] (dashed: truth)")
        axes[-1][0].set_xlabel("time [s]")
        fig.tight_layout()
        fig.savefig(os.path.join(plots, f"vehicle-{vid}-actuators.png"), dpi=110)
        plt.close(fig)

    for vid, cols in data.items():  # opt-in [vehicle.disturbances]: |τ| of each environment torque
        torques = [c for c in ("srp_torque_nm", "drag_torque_nm", "dipole_torque_nm") if c in cols]
        if not torques:
            continue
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

    formation = os.path.join(tel, "formation.csv")
    if os.path.exists(formation):
        _, cols = read(formation)
        for prefix, ylabel, name in (("angle_", "pairwise angle [deg]", "pairwise_angles"),
                                     ("relerr_", "relative attitude error [deg]", "relative_attitude_error"),
                                     ("target_error_", "true attitude to commanded target [deg]", "target_error")):
            names = [c for c in cols if c.startswith(prefix) and any(v == v for v in cols[c])]
            if not names:
                continue
            fig, ax = plt.subplots(figsize=(8, 4))
            plot_columns(ax, cols["t_s"], cols, names, [n[len(prefix):].replace("_deg", "") for n in names],
                         log=(prefix != "angle_"))
            ax.set_xlabel("time [s]")
            ax.set_ylabel(ylabel)
            fig.tight_layout()
            fig.savefig(os.path.join(plots, f"{name}.png"), dpi=110)
            plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
