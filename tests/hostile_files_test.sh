#!/usr/bin/env bash
# Hostile files and sizes, as a hostile user gives them on the command line: every case must
# end within seconds with exit status 2 and a message that names the problem (no signal, no
# hang, no standard-library or JSON-library text), and leave a run directory byte for byte.
# Then the journal's checksums: an edited journal or config.json is refused, a reindented or
# CRLF config.json still resumes.
#   usage: hostile_files_test.sh TRES_BINARY
set -euo pipefail
tres=$(realpath "$1")
cd "$(dirname "$0")/.."  # robots/ of the checkout
work=$(mktemp -d /tmp/tres-hostile-files.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; exit 1; }
cases=0

# refused EXPECTED-TEXT ARGS...: tres ARGS exits 2 within 30 s, saying EXPECTED-TEXT, and no
# library's words.
refused() {
  local expected=$1
  shift
  local status=0
  timeout -s KILL 30 "$tres" "$@" > "$work/out.log" 2> "$work/err.log" < /dev/null || status=$?
  local said
  said=$(cat "$work/out.log" "$work/err.log")
  [ "$status" -eq 137 ] && fail "tres $* did not end within 30 s"
  [ "$status" -eq 2 ] || fail "tres $* exited $status, not 2: $said"
  grep -qF -- "$expected" <<< "$said" || fail "tres $* did not say '$expected': $said"
  if grep -qE 'basic_filebuf|filesystem error|std::|bad_alloc|json\.exception|what\(\)' <<< "$said"; then
    fail "tres $* let a library's message through: $said"
  fi
  cases=$((cases + 1))
}

# A snapshot of a directory's files and bytes.
snapshot() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }

mkfifo "$work/fifo.json"
ln -s /dev/zero "$work/zero.json"
ln -s "$work/loop-b.json" "$work/loop-a.json"
ln -s "$work/loop-a.json" "$work/loop-b.json"
mkdir "$work/dir.json"

# --- every input file: a device, a FIFO, a directory, a loop of links -------------------------
for file in zero.json fifo.json dir.json loop-a.json; do
  path="$work/$file"
  refused "controller file '$path'" eval --controller "$path"
  refused "'$path'" eval --platform "$path"
  refused "'$path'" adapt --damage C --algorithm ite --map "$path" --out "$work/never"
  refused "predefined controllers '$path'" adapt --damage C --algorithm predefined \
    --controllers "$path" --out "$work/never"
done
refused "is a character device" eval --controller "$work/zero.json"
refused "is a FIFO" eval --controller "$work/fifo.json"
refused "is a directory" eval --platform "$work/dir.json"
refused "a loop of symbolic links" eval --controller "$work/loop-a.json"
for kind in zero fifo dir; do
  refused "damage file '$work/$kind.json'" eval --damage "$work/$kind.json"
done
[ -e "$work/never" ] && fail "a refused run created its directory"

# A robot description: the shipped quadruped, edited.
description() {  # description NAME PYTHON-EDIT: $work/NAME/robot.json
  mkdir -p "$work/$1"
  cp robots/quadruped/quadruped.xml "$work/$1/"
  python3 - "$work/$1/robot.json" "$2" << 'EOF'
import json, sys
d = json.load(open("robots/quadruped/quadruped.json"))
exec(sys.argv[2])
json.dump(d, open(sys.argv[1], "w"), indent=1)
EOF
}
description model-zero 'd["model"] = "zero.xml"'
ln -s /dev/zero "$work/model-zero/zero.xml"
refused "MJCF model '$work/model-zero/zero.xml' is a character device" eval --platform "$work/model-zero/robot.json"
description model-fifo 'd["model"] = "fifo.xml"'
mkfifo "$work/model-fifo/fifo.xml"
refused "is a FIFO" eval --platform "$work/model-fifo/robot.json"
description model-loop 'd["model"] = "loop.xml"'
ln -s "$work/model-loop/loop.xml" "$work/model-loop/loop.xml"
refused "a loop of symbolic links" eval --platform "$work/model-loop/robot.json"
# Files the model includes: checked before MuJoCo reads them.
description include-zero 'd["model"] = "main.xml"'
sed 's|<worldbody>|<include file="part.xml"/><worldbody>|' robots/quadruped/quadruped.xml \
  > "$work/include-zero/main.xml"
