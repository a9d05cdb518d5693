#!/usr/bin/env bash
# Hosts harness (issue 9 item 5): one formation run with every process on its own "host" — its own
# network namespace with its own address on a bridge — so the lockstep uses real UDP between hosts
# and discovers its peers from configured peer lists, never 127.0.0.1. It can drop a percentage of
# the packets each host receives and cut a host off for a while.
#
#   hosts.sh --build BUILD --scenario FILE --dds cyclonedds|fastdds|mixed --out DIR
#            [--loss PERCENT] [--cut HOST@SECONDS:DURATION] [--realtime --speed X] [--loss-timeout S]
#            [--timeout S] [--domain D] [--no-loss-repair]
#
# HOST is `coordinator` or `vehicle-N`. Loss is dropped on each host's INPUT hook (nftables
# `numgen random mod 100 < P drop`): a packet lost in transit. An output-hook drop would make
# sendto() fail, which the stacks handle differently from a loss on the wire. A cut drops
# everything to and from the host on the bridge, for
# DURATION seconds from SECONDS after the coordinator started its loop, then lifts it (a filter on
# the bridge, so the packets are lost in transit both ways).
# Fast DDS runs over UDP only here (no shared memory between hosts). The generated configuration is
# the multi-host one: loss repair on (as config/docker/), or the vendors' defaults with
# --no-loss-repair (Fast DDS lockstep heartbeat 20 ms, as on loopback).
#
# Prints one JSON line: ticks, ticks_per_s (the coordinator's loop), telemetry_sha256 (formsim
# summarize), losses, the realtime lateness p99 and the processes' exit codes. Needs root (ip netns,
# nft); run it inside `unshare --net` or not, it touches only namespaces it made (names fsh<pid>-*).
set -uo pipefail

build="" scenario="" dds="" out="" loss=0 cut="" realtime=0 speed=1 loss_timeout=2 tmo=300 domain=0 repair=1
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --dds) dds=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --loss) loss=$2; shift 2 ;;
    --cut) cut=$2; shift 2 ;;
    --realtime) realtime=1; shift ;;
    --speed) speed=$2; shift 2 ;;
    --loss-timeout) loss_timeout=$2; shift 2 ;;
    --timeout) tmo=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --no-loss-repair) repair=0; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "hosts.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -d "$build" && -f "$scenario" && -n "$out" ]] || { echo "hosts.sh: need --build DIR --scenario FILE --out DIR" >&2; exit 2; }
case "$dds" in cyclonedds|fastdds|mixed) ;; *) echo "hosts.sh: --dds must be cyclonedds, fastdds or mixed" >&2; exit 2 ;; esac
[[ "$loss" =~ ^[0-9]+$ ]] && ((loss <= 100)) || { echo "hosts.sh: --loss must be an integer percentage 0..100" >&2; exit 2; }
if [[ -n "$cut" ]]; then
  [[ "$cut" =~ ^(coordinator|vehicle-[0-9]+)@([0-9.]+):([0-9.]+)$ ]] ||
    { echo "hosts.sh: --cut must be HOST@SECONDS:DURATION (HOST coordinator or vehicle-N)" >&2; exit 2; }
  cut_host=${BASH_REMATCH[1]} cut_at=${BASH_REMATCH[2]} cut_for=${BASH_REMATCH[3]}
fi
((EUID == 0)) || { echo "hosts.sh: needs root (ip netns, nft)" >&2; exit 2; }

