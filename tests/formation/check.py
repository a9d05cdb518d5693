#!/usr/bin/env python3
"""Assertions of the formation tests (tests/formation/formation.sh) on a run's output folder.

usage: check.py CHECK OUT_DIR [arguments]

Every check prints the figures it compares, so the test output reports them; exit 1 on failure.
"""
import csv
import json
import math
import os
import sys


def load(out, name="summary.json"):
    with open(os.path.join(out, name)) as f:
        return json.load(f)


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def same_hash(dirs):
    hashes = {d: load(d)["telemetry_sha256"] for d in dirs}
    for d, h in hashes.items():
        s = load(d)
        print(f"telemetry_sha256 {h}  dds={s.get('dds')} processes={s.get('processes')} "
              f"ticks/s={s.get('ticks_per_s'):.0f}  ({os.path.basename(d)})")
    if len(set(hashes.values())) != 1:
        fail("telemetry differs between runs")


def processes(out):
    s = load(out)
    d = s["distributed"]
    print(f"domain {d['domain']}, {len(d['processes'])} processes, {s['ticks_per_s']:.0f} ticks/s "
          f"({s['realtime_factor']:.0f}x real time), total wall {d['total_wall_s']:.2f} s")
    for p in d["processes"]:
        print(f"  {p['name']:<12} {p['vendor']:<11} exit {p['exit_status']:>3}  wall {p['wall_s']:6.2f} s  "
              f"peak RSS {p['peak_rss_mib']:6.1f} MiB")
    bad = [p["name"] for p in d["processes"] if p["exit_status"] != 0]
    if bad:
        fail("processes did not exit 0: " + ", ".join(bad))


def converged(out, args):
    # --max-angle DEG: final largest pairwise true angle; --target-error DEG: every vehicle's final
    # angle to its commanded target; --aligned-before S: alignment_time_s; --phase N: final phase.
    opts = dict(zip(args[0::2], args[1::2]))
    s = load(out)
    f = s["formation"]
    print(f"{s['scenario']}: max pairwise angle {f['max_pairwise_angle_initial_deg']:.1f} -> "
          f"{f['max_pairwise_angle_final_deg']:.5f} deg, aligned (< 1 deg for good) after {f['alignment_time_s']} s, "
          f"final phase {f['final_phase']}; target error final "
          + ", ".join(f"{k}: {v:.5f}" for k, v in f["target_error_final_deg"].items()) + " deg; relative RMS "
          + ", ".join(f"{k}: {v:.5f}" for k, v in f["relative_attitude_rms_deg"].items()) + " deg")
    if "--max-angle" in opts and not f["max_pairwise_angle_final_deg"] < float(opts["--max-angle"]):
        fail(f"final pairwise angle {f['max_pairwise_angle_final_deg']} >= {opts['--max-angle']} deg")
    if "--target-error" in opts:
        for k, v in f["target_error_final_deg"].items():
            if v is None or not v < float(opts["--target-error"]):
                fail(f"vehicle {k} ends {v} deg from its target (limit {opts['--target-error']})")
    if "--aligned-before" in opts:
        a = f["alignment_time_s"]
        if a is None or not a < float(opts["--aligned-before"]):
            fail(f"aligned after {a} s, not before {opts['--aligned-before']} s")
    if "--phase" in opts and f["final_phase"] != int(opts["--phase"]):
        fail(f"final phase {f['final_phase']}, expected {opts['--phase']}")


def relative_rms(out):
    # Santos, §VIII: sigma21 = 0.0015, sigma13 = 0.0015, sigma32 = 0.0014 deg; within a factor 2.
    paper = {"2-1": 0.0015, "1-3": 0.0015, "3-2": 0.0014}
    got = load(out)["formation"]["relative_attitude_rms_deg"]
    for pair, p in paper.items():
        g = got[pair]
        print(f"relative attitude RMS {pair}: {g:.5f} deg (paper {p} deg, ratio {g / p:.2f})")
        if not (p / 2 <= g <= 2 * p):
            fail(f"{pair}: {g} deg is not within a factor 2 of the paper's {p} deg")


