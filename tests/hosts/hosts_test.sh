#!/usr/bin/env bash
# Hosts tests (tests/hosts.cmake): a formation with every process on its own network namespace
# (tests/hosts/hosts.sh), compared with the in-process run of the same scenario. No assertion is on
# speed (bench/hosts/bench-loss.sh measures that).
#
#   hosts_test.sh --build BUILD --source SRC --case loss --dds V --loss P
#   hosts_test.sh --build BUILD --source SRC --case cut-short|cut-long --dds V
#
# loss:      P % of every host's input dropped: the in-process telemetry_sha256, no loss decision,
#            every process exits 0.
# cut-short: vehicle-2 cut off for 1.5 s (loss timeout 2 s), then reconnected: the same.
# cut-long:  vehicle-2 cut off for 5 s (loss timeout 2 s): exactly one loss decision, for vehicle 2,
#            stamped with a tick; the coordinator and the other vehicles finish (exit 0).
set -uo pipefail
build="" source="" case_name="" dds="" loss=0
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --source) source=$2; shift 2 ;;
    --case) case_name=$2; shift 2 ;;
    --dds) dds=$2; shift 2 ;;
    --loss) loss=$2; shift 2 ;;
    *) echo "hosts_test.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scenario="$source/scenarios/formation-converse.toml"
timeout 60 "$build/apps/formsim/formsim" run "$scenario" --inprocess --out "$work/inproc" --no-plots >/dev/null || { echo "FAIL: in-process run" >&2; exit 1; }
args=(--build "$build" --scenario "$scenario" --dds "$dds" --out "$work/run" --timeout 240 --loss-timeout 2)
case "$case_name" in
  loss) args+=(--loss "$loss") ;;
  cut-short) args+=(--cut vehicle-2@0.2:1.5) ;;
  cut-long) args+=(--cut vehicle-2@0.2:5) ;;
  *) echo "hosts_test.sh: unknown case '$case_name'" >&2; exit 2 ;;
esac
line=$(timeout 280 bash "$source/tests/hosts/hosts.sh" "${args[@]}")
echo "$line"
python3 - "$case_name" "$work/inproc/summary.json" "$line" <<'PY' || { for f in "$work"/run/*.err; do echo "--- $f"; tail -n 8 "$f"; done >&2; exit 1; }
import json, sys
case, inproc, r = sys.argv[1], json.load(open(sys.argv[2]))["telemetry_sha256"], json.loads(sys.argv[3])
def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    return ok
ok = True
if case in ("loss", "cut-short"):
    ok &= check(r["telemetry_sha256"] == inproc, f"telemetry_sha256 {r['telemetry_sha256']} == in-process {inproc}")
    ok &= check(r["losses"] == [], f"no loss decision ({len(r['losses'])})")
    ok &= check(all(v == "0" for v in r["exit"].values()), f"every process exits 0 {r['exit']}")
else:
    losses = r["losses"]
    ok &= check(len(losses) == 1, f"exactly one loss decision ({len(losses)}: {losses})")
    if losses:
        l = losses[0]
        ok &= check(l.get("vehicle") == 2, f"the lost one is vehicle 2 ({l})")
        ok &= check(isinstance(l.get("tick"), int) and l["tick"] >= 0, f"stamped with tick {l.get('tick')}")
    ok &= check(all(r["exit"][h] == "0" for h in r["exit"] if h != "vehicle-2"), f"the others exit 0 {r['exit']}")
    ok &= check(r["telemetry_sha256"] != inproc, "the telemetry differs from the loss-free run (a vehicle was lost)")
sys.exit(0 if ok else 1)
PY
