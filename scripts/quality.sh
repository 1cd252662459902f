#!/usr/bin/env bash
# T-Resilience against the reference gait on the paper's damage cases B-F (or those CASES
# names), several seeds, then a summary table (ground truth, medians). Interrupted runs are
# resumed, finished ones kept, so the script can be run again until it completes.
#   usage: scripts/quality.sh [PRESET] [SEEDS] [OUT] [TRES ADAPT OPTIONS...]
#   e.g.   scripts/quality.sh paper "1 2 3 4 5" runs/quality-paper
#          scripts/quality.sh quick "1 2 3 4 5" runs/quality-quick-overlap --overlap on
#          CASES="D" scripts/quality.sh paper "1 2 3 4 5" runs/d --algorithm t-resilience-update
set -euo pipefail
preset=${1:-paper}
seeds=${2:-"1 2 3 4 5"}
out=${3:-runs/quality-$preset}
shift $(($# < 3 ? $# : 3))
tres=${TRES:-build/tres}
cases=${CASES:-"B C D E F"}
mkdir -p "$out"
for seed in $seeds; do
  for case in $cases; do
    dir="$out/$case-$seed"
    [ -f "$dir/result.json" ] && continue
    if [ -f "$dir/config.json" ]; then
      "$tres" adapt --resume "$dir"
    else
      "$tres" adapt --damage "$case" --seed "$seed" --preset "$preset" --out "$dir" "$@"
    fi
  done
done
# The runs only: OUT may also hold a report's figures/ and tables/.
runs=()
for dir in "$out"/*/; do [ -f "$dir/result.json" ] && runs+=("$dir"); done
"$tres" summarize "${runs[@]}"
