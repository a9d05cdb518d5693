#!/usr/bin/env bash
# Loss benchmark (issue 9): formation ticks/s with every process on its own host (tests/hosts/hosts.sh:
# network namespaces on a bridge, real UDP, input-hook loss) at several loss percentages, for each
# vendor setting, as ratios to the loss-free run of the same invocation; checks that every run kept
# the in-process telemetry_sha256 and declared no loss. Optionally one real-time run (10 Hz,
# --speed 1) per vendor at the highest loss, reporting the p99 tick lateness.
#
#   bench/hosts/bench-loss.sh [--build-dir build] [--scenario FILE] [--duration S]
#                             [--dds "cyclonedds mixed fastdds"] [--loss "0 1 10 30"] [--realtime S]
#
# --duration shortens the scenario to S simulated seconds (a copy; steady state from S/2), e.g. to
# measure a build without loss repair, which needs minutes per 100 ticks at 30 % loss. --realtime S
# adds the real-time runs, each S simulated seconds long. Needs root. Prints one JSON line per run and
# a table.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

build=build scenario=scenarios/formation-converse.toml duration="" vendors="cyclonedds mixed fastdds" losses="0 1 10 30" rt=""
while (($#)); do
  case "$1" in
    --build-dir) build=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --dds) vendors=$2; shift 2 ;;
    --loss) losses=$2; shift 2 ;;
    --realtime) rt=$2; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "bench-loss: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

shorten() {  # shorten FILE SECONDS -> a copy of the scenario FILE lasting SECONDS
  local copy="$work/$(basename "$1" .toml)-$2s.toml"
  sed -E "s/^duration_s = .*/duration_s = $2/; s/^steady_state_start_s = .*/steady_state_start_s = $(($2 / 2))/" "$1" >"$copy"
  echo "$copy"
}
[[ -n "$duration" ]] && scenario=$(shorten "$scenario" "$duration")

"$build/apps/formsim/formsim" run "$scenario" --inprocess --out "$work/inproc" --no-plots >/dev/null
inproc=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["telemetry_sha256"])' "$work/inproc/summary.json")
echo "in-process telemetry_sha256 $inproc; load average $(cut -d' ' -f1-3 /proc/loadavg)"

rt_inproc=""
if [[ -n "$rt" ]]; then
  rts=$(shorten "$scenario" "$rt")
  "$build/apps/formsim/formsim" run "$rts" --inprocess --out "$work/inproc-rt" --no-plots >/dev/null
  rt_inproc=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["telemetry_sha256"])' "$work/inproc-rt/summary.json")
fi
results="$work/results.jsonl"
for dds in $vendors; do
  for loss in $losses; do
    line=$(bash tests/hosts/hosts.sh --build "$build" --scenario "$scenario" --dds "$dds" --loss "$loss" --out "$work/$dds-$loss")
    echo "$line" | tee -a "$results"
  done
  if [[ -n "$rt" ]]; then
    max_loss=$(tr ' ' '\n' <<<"$losses" | sort -n | tail -n 1)
    line=$(bash tests/hosts/hosts.sh --build "$build" --scenario "$rts" --dds "$dds" --loss "$max_loss" --realtime --speed 1 \
      --out "$work/$dds-$max_loss-rt")
    echo "$line" | sed 's/^{/{"realtime": true, /' | tee -a "$results"
  fi
done

python3 - "$results" "$inproc" "$rt_inproc" <<'EOF'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
inproc, rt_inproc = sys.argv[2], sys.argv[3]
free = {r["dds"]: r["ticks_per_s"] for r in rows if r["loss_percent"] == 0 and not r.get("realtime")}
print(f"{'dds':<11} {'loss %':>6} {'ticks/s':>9} {'x loss-free':>11} {'same hash':>9} {'losses':>6} {'p99 ms':>7}")
for r in rows:
    tps = r["ticks_per_s"] or 0.0
    ratio = tps / free[r["dds"]] if free.get(r["dds"]) and not r.get("realtime") else float("nan")
    p99 = r.get("lateness_p99_ms")
    print(f"{r['dds']:<11} {r['loss_percent']:>6} {tps:>9.1f} {ratio:>11.3f} {str(r['telemetry_sha256'] == (rt_inproc if r.get('realtime') else inproc)):>9} "
          f"{len(r['losses']):>6} {('%.1f' % p99) if p99 is not None else '-':>7}" + ("  (real time, 10 Hz)" if r.get("realtime") else ""))
EOF
