#!/usr/bin/env bash
# Runs Python xacro 2.1.1's own test suite (test/test_xacro.py from its PyPI
# sdist) against `urdf-tool xacro` through harness.py, which replaces only
# the processing step. Usage: run.sh URDF_TOOL [CACHE_DIR]. The sdist and a
# venv with xacro 2.1.1 (the suite imports its helpers) are fetched once into
# the cache; exit 3 when they cannot be fetched.
set -uo pipefail
tool=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
cache=${2:-${XDG_CACHE_HOME:-$HOME/.cache}/urdf-tool-corpus}/xacro-2.1.1
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -f "$cache/src/test/test_xacro.py" ] || [ ! -x "$cache/venv/bin/python" ]; then
    rm -rf "$cache"
    mkdir -p "$cache"
    if ! { python3 -m venv "$cache/venv" &&
        "$cache/venv/bin/pip" install -q xacro==2.1.1 &&
        "$cache/venv/bin/pip" download -q --no-deps --no-binary :all: xacro==2.1.1 -d "$cache" &&
        tar xzf "$cache/xacro-2.1.1.tar.gz" -C "$cache" &&
        mv "$cache/xacro-2.1.1" "$cache/src"; } >&2; then
        echo "cannot fetch xacro 2.1.1 from PyPI into $cache" >&2
        rm -rf "$cache"
        exit 3
    fi
fi
cd "$cache/src/test" && URDF_TOOL="$tool" "$cache/venv/bin/python" "$here/harness.py" 2>/dev/null
