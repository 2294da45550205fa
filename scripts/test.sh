#!/usr/bin/env bash
# The README's test command: installs what is needed, builds every configuration and
# passes every test. Stages live in scripts/ci.d/ and run in name order; a stage fails
# the whole run. Set STEREOTRACK_STAGES="10-release 20-asan" to run only some.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/install-deps.sh
export CCACHE_DIR=${CCACHE_DIR:-$root/build/.ccache}
start=$(date +%s)
for stage in scripts/ci.d/*.sh; do
  name=$(basename "$stage" .sh)
  if [ -n "${STEREOTRACK_STAGES:-}" ] && ! grep -qw "$name" <<<"$STEREOTRACK_STAGES"; then
    continue
  fi
  t0=$(date +%s)
  echo "=================== stage $name"
  bash "$stage"
  echo "=================== stage $name passed in $(( $(date +%s) - t0 )) s"
done
echo "all stages passed in $(( $(date +%s) - start )) s"
