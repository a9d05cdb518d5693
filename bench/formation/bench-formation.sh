#!/usr/bin/env bash
# Lockstep benchmark: ticks per second of a formation run over DDS (formsim run, one process per
# vehicle plus the coordinator) for N = 3 under every vendor setting, N = 3, 6, 12, 24 and 32 on
# Cyclone DDS and N = 12, 32 on Fast DDS and mixed, next to the DDS round trip and the in-process rate
# measured in the same invocation (Cyclone's ddsperf ping/pong, listener mode, and the messaging
# layer's own ping/pong when built). Per process: CPU µs and context switches per tick of the
# lockstep loop (stats/<participant>.json loop_counters: getrusage of every thread from the first
# tick to the last, start-up excluded) and peak RSS. Prints a table; writes OUT/bench-formation.json
# (bench/formation/plot-tick-cost.py plots it).
#
#   bench/formation/bench-formation.sh [--build-dir build] [--repeat 3] [--ddsperf-seconds 5] [--out DIR]
#                                       [--sizes "3 6 12 24 32"]
#
# Uses DDS domains 150-199 (one per run: --repeat <= 3). Each row is the median of --repeat runs.
# Figures depend on machine load (the load average is printed before and after): on 2 vCPUs, four
# to thirty-three processes share two cores.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

build=build repeat=3 ddsperf_s=5 out="" sizes="3 6 12 24 32"
while (($#)); do
  case "$1" in
    --build-dir) build=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --ddsperf-seconds) ddsperf_s=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --sizes) sizes=$2; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "bench-formation: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
formsim="$build/apps/formsim/formsim"
pingpong="$build/bench/formsim-bench-messaging"
config="$build/config"
[[ -x "$formsim" && -x "$build/apps/formsim/formsim-vehicle" && -x "$build/apps/formsim/formsim-coordinator" ]] ||
  { echo "bench-formation: build formsim, formsim-vehicle and formsim-coordinator in $build first" >&2; exit 1; }
work=$(mktemp -d)
[[ -n "$out" ]] || out="$work"
mkdir -p "$out"

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
domain=150
((repeat >= 1 && repeat <= 3)) || { echo "bench-formation: --repeat must be 1..3 (domains 150-199)" >&2; exit 2; }
next_domain() {
  ((domain < 200)) || { echo "bench-formation: out of DDS domains (150-199): use a smaller --repeat" >&2; exit 2; }
}
# The scenario of N vehicles.
scenario_of() {
  case "$1" in
    3) echo scenarios/formation-converse.toml ;;
    6) echo scenarios/formation-six.toml ;;
    12) echo bench/formation/formation-twelve.toml ;;
    24) echo bench/formation/formation-twentyfour.toml ;;
    32) echo bench/formation/formation-thirtytwo.toml ;;
    *) echo "bench-formation: no scenario of $1 vehicles (3, 6, 12, 24, 32)" >&2; exit 2 ;;
  esac
}

# ddsperf ping/pong, listener mode (the way the layer is notified): prints the median round trip [us].
ddsperf_rtt() {
  command -v ddsperf >/dev/null || { echo "-"; return; }
  local uri="file://$(cd "$config" && pwd)/cyclonedds.xml"
  CYCLONEDDS_URI="$uri" ddsperf -D $((ddsperf_s + 2)) -i "$domain" pong listener >/dev/null 2>&1 &
  pids+=($!)
  sleep 0.5
  local line
  line=$(CYCLONEDDS_URI="$uri" ddsperf -D "$ddsperf_s" -i "$domain" ping listener 2>/dev/null | grep ' 50% ' | tail -n 1 || true)
  wait 2>/dev/null || true
  domain=$((domain + 1))
  [[ -n "$line" ]] || { echo "-"; return; }
  awk -v x="$(sed -E 's/.* 50% ([0-9.]+)us.*/\1/' <<<"$line")" 'BEGIN { printf "%.1f", 2 * x }'  # ddsperf prints half
}

# The messaging layer's VehicleState -> GroupTargets round trip, Cyclone <-> Cyclone [us, median].
layer_rtt() {
  [[ -x "$pingpong" ]] || { echo "-"; return; }
  "$pingpong" pong --dds cyclonedds --domain "$domain" --timeout 30 >/dev/null 2>&1 &
  pids+=($!)
  local o
  o=$("$pingpong" ping --dds cyclonedds --domain "$domain" --count 5000 --timeout 30 2>/dev/null || true)
  wait 2>/dev/null || true
  domain=$((domain + 1))
  grep -o '"median_us":[0-9.]*' <<<"$o" | cut -d: -f2 || echo "-"
}

