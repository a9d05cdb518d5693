#!/usr/bin/env bash
# Multi-process formation tests (tests/formation.cmake): formsim run without --inprocess (the launcher),
# formsim-coordinator / formsim-vehicle started by hand, formsim-probe inject. One case per call:
#
#   formation.sh --case CASE --build BUILD --source SRC --domain D [case arguments]
#
# Every process runs in this script's own process group (re-executed under setsid) and is killed by
# pid on exit, whatever happened; every command has its own deadline (timeout), below ctest's TIMEOUT.
# Assertions on figures are in check.py (they print what they compare). No assertion is on how fast
# anything ran.
set -uo pipefail

case_name="" build="" source="" domain=""
args=()
while (($#)); do
  case "$1" in
    --case) case_name=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --source) source=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
[[ -n "$case_name" && -d "$build" && -d "$source" && -n "$domain" ]] || { echo "formation.sh: need --case --build --source --domain" >&2; exit 2; }

# Own session, so that cleanup finds every process this test started (and only those), also those in
# the process groups `timeout` makes.
if [[ "$(ps -o sid= -p $$ | tr -d ' ')" != "$$" ]]; then
  exec setsid bash "$0" --case "$case_name" --build "$build" --source "$source" --domain "$domain" "${args[@]}"
fi

