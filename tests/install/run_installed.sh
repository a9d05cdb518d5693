#!/usr/bin/env bash
# run_installed.sh PREFIX WORK: runs PREFIX/bin/formsim from WORK (not the source or build tree) on
# the installed formation-converse scenario, once as processes over DDS and once in process; both
# must give the same telemetry hash, and the plots must exist (the plot script found in
# PREFIX/share/formsim). Exit 0 when they do.
set -euo pipefail
prefix=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
scenario="$prefix/share/formsim/scenarios/formation-converse.toml"
"$prefix/bin/formsim" run "$scenario" --out dds >dds.log 2>&1 || { cat dds.log; echo "FAIL: the installed formsim run failed"; exit 1; }
"$prefix/bin/formsim" run "$scenario" --inprocess --out inproc --no-plots >inproc.log 2>&1 || { cat inproc.log; exit 1; }
hash() { sed -n 's/.*"telemetry_sha256": *"\([0-9a-f]*\)".*/\1/p' "$1/summary.json"; }
a=$(hash dds) b=$(hash inproc)
echo "installed run: DDS $a, in process $b"
[[ -n "$a" && "$a" == "$b" ]] || { echo "FAIL: the hashes differ"; exit 1; }
ls dds/plots/*.png >/dev/null 2>&1 || { cat dds.log; echo "FAIL: no plots (plot script not found from $prefix/bin?)"; exit 1; }
echo "ok: $(ls dds/plots/*.png | wc -l) plots"
