#!/usr/bin/env python3
"""The Python module's overhead: the same adaptation through `tres adapt` and through
tres.adapt, alternating, in one process run; prints each wall time and the ratio of medians.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py --program build/tres \\
        [--repeats 2] [--damage C] [--preset quick] [--threads 0]

Both runs must give the same result (the same controller): the module is the program's
harness, in-process."""
import argparse
import json
import pathlib
import statistics
import subprocess
import tempfile
import time

import tres


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--program", required=True)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--damage", default="C")
    parser.add_argument("--preset", default="quick")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=0)
    a = parser.parse_args()
    times = {"command": [], "python": []}
    controllers = set()
    with tempfile.TemporaryDirectory() as work:
        for i in range(a.repeats):
            out = pathlib.Path(work, f"command-{i}")
            start = time.perf_counter()
            subprocess.run([a.program, "adapt", "--damage", a.damage, "--preset", a.preset,
                            "--seed", str(a.seed), "--threads", str(a.threads), "--out",
                            str(out)], check=True, stdout=subprocess.DEVNULL)
            times["command"].append(time.perf_counter() - start)
            controllers.add(tuple(json.loads((out / "result.json").read_text())["controller"]))

            start = time.perf_counter()
            result = tres.adapt(damage=a.damage, preset=a.preset, seed=a.seed, threads=a.threads,
                                out=str(pathlib.Path(work, f"python-{i}")), quiet=True)
            times["python"].append(time.perf_counter() - start)
            controllers.add(tuple(result["controller"]))
            print(f"repeat {i + 1}: command {times['command'][-1]:.2f} s, "
                  f"python {times['python'][-1]:.2f} s", flush=True)
    if len(controllers) != 1:
        raise SystemExit("the command and the module chose different controllers")
    command, python = (statistics.median(times[k]) for k in ("command", "python"))
    print(f"--damage {a.damage} --preset {a.preset} --seed {a.seed}, {a.repeats} repeats: "
          f"median command {command:.2f} s, python {python:.2f} s, ratio python/command "
          f"{python / command:.3f}")


if __name__ == "__main__":
    main()
