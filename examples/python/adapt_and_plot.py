#!/usr/bin/env python3
"""An adaptation from Python, and its best-so-far curve with matplotlib.

    PYTHONPATH=build/python python3 examples/python/adapt_and_plot.py --damage C --out best.png

(no PYTHONPATH once tres is installed). The curve is what the robot measured, trial by trial,
as the progress callback receives it; the run directory is the same as `tres adapt`'s."""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import tres  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--damage", default="C")
    parser.add_argument("--algorithm", default="t-resilience")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default="best-so-far.png")
    a = parser.parse_args()

    measured = []

    def progress(trial):
        measured.append(trial["displacement"])  # None when the robot lost track
        print(f"trial {trial['trial']}: {trial['displacement']}")

    result = tres.adapt(damage=a.damage, algorithm=a.algorithm, seed=a.seed,
                        preset="quick" if a.algorithm == "t-resilience" else None,
                        progress=progress, quiet=True)
    best, best_so_far = float("-inf"), []
    for value in measured:
        best = max(best, value if value is not None else float("-inf"))
        best_so_far.append(best)
    plt.step(range(1, len(best_so_far) + 1), best_so_far, where="post", label=a.algorithm)
    plt.xlabel("robot trial")
    plt.ylabel("best measured displacement so far [m]")
    plt.title(f"damage {a.damage}, seed {a.seed}")
    plt.legend()
    plt.savefig(a.out, dpi=120)
    print(f"chosen controller walks {result['true_displacement']:.3f} m (ground truth); the "
          f"reference gait {result['reference_true_displacement']:.3f} m; run in "
          f"{result['directory']}; plot in {a.out}")


if __name__ == "__main__":
    main()
