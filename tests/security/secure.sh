#!/usr/bin/env bash
# DDS Security tests with real processes (tests/security.cmake, docs/SECURITY.md). One case per call:
#
#   secure.sh --case CASE --build BUILD --source SRC --domain D
#
#   hashes    secure formation over fastdds, cyclonedds, mixed: the in-process telemetry_sha256,
#             summary.json "security": true
#   watch     during a secure run: a probe without credentials is not matched and gets 0 samples;
#             one with the observer identity gets the run's group targets
#   attacks   during a secure mixed run: formsim-probe attack without credentials (both vendors) and
#             with vehicle-2's (both vendors): hash unchanged, exit 0, forgeries denied or rejected
#   attacks_netns  the same attackers from another network namespace (a veth pair: another host);
#             vehicle-2's attacker reads the run from there (so the path works), the one without
#             credentials gets nothing; hash unchanged, exit 0
#   badfiles  tampered permissions, a foreign CA's certificate: exit 2, one line naming the file
#   pairing   Cyclone <-> Fast DDS authenticate when the Cyclone side has the smaller GUID, not else
#
# Every process runs in this script's own session and is killed by pid on exit; every command has its
# own deadline. No assertion is on how fast anything ran.
set -uo pipefail

case_name="" build="" source="" domain=""
while (($#)); do
  case "$1" in
    --case) case_name=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --source) source=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    *) echo "secure.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -n "$case_name" && -d "$build" && -d "$source" && -n "$domain" ]] || { echo "secure.sh: need --case --build --source --domain" >&2; exit 2; }
# attacks_netns runs in a network namespace of its own (unshare -rn: lo plus a veth to the attackers').
if [[ "$case_name" == attacks_netns && -z "${FORMSIM_IN_NETNS:-}" ]]; then
  exec unshare -rn env FORMSIM_IN_NETNS=1 bash -c 'ip link set lo up && exec bash "$@"' bash "$0" \
    --case "$case_name" --build "$build" --source "$source" --domain "$domain"
fi
if [[ "$(ps -o sid= -p $$ | tr -d ' ')" != "$$" ]]; then
  exec setsid bash "$0" --case "$case_name" --build "$build" --source "$source" --domain "$domain"
fi

formsim="$build/apps/formsim/formsim"
vehicle="$build/apps/formsim/formsim-vehicle"
probe="$build/apps/probe/formsim-probe"
scen="$source/scenarios/formation-converse.toml"
work=$(mktemp -d)
pki="$work/pki"