# run SCENARIO DDS -> one JSON line of the run's figures (median ticks/s of $repeat runs)
run_row() {
  local scenario=$1 dds=$2 results=()
  for ((i = 0; i < repeat; i++)); do
    next_domain
    local dir="$work/run-$domain"
    # Loss timeout 10 s: a false loss (a live process starved for 2 s on a loaded machine) would
    # change the run; every row's hash is compared with the in-process one.
    if ! "$formsim" run "$scenario" --dds "$dds" --domain "$domain" --out "$dir" --no-plots -q --loss-timeout 10 >/dev/null 2>"$dir.err"; then
      # A failed run is a row of its own (the others still count); its reason is in the table.
      local why
      why=$(grep -m1 "failure:" "$dir.err" || tail -n 1 "$dir.err")
      echo "bench-formation: $scenario over $dds failed: $why" >&2
      python3 -c 'import json, sys; print(json.dumps({"scenario": sys.argv[1], "dds": sys.argv[2], "failed": sys.argv[3]}))' \
        "$scenario" "$dds" "$why"
      domain=$((domain + 1))
      return 0
    fi
    domain=$((domain + 1))
    results+=("$dir/summary.json")
  done
  python3 - "$dds" "${results[@]}" <<'EOF'
import json, sys
dds, files = sys.argv[1], sys.argv[2:]
import os
pairs = sorted(((json.load(open(f)), os.path.dirname(f)) for f in files), key=lambda x: x[0]["ticks_per_s"])
runs = [r for r, _ in pairs]
s, run_dir = pairs[len(pairs) // 2]  # the median run
procs = s["distributed"]["processes"]
veh = [p["peak_rss_mib"] for p in procs if p["name"] != "coordinator"]
co = [p["peak_rss_mib"] for p in procs if p["name"] == "coordinator"][0]
# The loop counters of every process of the median run (stats/<participant>.json).
def loop(name):
    st = json.load(open(os.path.join(run_dir, "stats", name + ".json")))
    c, ticks = st["loop_counters"], max(1, st["ticks"])
    return {"cpu_us": 1e6 * (c["user_s"] + c["system_s"]) / ticks, "system_us": 1e6 * c["system_s"] / ticks,
            "vcsw": c["voluntary_ctxt_switches"] / ticks, "ivcsw": c["nonvoluntary_ctxt_switches"] / ticks}
co_loop = loop("coordinator")
veh_loops = [loop(p["name"]) for p in procs if p["name"] != "coordinator"]
mean = lambda key: sum(v[key] for v in veh_loops) / len(veh_loops)
print(json.dumps({"scenario": s["scenario"], "vehicles": len(veh), "dds": dds, "ticks": s["steps"],
                  "ticks_per_s": s["ticks_per_s"], "all_ticks_per_s": [r["ticks_per_s"] for r in runs],
                  "realtime_factor": s["realtime_factor"], "rss_coordinator_mib": co, "rss_vehicle_max_mib": max(veh),
                  "rss_vehicle_min_mib": min(veh), "cpu_us_per_tick_coordinator": co_loop["cpu_us"],
                  "system_us_per_tick_coordinator": co_loop["system_us"],
                  "cpu_us_per_tick_vehicle_mean": mean("cpu_us"), "system_us_per_tick_vehicle_mean": mean("system_us"),
                  "cpu_us_per_tick_all": co_loop["cpu_us"] + sum(v["cpu_us"] for v in veh_loops),
                  "ctxt_per_tick_coordinator": co_loop["vcsw"] + co_loop["ivcsw"],
                  "nonvoluntary_ctxt_per_tick_coordinator": co_loop["ivcsw"],
                  "ctxt_per_tick_vehicle_mean": mean("vcsw") + mean("ivcsw"),
                  "nonvoluntary_ctxt_per_tick_vehicle_mean": mean("ivcsw"),
                  "telemetry_sha256": s["telemetry_sha256"]}))
EOF
}

inprocess_rate() {
  local dir="$work/inproc-$1"
  "$formsim" run "$2" --inprocess --out "$dir" --no-plots >/dev/null
  python3 -c "import json; s = json.load(open('$dir/summary.json')); print(f\"{round(s['ticks_per_s'])}={s['telemetry_sha256']}\")"
}

load=$(cut -d' ' -f1-3 /proc/loadavg)
echo "formsim lockstep benchmark, $repeat runs per row (median), loopback, $(nproc) CPUs; load average: $load"
rtt_before=$(ddsperf_rtt)
domain=$((domain + 1))
layer=$(layer_rtt)
domain=$((domain + 1))
rows="$out/rows.jsonl"
: >"$rows"
# Rows: every N on Cyclone; N = 3, 12 and 32 on Fast DDS and mixed too. Not in $( ): the domain count must carry on.
for n in $sizes; do
  scenario=$(scenario_of "$n")
  run_row "$scenario" cyclonedds >>"$rows"
  case "$n" in 3 | 12 | 32) run_row "$scenario" fastdds >>"$rows"; run_row "$scenario" mixed >>"$rows" ;; esac
done
rtt_after=$(ddsperf_rtt)
inproc=()
for n in $sizes; do inproc+=("$n=$(inprocess_rate "$n" "$(scenario_of "$n")")"); done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
python3 "$(dirname "${BASH_SOURCE[0]}")/bench-table.py" "$rtt_before" "$rtt_after" "$layer" "$load" "$load_after" \
  "$out/bench-formation.json" "$rows" "${inproc[@]}"
