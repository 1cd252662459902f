#!/usr/bin/env bash
# A campaign over 2 MPI ranks gives the same results as in one process (timing fields aside).
#   usage: mpi_campaign_test.sh TRES_BINARY
set -euo pipefail
tres=$1
work=$(mktemp -d /tmp/tres-mpi-campaign.XXXXXX)
trap 'rm -rf "$work"' EXIT
options=(--cases B,C --algorithms t-resilience --replicates 2 --preset quick
         --population 8 --generations 12 --transfer-every 4 --seed 7)
"$tres" campaign "${options[@]}" --out "$work/one" --threads 2 > "$work/one.log"
# Root is allowed here because CI runs as root; --oversubscribe in case fewer slots are seen.
mpirun --allow-run-as-root --oversubscribe -np 2 "$tres" campaign "${options[@]}" \
  --out "$work/two" --threads 1 > "$work/two.log"
grep -q "over 2 MPI ranks" "$work/two.log" || { echo "mpirun did not start 2 ranks"; cat "$work/two.log"; exit 1; }
/usr/bin/python3 - "$work" <<'PY'
import json, pathlib, sys
work = pathlib.Path(sys.argv[1])
timing = {"compute_time_s", "wall_time_s", "finished"}
runs = sorted(p.name for p in (work / "one" / "runs").iterdir())
assert len(runs) == 4, runs
for name in runs:
    a, b = (json.loads((work / d / "runs" / name / "result.json").read_text()) for d in ("one", "two"))
    for r in (a, b):
        for key in timing:
            r.pop(key, None)
    assert a == b, f"{name}: the 2-rank campaign differs from the 1-process one"
print(f"{len(runs)} runs identical over 1 process and 2 MPI ranks")
PY
