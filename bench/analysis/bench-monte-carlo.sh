#!/usr/bin/env bash
# Parallel Monte Carlo: wall time of a 16-seed set with --jobs 1 and --jobs J (default 2), run in
# turns (1, J, 1, J, …) in this one invocation, the median of each and their ratio; and that the
# per-seed hashes are the same. On a machine that others load the ratio falls: the CPU seconds the
# runs got (user+sys of each) are printed beside the wall times.
#   bench/analysis/bench-monte-carlo.sh [--build-dir build] [--jobs 2] [--seeds 16] [--repeat 3]
set -euo pipefail
build=build jobs=2 seeds=16 repeat=3 scenario=scenarios/mekf-vectors.toml
while [ $# -gt 0 ]; do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    *) echo "bench-monte-carlo: unknown argument $1" >&2; exit 2 ;;
  esac
done
formsim=$build/apps/formsim/formsim
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

one() {  # one JOBS -> "wall cpu" (bash's time: real, user+sys); the summary in $work/jJOBS
  local TIMEFORMAT='%R %U %S' t
  t=$( { time "$formsim" run "$scenario" --inprocess --no-plots -q --monte-carlo "$seeds" --jobs "$1" \
          --out "$work/j$1" >/dev/null; } 2>&1 | tail -1)
  awk '{print $1, $2 + $3}' <<<"$t"
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

: >"$work/w1"; : >"$work/wj"
for _ in $(seq "$repeat"); do
  read -r w c < <(one 1); echo "$w" >>"$work/w1"; echo "jobs 1: wall $w s, cpu $c s"
  read -r w c < <(one "$jobs"); echo "$w" >>"$work/wj"; echo "jobs $jobs: wall $w s, cpu $c s"
done
m1=$(median <"$work/w1"); mj=$(median <"$work/wj")
same=$(python3 -c "
import json, sys
h = lambda d: [r['telemetry_sha256'] for r in json.load(open(d + '/summary.json'))['runs']]
print('identical' if h('$work/j1') == h('$work/j$jobs') else 'DIFFERENT')")
printf '%s, %d seeds: median wall jobs 1 %.3f s, jobs %d %.3f s, ratio %.2f; per-seed hashes %s\n' \
  "$scenario" "$seeds" "$m1" "$jobs" "$mj" "$(awk -v a="$m1" -v b="$mj" 'BEGIN {print a / b}')" "$same"
