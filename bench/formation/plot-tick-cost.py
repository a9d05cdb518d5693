#!/usr/bin/env python3
"""Plots the tick cost against the formation size from bench-formation.sh's JSON: wall time per tick
and CPU time per tick (summed over the N + 1 processes) of the Cyclone rows, the in-process tick,
and N log N through the N = 3 point for comparison (log-log axes).

    bench/formation/plot-tick-cost.py OUT/bench-formation.json docs/lockstep-tick-cost.png
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, dst):
    b = json.load(open(src))
    rows = sorted((r for r in b["rows"] if r["dds"] == "cyclonedds" and "failed" not in r), key=lambda r: r["vehicles"])
    n = [r["vehicles"] for r in rows]
    wall = [1e6 / r["ticks_per_s"] for r in rows]
    cpu = [r["cpu_us_per_tick_all"] for r in rows]
    inproc = {int(k): v for k, v in b["inprocess_ticks_per_s"].items()}
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(n, wall, "o-", label="wall time per tick over DDS (Cyclone)")
    ax.plot(n, cpu, "s-", label="CPU time per tick, all N + 1 processes")
    ax.plot([k for k in n if k in inproc], [1e6 / inproc[k] for k in n if k in inproc], "^-", label="in process (one thread)")
    for other, marker in (("fastdds", "x"), ("mixed", "+")):
        o = sorted((r for r in b["rows"] if r["dds"] == other and "failed" not in r), key=lambda r: r["vehicles"])
        if o:
            ax.plot([r["vehicles"] for r in o], [1e6 / r["ticks_per_s"] for r in o], marker, markersize=9,
                    label=f"wall time per tick, {other}")
    ref = lambda k: k * math.log(k)
    grid = [n[0] + (n[-1] - n[0]) * i / 50 for i in range(51)]
    ax.plot(grid, [wall[0] * ref(k) / ref(n[0]) for k in grid], "k--", linewidth=0.8, label="N log N through N = 3 (wall)")
    ax.plot(grid, [wall[0] * (k / n[0]) ** 2 for k in grid], "k:", linewidth=0.8, label="N² through N = 3 (wall)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(n)
    ax.set_xticklabels([str(k) for k in n])
    ax.set_xlabel("vehicles N")
    ax.set_ylabel("µs per tick")
    ax.set_title(f"formsim lockstep tick cost, 2 vCPUs; load average {b['load_average']} (start), "
                 f"{b.get('load_average_after', '?')} (end)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:3])
