#!/bin/bash
# The UAV search-and-rescue study: every setting of grid.txt, 5 seeds, configs/iql_rescue_grid.toml
# as it is (4,000 training episodes each, then a greedy evaluation over 1000 episodes), a random
# team of each size over 1000 episodes; then table.md, table.csv and curves.csv in OUT.
#
#   experiments/rescue_grid/run.sh [OUT]            (default OUT: runs/rescue_grid)
#   ROWS='three-*' experiments/rescue_grid/run.sh   only settings matching a glob
#   JOBS=2 SEEDS="0 1 2 3 4" COVEY=build/covey      the defaults
#   EXTRA="env.params.explore_reward_reading=visit" every run gets these --set overrides too
#                                                   (another reading; use another OUT)
#   KEEP=DIR   each finished run's results are also copied to DIR/<ID>-s<SEED>/, and runs found
#              there are restored, not trained (experiments/grid_runs.sh)
#
# Resumable: a finished run (eval.json present) is skipped, an interrupted one resumes from its
# newest checkpoint. The table is rebuilt from whatever has finished. Each run trains on one
# thread (train.torch_threads = 1 in the config).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-runs/rescue_grid}
covey=${COVEY:-$root/build/covey}
jobs=${JOBS:-2}
seeds=${SEEDS:-0 1 2 3 4}
rows=${ROWS:-*}
extra=${EXTRA:-}
# shellcheck source=experiments/grid_runs.sh
source "$here/../grid_runs.sh"
check_study_tools

jobs_file=$(mktemp)
trap 'rm -f "$jobs_file"' EXIT
declare -A baselines=()
while IFS='|' read -r id agents share overrides; do
  id=$(trim "$id")
  if [[ -z "$id" || "$id" == \#* ]]; then continue; fi
  # shellcheck disable=SC2053
  [[ "$id" == $rows ]] || continue
  agents=$(trim "$agents")
  share=$(trim "$share")
  baselines["$agents|$share"]=1
  sets=""
  for o in $overrides $extra; do sets="$sets --set $o"; done
  for s in $seeds; do echo "$id|$root/configs/iql_rescue_grid.toml|$s|$sets" >> "$jobs_file"; done
done < "$here/grid.txt"

status=0
# The table reads each run's episodes.csv too (its learning curve and convergence).
keep_files="eval.json metrics.csv episodes.csv"
run_grid_jobs "$jobs_file" "$jobs" || status=$?

# A uniform random team of each setting, 1000 episodes (the learning check's baseline).
for key in "${!baselines[@]}"; do
  IFS='|' read -r agents share <<< "$key"
  f="$out/random-n$agents-share-$share.json"
  [ -f "$f" ] && continue
  params=(--param agents="$agents" --param share_maps="$share")
  for o in $extra; do [[ $o == env.params.* ]] && params+=(--param "${o#env.params.}"); done
  "$covey" rollout --env rescue/grid "${params[@]}" --episodes 1000 --json > "$f.partial" && mv "$f.partial" "$f"
done
python3 "$here/table.py" "$here/grid.txt" "$out"
echo "results: $out/table.md, $out/table.csv, $out/curves.csv"
exit $status
