#!/usr/bin/env python3
"""Writes the larger benchmark formations (bench/formation/formation-<N>.toml, N = 24, 32) from
formation-twelve.toml: its twelve vehicles unchanged, then vehicles 13..N, each with the start
attitude of vehicle ((i - 13) mod 12) + 1 turned 90 deg about its body x axis (13..24) or body y
axis (25..32), without inertial attitude sensors (relative estimator: q_v = q_v1 (x) q_1), placed on a
Fibonacci sphere around vehicle 1 at 140-260 m (the twelve are at 62-269 m; 30-481 m apart in all),
so every vehicle sees every other beacon and each vehicle's pair with the chief has a triple whose
smallest interior angle is at least 45 deg (checked from the offsets when the files were written).

    bench/formation/make-formation.py 24 32      (run from the repository root)
"""
import math
import sys
import tomllib

HERE = "bench/formation"
NAMES = {24: "twentyfour", 32: "thirtytwo"}


def quat_mul(a, b):
    """Santos convention, [q1 q2 q3 q4], scalar last: a (x) b."""
    av, aw = a[:3], a[3]
    bv, bw = b[:3], b[3]
    cross = [av[1] * bv[2] - av[2] * bv[1], av[2] * bv[0] - av[0] * bv[2], av[0] * bv[1] - av[1] * bv[0]]
    v = [aw * bv[i] + bw * av[i] - cross[i] for i in range(3)]
    w = aw * bw - sum(av[i] * bv[i] for i in range(3))
    return v + [w]


def normalized(q):
    n = math.sqrt(sum(x * x for x in q))
    return [x / n for x in q]


def turned(q, axis):
    """q turned 90 deg about its own body axis (0: x, 1: y): q_axis (x) q."""
    r = [0.0, 0.0, 0.0, math.cos(math.pi / 4)]
    r[axis] = math.sin(math.pi / 4)
    return normalized(quat_mul(r, q))


def extra_offset(i, count):
    """Point i of `count` on a Fibonacci sphere, radius 140..260 m."""
    golden = math.pi * (3.0 - math.sqrt(5.0))
    z = 1.0 - 2.0 * (i + 0.5) / count
    r_xy = math.sqrt(1.0 - z * z)
    phi = golden * i
    radius = 140.0 + 120.0 * ((i * 7) % count) / max(1, count - 1)
    return [round(radius * r_xy * math.cos(phi), 1), round(radius * r_xy * math.sin(phi), 1), round(radius * z, 1)]


def vehicle_block(vid, q, offset):
    lines = ["[[vehicle]]", f"id = {vid}", "q_body_eci = [" + ", ".join(f"{x:.9f}" for x in q) + "]"]
    lines.append("formation_offset_m = [" + ", ".join(f"{x:g}" for x in offset) + "]")
    lines += ["", "[vehicle.sensors]", "sun = { enabled = false }", "horizon = { enabled = false }",
              "star_tracker = { enabled = false }", "gps = { enabled = false }", "", "[vehicle.thrusters]",
              'mode = "ideal"', "", "[vehicle.estimator]", 'attitude = "relative"', "", "[vehicle.controller]",
              'kind = "mlqr"', 'actuator = "thrusters"', ""]
    return "\n".join(lines)


def main(sizes):
    twelve_text = open(f"{HERE}/formation-twelve.toml").read()
    twelve = tomllib.loads(twelve_text)
    body = twelve_text[twelve_text.index("[[vehicle]]"):]
    for n in sizes:
        if not 12 < n <= 32:
            sys.exit(f"make-formation: N must be 13..32, not {n}")
        extra = n - 12
        blocks = []
        for i in range(13, n + 1):
            base = twelve["vehicle"][(i - 13) % 12]["q_body_eci"]
            q = turned(normalized(base), 0 if i <= 24 else 1)
            blocks.append(vehicle_block(i, q, extra_offset(i - 13, extra)))
        header = (f"# Benchmark scenario, written by bench/formation/make-formation.py (do not edit): {n} vehicles,\n"
                  f"# formation-twelve.toml's twelve and {extra} more without inertial attitude sensors (q_v = q_v1 (x) q_1)\n"
                  "# on a sphere of 140-260 m around vehicle 1; converse then average attitude, 30 s (300 ticks).\n"
                  "# Not one of the paper's figures: it scales formation-twelve up (docs/LOCKSTEP.md).\n"
                  f'description = "{n} vehicles, converse then average attitude (benchmark)"\n'
                  "duration_s = 30\nsteady_state_start_s = 25\nsettle_threshold_deg = 0.1\n\n"
                  "[coordinator]\nstrategy = \"converse\"\nchief = 1\naverage_switch_angle_deg = 1.0\n"
                  "alignment_threshold_deg = 1.0\n"
                  "# Only the pairs the strategy uses (each vehicle with the chief): N - 1 pairs instead of N(N-1)/2.\n"
                  "relative_pairs = \"chief\"\n\n")
        with open(f"{HERE}/formation-{NAMES.get(n, str(n))}.toml", "w") as f:
            f.write(header + body.rstrip() + "\n\n" + "\n".join(blocks))


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [24, 32])