def vehicle_lost(out, vid, kill_wall):
    vid = int(vid)
    kill_wall = float(kill_wall)
    co = load(out, "stats/coordinator.json")
    losses = co["losses"]
    for l in losses:
        print(f"loss: vehicle {l['vehicle']} at tick {l['tick']}: {l['reason']}; silent {l['silent_s']:.3f} s "
              f"(coordinator clock: last heard {l['last_heard_wall_s']:.3f}, declared {l['declared_wall_s']:.3f}); "
              f"{l['declared_wall_s'] - kill_wall:.3f} s after the test's kill (an upper bound)")
    print(f"loss timeout {co['loss_timeout_s']} s, heartbeat {co['heartbeat_period_s']} s; longest silence of a live "
          "vehicle while the coordinator waited: "
          + ", ".join(f"{k} {v:.3f} s" for k, v in co["max_silence_while_waiting_s"].items() if k != f"vehicle-{vid}"))
    if [l["vehicle"] for l in losses] != [vid]:
        fail(f"expected exactly one loss, of vehicle {vid}: {losses}")
    l = losses[0]
    # The criterion (1 s of wall time) on the coordinator's own timestamps: loss timeout 0.7 s (the
    # test's; the default is 2 s) + the 10 ms check period + scheduling, so 0.29 s of margin.
    if not l["silent_s"] < 1.0:
        fail(f"noticed after {l['silent_s']} s of silence, not within 1 s")
    # The decision is a row of the coordinator's telemetry: the vehicle-lost bit (decision kind 0)
    # at the decision tick, vehicle 3 out of the active set from then on.
    with open(os.path.join(out, "telemetry", "coordinator.csv")) as f:
        rows = list(csv.DictReader(f))
    tick = l["tick"]
    row = rows[tick]
    if int(float(row["tick"])) != tick or not int(float(row["decision_mask"])) & 1:
        fail(f"coordinator.csv tick {tick}: no vehicle-lost decision (decision_mask {row['decision_mask']})")
    for r in rows[tick:]:
        if float(r[f"cmd_{vid}_active"]) != 0.0 or float(r["active_count"]) != 2.0:
            fail(f"vehicle {vid} still active at tick {r['tick']}")
    for r in rows[:tick]:
        if float(r[f"cmd_{vid}_active"]) != 1.0:
            fail(f"vehicle {vid} inactive before the decision, at tick {r['tick']}")
    print(f"coordinator.csv: vehicle-lost decision at tick {tick} (t = {float(row['t_s']):.1f} s), "
          f"active_count 3 -> 2")
    # The rest of the formation completes its manoeuvre (converse of the two, then their average).
    s = load(out)
    f = s["formation"]
    te = f["target_error_final_deg"]
    print(f"after the loss: max pairwise angle at the decision "
          f"{max_angle_at(out, tick):.2f} deg -> final {f['max_pairwise_angle_final_deg']:.5f} deg; final target "
          f"errors " + ", ".join(f"{k}: {v}" for k, v in te.items()))
    if not f["max_pairwise_angle_final_deg"] < 0.05:
        fail("the remaining vehicles did not align (< 0.05 deg)")
    for k, v in te.items():
        if int(k) != vid and (v is None or not v < 0.05):
            fail(f"vehicle {k} ends {v} deg from its target")
    procs = {p["name"]: p["exit_status"] for p in s["distributed"]["processes"]}
    print("exit status: " + ", ".join(f"{k} {v}" for k, v in procs.items()))
    if procs[f"vehicle-{vid}"] != 137 or any(v != 0 for k, v in procs.items() if k != f"vehicle-{vid}"):
        fail(f"unexpected exit status: {procs}")


def max_angle_at(out, tick):
    with open(os.path.join(out, "telemetry", "formation.csv")) as f:
        for i, r in enumerate(csv.DictReader(f)):
            if i == tick:
                return float(r["max_pairwise_angle_deg"])
    return math.nan


