#!/usr/bin/env python3
"""The table of bench-formation.sh (and OUT/bench-formation.json) from its rows, one JSON line per
row, the round trips and the in-process rates of the same invocation.

    bench-table.py RTT_BEFORE RTT_AFTER LAYER_RTT LOAD LOAD_AFTER OUT_JSON ROWS_JSONL N=TICKS_PER_S...
"""
import json
import sys

before, after, layer, load, load_after, path, rows_file = sys.argv[1:8]
inproc, inproc_hash = {}, {}
for a in sys.argv[8:]:  # N=ticks_per_s=telemetry_sha256
    k, v, h = a.split("=")
    inproc[int(k)], inproc_hash[int(k)] = int(v), h
rows = [json.loads(line) for line in open(rows_file) if line.strip()]
num = lambda x: float(x) if x not in ("-", "") else None
rtts = [x for x in (num(before), num(after)) if x is not None]
rtt = sum(rtts) / len(rtts) if rtts else None
print(f"\nDDS round trip in this run: ddsperf ping/pong (listener) {before} us before, {after} us after; "
      f"messaging layer VehicleState->GroupTargets Cyclone<->Cyclone {layer} us (median); load average {load} before, "
      f"{load_after} after\n")
print(f"{'N':>3} {'vendors':<11} {'ticks/s':>8} {'us/tick':>8} {'tick/RTT':>8} {'in proc':>8} "
      f"{'CPU us/tick: all':>16} {'coord':>6} {'vehicle':>8} {'ctxsw/tick: coord':>18} {'vehicle':>8} "
      f"{'RSS coord':>10} {'RSS vehicles':>14} {'hash':>6}")
for r in rows:
    if "failed" in r:
        print(f"  - {r['dds']:<11} {r['scenario']}: FAILED: {r['failed']}")
        continue
    us = 1e6 / r["ticks_per_s"]
    ratio = f"{us / rtt:8.2f}" if rtt else "       -"
    print(f"{r['vehicles']:>3} {r['dds']:<11} {r['ticks_per_s']:8.0f} {us:8.0f} {ratio} {inproc.get(r['vehicles'], 0):>8} "
          f"{r['cpu_us_per_tick_all']:16.0f} {r['cpu_us_per_tick_coordinator']:6.0f} {r['cpu_us_per_tick_vehicle_mean']:8.0f} "
          f"{r['ctxt_per_tick_coordinator']:18.1f} {r['ctxt_per_tick_vehicle_mean']:8.1f} "
          f"{r['rss_coordinator_mib']:6.1f} MiB {r['rss_vehicle_min_mib']:5.1f}-{r['rss_vehicle_max_mib']:4.1f} MiB "
          f"{'same' if r['telemetry_sha256'] == inproc_hash.get(r['vehicles']) else 'DIFFERS':>7}")
    r["same_hash_as_inprocess"] = r["telemetry_sha256"] == inproc_hash.get(r["vehicles"])
print("\ntick/RTT: wall time of one tick over the mean ddsperf round trip of this run. in proc: ticks/s of the same "
      "scenario in one process (formsim run --inprocess), this invocation. CPU: user + system time of every thread "
      "of each process during its lockstep loop, per tick (all: summed over the N + 1 processes; divided by the CPUs "
      "it bounds the tick rate from above). ctxsw: voluntary + involuntary context switches of every thread per tick. "
      "hash: the row's telemetry against the in-process run's.")
print("\nticks/s of each run: " + "; ".join(f"N={r['vehicles']} {r['dds']}: " + ", ".join(f"{x:.0f}" for x in r["all_ticks_per_s"])
                                        for r in rows if "failed" not in r))
json.dump({"load_average": load, "load_average_after": load_after, "ddsperf_rtt_us": {"before": num(before), "after": num(after)},
           "layer_rtt_us": num(layer), "inprocess_ticks_per_s": inproc, "rows": rows}, open(path, "w"), indent=2)
print(f"written: {path}")
