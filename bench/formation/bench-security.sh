#!/usr/bin/env bash
# DDS Security overhead: lockstep ticks/s of formation-converse, plain and secure, for each vendor
# setting, in one invocation (interleaved, so that load from elsewhere hits both alike), and the
# ratio secure/plain (issue 11 asks >= 0.5). `cmake --build <dir> --target bench-security` runs it.
#   bench-security.sh --build-dir BUILD [--repeat N]
set -euo pipefail
build="" repeat=3
while (($#)); do
  case "$1" in
    --build-dir) build=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    *) echo "bench-security.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -d "$build" ]] || { echo "bench-security.sh: need --build-dir" >&2; exit 2; }
formsim="$build/apps/formsim/formsim"
scen=scenarios/formation-converse.toml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$formsim" pki init "$work/pki" --scenario "$scen" > /dev/null
rate() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['ticks_per_s'])" "$1/summary.json"; }
printf "%-11s %10s %10s %7s   (median of %d runs, ticks/s)\n" vendors plain secure ratio "$repeat"
for dds in ${BENCH_VENDORS:-fastdds cyclonedds mixed}; do
  plain=() secure=()
  for ((i = 0; i < repeat; ++i)); do
    "$formsim" run "$scen" --dds "$dds" --out "$work/p" --no-plots -q > /dev/null
    plain+=("$(rate "$work/p")")
    "$formsim" run "$scen" --dds "$dds" --security "$work/pki" --out "$work/s" --no-plots -q > /dev/null
    secure+=("$(rate "$work/s")")
  done
  python3 - "$dds" "${plain[*]}" "${secure[*]}" <<'PY'
import statistics, sys
p = statistics.median(map(float, sys.argv[2].split()))
s = statistics.median(map(float, sys.argv[3].split()))
print(f"{sys.argv[1]:<11} {p:10.0f} {s:10.0f} {s / p:7.2f}")
PY
done