grep -q 'include file' "$work/include-zero/main.xml" || fail "the test did not add an include"
ln -s /dev/zero "$work/include-zero/part.xml"
refused "MJCF file included by" eval --platform "$work/include-zero/robot.json"
description include-self 'd["model"] = "main.xml"'
sed 's|<worldbody>|<include file="main.xml"/><worldbody>|' robots/quadruped/quadruped.xml \
  > "$work/include-self/main.xml"
refused "which includes itself" eval --platform "$work/include-self/robot.json"
description mesh-fifo 'd["model"] = "main.xml"'
sed 's|<worldbody>|<asset><mesh name="m" file="m.stl"/></asset><worldbody>|' \
  robots/quadruped/quadruped.xml > "$work/mesh-fifo/main.xml"
mkfifo "$work/mesh-fifo/m.stl"
refused "file named by the MJCF model" eval --platform "$work/mesh-fifo/robot.json"

# --- every real number of a description: finite and in a stated range -------------------------
description step-tiny 'd["controller"]["control_step"] = 1e-300'
refused "field 'controller.control_step' is 1e-300; it must be a number in [0.001, 1] s" \
  eval --platform "$work/step-tiny/robot.json"
description step-huge 'd["controller"]["control_step"] = 1e12'
refused "field 'controller.control_step' is 1000000000000" eval --platform "$work/step-huge/robot.json"
description duration-tiny 'd["trial"]["duration"] = 1e-300'
refused "at least one" eval --platform "$work/duration-tiny/robot.json"
description settle-huge 'd["trial"]["settle_time"] = 1e12'
refused "field 'trial.settle_time' is 1000000000000; it must be a number in [0, 60] s" \
  eval --platform "$work/settle-huge/robot.json"
description timestep-tiny 'd["reality_gap"]["timestep"] = 1e-300'
refused "field 'reality_gap.timestep'" eval --platform "$work/timestep-tiny/robot.json"

# --- sizes: an upper bound, stated, checked before anything runs ------------------------------
refused "--population: '2147483648' is not allowed: give a whole number from 4 to 10000" \
  adapt --damage C --population 2147483648 --out "$work/never"
refused "from 4 to 10000" adapt --damage C --population 1000000000 --generations 1 \
  --transfer-every 1 --out "$work/never"
refused "from 1 to 100000" adapt --damage C --generations 2147483647 --out "$work/never"
refused "from 1 to 100000" adapt --damage C --algorithm local-search --trials 2147483648 \
  --out "$work/never"
refused "from 1 to 1000" adapt --damage C --algorithm policy-gradient --perturbations 2147483647 \
  --out "$work/never"
refused "robot trials; at most 100000" adapt --damage C --algorithm policy-gradient \
  --iterations 10000 --perturbations 1000 --out "$work/never"
refused "from 1 to 1000" campaign --replicates 2147483647 --out "$work/never"
refused "from 0 to 1024" adapt --damage C --threads 2147483647 --out "$work/never"
refused "from 0 to 18446744073709551615" adapt --damage C --seed 18446744073709551616 \
  --out "$work/never"
refused "from 0 to 3600" adapt --damage C --reset-time 1e300 --out "$work/never"
# The other commands' sizes.
refused "from 16 to 7680" render --width 2147483647 --out "$work/never.png"
refused "from 0 to 10000" self-modeling --damage C --population 2147483647
refused "from 1 to 1024" robot-server --max-connections 100000
refused "not in range" robot-server --reset-time 1e300
refused "from 1 to 100000000" ite-map --evaluations 1000000000000 --out "$work/never.json"
refused "from 1 to 1000" experiment appendix-e --runs 2147483647 --out "$work/never"
refused "from 1 to 1000" predefined learn --count 1000000 --out "$work/never.json"
refused "from 4 to 10000" predefined learn --population 2147483648 --out "$work/never.json"
[ -e "$work/never" ] && fail "a refused run created its directory"
grep -q "10000" <<< "$("$tres" adapt --help)" || fail "adapt --help does not state the maximum"

# --- paths that are loops of links -------------------------------------------------------------
refused "--out '$work/loop-a.json': a loop of symbolic links" adapt --damage C --out "$work/loop-a.json"
refused "--resume '$work/loop-a.json': a loop of symbolic links" adapt --resume "$work/loop-a.json"
refused "campaign directory '$work/loop-a.json'" report "$work/loop-a.json"

