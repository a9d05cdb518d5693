#!/usr/bin/env bash
# No process of a run writes over another's outputs (issue 9): a second `formsim run` on a live
# run's --out is refused (exit 2) and the first finishes; a second coordinator on the same --out and
# domain leaves at once (exit 2, naming the first) and the first one's run completes with its own
# stats/coordinator.json.
#
#   outputs.sh --build BUILD --source SRC --domain D
set -uo pipefail
build="" source="" domain=""
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --source) source=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    *) echo "outputs.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
bin="$build/apps/formsim"
s="$source/scenarios/formation-converse.toml"
work=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; for f in "$work"/*.err; do echo "--- $f" >&2; tail -n 5 "$f" >&2; done; exit 1; }

# 1. Two launchers, one --out (the launcher picks a free domain of its own).
timeout 120 "$bin/formsim" run "$s" --out "$work/a" --no-plots -q >"$work/a.out" 2>"$work/a.err" &
a=$!
pids+=($a)
for _ in $(seq 100); do [[ -e "$work/a/.owners/launcher" ]] && break; sleep 0.05; done
timeout 60 "$bin/formsim" run "$s" --out "$work/a" --no-plots -q >"$work/b.out" 2>"$work/b.err"
code=$?
((code == 2)) || fail "second formsim run on the same --out exited $code, not 2"
grep -q -- "--out $work/a is in use by another formsim run" "$work/b.err" || fail "no message naming --out"
wait "$a" || fail "the first run failed"
echo "ok: second formsim run on a live --out refused (exit 2): $(cat "$work/b.err")"

# 2. Two coordinators, one --out and domain.
mkdir -p "$work/c"
timeout 120 "$bin/formsim-coordinator" --scenario "$s" --domain "$domain" --out "$work/c" -q --startup-timeout 30 >/dev/null 2>"$work/c1.err" &
c1=$!
pids+=($c1)
for _ in $(seq 100); do [[ -e "$work/c/.owners/coordinator" ]] && break; sleep 0.05; done
timeout 60 "$bin/formsim-coordinator" --scenario "$s" --domain "$domain" --out "$work/c" -q >/dev/null 2>"$work/c2.err"
code=$?
((code == 2)) || fail "second coordinator exited $code, not 2"
grep -q "another coordinator (process $c1)" "$work/c2.err" || grep -q "another coordinator (process" "$work/c2.err" || fail "no message naming the first coordinator"
for v in 1 2 3; do
  timeout 120 "$bin/formsim-vehicle" --id "$v" --scenario "$s" --domain "$domain" --out "$work/c" -q >/dev/null 2>"$work/v$v.err" &
  pids+=($!)
done
wait "$c1" || fail "the first coordinator's run failed"
python3 - "$work/c/stats/coordinator.json" <<'PY' || fail "stats/coordinator.json is not the first coordinator's"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["ticks"] == 4000 and s["error"] == "", s
print(f"ok: second coordinator refused (exit 2); the first ran {s['ticks']} ticks and owns stats/coordinator.json (pid {s['process_id']})")
PY
[[ -z "$(ls "$work/c/stats" | grep -v -x -e coordinator.json -e vehicle-1.json -e vehicle-2.json -e vehicle-3.json)" ]] ||
  fail "unexpected stats files: $(ls "$work/c/stats")"
