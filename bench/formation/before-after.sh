#!/usr/bin/env bash
# Loss-free ticks/s of two builds in one invocation (issue 9: loss repair must not cost more than
# 10 % without loss): formation-converse over `formsim run` (loopback, each build's shipped config)
# for each vendor setting, the two builds alternating run by run so that both see the same machine
# load; prints the median ticks/s of each and the ratio after/before.
#
#   bench/formation/before-after.sh --before BUILD_DIR --after BUILD_DIR [--repeat 5] [--dds "cyclonedds fastdds mixed"]
#
# Uses DDS domains 150-179 (as bench-formation.sh; not both at once).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
before="" after="" repeat=5 vendors="cyclonedds fastdds mixed" scenario=scenarios/formation-converse.toml
while (($#)); do
  case "$1" in
    --before) before=$2; shift 2 ;;
    --after) after=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --dds) vendors=$2; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "before-after: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -x "$before/apps/formsim/formsim" && -x "$after/apps/formsim/formsim" ]] || { echo "before-after: need --before and --after build folders" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
domain=150
echo "load average $(cut -d' ' -f1-3 /proc/loadavg)"
for dds in $vendors; do
  for ((i = 0; i < repeat; i++)); do
    for which in before after; do
      build=${!which}
      dir="$work/$dds-$which-$i"
      "$build/apps/formsim/formsim" run "$scenario" --dds "$dds" --domain "$domain" --out "$dir" --no-plots -q >/dev/null 2>"$dir.err" ||
        { echo "before-after: $which over $dds failed: $(tail -n 2 "$dir.err")" >&2; exit 1; }
      domain=$((domain >= 179 ? 150 : domain + 1))
      python3 -c 'import json,sys; print(sys.argv[2], sys.argv[3], json.load(open(sys.argv[1]))["ticks_per_s"])' \
        "$dir/stats/coordinator.json" "$dds" "$which" >>"$work/rows"
    done
  done
done
python3 - "$work/rows" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
for dds in dict.fromkeys(r[0] for r in rows):
    b = [float(r[2]) for r in rows if r[0] == dds and r[1] == "before"]
    a = [float(r[2]) for r in rows if r[0] == dds and r[1] == "after"]
    mb, ma = statistics.median(b), statistics.median(a)
    print(f"{dds:<11} before {mb:8.0f} ticks/s  after {ma:8.0f} ticks/s  after/before {ma / mb:.3f}  "
          f"(runs before {' '.join('%.0f' % x for x in b)}; after {' '.join('%.0f' % x for x in a)})")
PY
