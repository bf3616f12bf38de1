# A composite GitHub Action: builds urdf-tool from this checkout (the
# action's own ref) with cargo, caches the build, and runs `validate` with
# annotations on the pull request (optionally SARIF for code scanning).
# The logic is in scripts/ci-validate.sh; docs/ci.md shows its use.
name: urdf-tool validate
description: Located checks of URDF and xacro robot descriptions, with annotations
branding:
  icon: check-circle
  color: blue
inputs:
  paths:
    description: Files or folders to check, separated by white space
    default: "."
  args:
    description: More `urdf-tool validate` arguments (e.g. `--fail-on warning --no-round-trip`)
    default: ""
  sarif:
    description: Also write the findings as SARIF to this file (empty for none)
    default: ""
outputs:
  exit-code:
    description: "validate's exit code: 0 clean, 1 findings, 2 could not run"
    value: ${{ steps.validate.outputs.exit-code }}
runs:
  using: composite
  steps:
    - id: key
      shell: bash
      run: echo "key=$("$GITHUB_ACTION_PATH/scripts/ci-validate.sh" key)" >> "$GITHUB_OUTPUT"
    - uses: actions/cache@v4
      with:
        path: ${{ runner.tool_cache }}/urdf-tool
        key: ${{ steps.key.outputs.key }}
    - shell: bash
      run: |
        "$GITHUB_ACTION_PATH/scripts/ci-validate.sh" install "$RUNNER_TOOL_CACHE/urdf-tool"
        echo "$RUNNER_TOOL_CACHE/urdf-tool/bin" >> "$GITHUB_PATH"
    - id: validate
      shell: bash
      env:
        URDF_TOOL_ARGS: ${{ inputs.args }}
        URDF_TOOL_SARIF: ${{ inputs.sarif }}
        PATHS: ${{ inputs.paths }}
      run: |
        # shellcheck disable=SC2086
        status=0
        "$GITHUB_ACTION_PATH/scripts/ci-validate.sh" run $PATHS || status=$?
        echo "exit-code=$status" >> "$GITHUB_OUTPUT"
        exit "$status"
