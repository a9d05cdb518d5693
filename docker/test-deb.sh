#!/usr/bin/env bash
# Installs the .deb (cpack -G DEB) into a clean Debian 12 container — formsim-base:bookworm, built
# here by debootstrap with only the runtime libraries (docker/build-images.sh), no network — and runs
# the installed formation there from another folder: as processes over DDS and in one process; both
# must give the same telemetry hash.
# Usage: docker/test-deb.sh BUILD_DIR   (after `cmake --build BUILD_DIR && (cd BUILD_DIR && cpack -G DEB)`)
# Takes /tmp/formsim-docker.lock for the whole run (image names are shared with docker/run-formation.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build}
deb=$(ls -t "$build"/formsim_*.deb 2>/dev/null | head -1)
[[ -n "$deb" ]] || { echo "test-deb: no $build/formsim_*.deb: run cpack -G DEB in $build first" >&2; exit 2; }
exec 9>/tmp/formsim-docker.lock
flock 9
FORMSIM_BASE_ONLY=1 docker/build-images.sh "$build"
name="formsim-deb-test-$$"
trap 'docker rm -f "$name" >/dev/null 2>&1 || true' EXIT
docker run --rm --name "$name" --network none -v "$(realpath "$deb")":/formsim.deb:ro formsim-base:bookworm bash -c '
  set -e
  dpkg -i /formsim.deb >/tmp/dpkg.log 2>&1 || { cat /tmp/dpkg.log; exit 1; }
  cd "$(mktemp -d)"
  s=/usr/share/formsim/scenarios/formation-converse.toml
  formsim run "$s" --out dds --no-plots >dds.log 2>&1 || { cat dds.log; exit 1; }
  formsim run "$s" --inprocess --out one --no-plots >one.log 2>&1 || { cat one.log; exit 1; }
  a=$(sed -n "s/.*\"telemetry_sha256\": *\"\([0-9a-f]*\)\".*/\1/p" dds/summary.json)
  b=$(sed -n "s/.*\"telemetry_sha256\": *\"\([0-9a-f]*\)\".*/\1/p" one/summary.json)
  echo "in the container: $(formsim --version); DDS $a, in process $b"
  [ -n "$a" ] && [ "$a" = "$b" ]'
echo "test-deb: $(basename "$deb") installs and runs on a clean Debian 12 container"
