#!/usr/bin/env bash
# Multi-process check of the messaging layer with two formsim-probe processes.
#
#   pubsub.sh --probe PATH --pub fastdds|cyclonedds --sub fastdds|cyclonedds --domain N
#             [--order subfirst|pubfirst] [--type TYPE] [--count N] [--ids a,b,...] [--bad] [--netns]
#             [--no-handshake]
#
# content (default): the publisher prints every sample it sends (doubles as hex of their bits), the
#   subscriber prints every sample it receives; the sorted lists must be identical, so ids, keys and
#   every double arrive bit for bit, each exactly once.
# --bad: the publisher first sends one NaN-quaternion, one non-unit-quaternion, one wrong-schema and
#   one unknown-id sample, then good ones; the subscriber (known ids = --ids) must reject exactly those
#   four, one per reason, log each reason, and pass the good ones on.
# --netns: run both processes in a fresh network namespace that has only `lo` (unshare -rn).
# --no-handshake: for participant_status itself, which the handshake also uses (transient-local keeps
#   every instance's latest sample for the late-matching reader instead).
#
# The second process starts 1 s after the first (--order), so both start orders are tested; the
# probes' READY handshake, not the delay, makes delivery safe. Both probes have an internal deadline
# (--timeout) and are killed on exit, whatever happens.
set -euo pipefail

all_args=("$@")
probe="" pub="" sub="" domain="" order=subfirst type=vehicle_state count=12 bad=0 netns=0 handshake=()
ids="vehicle-1,vehicle-2,vehicle-3,vehicle-with-a-full-length-id-32"
while (($#)); do
  case "$1" in
    --probe) probe=$2; shift 2 ;;
    --pub) pub=$2; shift 2 ;;
    --sub) sub=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --order) order=$2; shift 2 ;;
    --type) type=$2; shift 2 ;;
    --count) count=$2; shift 2 ;;
    --ids) ids=$2; shift 2 ;;
    --bad) bad=1; shift ;;
    --netns) netns=1; shift ;;
    --no-handshake) handshake=(--no-handshake); shift ;;
    *) echo "pubsub.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ -x "$probe" && -n "$pub" && -n "$sub" && -n "$domain" ]] || { echo "pubsub.sh: need --probe, --pub, --sub, --domain" >&2; exit 2; }

if ((netns)) && [[ -z "${FORMSIM_IN_NETNS:-}" ]]; then
  # Re-run this script inside a new user + network namespace; only lo exists there, brought up here.
  exec unshare -rn env FORMSIM_IN_NETNS=1 bash -c 'ip link set lo up && exec bash "$@"' bash "$0" "${all_args[@]}"
fi

work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

deadline=30  # seconds each probe may take; ctest's TIMEOUT is above it
name_pub="pub-$$" name_sub="sub-$$"
pub_cmd=("$probe" --dds "$pub" --domain "$domain" --timeout "$deadline" --name "$name_pub"
         publish --type "$type" --count "$count" --ids "$ids" --peer peer-vehicle --print --hex "${handshake[@]}")
sub_cmd=("$probe" --dds "$sub" --domain "$domain" --timeout "$deadline" --name "$name_sub"
         receive --type "$type" --expect "$count" --hex "${handshake[@]}")
if ((bad)); then
  pub_cmd+=(--defect nan-quaternion --defect non-unit-quaternion --defect wrong-schema --defect unknown-id)
  sub_cmd+=(--known-ids "$ids,peer-vehicle" --expect-rejections 4)
fi

start_pub() { timeout $((deadline + 5)) "${pub_cmd[@]}" >"$work/pub.out" 2>"$work/pub.err" & pids+=($!); pub_pid=$!; }
start_sub() { timeout $((deadline + 5)) "${sub_cmd[@]}" >"$work/sub.out" 2>"$work/sub.err" & pids+=($!); sub_pid=$!; }
if [[ "$order" == subfirst ]]; then start_sub; sleep 1; start_pub; else start_pub; sleep 1; start_sub; fi

fail=0
wait "$pub_pid" || { echo "publisher ($pub) exited with $?" >&2; fail=1; }
wait "$sub_pid" || { echo "subscriber ($sub) exited with $?" >&2; fail=1; }
pids=()

show() { for f in pub.err sub.err; do [[ -s "$work/$f" ]] && { echo "--- $f"; cat "$work/$f"; }; done; }

grep -v '"type":"summary"' "$work/sub.out" | sort >"$work/received" || true
summary=$(grep '"type":"summary"' "$work/sub.out" || true)
if ((bad)); then
  # Only the good samples (the last $count the publisher printed) may arrive.
  tail -n "$count" "$work/pub.out" | sort >"$work/expected"
  for reason in non_finite non_unit_vector schema_mismatch unknown_id; do
    grep -q "\"$reason\":1[,}]" <<<"$summary" || { echo "expected exactly one rejection for $reason: $summary" >&2; fail=1; }
    grep -q "rejected a sample on topic '[^']*': $reason" "$work/sub.err" \
      || { echo "no log line for rejection reason $reason" >&2; fail=1; }
  done
  for reason in invalid_field duplicate_id tick_in_past tick_too_far_ahead; do
    grep -q "\"$reason\":0[,}]" <<<"$summary" || { echo "unexpected $reason rejections: $summary" >&2; fail=1; }
  done
else
  sort "$work/pub.out" >"$work/expected"
  grep -q '"rejected":{"schema_mismatch":0,"non_finite":0,"non_unit_vector":0,"unknown_id":0,"invalid_field":0,"duplicate_id":0,"tick_in_past":0,"tick_too_far_ahead":0,"forged_source":0}' \
    <<<"$summary" || { echo "unexpected rejections: $summary" >&2; fail=1; }
fi
n_expected=$(wc -l <"$work/expected")
n_received=$(wc -l <"$work/received")
if [[ "$n_expected" -ne "$count" ]]; then
  echo "publisher printed $n_expected good samples, expected $count" >&2; fail=1
fi
if ! diff "$work/expected" "$work/received" >"$work/diff"; then
  echo "received samples differ from those sent ($n_received received, $n_expected sent):" >&2
  head -n 20 "$work/diff" >&2
  fail=1
fi

if ((fail)); then
  show >&2
  echo "FAIL: $pub -> $sub, $type, $order$( ((bad)) && echo ', bad samples' )$( ((netns)) && echo ', netns' )" >&2
  exit 1
fi
echo "ok: $pub -> $sub, $type, $order: $n_received samples identical bit for bit$( ((bad)) && echo ', 4 bad samples rejected one per reason and logged' )$( ((netns)) && echo ' (network namespace with only lo)' )"
