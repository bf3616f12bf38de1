#!/usr/bin/env bash
# The logic of the urdf-tool GitHub Action (action.yml), kept here so it can
# be run, and tested, anywhere:
#
#   ci-validate.sh key                cache key of the urdf-tool built from this checkout
#   ci-validate.sh install ROOT       cargo install this checkout into ROOT (skipped when
#                                     ROOT/bin/urdf-tool is already the build of this key)
#   ci-validate.sh run [PATH...]      urdf-tool validate PATH... --format github
#
# `run` reads URDF_TOOL_ARGS (extra validate arguments, split at white space),
# URDF_TOOL_SARIF (also write SARIF to this file) and URDF_TOOL (the binary;
# default: urdf-tool on PATH). It exits with validate's code: 0 clean, 1
# findings, 2 could not run. `install` runs ${CARGO:-cargo}.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# The sources that decide the binary: a change to any gives a new key.
key() {
    local sum
    sum="$(cd "$here" && find Cargo.toml Cargo.lock build.rs src templates -type f 2>/dev/null |
        LC_ALL=C sort | xargs sha256sum | sha256sum | cut -c1-16)"
    echo "urdf-tool-$(uname -s)-$(uname -m)-$sum"
}

case "${1:-}" in
key)
    key
    ;;
install)
    root="${2:?usage: ci-validate.sh install ROOT}"
    stamp="$root/.urdf-tool-key"
    if [[ -x "$root/bin/urdf-tool" && -f "$stamp" && "$(cat "$stamp")" == "$(key)" ]]; then
        echo "urdf-tool: cached build $(cat "$stamp")"
        exit 0
    fi
    "${CARGO:-cargo}" install --locked --path "$here" --root "$root" --force
    key >"$stamp"
    ;;
run)
    shift
    [[ $# -gt 0 ]] || set -- .
    tool="${URDF_TOOL:-urdf-tool}"
    # Word splitting of the extra arguments is wanted here.
    # shellcheck disable=SC2206
    extra=(${URDF_TOOL_ARGS:-})
    sarif=()
    [[ -n "${URDF_TOOL_SARIF:-}" ]] && sarif=(--sarif "$URDF_TOOL_SARIF")
    status=0
    "$tool" validate "$@" --format github "${sarif[@]}" "${extra[@]}" || status=$?
    exit "$status"
    ;;
*)
    echo "usage: ci-validate.sh key | install ROOT | run [PATH...]" >&2
    exit 2
    ;;
esac
