#!/usr/bin/env bash
# Runs a three-vehicle formation with one container per process (docker/compose.yml: coordinator
# and vehicle 2 on Cyclone DDS, vehicles 1 and 3 on Fast DDS, over a bridge network), summarises
# it, and checks that its telemetry is bit-identical to the same scenario run in one process.
# Usage: docker/run-formation.sh [--secure] [SCENARIO_NAME] [BUILD_DIR]   (default formation-converse, build)
#   --secure  DDS Security (compose.secure.yml): a fresh PKI, each container mounts only its own key
#   FORMSIM_DOCKER_OUT  output folder (default out/docker/<scenario>)
#   FORMSIM_DOCKER_KILL a vehicle service (e.g. vehicle-2) to kill mid-run (SIGKILL): Docker restarts
#                       it (restart: on-failure), it resumes from its journal; the hash must not change
# Exit status: 0 identical, 1 the run failed or the hashes differ, 2 bad input.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
secure=0
if [[ "${1:-}" == --secure ]]; then secure=1; shift; fi
scenario=${1:-formation-converse}
build=${2:-build}
[[ -f "scenarios/$scenario.toml" ]] || { echo "run-formation: no scenarios/$scenario.toml" >&2; exit 2; }
# Compose v2 is `docker compose` (a Docker CLI plugin), v1 is Debian 12's `docker-compose`: either works.
if docker compose version >/dev/null 2>&1; then
  compose_cmd=(docker compose)
elif command -v docker-compose >/dev/null; then
  compose_cmd=(docker-compose)
else
  echo "run-formation: neither 'docker compose' nor 'docker-compose' is installed (scripts/setup)" >&2; exit 2
fi

docker/build-images.sh "$build"

out=$(realpath -m "${FORMSIM_DOCKER_OUT:-out/docker/$scenario}")
rm -rf "$out" "$out-inprocess"
mkdir -p "$out"
project="formsim-$$"
compose=("${compose_cmd[@]}" -p "$project" -f docker/compose.yml)
export FORMSIM_OUT="$out" FORMSIM_SCENARIO="$scenario"
if ((secure)); then
  # One folder per container: the public CA certificate and governance, and that identity only.
  "$build/apps/formsim/formsim" pki init "$out/pki" --scenario "scenarios/$scenario.toml" >/dev/null
  for id in coordinator vehicle-1 vehicle-2 vehicle-3; do
    mkdir -p "$out/pki-hosts/$id"
    cp "$out/pki/ca.cert.pem" "$out/pki/governance.p7s" "$out/pki-hosts/$id/"
    cp -rp "$out/pki/$id" "$out/pki-hosts/$id/"
  done
  export FORMSIM_PKI_HOSTS="$out/pki-hosts"
  compose+=(-f docker/compose.secure.yml)
fi
cleanup() { "${compose[@]}" down --remove-orphans >/dev/null 2>&1 || true; }
trap cleanup EXIT

start=$(date +%s.%N)
kill_service=${FORMSIM_DOCKER_KILL:-}
if [[ -z "$kill_service" ]]; then
  if ! "${compose[@]}" up --no-color --abort-on-container-exit --exit-code-from coordinator >"$out/compose.log" 2>&1; then
    tail -30 "$out/compose.log" >&2
    echo "run-formation: the containers failed (full log: $out/compose.log)" >&2
    exit 1
  fi
