#!/usr/bin/env bash
# The self-model update's evidence model (src/resilience/damage_inference.hpp), measured where
# the self-model is right: controllers on the hexapod with damage DAMAGE (default A, undamaged),
# in the self-model with that damage put in and on the simulated robot with it. Prints the rms of measured - predicted displacement among the tracked
# trials, how often the robot lost track when the self-model predicted it would (tilt past
# 0.52 rad or the body on the floor, its sensors' conditions) and when it predicted it would
# not, and the rms of measured - predicted mean attitude (each component, every trial).
#   usage: scripts/calibrate-inference.sh [N] [RUN_DIR ...]
# N random controllers (default 200; 0: none), then every trial of each RUN_DIR's trials.jsonl
# (e.g. runs of `tres adapt --damage A`: the gaits a search makes). DAMAGE=D calibrates where
# the damaged self-model is right: the robot with D against the candidate D.
# About 2 minutes on one core per 200 controllers.
set -euo pipefail
n=${1:-200}
shift || true
tres=${TRES:-build/tres}
damage=${DAMAGE:-A}
python3 - "$tres" "$damage" "$n" "$@" <<'PY'
import json, math, subprocess, sys

tres, damage, n, runs = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]

def evaluate(controller, *where):
    out = subprocess.run([tres, "eval", "--controller", controller, *where, "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)

def log_t(x, scale, dof):
    return (math.lgamma((dof + 1) / 2) - math.lgamma(dof / 2) - 0.5 * math.log(dof * math.pi)
            - math.log(scale) - (dof + 1) / 2 * math.log1p((x / scale) ** 2 / dof))

def fit_t(xs):
    """Maximum-likelihood Student-t (scale, degrees of freedom) on a grid."""
    best = None
    for dof in (1, 2, 3, 4, 6, 8, 12, 20, 50, 200):
        for k in range(200):
            scale = 0.001 * 1.05 ** k
            ll = sum(log_t(x, scale, dof) for x in xs)
            if best is None or ll > best[0]:
                best = (ll, scale, dof)
    return best[1], best[2]

def calibrate(name, controllers):
    counts = {True: [0, 0], False: [0, 0]}  # predicted lost -> [trials, lost on the robot]
    gaps, attitude = [], {True: [], False: []}  # predicted lost -> residuals
    for c in controllers:
        s = evaluate(c, "--damage", damage)
        r = evaluate(c, "--on", "robot", "--damage", damage)
        predicted_lost = s["body_touched_ground"] or s["max_tilt"] > 0.52
        lost = r["displacement"] is None
        counts[predicted_lost][0] += 1
        counts[predicted_lost][1] += lost
        if not predicted_lost and not lost:
            gaps.append(r["displacement"] - s["displacement"])
        for axis in ("forward", "left", "up"):
            attitude[predicted_lost].append(r["attitude"][axis] - s["attitude"][axis])
    rms = lambda xs: math.sqrt(sum(x * x for x in xs) / len(xs))
    print(f"{name}: {len(controllers)} controllers, damage {damage}")
    scale, dof = fit_t(gaps)
    print(f"  gap_sd: rms of measured - predicted over {len(gaps)} tracked trials: {rms(gaps):.3f} m;"
          f" Student-t fit: scale {scale:.3f} m, {dof} degrees of freedom")
    for predicted, (trials, lost) in sorted(counts.items(), reverse=True):
        label = "lost_if_predicted_lost" if predicted else "lost_if_predicted_tracked"
        print(f"  {label}: {lost} of {trials} lost; Laplace's rule ({lost} + 1) / ({trials} + 2)"
              f" = {(lost + 1) / (trials + 2):.3f}")
    for predicted, residuals in sorted(attitude.items(), reverse=True):
        if not residuals:
            continue
        a = rms(residuals)
        beyond = sum(abs(x) > 3 * a for x in residuals)
        label = "lost_attitude_sd" if predicted else "tracked_attitude_sd"
        scale, dof = fit_t(residuals)
        print(f"  {label}: rms of measured - predicted over the {len(residuals)} components of"
              f" the trials predicted {'lost' if predicted else 'tracked'}: {a:.3f}"
              f" ({beyond} beyond 3 rms); Student-t fit: scale {scale:.3f}, {dof} degrees of"
              f" freedom")

if n > 0:
    calibrate("random controllers", [f"random:{k}" for k in range(1, n + 1)])
trials = []
for run in runs:
    for line in open(f"{run}/trials.jsonl"):
        trials.append(",".join(repr(v) for v in json.loads(line)["parameters"]))
if trials:
    calibrate(f"the trials of {len(runs)} runs", trials)
PY
