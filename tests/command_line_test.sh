#!/usr/bin/env bash
# Commands as a user types them, where the command line itself does the work: an algorithm's
# text option given to tres campaign reaches its runs; tres model writes a described robot's
# compiled model and refuses standard output for it; tres summarize labels runs by preset; tres
# report reads runs of a shipped description made in another checkout; tres help-markdown prints
# a command's options as a Markdown table.
#   usage: command_line_test.sh TRES_BINARY
set -euo pipefail
tres=$1
work=$(mktemp -d /tmp/tres-command-line.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; exit 1; }

"$tres" campaign --platform quadruped --cases short-shin --algorithms t-resilience \
  --replicates 1 --preset quick --population 8 --generations 8 --transfer-every 4 \
  --overlap on --threads 1 --out "$work/campaign" > "$work/campaign.log"
grep -q '"overlap": true' "$work"/campaign/runs/*/config.json ||
  fail "campaign --overlap on did not reach the run's config.json"

"$tres" model --platform quadruped --damage short-shin --out "$work/q.mjb" 2> "$work/model.log"
[ -s "$work/q.mjb" ] || fail "tres model wrote no .mjb"
if "$tres" model --platform quadruped > /dev/null 2> "$work/refusal.log"; then
  fail "tres model wrote a compiled model to standard output"
fi
grep -q "give --out FILE.mjb" "$work/refusal.log" || fail "no actionable refusal: $(cat "$work/refusal.log")"
# Output to files, not pipes: grep -q would close a pipe early, and pipefail see SIGPIPE.
"$tres" model --damage C > "$work/hexapod.xml"
grep -q '<mujoco model="hexapod">' "$work/hexapod.xml" || fail "no hexapod MJCF on stdout"

"$tres" summarize "$work"/campaign/runs/*/ > "$work/summary.txt"
grep -q "t-resilience quick" "$work/summary.txt" ||
  fail "tres summarize does not label the run with its preset"
grep -q "^short-shin " "$work/summary.txt" ||
  fail "tres summarize does not group a described robot's run by its case name"
# A damage longer than the column: every row keeps the header's columns.
"$tres" adapt --platform quadruped --damage "shorten:fr_foot:0.5+unpower:fl_knee+block:rr_hip_pitch" \
  --population 8 --generations 8 --transfer-every 4 --out "$work/long" > /dev/null
"$tres" summarize "$work"/campaign/runs/*/ "$work/long" > "$work/summary-long.txt"
# The runs' table (up to the blank line): each seed ends where the header's "seed" ends.
awk 'NR == 1 { end = index($0, "seed") + 3; next } /^$/ { exit }
     substr($0, end, 1) !~ /[0-9]/ || substr($0, end + 1, 1) != " " { print "misaligned: " $0; bad = 1 }
     END { exit bad }' "$work/summary-long.txt" ||
  fail "tres summarize's columns go out of line for a long damage"
# Results read in another checkout: the description's recorded path is not there.
sed -i 's|"path": "[^"]*quadruped.json"|"path": "/elsewhere/robots/quadruped/quadruped.json"|' \
  "$work"/campaign/runs/*/config.json
grep -q '/elsewhere/' "$work"/campaign/runs/*/config.json || fail "the test did not move the path"
"$tres" report "$work/campaign" --out "$work/moved/report.md" > "$work/report.log" 2>&1 ||
  fail "tres report refused runs whose description moved: $(tail -3 "$work/report.log")"
grep -q "short-shin" "$work/moved/report.md" || fail "the report lacks the case"
# A command's options as Markdown, a subcommand's too; a command that is not there is refused.
"$tres" help-markdown validate timestep > "$work/options.md"
grep -q '^| `--controllers` | `INT' "$work/options.md" || fail "no row for --controllers: $(head -3 "$work/options.md")"
if "$tres" help-markdown validate nothing > /dev/null 2> "$work/help-refusal.log"; then
  fail "tres help-markdown printed a command that does not exist"
fi
grep -q "'nothing' is no command of tres validate" "$work/help-refusal.log" ||
  fail "no actionable refusal: $(cat "$work/help-refusal.log")"
echo "command line: campaign text option, model, summarize, report, help-markdown as expected"
