#!/usr/bin/env bash
# Runs a three-vehicle formation with one container per process (docker/compose.yml: coordinator
# and vehicle 2 on Cyclone DDS, vehicles 1 and 3 on Fast DDS, over a bridge network), summarises
# it, and checks that its telemetry is bit-identical to the same scenario run in one process.
# Usage: docker/run-formation.sh [--secure] [SCENARIO_NAME] [BUILD_DIR]   (default formation-converse, build)
#   --secure  DDS Security (compose.secure.yml): a fresh PKI, each container mounts only its own key
#   FORMSIM_DOCKER_OUT  output folder (default out/docker/<scenario>)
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
if ! "${compose[@]}" up --no-color --abort-on-container-exit --exit-code-from coordinator >"$out/compose.log" 2>&1; then
  tail -30 "$out/compose.log" >&2
  echo "run-formation: the containers failed (full log: $out/compose.log)" >&2
  exit 1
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
