#!/usr/bin/env python3
"""The self-model update's evidence model (src/resilience/damage_inference.hpp), measured where
the self-model is right: controllers in the self-model with a damage put in and on the
simulated robot with that damage (by default none: the undamaged robot and the algorithms' own
self-model; with --damage D, the robot with D against the candidate D; with --damage of-run,
each run's trials with that run's own damage).

    PYTHONPATH=build/python scripts/calibrate-inference.py [--platform P] [--damage D]
        [--random N] [RUN_DIR ...]

The controllers: N random ones (tres eval's random:1..N), then every trial of each RUN_DIR's
trials.jsonl (the gaits a search makes). Prints, with each density's maximum-likelihood
Student t: measured - predicted displacement over the trials both tracked, how often the robot
lost track when the self-model predicted it would and when it predicted it would not
(Laplace's rule), and measured - predicted mean attitude (each component) over the trials
predicted tracked and those predicted lost. The robot's readings are those of run seed 1,
trial 0, as `tres eval --on robot` gives them."""
import argparse
import json
import math
import os
import subprocess

import tres


def log_t(x, scale, dof):
    return (math.lgamma((dof + 1) / 2) - math.lgamma(dof / 2) - 0.5 * math.log(dof * math.pi)
            - math.log(scale) - (dof + 1) / 2 * math.log1p((x / scale) ** 2 / dof))


def fit_t(xs):
    """Maximum-likelihood Student t (scale, degrees of freedom) on a grid."""
    best = None
    for dof in (1, 2, 3, 4, 6, 8, 12, 20, 50, 200):
        for k in range(200):
            scale = 0.001 * 1.05 ** k
            ll = sum(log_t(x, scale, dof) for x in xs)
            if best is None or ll > best[0]:
                best = (ll, scale, dof)
    return best[1], best[2]


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs))


def calibrate(platform, name, trials):
    """trials: (damage, controller) pairs."""
    robots = {}
    counts = {True: [0, 0], False: [0, 0]}  # predicted lost -> [trials, lost on the robot]
    gaps, attitude = [], {True: [], False: []}  # predicted lost -> residuals
    for damage, c in trials:
        if damage not in robots:
            robots[damage] = platform.simulated_robot(damage=damage, seed=1)
        predicted = platform.self_model_trial(c, damage=damage)
        measured, _, _, measured_attitude = robots[damage].trial(c, 0)
        if predicted is None:
            continue  # the self-model diverged: no prediction to compare
        predicted_lost = not predicted["tracked"]
        counts[predicted_lost][0] += 1
        counts[predicted_lost][1] += measured is None
        if not predicted_lost and measured is not None:
            gaps.append(measured - predicted["displacement"])
        if measured_attitude is not None and predicted["attitude"] is not None:
            attitude[predicted_lost] += [m - p for m, p in
                                         zip(measured_attitude, predicted["attitude"])]
    print(f"{name}: {len(trials)} controllers, {platform.name}, damage {', '.join(robots)}")
    if gaps:
        scale, dof = fit_t(gaps)
        print(f"  gap: rms of measured - predicted over {len(gaps)} tracked trials: "
              f"{rms(gaps):.3f} m; Student t: scale {scale:.3f} m, {dof} degrees of freedom")
    for predicted_lost, (trials, lost) in sorted(counts.items(), reverse=True):
        label = "lost_if_predicted_lost" if predicted_lost else "lost_if_predicted_tracked"
        print(f"  {label}: {lost} of {trials} lost; Laplace's rule ({lost} + 1) / ({trials} + 2)"
              f" = {(lost + 1) / (trials + 2):.3f}")
    for predicted_lost, residuals in sorted(attitude.items(), reverse=True):
        if not residuals:
            continue
        a = rms(residuals)
        beyond = sum(abs(x) > 3 * a for x in residuals)
        label = "lost_attitude" if predicted_lost else "tracked_attitude"
        scale, dof = fit_t(residuals)
        print(f"  {label}: rms of measured - predicted over the {len(residuals)} components of"
              f" the trials predicted {'lost' if predicted_lost else 'tracked'}: {a:.3f}"
              f" ({beyond} beyond 3 rms); Student t: scale {scale:.3f}, {dof} degrees of freedom")


def random_controllers(platform, n):
    program = os.environ.get("TRES", "build/tres")
    controllers = []
    for k in range(1, n + 1):
        out = subprocess.run([program, "eval", "--platform", platform, "--controller",
                              f"random:{k}", "--json"], check=True, capture_output=True,
                             text=True).stdout
        controllers.append(json.loads(out)["controller"])
    return controllers


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--platform", default="hexapod")
    parser.add_argument("--damage", default="none", help="a damage, or of-run [none]")
    parser.add_argument("--random", type=int, default=0, metavar="N",
                        help="random controllers (needs the program: TRES, default build/tres)")
    parser.add_argument("runs", nargs="*", metavar="RUN_DIR")
    a = parser.parse_args()
    platform = tres.platform(a.platform)
    if a.random > 0:
        if a.damage == "of-run":
            parser.error("--damage of-run takes the damage of each RUN_DIR; give one for --random")
        calibrate(platform, "random controllers",
                  [(a.damage, c) for c in random_controllers(a.platform, a.random)])
    trials = []
    for run in a.runs:
        damage = a.damage
        if damage == "of-run":
            with open(os.path.join(run, "config.json")) as config:
                damage = json.load(config)["damage"]
        with open(os.path.join(run, "trials.jsonl")) as lines:
            trials += [(damage, json.loads(line)["parameters"]) for line in lines]
    if trials:
        calibrate(platform, f"the trials of {len(a.runs)} runs", trials)


if __name__ == "__main__":
    main()