formsim="$build/apps/formsim/formsim"
vehicle_exe="$build/apps/formsim/formsim-vehicle"
coordinator_exe="$build/apps/formsim/formsim-coordinator"
ids=$(sed -n 's/^[[:space:]]*id[[:space:]]*=[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$scenario")  # [[vehicle]] ids
[[ -n "$ids" ]] || { echo "hosts.sh: $scenario has no vehicle ids" >&2; exit 2; }
hosts=(coordinator)
for v in $ids; do hosts+=("vehicle-$v"); done

p="fsh$$"
work=$(mktemp -d)
pids=()
cleanup() {
  for q in "${pids[@]}"; do kill -TERM "$q" 2>/dev/null || true; done
  sleep 0.5
  for q in "${pids[@]}"; do kill -KILL "$q" 2>/dev/null || true; done
  wait 2>/dev/null
  # Whatever still runs on one of this run's hosts (a child `timeout` did not take with it) ends here.
  for ((i = 0; i < ${#hosts[@]}; i++)); do
    for q in $(ip netns pids "$p-h$i" 2>/dev/null); do kill -KILL "$q" 2>/dev/null; done
    ip netns del "$p-h$i" 2>/dev/null
  done
  ip netns del "$p-hub" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

addr() { echo "10.77.0.$((10 + $1))"; }
host_index() { local i; for ((i = 0; i < ${#hosts[@]}; i++)); do [[ "${hosts[$i]}" == "$1" ]] && { echo "$i"; return; }; done; echo -1; }

# The network: a bridge in a hub namespace, one veth per host.
ip netns add "$p-hub" && ip -n "$p-hub" link add br0 type bridge && ip -n "$p-hub" link set br0 up || exit 1
for ((i = 0; i < ${#hosts[@]}; i++)); do
  ns="$p-h$i"
  ip netns add "$ns" || exit 1
  ip -n "$p-hub" link add "v$i" type veth peer name eth0 netns "$ns" || exit 1
  ip -n "$p-hub" link set "v$i" master br0 up
  ip -n "$ns" addr add "$(addr "$i")/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" link set lo up
  ip netns exec "$ns" nft -f - <<EOF || exit 1
table inet formsim_hosts {
  chain input {
    type filter hook input priority 0; policy accept;
    iifname "eth0" numgen random mod 100 < $loss drop
  }
}
EOF
done

# DDS configuration of every host: unicast discovery to every host's address, only eth0.
cfg="$work/config"
mkdir -p "$cfg"
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo '<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any">'
  echo '  <General><Interfaces><NetworkInterface name="eth0"/></Interfaces><AllowMulticast>false</AllowMulticast></General>'
  echo '  <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>7</MaxAutoParticipantIndex><Peers>'
  for ((i = 0; i < ${#hosts[@]}; i++)); do echo "    <Peer address=\"$(addr "$i")\"/>"; done
  echo '  </Peers></Discovery>'
  # Loss repair between hosts, as config/docker/cyclonedds.xml (docs/LOCKSTEP.md "Lost packets").
  ((repair)) && echo '  <Internal><HeartbeatInterval min="200 us" minsched="200 us" max="100 ms">200 us</HeartbeatInterval><NackDelay>0 ms</NackDelay></Internal>'
  echo '</Domain></CycloneDDS>'
} >"$cfg/cyclonedds.xml"
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>'
  echo '  <transport_descriptors><transport_descriptor><transport_id>formsim_udp</transport_id><type>UDPv4</type>'
  echo '    <maxInitialPeersRange>8</maxInitialPeersRange></transport_descriptor></transport_descriptors>'
  echo '  <participant profile_name="formsim_participant"><rtps><useBuiltinTransports>false</useBuiltinTransports>'
  echo '    <userTransports><transport_id>formsim_udp</transport_id></userTransports><builtin><initialPeersList>'
  for ((i = 0; i < ${#hosts[@]}; i++)); do echo "      <locator><udpv4><address>$(addr "$i")</address></udpv4></locator>"; done
  echo '    </initialPeersList></builtin></rtps></participant>'
  # Loss repair between hosts, as config/docker/fastdds.xml: the lockstep writers' heartbeat period.
  echo "  <data_writer profile_name=\"formsim_lockstep\"><times><heartbeatPeriod><sec>0</sec><nanosec>$( ((repair)) && echo 200000 || echo 20000000)</nanosec></heartbeatPeriod></times></data_writer>"
  echo '</profiles></dds>'
} >"$cfg/fastdds.xml"

mkdir -p "$out"
common=(--scenario "$scenario" --domain "$domain" --out "$out" --dds-config "$cfg" --startup-timeout 60)
vendor_of() {  # as the launcher's mixed: coordinator on Fast DDS, vehicles alternating Cyclone, Fast, ...
  case "$dds" in mixed) if (($1 == 0)); then echo fastdds; elif ((($1 - 1) % 2 == 0)); then echo cyclonedds; else echo fastdds; fi ;;
                 *) echo "$dds" ;; esac
}
for ((i = 1; i < ${#hosts[@]}; i++)); do
  ip netns exec "$p-h$i" timeout "$tmo" "$vehicle_exe" --id "${hosts[$i]#vehicle-}" "${common[@]}" --dds "$(vendor_of "$i")" \
    --coordinator-timeout "$(awk -v t="$loss_timeout" 'BEGIN { print (4 * t > 2 ? 4 * t : 2) }')" -q \
    >"$work/${hosts[$i]}.out" 2>"$out/${hosts[$i]}.err" &
  pids+=($!)
done
rt=()
((realtime)) && rt=(--realtime --speed "$speed")
ip netns exec "$p-h0" timeout "$tmo" "$coordinator_exe" "${common[@]}" --dds "$(vendor_of 0)" --loss-timeout "$loss_timeout" \
  --progress "${rt[@]}" -q >"$work/coordinator.out" 2>"$out/coordinator.err" &
co=$!
pids+=($co)

if [[ -n "$cut" ]]; then
  (
    c=$(host_index "$cut_host")
    ((c >= 0)) || { echo "hosts.sh: --cut: no host $cut_host" >&2; exit 0; }
    until grep -q '^progress' "$work/coordinator.out" 2>/dev/null; do sleep 0.05; kill -0 "$co" 2>/dev/null || exit 0; done
    sleep "$cut_at"
    # One nftables transaction on the bridge cuts both directions at once (in transit: the host's
    # sendto() still succeeds); deleting the table reconnects it.
    ip netns exec "$p-hub" nft -f - <<EOT
table bridge formsim_cut {
  chain forward {
    type filter hook forward priority 0; policy accept;
    iifname "v$c" drop
    oifname "v$c" drop
  }
}
EOT
    echo "cut $cut_host off at $(date +%s.%N)" >>"$out/hosts.log"
    sleep "$cut_for"
    ip netns exec "$p-hub" nft delete table bridge formsim_cut
    echo "reconnected $cut_host at $(date +%s.%N)" >>"$out/hosts.log"
  ) &
  pids+=($!)
fi

codes=()
for ((i = 0; i < ${#hosts[@]}; i++)); do
  if ((i == 0)); then wait "$co"; else wait "${pids[$((i - 1))]}"; fi
  codes+=("${hosts[$i]}=$?")
done
sha=$("$formsim" summarize "$scenario" --out "$out" --dds "$dds" --processes "${#hosts[@]}" 2>"$work/summarize.err" |
  sed -n 's/.*telemetry_sha256 //p')
python3 - "$out/stats/coordinator.json" "$sha" "$loss" "$dds" "${codes[@]}" <<'EOF'
import json, sys
path, sha, loss, dds, codes = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5:]
try:
    s = json.load(open(path))
except (OSError, ValueError):
    s = {}
rt = s.get("realtime", {})
print(json.dumps({"dds": dds, "loss_percent": loss, "ticks": s.get("ticks"), "ticks_per_s": s.get("ticks_per_s"),
                  "telemetry_sha256": sha, "losses": s.get("losses", []), "lateness_p99_ms": rt.get("tick_lateness_p99_ms"),
                  "exit": dict(c.split("=", 1) for c in codes)}))
EOF
