#!/usr/bin/env python3
"""The CTest labels (docs/testing.md): every test has a room's label, and every test that
tests/CMakeLists.txt lists as slow is labelled `slow`.
    labels_test.py CTEST BUILD_DIR SLOW_TEST..."""
import re
import subprocess
import sys


def listed(ctest, build, *selection):
    out = subprocess.run([ctest, "--test-dir", build, "-N", *selection], capture_output=True,
                         text=True, check=True).stdout
    return [m.group(1) for m in re.finditer(r"Test +#\d+: (\S+)", out)]


def main(ctest, build, slow_tests):
    failures = [f"{name}: no label (give its file a room in tests/CMakeLists.txt)"
                for name in listed(ctest, build, "-LE", ".")]
    labelled_slow = set(listed(ctest, build, "-L", "slow"))
    failures += [f"{name}: listed as slow in tests/CMakeLists.txt but no test is labelled so "
                 "(renamed?)" for name in slow_tests if name not in labelled_slow]
    print("\n".join(failures + [f"{len(labelled_slow)} slow tests, {len(failures)} problems"]))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], sys.argv[3:]))
