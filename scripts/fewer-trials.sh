#!/usr/bin/env bash
# The paper's T-Resilience against its variants (GP transferability, chosen
# transfers, learning from lost trials, early stopping), Intelligent Trial and Error and local
# search, on the damage cases B-F, several seeds each, then the report (its "trials to
# quality" figure and table answer how many trials each needs). It is one `tres campaign`:
# run it again after an interruption and finished runs are kept, stopped ones resumed.
#   usage: scripts/fewer-trials.sh [PRESET] [REPLICATES] [OUT]
#   e.g.   scripts/fewer-trials.sh quick 10 runs/fewer-trials-quick
# IT&E needs its map first (data/ite-map-hexapod.json; `tres ite-map`, docs/algorithms.md).
set -euo pipefail
preset=${1:-quick}
replicates=${2:-10}
out=${3:-runs/fewer-trials-$preset}
tres=${TRES:-build/tres}
map=${ITE_MAP:-data/ite-map-hexapod.json}
algorithms=${ALGORITHMS:-t-resilience,t-resilience-gp,t-resilience-chosen,t-resilience-lost,t-resilience-stop,ite,local-search}
cases=${CASES:-B-F}
if [[ ",$algorithms," == *",ite,"* && ! -f "$map" ]]; then
  echo "fewer-trials: $map is missing; make it first with: $tres ite-map --out $map --evaluations N" >&2
  exit 2
fi
"$tres" campaign --cases "$cases" --algorithms "$algorithms" --replicates "$replicates" \
  --preset "$preset" --out "$out" ${CAMPAIGN_OPTIONS:-}
"$tres" report "$out"
