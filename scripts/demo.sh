#!/usr/bin/env bash
# `make demo`: covey's main job. Trains MAPPO on mpe/simple_spread (N=3) with its default config
# until a 1000-episode greedy evaluation reaches the -12.0 per-agent return threshold (or the 10M
# env-step budget is spent), evaluates the result over those 1000 episodes, and prints the summary and
# where the run is (runs/mappo_simple_spread-<UTC time>/: config.toml, metrics.csv, checkpoints/,
# eval.json), and writes the run's report (report.html there, covey report) and a replay of five of
# its evaluation episodes (replay.html there, covey render) to open.
#
# Usage: scripts/demo.sh BUILD_DIR   (the folder holding the built covey program)
set -euo pipefail

build=${1:?usage: scripts/demo.sh BUILD_DIR}
covey="$build/covey"
if [[ ! -x "$covey" ]]; then
  echo "demo: $covey is not built (run make build)" >&2
  exit 1
fi

echo "covey demo: MAPPO on mpe/simple_spread until the greedy evaluation reaches -12.0 per agent"
echo "(random policy: -26.6; a scripted oracle: -7.8)"
echo
# The periodic evaluations use the same 1000 episodes as the final one (a few seconds in all), so
# the run stops exactly when the figure it prints reaches the threshold.
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$covey" train configs/mappo_simple_spread.toml --set train.eval_episodes=1000 | tee "$log"
run=$(sed -n 's/^run: //p' "$log" | head -1)
# Something to look at: the run's learning curves and final evaluation in one page, and the trained
# team acting in the first five of the evaluation's episodes.
"$covey" report "$run" --out "$run/report.html" >/dev/null
"$covey" render "$run" --episodes 5 --out "$run/replay.html" >/dev/null
echo
echo "open the report: $run/report.html"
echo "open the replay: $run/replay.html"