# --- a run directory: its files hostile, its journal edited ------------------------------------
"$tres" adapt --damage C --algorithm local-search --trials 3 --out "$work/run" > /dev/null
[ -s "$work/run/result.json" ] || fail "the small run did not finish"
cp -a "$work/run" "$work/run-zero"
ln -sf /dev/zero "$work/run-zero/result.json"
refused "is a character device" summarize "$work/run-zero"
cp -a "$work/run" "$work/run-fifo"
rm "$work/run-fifo/result.json"
mkfifo "$work/run-fifo/result.json"
refused "is a FIFO" summarize "$work/run-fifo"
mkdir -p "$work/campaign-fifo"
cp -a "$work/run" "$work/campaign-fifo/run"
rm "$work/campaign-fifo/run/config.json"
mkfifo "$work/campaign-fifo/run/config.json"
refused "run configuration '$work/campaign-fifo/run/config.json' is a FIFO" \
  report "$work/campaign-fifo" --out "$work/report/report.md"

# A stopped run: the finished one without its result.
stopped() {  # stopped NAME: $work/NAME, the run as if stopped after its trials
  rm -rf "$work/$1"
  cp -a "$work/run" "$work/$1"
  rm "$work/$1/result.json"
}
# refused_resume NAME EXPECTED: resuming $work/NAME is refused and leaves it byte for byte.
refused_resume() {
  local before
  before=$(snapshot "$work/$1")
  refused "$2" adapt --resume "$work/$1"
  [ "$(snapshot "$work/$1")" = "$before" ] || fail "the refused --resume $1 modified it"
}
stopped edited
python3 - "$work/edited/trials.jsonl" << 'EOF'
import sys
lines = open(sys.argv[1]).read().splitlines(True)
import json
last = json.loads(lines[-1])
last["performance"] = 9.99
lines[-1] = json.dumps(last, separators=(",", ":")) + "\n"
open(sys.argv[1], "w").write("".join(lines))
EOF
refused_resume edited "trials.jsonl line 3: its checksum does not match its content"
for field in 'c["sensor_seed"] += 1' 'c["robot"]["reset_time"] = 11' \
             'c["robot"]["physics"]["timestep"] = c["robot"]["physics"].get("timestep", 0.01) / 2'; do
  stopped config-edited
  python3 - "$work/config-edited/config.json" "$field" << 'EOF'
import json, sys
c = json.load(open(sys.argv[1]))
exec(sys.argv[2])
json.dump(c, open(sys.argv[1], "w"), indent=2)
EOF
  refused_resume config-edited "recorded for another configuration"
done
# With no trial journaled yet, a changed config.json is a new run, but its numbers are still
# checked: a time step of 1e-300 would make a trial last forever.
stopped no-trials
: > "$work/no-trials/trials.jsonl"
python3 - "$work/no-trials/config.json" << 'EOF'
import json, sys
c = json.load(open(sys.argv[1]))
c["robot"]["physics"]["timestep"] = 1e-300
json.dump(c, open(sys.argv[1], "w"), indent=2)
EOF
refused_resume no-trials "field 'robot.physics.timestep' is 1e-300; it must be a number in [0.0001, 0.1]"
stopped old-format
python3 - "$work/old-format/trials.jsonl" << 'EOF'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
for l in lines:
    del l["config"], l["chain"]
open(sys.argv[1], "w").write("".join(json.dumps(l) + "\n" for l in lines))
EOF
refused_resume old-format "finish the run with the release that started it"

# Reindented, CRLF: the same configuration, which resumes to the same result.
stopped reformatted
python3 - "$work/reformatted/config.json" << 'EOF'
import json, sys
c = json.load(open(sys.argv[1]))
open(sys.argv[1], "w", newline="\r\n").write(json.dumps(c, indent=7) + "\n")
EOF
"$tres" adapt --resume "$work/reformatted" > /dev/null ||
  fail "a reindented CRLF config.json did not resume"
python3 - "$work/run/result.json" "$work/reformatted/result.json" << 'EOF'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
for r in (a, b):
    for timing in ("compute_time_s", "wall_time_s", "finished"):
        r.pop(timing, None)
assert a == b, "the resumed run's result differs"
EOF
echo "hostile files and sizes: $cases cases refused with exit status 2 and their message"
