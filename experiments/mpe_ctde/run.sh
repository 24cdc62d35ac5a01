#!/bin/bash
# The UAV CTDE study: every row of grid.txt, 3 seeds, STEPS env-steps per run (evaluated greedily
# over 200 episodes every 100k env-steps as the configs say, and over 1000 at the end), random
# baselines for part (d); then table.md, table.csv and curves.csv in OUT.
#
#   experiments/mpe_ctde/run.sh [OUT]             (default OUT: runs/mpe_ctde)
#   ROWS='a-*' experiments/mpe_ctde/run.sh        only rows matching a glob
#   JOBS=2 SEEDS="0 1 2" STEPS=2000000 COVEY=build/covey   the defaults
#   KEEP=DIR   each finished run's results are also copied to DIR/<ID>-s<SEED>/, and runs found
#              there are restored, not trained (experiments/grid_runs.sh)
#
# Resumable: a finished run (eval.json present) is skipped, an interrupted one resumes from its
# newest checkpoint, so the grid can run in parts. The table is rebuilt from whatever has finished.
# Each run trains on one thread (train.torch_threads = 1 in the configs).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-runs/mpe_ctde}
covey=${COVEY:-$root/build/covey}
jobs=${JOBS:-2}
seeds=${SEEDS:-0 1 2}
steps=${STEPS:-2000000}
rows=${ROWS:-*}
# shellcheck source=experiments/grid_runs.sh
source "$here/../grid_runs.sh"
check_study_tools

jobs_file=$(mktemp)
trap 'rm -f "$jobs_file"' EXIT
while IFS='|' read -r id part config overrides; do
  id=$(trim "$id")
  if [[ -z "$id" || "$id" == \#* ]]; then continue; fi
  # shellcheck disable=SC2053
  [[ "$id" == $rows ]] || continue
  config=$(trim "$config")
  sets="--set train.total_env_steps=$steps"
  for o in $overrides; do sets="$sets --set $o"; done
  for s in $seeds; do echo "$id|$root/configs/$config.toml|$s|$sets" >> "$jobs_file"; done
done < "$here/grid.txt"

status=0
run_grid_jobs "$jobs_file" "$jobs" || status=$?

# Part (d)'s baselines: a uniform random team at each N, 1000 episodes.
for n in 3 4 5; do
  f="$out/random-spread-n$n.json"
  [ -f "$f" ] && continue
  "$covey" rollout --env mpe/simple_spread --param N="$n" --param continuous_actions=true --episodes 1000 --json \
    > "$f.partial" && mv "$f.partial" "$f"
done
python3 "$here/table.py" "$here/grid.txt" "$out"
echo "results: $out/table.md, $out/table.csv, $out/curves.csv"
exit $status
