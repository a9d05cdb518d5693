#!/usr/bin/env bash
# Streaming summary: peak resident memory (GNU time's "Maximum resident set size") of an in-process
# run and of `formsim summarize` on its telemetry, at two run lengths in this one invocation, and
# their ratio. The summary reads the telemetry one row per file at a time, so the peak does not grow
# with the run (ratio ≈ 1; before it held every row: 208 MiB at 10⁵ ticks, 2.0 GiB at 10⁶).
#   bench/analysis/bench-summary-memory.sh [--build-dir build] [--scenario F] [--durations "10000 100000"]
# The default scenario has three vehicles and a coordinator at 10 Hz: 10⁵ and 10⁶ ticks (the long
# one writes ≈ 3.5 GB of telemetry into a temporary folder, removed at the end; --max-telemetry-gb 8).
set -euo pipefail
build=build scenario=scenarios/formation-one-orbit.toml durations="10000 100000"
while [ $# -gt 0 ]; do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --durations) durations=$2; shift 2 ;;
    *) echo "bench-summary-memory: unknown argument $1" >&2; exit 2 ;;
  esac
done
formsim=$build/apps/formsim/formsim
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

peak_mib() {  # COMMAND… -> peak RSS in MiB and wall seconds of COMMAND
  /usr/bin/time -f '%M %e' -o "$work/time" "$@" >/dev/null
  awk '{printf "%.1f %.2f\n", $1 / 1024, $2}' "$work/time"
}

first_run="" first_sum=""
for d in $durations; do
  out=$work/d$d
  read -r run_mib run_s < <(peak_mib "$formsim" run "$scenario" --inprocess --no-plots -q --max-telemetry-gb 8 --set "duration_s=$d" --out "$out")
  read -r sum_mib sum_s < <(peak_mib "$formsim" summarize "$scenario" --set "duration_s=$d" --out "$out")
  ticks=$(python3 -c "import json; print(json.load(open('$out/summary.json'))['steps'])")
  bytes=$(du -sb "$out/telemetry" | cut -f1)
  printf '%s, %s ticks (%.0f MB telemetry): run peak %s MiB (%s s), summarize peak %s MiB (%s s)\n' \
    "$scenario" "$ticks" "$(awk -v b="$bytes" 'BEGIN {print b / 1e6}')" "$run_mib" "$run_s" "$sum_mib" "$sum_s"
  [ -n "$first_run" ] || { first_run=$run_mib; first_sum=$sum_mib; }
  rm -rf "$out"
done
printf 'peak ratio longest/shortest: run %.2f, summarize %.2f\n' \
  "$(awk -v a="$run_mib" -v b="$first_run" 'BEGIN {print a / b}')" "$(awk -v a="$sum_mib" -v b="$first_sum" 'BEGIN {print a / b}')"
