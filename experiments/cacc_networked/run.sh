#!/bin/bash
# The networked-control study: every row of grid.txt, 3 seeds, 500k env-steps per run, evaluated
# greedily on the reference's 50 seeds; then table.md, table.csv and curves.csv in OUT.
#
#   experiments/cacc_networked/run.sh [OUT]          (default OUT: runs/cacc_networked)
#   ROWS='slowdown-4-*' experiments/cacc_networked/run.sh     only rows matching a glob
#   JOBS=2 SEEDS="0 1 2" STEPS=500000 COVEY=build/covey   the defaults
#   KEEP=DIR   each finished run's results are also copied to DIR/<ID>-s<SEED>/, and runs found
#              there are restored, not trained (experiments/grid_runs.sh)
#
# Resumable: a finished run (eval.json present) is skipped, an interrupted one resumes from its
# newest checkpoint, so the grid can run in parts (by ROWS, or by stopping and starting again).
# The table is rebuilt from whatever runs have finished.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-runs/cacc_networked}
covey=${COVEY:-$root/build/covey}
jobs=${JOBS:-2}
seeds=${SEEDS:-0 1 2}
steps=${STEPS:-500000}
rows=${ROWS:-*}
# shellcheck source=experiments/grid_runs.sh
source "$here/../grid_runs.sh"
check_study_tools

jobs_file=$(mktemp)
trap 'rm -f "$jobs_file"' EXIT
while IFS='|' read -r id scenario vehicles algo params; do
  id=$(trim "$id")
  if [[ -z "$id" || "$id" == \#* ]]; then continue; fi
  # shellcheck disable=SC2053
  [[ "$id" == $rows ]] || continue
  scenario=$(trim "$scenario"); vehicles=$(trim "$vehicles"); algo=$(trim "$algo")
  sets="--set env.params.n_vehicle=$vehicles --set train.total_env_steps=$steps --set train.checkpoint_every=96000"
  for p in $params; do sets="$sets --set env.params.$p"; done
  if [ "$algo" = consensusnet ]; then sets="$sets --set algo_params.consensus_channel=clean"; fi
  sets="$sets --set algo_params.critic_channel=clean"
  # The study scores each run's last policy, its evaluations during training on the reference's
  # seeds (its table predates the configs' policy selection; docs/results/cacc_networked.md).
  sets="$sets --set train.select_policy=last --set train.validation_seeds_from=-1"
  for s in $seeds; do
    echo "$id|$root/configs/${algo}_${scenario}.toml|$s|$sets" >> "$jobs_file"
  done
done < "$here/grid.txt"

status=0
run_grid_jobs "$jobs_file" "$jobs" || status=$?

# Baselines: the random policy and the best constant action on the same 50 seeds.
for scenario in catchup slowdown; do
  for vehicles in 4 8; do
    for policy in random 3; do
      f="$out/baseline-$scenario-$vehicles-$policy.json"
      [ -f "$f" ] && continue
      action=(); [ "$policy" = random ] || action=(--action "$policy")
      "$covey" rollout --env "cacc/$scenario" --param n_vehicle="$vehicles" --param reference_seeding=true \
        --episode-seeds 2000:2500:10 "${action[@]}" --json > "$f.partial" && mv "$f.partial" "$f"
    done
  done
done
python3 "$here/table.py" "$here/grid.txt" "$out"
echo "results: $out/table.md, $out/table.csv, $out/curves.csv"
exit $status