else
  # Detached (--abort-on-container-exit would stop everything at the kill): kill the vehicle once
  # its journal holds ~1000 ticks, then wait for the coordinator's exit status.
  [[ "$kill_service" =~ ^vehicle-[0-9]+$ ]] || { echo "run-formation: FORMSIM_DOCKER_KILL=$kill_service: expected vehicle-N" >&2; exit 2; }
  "${compose[@]}" up --no-color -d >"$out/compose.log" 2>&1 || { cat "$out/compose.log" >&2; exit 1; }
  journal="$out/journal/$kill_service.bin"
  # The docker CLI, not compose's (which takes ~1 s): the run lasts a few seconds.
  victim=$(docker ps -q --filter "label=com.docker.compose.project=$project" --filter "label=com.docker.compose.service=$kill_service")
  [[ -n "$victim" ]] || { echo "run-formation: no running container of $kill_service" >&2; exit 1; }
  for _ in $(seq 1200); do
    size=$(stat -c %s "$journal" 2>/dev/null || echo 0)
    ((size > 200000)) && break  # ~500 ticks of ~300 bytes
    sleep 0.01
  done
  ((size > 200000)) || { echo "run-formation: $kill_service never got ~500 ticks into the run" >&2; exit 1; }
  # Docker does not apply a restart policy to a container stopped by `docker kill` (a manual stop);
  # it does to one whose process died. So: SIGKILL the container's process as a crash would (needs
  # root on the host), else `docker kill` and start it again by hand.
  pid=$(docker inspect -f '{{.State.Pid}}' "$victim")
  ((pid > 1)) || { echo "run-formation: $kill_service is not running any more (the run was faster than this script)" >&2; exit 1; }
  if [[ $(id -u) == 0 ]]; then
    kill -KILL "$pid"
    echo "run-formation: SIGKILL to the process of $kill_service after $size journal bytes (Docker restarts it: on-failure)" >&2
  else
    docker kill -s KILL "$victim" >/dev/null
    docker start "$victim" >/dev/null
    echo "run-formation: docker kill of $kill_service after $size journal bytes, then docker start" >&2
  fi
  coordinator_id=$("${compose[@]}" ps -q coordinator)
  status=$(timeout 600 docker wait "$coordinator_id")
  "${compose[@]}" logs --no-color >>"$out/compose.log" 2>&1
  if [[ "$status" != 0 ]]; then
    tail -30 "$out/compose.log" >&2
    echo "run-formation: the coordinator exited $status (full log: $out/compose.log)" >&2
    exit 1
  fi
  grep -q "resumed at tick" "$out/compose.log" || { echo "run-formation: $kill_service did not resume from its journal" >&2; exit 1; }
  grep -h "resumed at tick" "$out/compose.log" >&2
  # Loss decisions only: the coordinator prints every decision (phase changes too) as it takes it.
  grep -Eq "decision at tick [0-9]+: .* lost, " "$out/compose.log" && { echo "run-formation: a vehicle was declared lost" >&2; exit 1; }
  for _ in $(seq 100); do  # the vehicles leave after the coordinator (at most a few seconds)
    [[ -z "$(docker ps -q --filter "label=com.docker.compose.project=$project")" ]] && break
    sleep 0.1
  done
fi
wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }')
# The containers run as root: hand the files back to the caller before summarising on the host.
docker run --rm -v "$out:/out" formsim:latest chown -R "$(id -u):$(id -g)" /out

"$build/apps/formsim/formsim" summarize "scenarios/$scenario.toml" --out "$out" --dds mixed --processes 4 --wall-s "$wall"
"$build/apps/formsim/formsim" run "scenarios/$scenario.toml" --inprocess --out "$out-inprocess" --no-plots >/dev/null
hash() { sed -n 's/.*"telemetry_sha256": *"\([0-9a-f]*\)".*/\1/p' "$1/summary.json"; }
containers=$(hash "$out")
inprocess=$(hash "$out-inprocess")
if ((secure)); then
  echo "secure containers: each mounted only its own identity ($out/pki-hosts/<identity>/)"
fi
echo "containers (mixed vendors): $containers"
echo "in one process:             $inprocess"
if [[ -z "$containers" || "$containers" != "$inprocess" ]]; then
  echo "run-formation: telemetry differs between the containers and the in-process run" >&2
  exit 1
fi
echo "run-formation: identical telemetry; outputs in $out/"
