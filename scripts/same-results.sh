#!/usr/bin/env bash
# Checks that a change of the code changed no result: every algorithm of `tres adapt` with a
# fixed seed on three damages, and `tres report` over the committed docs/results, compared with
# what was recorded before the change (tests/data/same-results/). Timing fields aside, every
# result.json must be byte-identical and every report table the same.
#   usage: scripts/same-results.sh check [WORK]    compare with the recording (exit 1 on a difference)
#          scripts/same-results.sh record [WORK]   replace the recording (after a deliberate change)
# WORK (default /tmp/tres-same-results) holds the runs; finished runs are kept, so a stopped
# check can be started again. About 10 minutes on 2 cores.
set -euo pipefail
mode=${1:?usage: scripts/same-results.sh check|record [WORK]}
work=${2:-/tmp/tres-same-results}
tres=${TRES:-build/tres}
recorded=tests/data/same-results
[ "$mode" = check ] || [ "$mode" = record ] || { echo "same-results: check or record, not '$mode'" >&2; exit 2; }
[ -x "$tres" ] || { echo "same-results: no $tres: build first (cmake --build build)" >&2; exit 2; }

# Every algorithm the program offers (its --help names them), on the hexapod's three damages;
# on a described robot, every algorithm but those a description cannot give: self-modeling
# (one-leg actions), predefined (the built-in controllers are the hexapod's) and ite (checked on
# the hexapod's map).
algorithms=$("$tres" adapt --help | sed -n 's/^ *--algorithm TEXT *\([^[]*\)\[.*/\1/p' | tr -d '|')
[ -n "$algorithms" ] || { echo "same-results: no algorithm list in tres adapt --help" >&2; exit 2; }
described_only_not="self-modeling predefined ite"
# The algorithms that have a quick preset (the --preset line of --help names them).
quick=$("$tres" adapt --help | sed -n 's/^ *--preset TEXT *\([^:]*\):.*/\1/p' | tr -d ',')
out=$work/current
mkdir -p "$work/runs" "$out/results" "$out/tables"

# run PLATFORM DAMAGE ALGORITHM: one run with seed 7, kept when finished.
run() {
  local platform=$1 damage=$2 algorithm=$3 name dir preset=()
  name=$(printf '%s-%s' "$damage" "$algorithm" | tr ':+.' '__-')
  [ "$platform" = hexapod ] || name="$platform-$name"
  dir=$work/runs/$name
  [ -f "$dir/result.json" ] && return 0
  rm -rf "$dir"
  case " $quick " in *" $algorithm "*) preset=(--preset quick) ;; esac
  echo "same-results: $algorithm on $platform, $damage" >&2
  "$tres" adapt --platform "$platform" --algorithm "$algorithm" --damage "$damage" --seed 7 \
    "${preset[@]}" --out "$dir" >"$dir.log" 2>&1 || { cat "$dir.log" >&2; exit 1; }
}

for damage in C F lose:2+unpower:4.j1; do
  for algorithm in $algorithms; do run hexapod "$damage" "$algorithm"; done
done
for algorithm in $algorithms; do
  case " $described_only_not " in *" $algorithm "*) continue ;; esac
  run quadruped short-shin "$algorithm"
done

# result.json without the fields that depend on timing (harness::kTimingFields), and without
# self-modeling's model_simulations: two threads that miss the prediction cache for the same
# model at once both simulate it, so that count varies from run to run of the same binary
# (measured: 19114, 19114 and 19095 for one run's three repetitions); its results do not.
for dir in "$work"/runs/*/; do
  python3 - "$dir/result.json" >"$out/results/$(basename "$dir").json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
for field in ("compute_time_s", "wall_time_s", "finished", "model_simulations"):
    r.pop(field, None)
print(json.dumps(r, indent=1, sort_keys=True))
PY
done

# The report's tables over the committed results (figures are left to matplotlib).
for report in quality-paper quality-quick campaign-quick-B; do
  "$tres" report "docs/results/$report" --out "$work/report-$report/report.md" >/dev/null
  mkdir -p "$out/tables/$report"
  cp "$work/report-$report/tables/"*.csv "$out/tables/$report/"
done
"$tres" report docs/results/campaign-paper docs/results/campaign-paper-seed2 \
  docs/results/quality-paper docs/results/self-modeling-paper \
  --out "$work/report-paper/report.md" >/dev/null
mkdir -p "$out/tables/paper"
cp "$work/report-paper/tables/"*.csv "$out/tables/paper/"

if [ "$mode" = record ]; then
  rm -rf "$recorded"
  mkdir -p "$(dirname "$recorded")"
  cp -r "$out" "$recorded"
  echo "same-results: recorded $(find "$recorded" -type f | wc -l) files in $recorded"
elif diff -r "$recorded" "$out" >"$work/diff.txt"; then
  echo "same-results: the same results ($(find "$out" -type f | wc -l) files)"
else
  echo "same-results: results differ (see $work/diff.txt):" >&2
  head -40 "$work/diff.txt" >&2
  exit 1
fi
