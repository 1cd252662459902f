#!/usr/bin/env python3
"""How strongly the self-model update should weigh its evidence: the trials of runs whose damage
is known, replayed through the update's evidence (src/resilience/damage_inference.hpp) with the
summed log-likelihoods multiplied by a temperature tau, as the update's `evidence_weight` does.

    PYTHONPATH=build/python scripts/calibrate-tempering.py --evidence-of UPDATE_RUN RUN_DIR ...

Each RUN_DIR's journal (trials.jsonl: the measured displacement, or lost, and the attitude) is
replayed twice, the trials in the order they were made:
  from the right model: the model in use is the run's own damage, the candidates it with one
    more item. Any move is spurious: the right model left for one with damage that is not there.
  from the undamaged model (a damaged run only): the first move, and whether it names the
    damaged leg.
For each tau, the trial after which the first candidate's posterior reaches move_posterior
(or - : none within the journal). The evidence's other numbers are those UPDATE_RUN's
config.json recorded. Predictions are cached in --cache (a JSON file), so a second call with
other temperatures costs nothing."""
import argparse
import concurrent.futures
import json
import os

import tres


def first_move(log_likelihoods, weight, settings):
    """log_likelihoods: per trial, [model in use, candidates...]; weight(n): the evidence weight
    after n trials. (trial, candidate) of the first move, or None."""
    sums = [0.0] * len(log_likelihoods[0])
    for t, row in enumerate(log_likelihoods, start=1):
        sums = [s + v for s, v in zip(sums, row)]
        k = tres.evidence_move(sums, dict(settings, evidence_weight=weight(t)))
        if k is not None:
            return t, k
    return None


class Predictions:
    def __init__(self, platform, path):
        self.platform, self.path = platform, path
        self.cache = json.load(open(path)) if path and os.path.exists(path) else {}

    def get(self, damage, controllers):
        key = lambda c: f"{self.platform.name}|{damage}|{json.dumps(c)}"
        missing = [c for c in controllers if key(c) not in self.cache]
        with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
            for c, r in zip(missing, pool.map(lambda c: self.platform.self_model_trial(c, damage=damage), missing)):
                self.cache[key(c)] = None if r is None else {
                    "displacement": r["displacement"], "tracked": r["tracked"],
                    "attitude": r["attitude"]}
        return [self.cache[key(c)] for c in controllers]

    def save(self):
        if self.path:
            with open(self.path, "w") as f:
                json.dump(self.cache, f)


def replay(platform, predictions, trials, items, settings):
    """Per trial, the log-likelihood of [model of `items`, each candidate]."""
    controllers = [t["parameters"] for t in trials]
    models = [items] + platform.candidate_damages(items)
    columns = [predictions.get("+".join(m) or "none", controllers) for m in models]
    rows = []
    for i, t in enumerate(trials):
        a = t.get("attitude")
        attitude = None if a is None else (a["forward"], a["left"], a["up"])
        rows.append([tres.evidence_log_likelihood(col[i], t["performance"], attitude, settings)
                     for col in columns])
    return models, rows


def leg_of(item):
    return item.split(":")[1].split(".")[0].split("_")[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--evidence-of", required=True, metavar="UPDATE_RUN",
                        help="a run of t-resilience-update: its config.json gives the evidence")
    parser.add_argument("--temperatures", default="1,0.5,0.33,0.25,0.2,0.15,0.1",
                        help="constant weights tau")
    parser.add_argument("--correlations", default="",
                        help="weights 1 / (1 + (n - 1) rho) of n trials correlated by rho")
    parser.add_argument("--cache", default="", help="a JSON file of predictions, read and written")
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR")
    a = parser.parse_args()
    with open(os.path.join(a.evidence_of, "config.json")) as f:
        settings = json.load(f)["variant"]["self_model_update"]
    weights = [(f"tau {t}", lambda n, t=float(t): t) for t in a.temperatures.split(",") if t]
    weights += [(f"rho {r}", lambda n, r=float(r): 1 / (1 + (n - 1) * r))
                for r in a.correlations.split(",") if r]
    print("run | damage | " + " | ".join(f"{w}: spurious; first (names the leg)" for w, _ in weights))
    for run in a.runs:
        with open(os.path.join(run, "config.json")) as f:
            config = json.load(f)
        platform = tres.platform(config["platform"])
        predictions = Predictions(platform, a.cache)
        with open(os.path.join(run, "trials.jsonl")) as f:
            trials = [json.loads(line) for line in f]
        damage = config["damage"]
        items = [] if damage == "none" else damage.split("+")
        cells = []
        right = replay(platform, predictions, trials, items, settings) if len(items) < settings["max_moves"] else None
        undamaged = replay(platform, predictions, trials, [], settings) if items else None
        predictions.save()
        for _, weight in weights:
            cell = ""
            if right:
                m = first_move(right[1], weight, settings)
                cell += "-" if m is None else f"{m[0]} (+{right[0][m[1] + 1][-1]})"
            else:
                cell += "n/a"
            if undamaged:
                m = first_move(undamaged[1], weight, settings)
                if m is None:
                    cell += "; -"
                else:
                    item = undamaged[0][m[1] + 1][-1]
                    legs = {leg_of(i) for i in items if ":" in i}
                    mark = "exact" if item in items else ("leg" if leg_of(item) in legs else "wrong")
                    cell += f"; {m[0]} ({item}, {mark})"
            cells.append(cell)
        print(f"{os.path.basename(run.rstrip('/'))} | {damage} | " + " | ".join(cells), flush=True)


if __name__ == "__main__":
    main()
