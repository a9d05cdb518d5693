#!/usr/bin/env bash
# check_no_dds.sh LIST: LIST has one "target path" line per model-library unit test executable
# (written by tests/layers.cmake). Fails if any of them is missing or loads libfastrtps, libfastcdr or
# libddsc. An empty list fails: it would mean the model tests were not found, not that they are clean.
set -euo pipefail
list=$1
[[ -f "$list" ]] || { echo "layer check: $list not found (re-run cmake)" >&2; exit 1; }
fail=0 n=0
while read -r target path; do
  [[ -n "${target:-}" ]] || continue
  n=$((n + 1))
  if [[ ! -x "$path" ]]; then
    echo "FAIL $target: $path is not built" >&2; fail=1; continue
  fi
  if dds=$(ldd "$path" | grep -E 'lib(fastrtps|fastcdr|ddsc)\.so'); then
    echo "FAIL $target loads DDS libraries (model code must not depend on DDS, docs/ARCHITECTURE.md):" >&2
    echo "$dds" >&2
    fail=1
  else
    echo "ok   $target"
  fi
done <"$list"
echo "layer check: $n model unit test executables checked"
if ((n == 0)); then echo "FAIL no model unit test executables listed in $list" >&2; exit 1; fi
exit $fail