formsim="$build/apps/formsim/formsim"
vehicle="$build/apps/formsim/formsim-vehicle"
coordinator="$build/apps/formsim/formsim-coordinator"
probe="$build/apps/probe/formsim-probe"
check="python3 $source/tests/formation/check.py"
scen="$source/scenarios"
work=$(mktemp -d)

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
    for f in "$work"/*.err "$work"/*/logs/*.log; do
      [[ -s "$f" ]] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }
    done
  fi
  rm -rf "$work"
  exit "$code"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

die() { echo "FAIL: $*" >&2; exit 1; }

# formsim run in process, into $work/$1.
inprocess() { timeout 60 "$formsim" run "$scen/$2.toml" --inprocess --out "$work/$1" --no-plots >"$work/$1.out" 2>"$work/$1.err" || die "in-process run of $2 failed"; }
# formsim run over DDS (the launcher), into $work/$1; more options after the scenario.
distributed() {
  local dir=$1 name=$2
  shift 2
  timeout 120 "$formsim" run "$scen/$name.toml" --out "$work/$dir" --no-plots --domain "$domain" --startup-timeout 30 "$@" \
    >"$work/$dir.out" 2>"$work/$dir.err" || die "distributed run of $name ($*) failed: $(tail -n 3 "$work/$dir.err")"
}

case "$case_name" in
  hashes)
    # Same scenario and seed: the in-process run and the runs over Fast DDS, Cyclone DDS and a mix
    # (coordinator on Fast DDS, vehicles alternating) write bit-identical telemetry.
    inprocess inproc formation-converse
    distributed fast formation-converse --dds fastdds
    distributed cyclone formation-converse --dds cyclonedds
    distributed mixed formation-converse --dds mixed
    $check same-hash "$work/inproc" "$work/fast" "$work/cyclone" "$work/mixed" || exit 1
    $check processes "$work/mixed" || exit 1
    ;;

  strategy)
    # A strategy converges over DDS as in process (same hash), to the stated figures.
    name=${args[0]} dds=${args[1]}
    inprocess inproc "$name"
    distributed dist "$name" --dds "$dds"
    $check same-hash "$work/inproc" "$work/dist" || exit 1
    $check converged "$work/dist" "${args[@]:2}" || exit 1
    ;;

  scale)
    # A large formation (bench/formation/formation-<N>.toml) runs over DDS to completion with the
    # in-process hash: the LOS to every other vehicle in each state, every target in one sample.
    # Loss timeout 10 s (default 2): 33 processes on two cores; under ctest with other builds beside
    # it (load average 30-50) live Cyclone vehicles of the mixed run were silent for 2.2-2.8 s and
    # declared lost (false alarms change the telemetry); in a run that passed the longest was 0.08 s.
    file=$source/${args[0]} dds=${args[1]}
    timeout 120 "$formsim" run "$file" --inprocess --out "$work/inproc" --no-plots >"$work/inproc.out" 2>"$work/inproc.err" ||
      die "in-process run of ${args[0]} failed"
    timeout 240 "$formsim" run "$file" --out "$work/dist" --no-plots --domain "$domain" --startup-timeout 60 --loss-timeout 10 --dds "$dds" \
      >"$work/dist.out" 2>"$work/dist.err" || die "distributed run of ${args[0]} ($dds) failed: $(tail -n 3 "$work/dist.err")"
    $check same-hash "$work/inproc" "$work/dist" || exit 1
    $check processes "$work/dist" || exit 1
    ;;

  relative)
    inprocess inproc relative-attitude
    distributed dist relative-attitude --dds mixed
    $check same-hash "$work/inproc" "$work/dist" || exit 1
    $check relative-rms "$work/dist" || exit 1
    ;;

  order)
    # Start order does not matter: the vehicles first (reverse: the coordinator last), or shuffled,
    # each start a while after the previous one.
    inprocess inproc formation-converse
    distributed dist formation-converse --dds mixed "${args[@]}"
    $check same-hash "$work/inproc" "$work/dist" || exit 1
    # The order took effect: the launcher announces the sequence in which it starts the processes.
    line=$(grep -F "as 4 processes" "$work/dist.err") || die "the launcher did not announce its processes"
    echo "$line" >&2
    started=$(grep -o '\(vehicle-[0-9]*\|coordinator\) (' <<<"$line" | tr -d ' (' | tr '\n' ' ')
    case " ${args[*]} " in
      *" reverse "*) [[ "$started" == "vehicle-3 vehicle-2 vehicle-1 coordinator " ]] || die "--order reverse started: $started" ;;
      *) [[ "$started" != "coordinator vehicle-1 vehicle-2 vehicle-3 " ]] || die "${args[*]} started in the default order" ;;
    esac
    ;;

  vehicle-lost)
    # Kill vehicle 3 (SIGKILL: no goodbye) a third into a real-time run. The coordinator must declare
    # it lost from its heartbeat silence, stamp the decision into its telemetry, and the other two
    # must finish the manoeuvre; nobody else may be declared lost.
    out="$work/lost"
    timeout 120 "$formsim" run "$scen/formation-converse.toml" --out "$out" --no-plots --domain "$domain" --dds mixed \
      --realtime --speed 40 --loss-timeout 0.7 >"$work/lost.out" 2>"$work/lost.err" &
    launcher=$!
    for _ in $(seq 600); do grep -q "started: " "$out/logs/coordinator.log" 2>/dev/null && break; sleep 0.05; done
    grep -q "started: " "$out/logs/coordinator.log" 2>/dev/null || die "the run did not start"
    sleep 1  # ~40 s of 400 s simulated (speed 40): in the converse phase, the group still ~60° apart
    pid=$(sed -n 's/^# pid //p' "$out/logs/vehicle-3.log")
    [[ -n "$pid" ]] || die "no pid of vehicle-3"
    kill_wall=$(date +%s.%N)  # taken before the kill: the latency below is an upper bound
    kill -KILL "$pid" || die "vehicle-3 (pid $pid) was not running"
    wait "$launcher" || die "formsim run failed after the loss: $(tail -n 3 "$work/lost.err")"
    $check vehicle-lost "$out" 3 "$kill_wall" || exit 1
    ;;

  vehicle-missing)
    # Vehicle 3 never starts: the coordinator gives up after its start-up timeout with one line naming
    # it, and tells the two waiting vehicles, which stop too.
    out="$work/missing"
    s="$scen/formation-converse.toml"
    t0=$(date +%s.%N)
    timeout 60 "$coordinator" --scenario "$s" --domain "$domain" --out "$out" --startup-timeout 4 >"$work/co.out" 2>"$work/co.err" &
    co=$!
    timeout 60 "$vehicle" --id 1 --scenario "$s" --domain "$domain" --out "$out" --dds fastdds >"$work/v1.out" 2>"$work/v1.err" &
    v1=$!
    timeout 60 "$vehicle" --id 2 --scenario "$s" --domain "$domain" --out "$out" >"$work/v2.out" 2>"$work/v2.err" &
    v2=$!
    wait "$co"
    co_status=$?
    wait "$v1"
    v1_status=$?
    wait "$v2"
    v2_status=$?
    t1=$(date +%s.%N)
    cat "$work/co.err" >&2
    [[ $co_status == 1 ]] || die "the coordinator exited with $co_status, not 1"
    grep -q "error: start-up timed out after 4.000000 s on DDS domain $domain: missing vehicle-3 (never seen)" "$work/co.err" \
      || die "the coordinator's error does not name the missing vehicle-3"
    grep -q "vehicle-1\|vehicle-2" <(grep "error:" "$work/co.err") && die "the error names a vehicle that was there"
    [[ $v1_status == 1 && $v2_status == 1 ]] || die "the waiting vehicles exited with $v1_status and $v2_status, not 1"
    grep -q "aborted the run before it started" "$work/v1.err" || die "vehicle-1 was not told: $(cat "$work/v1.err")"
    echo "coordinator and both vehicles ended $(python3 -c "print(round($t1 - $t0, 1))") s after the start (start-up timeout 4 s)" >&2
    ;;

  bad-samples)
    # Forged samples of every kind into a running formation (real time, so that "in the tick
    # window" means something), plus a second real process claiming vehicle-2: all rejected, counted
    # per reason and logged, nothing crashes, and the telemetry is the in-process run's.
    inprocess inproc relative-attitude
    out="$work/dist"
    timeout 120 "$formsim" run "$scen/relative-attitude.toml" --out "$out" --no-plots --domain "$domain" --dds mixed \
      --realtime --speed 6 >"$work/dist.out" 2>"$work/dist.err" &
    launcher=$!
    timeout 60 "$probe" --dds fastdds --domain "$domain" --timeout 50 --name injector inject --victim vehicle-2 \
      --vehicles 3 --after-tick 100 --rounds 2 >"$work/inject.out" 2>"$work/inject.err" || die "the injector failed: $(cat "$work/inject.err")"
    # A second formsim-vehicle --id 2, writing to the same output folder: refused, told why, the run
    # unharmed (its telemetry file too: the hash below covers vehicle-2.csv).
    timeout 60 "$vehicle" --id 2 --scenario "$scen/relative-attitude.toml" --domain "$domain" --out "$out" \
      >"$work/dup.out" 2>"$work/dup.err"
    dup_status=$?
    wait "$launcher" || die "formsim run failed: $(tail -n 3 "$work/dist.err")"
    [[ $dup_status == 3 ]] || die "the duplicate vehicle-2 exited with $dup_status, not 3: $(cat "$work/dup.err")"
    grep -q "is already in run" "$work/dup.err" || die "the duplicate was not told why: $(cat "$work/dup.err")"
    cat "$work/dup.err" >&2
    $check same-hash "$work/inproc" "$out" || exit 1
    $check rejections "$out" "$work/inject.out" || exit 1
    ;;

  interrupt)
    # Ctrl-C (SIGINT to the launcher) during a run: every process stops, the launcher says so and
    # fails; no process is left.
    out="$work/int"
    timeout 120 "$formsim" run "$scen/formation-converse.toml" --out "$out" --no-plots --domain "$domain" --dds mixed \
      --realtime --speed 20 >"$work/int.out" 2>"$work/int.err" &
    launcher=$!
    for _ in $(seq 600); do grep -q "started: " "$out/logs/coordinator.log" 2>/dev/null && break; sleep 0.05; done
    grep -q "started: " "$out/logs/coordinator.log" 2>/dev/null || die "the run did not start"
    sleep 1
    pids=$(sed -n 's/^# pid //p' "$out"/logs/*.log)
    (($(echo $pids | wc -w) == 4)) || die "expected the pids of 4 processes in $out/logs, found: $pids"
    for p in $pids; do kill -0 "$p" 2>/dev/null || die "process $p ended before the interrupt"; done
    kill -INT "$launcher"
    wait "$launcher"
    status=$?
    [[ $status == 1 ]] || die "formsim run exited with $status after SIGINT, not 1"
    grep -q "interrupted (signal 2): every process was stopped" "$work/int.err" || die "no 'interrupted' message: $(cat "$work/int.err")"
    for p in $pids; do kill -0 "$p" 2>/dev/null && die "process $p outlived the launcher"; done
    echo "SIGINT: launcher exit 1, all of $(echo $pids | wc -w) processes gone" >&2
    ;;

  progress)
    # `formsim run … | cat` over DDS: stdout is a pipe, so a progress line (tick, simulated time,
    # ticks/s, ETA) every --progress-interval seconds WHILE the run goes (each line stamped on
    # arrival: the first comes ≥ 5 s before the last of a 20 s run), and the coordinator's decision
    # (the convergence phase change) as it happens; -q: the decision, no progress lines.
    stamp() { while IFS= read -r l; do printf '%s %s\n' "$(date +%s.%N)" "$l"; done; }
    timeout 120 "$formsim" run "$scen/formation-converse.toml" --out "$work/prog" --no-plots --domain "$domain" --dds cyclonedds \
      --realtime --speed 20 --progress-interval 2 2>&1 | stamp >"$work/prog.out"
    [[ ${PIPESTATUS[0]} == 0 ]] || die "the run failed: $(tail -n 3 "$work/prog.out")"
    cat "$work/prog.out" >&2
    n=$(grep -cE '^[0-9.]+ progress: formation-converse seed 1 tick [0-9]+/4000, t = [0-9.]+ s, [0-9]+ ticks/s, ETA [0-9]+ s$' "$work/prog.out" || true)
    ((n >= 5)) || die "expected ≥ 5 progress lines in a 20 s run at 2 s intervals, got $n"
    first=$(grep -m1 ' progress: ' "$work/prog.out" | cut -d' ' -f1)
    last=$(tail -n 1 "$work/prog.out" | cut -d' ' -f1)
    awk -v a="$first" -v b="$last" 'BEGIN {exit !(b - a >= 5)}' || die "progress lines not printed during the run ($first .. $last)"
    grep -q 'decision at tick [0-9]*: phase change' "$work/prog.out" || die "no decision line"
    timeout 120 "$formsim" run "$scen/formation-converse.toml" --out "$work/quiet" --no-plots --domain "$domain" --dds cyclonedds \
      -q 2>&1 | cat >"$work/quiet.out"
    grep -q ' progress: ' "$work/quiet.out" && die "-q printed progress lines"
    grep -q 'decision at tick [0-9]*: phase change' "$work/quiet.out" || die "-q hid the decision"
    ;;

  readme)
    # The README's command, as written, from a checkout's top folder: default vendor, domain and
    # output folder, plots included; it says where the outputs are.
    mkdir "$work/clone" && ln -s "$scen" "$work/clone/scenarios"
    (cd "$work/clone" && timeout 120 "$formsim" run scenarios/formation-converse.toml >"$work/readme.out" 2>"$work/readme.err") \
      || die "the README command failed: $(tail -n 3 "$work/readme.err")"
    cat "$work/readme.out" >&2
    grep -q "^outputs: out/formation-converse/ (summary.json, telemetry/, plots/, logs/, stats/)$" "$work/readme.out" \
      || die "it did not say where the outputs are"
    for f in summary.json telemetry/vehicle-1.csv telemetry/coordinator.csv telemetry/formation.csv logs/coordinator.log; do
      [[ -s "$work/clone/out/formation-converse/$f" ]] || die "no $f"
    done
    ls "$work/clone/out/formation-converse/plots/"*.png >/dev/null 2>&1 || die "no plots"
    $check processes "$work/clone/out/formation-converse" || exit 1
    ;;

  faults)
    # The acceptance command of the faults work (docs/LOCKSTEP.md "Faults"): the active coordinator
    # and two vehicles killed with SIGKILL; the standby takes over, the vehicles resume from their
    # journals; three recovered faults and the in-process telemetry.
    dds=${args[0]}
    inprocess inproc formation-converse
    distributed dist formation-converse --dds "$dds" --standby-coordinator --restart-on-crash \
      --kill coordinator@1000 --kill vehicle-2@2000 --kill vehicle-3@2500
    $check same-hash "$work/inproc" "$work/dist" || exit 1
    $check faults "$work/dist" 3 || exit 1
    ;;

  chaos)
    # Seeded chaos: random SIGKILLs of random processes (both coordinators among them: the first
    # `coordinator` kill hits the primary, the next one the former standby, which took over), one at
    # a time (the launcher waits for each recovery) -> the in-process telemetry.
    seed=${args[0]} dds=${args[1]}
    mapfile -t kills < <(python3 - "$seed" <<'PY'
import random, sys
r = random.Random(int(sys.argv[1]))
procs = ["coordinator", "coordinator", "standby"] + [r.choice(["vehicle-1", "vehicle-2", "vehicle-3"]) for _ in range(3)]
r.shuffle(procs)
ticks = sorted(r.sample(range(100, 3900), len(procs)))
for p, t in zip(procs, ticks):
    print(f"--kill={p}@{t}")
PY
)
    echo "chaos seed $seed: ${kills[*]}" >&2
    inprocess inproc formation-converse
    distributed dist formation-converse --dds "$dds" --standby-coordinator --restart-on-crash "${kills[@]}"
    $check same-hash "$work/inproc" "$work/dist" || exit 1
    $check faults "$work/dist" "${#kills[@]}" || exit 1
    ;;

  no-coordinator-left)
    # The standby, then the primary killed with no restarts: the vehicles stop within their
    # coordinator timeout with one line naming the coordinator, every telemetry row written is intact.
    out="$work/nocoord"
    timeout 120 "$formsim" run "$scen/formation-converse.toml" --out "$out" --no-plots --domain "$domain" --dds mixed \
      --standby-coordinator --loss-timeout 1 --kill standby@500 --kill coordinator@1500 >"$work/nocoord.out" 2>"$work/nocoord.err"
    status=$?
    [[ $status == 1 ]] || die "formsim run exited $status, not 1, with no coordinator left"
    for v in 1 2 3; do
      line=$(grep "error: lost the coordinator" "$out/logs/vehicle-$v.log") || die "vehicle-$v did not say it lost the coordinator"
      [[ $(wc -l <<<"$line") == 1 ]] || die "vehicle-$v: more than one line"
      echo "vehicle-$v: $line" >&2
    done
    $check rows-intact "$out" 1500 || exit 1
    ;;

  *) die "unknown case '$case_name'" ;;
esac
echo "PASS: $case_name ${args[*]}"
