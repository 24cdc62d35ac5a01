#!/bin/bash
# The ARE study (set encoders for teams that change size): every row of grid.txt, 3 seeds, its
# config as it is with the row's overrides (1M env-steps, a greedy evaluation over 1000 episodes
# at the end), then each final policy evaluated unchanged at every team size its row lists (1000
# episodes each, eval-N<k>.json in the run's directory), a uniform random team at each size; then
# table.md, table.csv and curves.csv in OUT.
#
#   experiments/are/run.sh [OUT]              (default OUT: runs/are)
#   ROWS='spread-are*' experiments/are/run.sh only rows matching a glob
#   JOBS=2 SEEDS="0 1 2" COVEY=build/covey    the defaults
#   STEPS=N    env-steps per run instead of the config's (a quick look; use another OUT)
#   KEEP=DIR   each finished run's results (its evaluations at every size included) are also
#              copied to DIR/<ID>-s<SEED>/, and runs found there are restored, not trained
#              (experiments/grid_runs.sh)
#
# Resumable: a finished run (eval.json present) is skipped, an interrupted one resumes from its
# newest checkpoint; an evaluation already written is not made again. The table is rebuilt from
# whatever has finished.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-runs/are}
covey=${COVEY:-$root/build/covey}
jobs=${JOBS:-2}
seeds=${SEEDS:-0 1 2}
rows=${ROWS:-*}
steps=${STEPS:-}
# shellcheck source=experiments/grid_runs.sh
source "$here/../grid_runs.sh"
check_study_tools

jobs_file=$(mktemp)
trap 'rm -f "$jobs_file"' EXIT
declare -A sizes_of=()
while IFS='|' read -r id config sizes overrides; do
  id=$(trim "$id")
  if [[ -z "$id" || "$id" == \#* ]]; then continue; fi
  # shellcheck disable=SC2053
  [[ "$id" == $rows ]] || continue
  config=$(trim "$config")
  sizes_of[$id]=$(trim "$sizes")
  sets=""
  [ -n "$steps" ] && sets="--set train.total_env_steps=$steps"
  for o in $overrides; do sets="$sets --set $o"; done
  for s in $seeds; do echo "$id|$root/configs/$config.toml|$s|$sets" >> "$jobs_file"; done
done < "$here/grid.txt"

status=0
run_grid_jobs "$jobs_file" "$jobs" || status=$?

# Each finished run's policy at every size of its row (restored from KEEP where it was kept).
declare -A all_sizes=()
for id in "${!sizes_of[@]}"; do
  for s in $seeds; do
    dir="$out/runs/$id-s$s"
    [ -f "$dir/eval.json" ] || continue
    for n in ${sizes_of[$id]}; do
      all_sizes[$n]=1
      f="$dir/eval-N$n.json"
      kept="${KEEP:-}/$id-s$s/eval-N$n.json"
      if [ ! -f "$f" ] && [ -n "${KEEP:-}" ] && [ -f "$kept" ]; then cp "$kept" "$f"; fi
      if [ ! -f "$f" ]; then
        "$covey" eval "$dir" --param N="$n" --episodes 1000 --out "$f.partial" > /dev/null &&
          mv "$f.partial" "$f" || { echo "run.sh: evaluating $id seed $s at N=$n failed" >&2; status=1; continue; }
      fi
      if [ -n "${KEEP:-}" ] && [ -d "$KEEP/$id-s$s" ] && [ ! -f "$kept" ]; then cp "$f" "$kept"; fi
    done
  done
done
# A uniform random team at each size, 1000 episodes.
for n in "${!all_sizes[@]}"; do
  f="$out/random-spread-N$n.json"
  [ -f "$f" ] && continue
  "$covey" eval --env mpe/simple_spread --param N="$n" --episodes 1000 --out "$f.partial" > /dev/null &&
    mv "$f.partial" "$f"
done
python3 "$here/table.py" "$here/grid.txt" "$out"
echo "results: $out/table.md, $out/table.csv, $out/curves.csv"
exit $status
