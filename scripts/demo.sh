#!/usr/bin/env bash
# `make demo`: what covey does today, in under a minute. Runs a random-policy rollout of
# mpe/simple_spread and the env benchmark (1 and 2 threads, interleaved, with the speedup), prints the
# results and keeps them under runs/demo-<UTC time>/. The run folder is filled under a temporary
# name and renamed at the end, so a runs/demo-* folder is always complete.
#
# Usage: scripts/demo.sh BUILD_DIR   (the folder holding the built covey program)
set -euo pipefail

build=${1:?usage: scripts/demo.sh BUILD_DIR}
covey="$build/covey"
if [[ ! -x "$covey" ]]; then
  echo "demo: $covey is not built (run make build)" >&2
  exit 1
fi

stamp=$(date -u +%Y%m%dT%H%M%SZ)
final="runs/demo-$stamp"
partial="runs/.demo-$stamp.partial"
mkdir -p runs
rm -rf "$partial"
mkdir "$partial"
trap 'rm -rf "$partial"' EXIT

run() {  # run FILE ARGS...: print a header, run covey, show and keep its output
  local file=$1
  shift
  echo
  echo "\$ covey $*"
  "$covey" "$@" | tee "$partial/$file"
}

echo "covey demo: random policy and simulation speed on mpe/simple_spread"
run rollout.txt rollout --env mpe/simple_spread --episodes 100 --seed 0
"$covey" rollout --env mpe/simple_spread --episodes 100 --seed 0 --json >"$partial/rollout.json"
run bench.txt bench env --env mpe/simple_spread --threads 2

mv "$partial" "$final"
trap - EXIT
echo
echo "results saved in $final/"
