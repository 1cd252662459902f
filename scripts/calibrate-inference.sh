#!/usr/bin/env bash
# The self-model update's evidence model (src/resilience/damage_inference.hpp), measured where
# the self-model is right: N random controllers on the undamaged hexapod, in the self-model and
# on the simulated robot. Prints the rms of measured - predicted displacement among the tracked
# trials, and how often the robot lost track when the self-model predicted it would (tilt past
# 0.52 rad or the body on the floor, its sensors' conditions) and when it predicted it would not.
#   usage: scripts/calibrate-inference.sh [N]     (default 200: about 2 minutes on one core)
set -euo pipefail
n=${1:-200}
tres=${TRES:-build/tres}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for k in $(seq 1 "$n"); do
  "$tres" eval --controller "random:$k" --json >"$work/self-$k.json"
  "$tres" eval --controller "random:$k" --on robot --damage A --json >"$work/robot-$k.json"
done
python3 - "$work" "$n" <<'PY'
import json, math, sys
work, n = sys.argv[1], int(sys.argv[2])
counts = {True: [0, 0], False: [0, 0]}  # predicted lost -> [trials, lost on the robot]
residuals = []
for k in range(1, n + 1):
    s = json.load(open(f"{work}/self-{k}.json"))
    r = json.load(open(f"{work}/robot-{k}.json"))
    predicted_lost = s["body_touched_ground"] or s["max_tilt"] > 0.52
    lost = r["displacement"] is None
    counts[predicted_lost][0] += 1
    counts[predicted_lost][1] += lost
    if not predicted_lost and not lost:
        residuals.append(r["displacement"] - s["displacement"])
rms = math.sqrt(sum(x * x for x in residuals) / len(residuals))
print(f"gap_sd: rms of measured - predicted over {len(residuals)} tracked trials: {rms:.3f} m")
for predicted, (trials, lost) in sorted(counts.items(), reverse=True):
    name = "lost_if_predicted_lost" if predicted else "lost_if_predicted_tracked"
    print(f"{name}: {lost} of {trials} lost; Laplace's rule ({lost} + 1) / ({trials} + 2) = "
          f"{(lost + 1) / (trials + 2):.3f}")
PY
