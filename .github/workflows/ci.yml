# CI: .ci/run on a fresh Debian 12 (bookworm), the distribution .ci/run and bin/system-deps
# are written and tested on (their apt package names are bookworm's). The job runs in a
# debian:bookworm container as root, with Debian's python3.11 (no setup-python): install,
# tests (bin/test on both cores), actionlint, snakemake --lint, the smoke run, the browser
# walk of its HTML report, and a part of the smoke DAG again on a real single-node Slurm.
# The nightly job (schedule, or by hand) also runs the tests marked slow and the full
# paper-scale run (CI_FULL=1). Linted by .ci/actionlint in .ci/run and tests/test_ci.py.
name: ci
on:
  push:
  pull_request:
  schedule:
    - cron: "17 3 * * *"
  workflow_dispatch:
    inputs:
      full:
        description: "also the slow tests and the full paper-scale run (CI_FULL=1)"
        type: boolean
        default: false
jobs:
  ci:
    name: .ci/run in debian:bookworm${{ (github.event_name == 'schedule' || inputs.full) && ' (full)' || '' }}
    runs-on: ubuntu-24.04
    container:
      image: debian:bookworm
    timeout-minutes: 90
    defaults:
      run:
        shell: bash
    steps:
      - name: the fresh machine .ci/run assumes (Python 3.11, gcc, apt), and git for the checkout
        run: |
          apt-get update -qq
          DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3 python3-venv gcc git ca-certificates >/dev/null
          python3 --version; gcc --version | head -1
      - uses: actions/checkout@v4
      - name: git may read the checkout (owned by another uid than the container's root)
        run: git config --global --add safe.directory "$GITHUB_WORKSPACE"
      # Go for actionlint (.ci/actionlint builds it with go install); Debian 12's golang is too old.
      - uses: actions/setup-go@v5
        with:
          go-version: "1.26"
          cache: false
      - name: .ci/run
        env:
          CI_FULL: ${{ (github.event_name == 'schedule' || inputs.full) && '1' || '0' }}
        run: bash .ci/run
      - name: logs of a failed run
        if: failure()
        run: |
          find results -name '*.log' -newer pyproject.toml -size +0 | head -50 | while read -r f; do
            echo "::group::$f"; tail -50 "$f"; echo "::endgroup::"; done