def rejections(out, inject_out):
    sent = {}
    with open(inject_out) as f:
        for line in f:
            j = json.loads(line)
            if j["type"] == "injected":
                sent.setdefault(j["topic"], {}).setdefault(j["expect"], 0)
                sent[j["topic"]][j["expect"]] += 1
    print("injected: " + json.dumps(sent))
    # The injector forges every kind on both topics (apps/probe/inject.cpp); a run that injected
    # fewer would leave the loop below checking less than it claims.
    every_kind = {"non_finite", "non_unit_vector", "tick_in_past", "tick_too_far_ahead", "unknown_id", "duplicate_id"}
    for topic in ("formsim/vehicle_state", "formsim/group_targets"):
        missing = every_kind - set(sent.get(topic, {}))
        if missing:
            fail(f"the injector sent no {', '.join(sorted(missing))} sample on {topic}")
    readers = {"formsim/vehicle_state": [("coordinator", "vehicle_state")],
               "formsim/group_targets": [(f"vehicle-{i}", "group_targets") for i in (1, 2, 3)]}
    for topic, kinds in sent.items():
        for proc, reader in readers[topic]:
            st = load(out, f"stats/{proc}.json")
            rej = st["readers"][reader]["rejected"]
            print(f"{proc} {reader}: accepted {st['readers'][reader]['accepted']}, rejected "
                  + json.dumps({k: v for k, v in rej.items() if v}))
            # Exactly the injected ones: a forged sample is never accepted, a genuine one never rejected.
            for reason, n in rej.items():
                if n != kinds.get(reason, 0):
                    fail(f"{proc} {reader}: {n} rejected as {reason}, {kinds.get(reason, 0)} injected")
            with open(os.path.join(out, "logs", f"{proc}.log")) as f:
                log = f.read()
            for reason in kinds:
                if f"rejected a sample on topic '{topic}': {reason}" not in log:
                    fail(f"{proc}: no log line for {reason} on {topic}")
    st = load(out, "stats/coordinator.json")
    dup = st["readers"]["participant_status"]["rejected"]["duplicate_id"]
    print(f"coordinator participant_status: {dup} status samples of the second vehicle-2 rejected as duplicate_id")
    if dup < 1:
        fail("the second vehicle-2's status was not rejected as duplicate_id")


def faults(out, expected):
    """Every fault of distributed.faults recovered, the expected number of them, no vehicle lost."""
    d = load(out)["distributed"]
    fs = d.get("faults", [])
    for f in fs:
        rec = f"recovered in {f['recovery_s']:.3f} s: {f.get('recovery', '')}" if f["recovered"] else "NOT recovered"
        print(f"  fault {f['kind']:<5} {f['process']:<11} ({f['child']}) after tick {f['tick']:>5}: {rec}")
    if len(fs) != int(expected):
        fail(f"{len(fs)} faults in summary.json, expected {expected}")
    if not all(f["recovered"] for f in fs):
        fail("a fault did not recover")
    if d.get("losses"):
        fail("vehicles were declared lost: " + json.dumps(d["losses"]))


def rows_intact(out, min_ticks):
    """Every telemetry file: whole lines only, each row as wide as the header, ticks 0, 1, 2, ...;
    the vehicles' files reach at least min_ticks rows."""
    tel = os.path.join(out, "telemetry")
    for name in sorted(os.listdir(tel)):
        if not name.endswith(".csv") or name == "formation.csv":
            continue
        with open(os.path.join(tel, name), newline="") as f:
            text = f.read()
        if text and not text.endswith("\n"):
            fail(f"{name}: the last row is cut off")
        rows = list(csv.reader(text.splitlines()))
        header, body = rows[0], rows[1:]
        if any(len(r) != len(header) for r in body):
            fail(f"{name}: a row has another number of fields than the header")
        ticks = [int(r[header.index("tick")]) for r in body]
        if ticks != list(range(len(ticks))):
            fail(f"{name}: ticks are not 0, 1, 2, ... (a row lost or duplicated)")
        print(f"  {name}: {len(ticks)} whole rows, ticks 0..{len(ticks) - 1}")
        # The vehicles outlive the coordinator and close their files; a SIGKILLed coordinator loses
        # the rows still in its buffer (they are in its journal, which a standby would replay).
        if name.startswith("vehicle-") and len(ticks) < int(min_ticks):
            fail(f"{name}: only {len(ticks)} rows, expected at least {min_ticks}")


def main():
    if len(sys.argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    check, out, rest = sys.argv[1], sys.argv[2], sys.argv[3:]
    if check == "same-hash":
        same_hash([out] + rest)
    elif check == "processes":
        processes(out)
    elif check == "converged":
        converged(out, rest)
    elif check == "relative-rms":
        relative_rms(out)
    elif check == "vehicle-lost":
        vehicle_lost(out, *rest)
    elif check == "rows-intact":
        rows_intact(out, *rest)
    elif check == "faults":
        faults(out, *rest)
    elif check == "rejections":
        rejections(out, *rest)
    else:
        fail("unknown check " + check)
    return 0


if __name__ == "__main__":
    sys.exit(main())
