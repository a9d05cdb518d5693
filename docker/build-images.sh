#!/usr/bin/env bash
# Builds the formsim container images locally, without a registry:
#   formsim-base:bookworm  Debian 12 (debootstrap --variant=minbase) with exactly the Debian runtime
#                          packages the executables link against, found with ldd + dpkg -S.
#   formsim:latest         the base plus build/'s executables, config/ and scenarios/.
# Usage: docker/build-images.sh [BUILD_DIR]   (default: build; run scripts/setup and build first)
#        FORMSIM_BASE_ONLY=1 docker/build-images.sh [BUILD_DIR]   only the base (docker/test-deb.sh)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build}
bins=("$build/apps/formsim/formsim" "$build/apps/formsim/formsim-vehicle" "$build/apps/formsim/formsim-coordinator"
      "$build/apps/probe/formsim-probe")
for b in "${bins[@]}"; do
  [[ -x "$b" ]] || { echo "build-images: $b is missing: build the project first (cmake --build $build)" >&2; exit 2; }
done

# The runtime packages: the owners of every shared library the executables load.
packages=$(for b in "${bins[@]}"; do ldd "$b"; done | awk '/=> \//{print $3}' | sort -u |
           while read -r lib; do dpkg -S "$(realpath "$lib")" 2>/dev/null || dpkg -S "$lib" 2>/dev/null || true; done |
           cut -d: -f1 | sort -u | tr '\n' ',' | sed 's/,$//')
stamp=$(printf '%s' "$packages" | sha256sum | cut -c1-16)

if [[ "$(docker image inspect -f '{{index .Config.Labels "formsim.packages"}}' formsim-base:bookworm 2>/dev/null || true)" != "$stamp" ]]; then
  echo "build-images: formsim-base:bookworm from debootstrap with: ${packages//,/ }"
  rootfs=$(mktemp -d)
  trap 'rm -rf "$rootfs"' EXIT
  debootstrap --variant=minbase --include="$packages" bookworm "$rootfs" >"$rootfs.log" 2>&1 ||
    { tail -20 "$rootfs.log" >&2; echo "build-images: debootstrap failed (log above)" >&2; exit 1; }
  rm -f "$rootfs.log"
  rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*
  tar -C "$rootfs" -c . | docker import --change "LABEL formsim.packages=$stamp" - formsim-base:bookworm >/dev/null
  rm -rf "$rootfs"
  trap - EXIT
else
  echo "build-images: formsim-base:bookworm is up to date"
fi

if [[ "${FORMSIM_BASE_ONLY:-0}" == 1 ]]; then exit 0; fi

context=$(mktemp -d)
trap 'rm -rf "$context"' EXIT
mkdir -p "$context/bin" "$context/share"
cp "${bins[@]}" "$context/bin/"
cp -r config scenarios "$context/share/"
docker build -q -t formsim:latest -f docker/Dockerfile "$context" >"$context.log" 2>&1 ||
  { cat "$context.log" >&2; rm -f "$context.log"; echo "build-images: docker build failed" >&2; exit 1; }
rm -f "$context.log"
echo "build-images: formsim:latest ($(docker image inspect -f '{{.Size}}' formsim:latest | awk '{printf "%.0f MB", $1/1e6}'))"
