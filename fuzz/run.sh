#!/usr/bin/env bash
# run.sh MODE BIN SECONDS WORKDIR REGRESSIONS SEEDS...   (called by ctest, fuzz/CMakeLists.txt)
#   replay: runs BIN once over REGRESSIONS and SEEDS (a build without libFuzzer).
#   fuzz:   libFuzzer for SECONDS, from REGRESSIONS and SEEDS (read only) into WORKDIR/corpus; a crash,
#           leak, hang (> 10 s on one input) or out-of-memory (> 2 GB) fails the test and leaves the
#           input in WORKDIR (crash-*, timeout-*, oom-*): copy it into REGRESSIONS once it is fixed.
set -euo pipefail
mode=$1 bin=$2 seconds=$3 work=$4 regressions=$5
shift 5
dirs=()
for d in "$regressions" "$@"; do
  [[ -d "$d" ]] && dirs+=("$d")
done
if [[ "$mode" == replay ]]; then
  exec "$bin" "${dirs[@]}"
fi
rm -rf "$work"
mkdir -p "$work/corpus"
cd "$work"
# Every line of libFuzzer's output stays in the log; the summary line states the inputs run.
set +e
"$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/" "$work/corpus" "${dirs[@]}" >"$work/log" 2>&1
rc=$?
set -e
tail -n 30 "$work/log"
runs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$work/log" | grep -Eo '[0-9]+$' || echo '?')
echo "fuzz: $(basename "$bin"): $runs inputs in ${seconds} s, exit $rc"
exit $rc