cleanup() {
  local code=$?
  trap - EXIT INT TERM
  local mine
  mine=$(ps -o pid= -s $$ | tr -d ' ' | grep -vx "$$" || true)
  for p in $mine; do kill -TERM "$p" 2>/dev/null || true; done
  [[ -n "$mine" ]] && sleep 1
  mine=$(ps -o pid= -s $$ | tr -d ' ' | grep -vx "$$" || true)
  for p in $mine; do kill -KILL "$p" 2>/dev/null || true; done
  if ((code != 0)); then
    echo "--- $case_name failed (exit $code); logs:" >&2
    for f in "$work"/*.txt "$work"/*/logs/*.log; do [[ -s "$f" ]] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }; done
  fi
  rm -rf "$work"
  exit "$code"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() { echo "FAIL: $*" >&2; exit 1; }
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

timeout 60 "$formsim" pki init "$pki" --scenario "$scen" > "$work/pki.txt" || fail "pki init"
inproc_hash() {
  timeout 120 "$formsim" run "$scen" --inprocess --out "$work/inproc" --no-plots > /dev/null 2>&1 || fail "in-process run"
  json "$work/inproc/summary.json" "d['telemetry_sha256']"
}
# secure_run OUT VENDORS [more formsim run options]: a secure distributed run on our domain.
secure_run() {
  local out=$1 dds=$2; shift 2
  timeout 180 "$formsim" run "$scen" --dds "$dds" --security "$pki" --domain "$domain" --out "$work/$out" --no-plots -q \
    --startup-timeout 30 "$@" > "$work/$out.txt" 2>&1
}

case "$case_name" in
  hashes)
    want=$(inproc_hash)
    for dds in fastdds cyclonedds mixed; do
      secure_run "$dds" "$dds" || fail "secure $dds run exited $?"
      got=$(json "$work/$dds/summary.json" "d['telemetry_sha256']")
      sec=$(json "$work/$dds/summary.json" "d['security']")
      echo "secure $dds: telemetry_sha256 $got (in process $want), security $sec"
      [[ "$got" == "$want" && "$sec" == "True" ]] || fail "secure $dds"
    done ;;
  standby)
    # A standby coordinator under its own identity (coordinator-standby) takes over a secure mixed run.
    want=$(inproc_hash)
    secure_run standby mixed --standby-coordinator --restart-on-crash --kill coordinator@1000 ||
      fail "secure run with a standby exited $?"
    got=$(json "$work/standby/summary.json" "d['telemetry_sha256']")
    faults=$(json "$work/standby/summary.json" "[(f['process'], f['tick'], f['recovered']) for f in d['distributed']['faults']]")
    echo "secure mixed, coordinator killed at 1000: telemetry_sha256 $got (in process $want), faults $faults"
    [[ "$got" == "$want" && "$faults" == "[('coordinator', 1000, True)]" ]] || fail "secure takeover" ;;
  watch)
    # Paced (40x real time, about 10 s) so that the watchers see the run.
    secure_run run mixed --realtime --speed 40 & run=$!
    timeout 30 "$probe" --dds fastdds --domain "$domain" --timeout 12 watch --type group_targets --no-handshake \
      > "$work/plain.txt" 2>&1 &
    timeout 30 "$probe" --dds cyclonedds --domain "$domain" --timeout 12 --security "$pki" watch --type group_targets \
      > "$work/observer.txt" 2>&1 &
    wait $run || fail "secure run exited $?"
    wait
    plain=$(grep -c '"type":"group_targets"' "$work/plain.txt")
    observed=$(grep -c '"type":"group_targets"' "$work/observer.txt")
    plain_matched=$(grep -o '"matched_writers":[0-9]*' "$work/plain.txt" | cut -d: -f2)
    echo "without credentials: $plain group_targets samples, $plain_matched writers matched; observer identity: $observed samples"
    ((plain == 0 && plain_matched == 0 && observed > 0)) || fail "watch"
    ;;
  attacks)
    want=$(inproc_hash)
    secure_run run mixed --realtime --speed 40 & run=$!
    sleep 1
    for dds in fastdds cyclonedds; do
      timeout 30 "$probe" --dds "$dds" --domain "$domain" attack --duration 8 > "$work/none-$dds.txt" 2>&1 &
      timeout 30 "$probe" --dds "$dds" --domain "$domain" --security "$pki" --identity vehicle-2 attack --duration 8 \
        > "$work/v2-$dds.txt" 2>&1 &
    done
    wait $run || fail "secure run under attack exited $?"
    wait
    got=$(json "$work/run/summary.json" "d['telemetry_sha256']")
    echo "under attack: telemetry_sha256 $got (in process $want)"
    [[ "$got" == "$want" ]] || fail "hash changed under attack"
    for dds in fastdds cyclonedds; do
      grep -q '"attack":"eavesdrop","samples":0,' "$work/none-$dds.txt" || fail "$dds attacker without credentials eavesdropped"
      grep -q '"attack":"eavesdrop","samples":[1-9]' "$work/v2-$dds.txt" || fail "vehicle-2 reads the run (it may)"
      for a in group_targets abort start; do
        grep -q "\"attack\":\"$a\",\"writer\":\"denied\"" "$work/v2-$dds.txt" || fail "vehicle-2 ($dds) may publish $a"
      done
    done
    forged=$(python3 - "$work/run/stats" <<'EOF'
import json, pathlib, sys
n = 0
for f in pathlib.Path(sys.argv[1]).glob('*.json'):
    for r in json.loads(f.read_text()).get('readers', {}).values():
        n += r['rejected'].get('forged_source', 0)
print(n)
EOF
)
    echo "forged_source rejections counted by the formation: $forged"
    ((forged > 0)) || fail "vehicle-2's forged chief state / FAILED status not rejected as forged_source"
    ;;
  attacks_netns)
    want=$(inproc_hash)
    # The attackers' namespace: its own (unshare -n), joined to ours by a veth pair 10.77.0.1 <-> .2;
    # their DDS configuration names our side as the discovery peer.
    ip link add fsa type veth peer name fsb || fail "cannot make a veth pair"
    ip addr add 10.77.0.1/24 dev fsa && ip link set fsa up
    cp -r "$build/config" "$work/cfg" && sed -i 's/127\.0\.0\.1/10.77.0.1/' "$work/cfg/fastdds.xml" "$work/cfg/cyclonedds.xml"
    secure_run run mixed --realtime --speed 40 & run=$!
    unshare -n bash -c '
      for i in $(seq 100); do ip link show fsb >/dev/null 2>&1 && break; sleep 0.05; done
      ip link set lo up && ip addr add 10.77.0.2/24 dev fsb && ip link set fsb up || exit 1
      sleep 1
      # 14 s: the attackers outlive the run (about 10 s). One that leaves during the run from here
      # was measured to stall the Cyclone vehicles 2 s (declared lost): docs/SECURITY.md, threat model.
      for dds in fastdds cyclonedds; do
        timeout 40 "$0" --dds "$dds" --dds-config "$1" --domain "$2" attack --duration 14 > "$3/none-$dds.txt" 2>&1 &
        timeout 40 "$0" --dds "$dds" --dds-config "$1" --domain "$2" --security "$4" --identity vehicle-2 attack \
          --duration 14 > "$3/v2-$dds.txt" 2>&1 &
      done
      wait' "$probe" "$work/cfg" "$domain" "$work" "$pki" & attackers=$!
    # Move the veth end once the attackers' shell is in its own namespace (unshare may not be yet).
    for i in $(seq 100); do [[ "$(readlink /proc/$attackers/ns/net)" != "$(readlink /proc/$$/ns/net)" ]] && break; sleep 0.05; done
    ip link set fsb netns $attackers || fail "cannot move the veth end to the attackers' namespace"
    wait $run || fail "secure run under attack exited $?"
    wait $attackers || fail "attackers' namespace failed"
    got=$(json "$work/run/summary.json" "d['telemetry_sha256']")
    echo "under attack from another network namespace: telemetry_sha256 $got (in process $want)"
    [[ "$got" == "$want" ]] || fail "hash changed under attack"
    reached=0
    for dds in fastdds cyclonedds; do
      grep -q '"attack":"eavesdrop","samples":0,' "$work/none-$dds.txt" || fail "$dds attacker without credentials eavesdropped"
      grep -q '"attack":"eavesdrop","samples":[1-9]' "$work/v2-$dds.txt" && reached=$((reached + 1))
      grep '"attack":"eavesdrop"' "$work/none-$dds.txt" "$work/v2-$dds.txt"
    done
    # The test is only meaningful if an authenticated attacker really took part in the run. The Cyclone
    # one always has; the Fast DDS one, from the other namespace, has received nothing genuine in one
    # run of several (it starts every handshake with the Cyclone vehicles, which fail, and its Fast DDS
    # peers' data did not reach it within the run; only its own forgeries came back): at least one.
    ((reached >= 1)) || fail "no vehicle-2 attacker reached the run"
    ;;
  badfiles)
    cp -r "$pki" "$work/bad"
    sed -i 's|<topic>formsim/vehicle_state</topic>|<topic>formsim/group_targets</topic>|' "$work/bad/vehicle-1/permissions.p7s"
    timeout 30 "$vehicle" --id 1 --scenario "$scen" --domain "$domain" --security "$work/bad" --out "$work/o" \
      > /dev/null 2> "$work/tampered.txt"
    code=$?
    echo "tampered permissions: exit $code: $(cat "$work/tampered.txt")"
    ((code == 2)) && [[ $(wc -l < "$work/tampered.txt") == 1 ]] && grep -q "vehicle-1/permissions.p7s: signature does not verify" \
      "$work/tampered.txt" || fail "tampered permissions"
    timeout 60 "$formsim" pki init "$work/other" --vehicles 3 > /dev/null || fail "second pki"
    rm -rf "$work/bad/vehicle-1" && cp -r "$work/other/vehicle-1" "$work/bad/vehicle-1"
    timeout 60 "$formsim" run "$scen" --security "$work/bad" --domain "$domain" --out "$work/o" --no-plots \
      > /dev/null 2> "$work/foreign.txt"
    code=$?
    echo "foreign CA: exit $code: $(cat "$work/foreign.txt")"
    ((code == 2)) && [[ $(wc -l < "$work/foreign.txt") == 1 ]] && grep -q "vehicle-1/cert.pem: not issued by the CA of this folder" \
      "$work/foreign.txt" || fail "foreign CA"
    # An expired certificate: vehicle-1's own key and subject, signed by this folder's CA, valid until
    # yesterday (openssl's command line: an independent issuer, not the project's pki code).
    rm -rf "$work/bad" && cp -r "$pki" "$work/bad"
    openssl x509 -x509toreq -in "$pki/vehicle-1/cert.pem" -signkey "$pki/vehicle-1/key.pem" -out "$work/v1.csr" \
      > /dev/null 2>&1 || fail "openssl x509toreq"
    openssl x509 -req -in "$work/v1.csr" -CA "$pki/ca.cert.pem" -CAkey "$pki/ca/ca.key.pem" -days -1 \
      -copy_extensions copyall -out "$work/bad/vehicle-1/cert.pem" > /dev/null 2>&1 || fail "openssl x509 -req"
    timeout 30 "$vehicle" --id 1 --scenario "$scen" --domain "$domain" --security "$work/bad" --out "$work/o" \
      > /dev/null 2> "$work/expired.txt"
    code=$?
    echo "expired certificate: exit $code: $(cat "$work/expired.txt")"
    ((code == 2)) && [[ $(wc -l < "$work/expired.txt") == 1 ]] && grep -q "vehicle-1/cert.pem: certificate has expired" \
      "$work/expired.txt" || fail "expired certificate"
    ;;
  pairing)
    # GUID heads (security_test): vehicle-2 8c2c.. < vehicle-3 8eb7.. < vehicle-1 98be...
    pair() {  # pair CYCLONE_ID FAST_ID: a Fast DDS publisher, a Cyclone DDS receiver
      timeout 30 "$probe" --dds cyclonedds --domain "$domain" --timeout 10 --security "$pki" --identity "$1" \
        receive --type vehicle_state --expect 1 --no-handshake > "$work/recv-$1.txt" 2>&1 & local r=$!
      timeout 30 "$probe" --dds fastdds --domain "$domain" --timeout 10 --security "$pki" --identity "$2" --name "$2" \
        publish --type vehicle_state --ids "$2" --count 200 --period 0.05 --no-handshake > /dev/null 2>&1 & local w=$!
      wait $r; local code=$?
      kill "$w" 2>/dev/null; wait "$w" 2>/dev/null  # gone before the next pair starts
      return $code
    }
    pair vehicle-3 vehicle-1; lower=$?
    pair vehicle-1 vehicle-2; higher=$?
    echo "Cyclone side with the smaller GUID: receiver exit $lower; with the larger: receiver exit $higher"
    ((lower == 0)) || fail "Cyclone-initiated handshake did not authenticate"
    ((higher != 0)) || fail "Fast-DDS-initiated handshake works now: the secure mixed placement is no longer needed"
    ;;
  *) echo "secure.sh: unknown case $case_name" >&2; exit 2 ;;
esac
echo "secure.sh $case_name: ok"
