#!/usr/bin/env bash
# The quadruped (robots/quadruped): T-Resilience (quick and paper presets) against the
# reference gait and local search on three of its damage cases, several seeds, ground truth
# (not lost-leg by default: with a leg lost, the robot's tracker loses almost every trial, 0 of
# 25 random controllers measured, docs/bring-your-own-robot.md, and T-Resilience learns from
# none);
# then a summary table. Interrupted runs are resumed, finished ones kept, so the script can be
# run again until it completes.
#   usage: scripts/quality-quadruped.sh [SEEDS] [OUT] [CASES]
#   e.g.   scripts/quality-quadruped.sh "1 2 3 4 5" runs/quality-quadruped
#   smoke test (seconds): TR_EXTRA="--population 8 --generations 8 --transfer-every 8" \
#          LS_EXTRA="--trials 2" scripts/quality-quadruped.sh 1 /tmp/q short-shin
set -euo pipefail
seeds=${1:-"1 2 3 4 5"}
out=${2:-runs/quality-quadruped}
cases=${3:-"short-shin unpowered-knee blocked-hip"}
tres=${TRES:-build/tres}
tr_extra=${TR_EXTRA:-}  # options added to every T-Resilience run (smoke tests only)
ls_extra=${LS_EXTRA:-}  # options added to every local-search run (smoke tests only)
mkdir -p "$out"
run() {  # DIR, then the options of a new run
  local dir=$1
  shift
  [ -f "$dir/result.json" ] && return
  if [ -f "$dir/config.json" ]; then
    "$tres" adapt --resume "$dir"
  else
    "$tres" adapt --platform quadruped --out "$dir" "$@"
  fi
}
for seed in $seeds; do
  for case in $cases; do
    # shellcheck disable=SC2086  # the extras are lists of options
    run "$out/$case-quick-$seed" --damage "$case" --seed "$seed" --preset quick $tr_extra
    # shellcheck disable=SC2086
    run "$out/$case-paper-$seed" --damage "$case" --seed "$seed" --preset paper $tr_extra
    # shellcheck disable=SC2086
    run "$out/$case-local-search-$seed" --damage "$case" --seed "$seed" --algorithm local-search $ls_extra
  done
done
# The reference gait is deterministic on the robot: one run per case is enough.
for case in $cases; do
  run "$out/$case-reference" --damage "$case" --seed 1 --algorithm reference
done
"$tres" summarize "$out"/*/
