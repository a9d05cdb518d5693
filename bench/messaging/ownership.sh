#!/usr/bin/env bash
# Exclusive OWNERSHIP + liveliness across DDS vendors (issue 9, docs/LOCKSTEP.md "Faults"): for each
# vendor combination, a strong (strength 20) and a weak (strength 10) writer of one GroupTargets
# instance, each in its own process, and a reader in a third; the reader counts whose samples it gets
# while both write, SIGKILLs the strong writer and times the takeover by the weak one. Prints a table.
#
#   bench/messaging/ownership.sh [--build-dir build] [--lease-ms 200] [--liveliness automatic|participant]
#                                [--repeat 3] [--both-s 2] [--dds-config DIR] [--stop]
#
# --stop: SIGSTOP instead of SIGKILL (a stalled primary), SIGCONT 1 s after the takeover; the last
# column then counts whose samples the reader gets in the 2 s after the strong writer continues
# (the "liveliness lost" and "takeover" columns then time the SIGSTOP).
#
# Run it inside its own network namespace when other DDS programs run on the machine. Domains 200-231.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

stop=0 config="" build=build lease=200 liveliness=automatic repeat=3 both=2
while (($#)); do
  case "$1" in
    --build-dir) build=$2; shift 2 ;;
    --lease-ms) lease=$2; shift 2 ;;
    --liveliness) liveliness=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --stop) stop=1; shift ;;
    --both-s) both=$2; shift 2 ;;
    --dds-config) config=$2; shift 2 ;;  # a configuration folder (fastdds.xml, cyclonedds.xml)
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "ownership.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
bench="$build/bench/formsim-bench-ownership"
[[ -x "$bench" ]] || { echo "ownership.sh: $bench not built (cmake --build $build --target formsim-bench-ownership)" >&2; exit 1; }
config=${config:-$build/config}
[[ -f "$config/cyclonedds.xml" ]] || { echo "ownership.sh: $config/cyclonedds.xml missing (re-run cmake on that build folder, or --dds-config)" >&2; exit 1; }

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

domain=200
field() { grep -o "\"$2\":[-0-9.]*" <<<"$1" | cut -d: -f2; }

# run_one STRONG WEAK READER: prints the reader's JSON line (empty on failure)
run_one() {
  local common=(--domain "$domain" --dds-config "$config" --lease-ms "$lease" --liveliness "$liveliness")
  "$bench" writer --dds "$1" --strength 20 "${common[@]}" 2>/dev/null &
  local strong=$!
  "$bench" writer --dds "$2" --strength 10 "${common[@]}" 2>/dev/null &
  local weak=$!
  pids+=("$strong" "$weak")
  "$bench" reader --dds "$3" --strong 20 --kill "$strong" $( ((stop)) && echo --stop) --both-s "$both" "${common[@]}" 2>/dev/null || true
  kill -CONT "$strong" 2>/dev/null || true
  kill "$weak" "$strong" 2>/dev/null || true
  wait "$strong" "$weak" 2>/dev/null || true
  domain=$(( domain < 231 ? domain + 1 : 200 ))
}

v() { [[ $1 == fastdds ]] && echo Fast || echo Cyclone; }
echo "exclusive ownership, strengths 20/10, liveliness $liveliness, lease $lease ms, writers every 10 ms;" \
  "$repeat run(s) per row; load average: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '\n%-10s %-10s %-10s | %-22s | %-20s | %-22s | %s\n' "strong" "weak" "reader" \
  "both alive: strong/weak" "liveliness lost [ms]" "takeover [ms]" "$( ((stop)) && echo "resumed: strong/weak" || echo "strong after kill")"
for combo in "fastdds fastdds fastdds" "cyclonedds cyclonedds cyclonedds" "fastdds fastdds cyclonedds" \
             "cyclonedds cyclonedds fastdds" "fastdds cyclonedds fastdds" "fastdds cyclonedds cyclonedds" \
             "cyclonedds fastdds fastdds" "cyclonedds fastdds cyclonedds"; do
  read -r s w r <<<"$combo"
  counts="" lost="" takeover="" late=""
  for ((i = 0; i < repeat; i++)); do
    out=$(run_one "$s" "$w" "$r")
    if [[ -z "$out" ]]; then counts+="fail "; lost+="- "; takeover+="- "; late+="- "; continue; fi
    counts+="$(field "$out" both_strong)/$(field "$out" both_weak) "
    lost+="$(field "$out" liveliness_lost_ms | cut -d. -f1) "
    t=$(field "$out" takeover_ms | cut -d. -f1)
    [[ $t == -1 ]] && t="none"
    takeover+="$t "
    if ((stop)); then late+="$(field "$out" resumed_strong)/$(field "$out" resumed_weak) "
    else late+="$(field "$out" strong_after_kill) "; fi
  done
  printf '%-10s %-10s %-10s | %-22s | %-20s | %-22s | %s\n' "$(v "$s")" "$(v "$w")" "$(v "$r")" \
    "$counts" "$lost" "$takeover" "$late"
done
echo
echo "both alive: samples of the strong / weak writer in ${both} s while both write (10 ms period: ~$((both * 100)) each);"
echo "liveliness lost: reader's alive_count drops after the SIGKILL (-1: never seen within the timeout);"
echo "takeover: SIGKILL to the first sample of the weak writer (none: not within the 30 s timeout)."
