#!/usr/bin/env bash
# The installed tres as a user meets it: `cmake --install` into a fresh prefix, then from
# another working directory the program (shipped robots and the IT&E map found beside it), the
# Python module, and examples/cpp built as a project of its own against the CMake package.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR PYTHON
set -euo pipefail
build=$(cd "$1" && pwd) source=$(cd "$2" && pwd) python=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" >/dev/null
cd "$work"   # neither the source nor the build tree

"$prefix/bin/tres" eval --platform quadruped --controller reference --json >eval.json
grep -q '"displacement"' eval.json
"$prefix/bin/tres" adapt --algorithm ite --damage C --out ite-run >ite.log
grep -q '"map": "'"$prefix"'/share/tres/data/ite-map-hexapod.json"' ite-run/config.json

PYTHONPATH=$prefix/lib/python3/dist-packages "$python" - "$prefix" <<'PY'
import sys
import tres
prefix = sys.argv[1]
assert tres.__file__.startswith(prefix), tres.__file__
assert tres._tres.shared_directory() == prefix + "/share/tres", tres._tres.shared_directory()
assert "quadruped" in tres.platforms()
PY

cmake -S "$source/examples/cpp" -B toy -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build toy >/dev/null
toy/toy_robot
echo "install: the program, the module and examples/cpp work from $prefix"
