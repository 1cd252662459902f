#!/usr/bin/env bash
# Re-measures every committed result with the current physics, part by part, replacing the
# old one in docs/results (the results there are the current code's). A part's old
# directory is removed when the part starts ("PART started" in docs/results/REMEASURED); a
# stopped part resumes from its run directories' journals when the script is run again, and a
# finished part ("PART done") is skipped. So the script can be run, stopped and run again,
# across sessions, until it prints "every part is re-measured".
#   usage: scripts/remeasure.sh [PART...]     (default: every part, in the order below)
#   parts: quality-quick quality-paper campaign-quick-B predefined-G campaign-paper
#          campaign-paper-seed2 self-modeling-paper appendix-e paper-report appendix-e-1e5
# About 10 hours on 2 idle cores (appendix-e-1e5 alone 2); quality-quick about 15 minutes.
set -euo pipefail
tres=${TRES:-build/tres}
results=docs/results
done_list=$results/REMEASURED
all_parts="quality-quick quality-paper campaign-quick-B predefined-G campaign-paper
  campaign-paper-seed2 self-modeling-paper appendix-e paper-report appendix-e-1e5"
[ -x "$tres" ] || { echo "remeasure: no $tres: build first (cmake --build build)" >&2; exit 2; }
touch "$done_list"

has() { grep -qx "$1" "$done_list"; }

# Removes a part's old results (its README.md, written by people, stays), the first time the
# part starts.
start() {
  local name=$1 dir=$2
  has "$name started" && return
  [ -d "$dir" ] && find "$dir" -mindepth 1 -maxdepth 1 ! -name README.md -exec rm -rf {} +
  echo "$name started" >>"$done_list"
}

# A campaign (continued when its directory already holds it), then its report.
# tres campaign starts only in an empty directory, so a part's README.md waits beside it until
# the campaign has stopped (finished or interrupted).
campaign() {
  local dir=$1
  shift
  if [ ! -f "$dir/campaign.json" ] && [ -f "$dir/README.md" ]; then
    local notes="$dir.README.md.kept"
    mv "$dir/README.md" "$notes"
    trap "mv '$notes' '$dir/README.md'" EXIT  # expanded now: the locals are gone at exit
  fi
  "$tres" campaign "$@" --out "$dir"
  "$tres" report "$dir" --out "$dir/report.md" >/dev/null
}

part() {
  case $1 in
  quality-quick | quality-paper)
    local preset=${1#quality-}
    start "$1" "$results/$1"
    mkdir -p "$results/$1"
    scripts/quality.sh "$preset" "1 2 3 4 5" "$results/$1" >&2  # progress, then the table
    "$tres" summarize "$results/$1"/*/ >"$results/$1/summary.txt"
    ;;
  campaign-quick-B)
    start "$1" "$results/$1"
    campaign "$results/$1" --cases B --preset quick --replicates 3
    ;;
  predefined-G)
    # The program builds the file in (the default of --algorithm predefined): rebuild after.
    "$tres" predefined learn --preset quick --population 20 --generations 100 \
      --transfer-every 4 --seed 1 --count 10 --out data/predefined-G.json
    cmake --build "$(dirname "$tres")"
    ;;
  campaign-paper)
    start "$1" "$results/$1"
    campaign "$results/$1" --cases A-G --replicates 1 --preset paper \
      --algorithms t-resilience,local-search,policy-gradient,reference,predefined
    ;;
  campaign-paper-seed2)
    start "$1" "$results/$1"
    campaign "$results/$1" --cases A-G --replicates 4 --seed 2 --preset paper \
      --algorithms local-search,policy-gradient,reference,predefined
    ;;
  self-modeling-paper)
    start "$1" "$results/$1"
    for budget in tests time; do
      local dir=$results/$1/B-1
      [ "$budget" = time ] && dir+=-time
      [ -f "$dir/result.json" ] && continue
      if [ -f "$dir/config.json" ]; then
        "$tres" adapt --resume "$dir"
      else
        "$tres" adapt --algorithm self-modeling --budget "$budget" --damage B --seed 1 --out "$dir"
      fi
    done
    ;;
  appendix-e)
    start "$1" "$results/$1"
    "$tres" experiment appendix-e --runs 40 --evaluations 60 --out "$results/$1/first-60"
    "$tres" experiment appendix-e --runs 4 --evaluations 20000 --out "$results/$1/2e4"
    ;;
  appendix-e-1e5)
    "$tres" experiment appendix-e --runs 2 --evaluations 100000 --out "$results/appendix-e/1e5"
    ;;
  paper-report)
    "$tres" report "$results/campaign-paper" "$results/campaign-paper-seed2" \
      "$results/quality-paper" "$results/self-modeling-paper" --out "$results/paper/report.md"
    ;;
  *)
    echo "remeasure: '$1' is not a part: use one of" $all_parts >&2
    exit 2
    ;;
  esac
}

for name in ${@:-$all_parts}; do
  if has "$name done"; then
    echo "remeasure: $name: done already"
    continue
  fi
  echo "remeasure: $name: started $(date -u +%FT%TZ)"
  part "$name"
  echo "$name done" >>"$done_list"
  echo "remeasure: $name: finished $(date -u +%FT%TZ)"
done
if [ -z "${*}" ]; then echo "remeasure: every part is re-measured"; fi
