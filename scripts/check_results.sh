#!/usr/bin/env bash
# `make check-results`: re-makes one cheap row of each committed study with the study's own
# command and compares it with the committed table, so a change that moves a committed figure is
# seen at once. Each check prints "same" (the figure to the table's digits) or the table's figure,
# today's and their difference; the script exits 1 when any differs.
#
#   scripts/check_results.sh BUILD_DIR [CHECK ...]      (default: every check below)
#   OUT=runs/check-results (kept: a check whose output is there is only re-compared)
#
# A figure that differs is not a failure of the code: it says the committed table no longer
# describes it. Re-make the table with its command (docs/results/*.md name them) and commit it.
set -uo pipefail

build=${1:?usage: scripts/check_results.sh BUILD_DIR [CHECK ...]}
shift
covey=$(cd "$(dirname "$build/covey")" && pwd)/covey
root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT:-runs/check-results}
mkdir -p "$out"
out=$(cd "$out" && pwd)
[[ -x $covey ]] || { echo "check_results.sh: $covey not built (make build)" >&2; exit 2; }

# compare NAME TABLE_FIGURE NOW_FIGURE DIGITS: prints the verdict, returns 1 when they differ at
# the table's DIGITS decimals.
compare() {
  local name=$1 table=$2 now=$3 digits=$4
  if [[ -z $now ]]; then
    printf '  %-58s table %s, now: no figure (see %s)\n' "$name" "$table" "$out"
    return 1
  fi
  local a b
  a=$(printf "%.${digits}f" "$table")
  b=$(printf "%.${digits}f" "$now")
  if [[ $a == "$b" ]]; then
    printf '  %-58s same (%s)\n' "$name" "$a"
    return 0
  fi
  printf '  %-58s table %s, now %s (difference %s)\n' "$name" "$a" "$b" \
    "$(awk -v x="$now" -v y="$table" "BEGIN { printf \"%+.${digits}f\", x - y }")"
  return 1
}

# The networked-control study (docs/results/cacc_networked.md): row catchup-4-none-ia2c, seed 0,
# its evaluation on the reference's 50 seeds at 96k env-steps (the curve the study commits), from a
# 192k-step run of the study's script (nothing in that row's config depends on the run's length).
check_cacc_study() {
  local row=catchup-4-none-ia2c
  local dir="$out/cacc_networked"
  if ! grep -q "^$row,0,96000," "$dir/curves.csv" 2>/dev/null; then
    ROWS=$row SEEDS=0 STEPS=192000 JOBS=1 COVEY=$covey "$root/experiments/cacc_networked/run.sh" "$dir" \
      > "$out/cacc_networked.log" 2>&1
  fi
  local table now
  table=$(awk -F, -v r="$row" '$1 == r && $2 == 0 && $3 == 96000 { print $4 }' \
    "$root/docs/results/cacc_networked_curves.csv")
  now=$(awk -F, -v r="$row" '$1 == r && $2 == 0 && $3 == 96000 { print $4 }' "$dir/curves.csv" 2>/dev/null)
  compare "cacc_networked $row seed 0, R_bar at 96k env-steps" "$table" "$now" 6
}

# The learning checks (docs/results/learning_checks.md), MPE: MAPPO simple_speaker_listener seed
# 0 (the cheapest check: about 0.4M env-steps), trained as scripts/check_learning.sh trains it.
check_mpe_learning() {
  local dir="$out/mappo_simple_speaker_listener-seed0"
  if [[ ! -f $dir/eval.json ]]; then
    rm -rf "$dir"
    "$covey" train "$root/configs/mappo_simple_speaker_listener.toml" --run-dir "$dir" --set seed=0 \
      --set train.total_env_steps=5000000 --set train.stop_at_return=-12.0 --set train.eval_every=100000 \
      --set train.eval_episodes=1000 --set train.final_eval_episodes=1000 --set train.torch_threads=1 --quiet \
      > "$out/mappo_simple_speaker_listener.log" 2>&1
  fi
  local table now
  # "| MAPPO simple_speaker_listener | -12.0 | -10.27 (0.4M) | ..." : seed 0's figure.
  # The first table naming the check holds the current figures (older ones follow it).
  table=$(awk -F'|' '$2 ~ /MAPPO simple_speaker_listener/ { split($4, f, " "); print f[1]; exit }' \
    "$root/docs/results/learning_checks.md")
  # The team return: the mean over groups of each group's mean return (eval.json, one key a line).
  now=$(awk '/"return_mean":/ { gsub(/[ ,]/, "", $2); s += $2; n += 1 } END { if (n) printf "%.6f", s / n }' \
    "$dir/eval.json" 2>/dev/null)
  compare "learning check mappo_simple_speaker_listener seed 0" "$table" "$now" 2
}

check_rescue_learning() {
  local dir="$out/iql_rescue_grid-seed0"
  if [[ ! -f $dir/eval.json ]]; then
    rm -rf "$dir"
    "$covey" train "$root/configs/iql_rescue_grid.toml" --run-dir "$dir" --set seed=0 \
      --set train.final_eval_episodes=1000 --set train.torch_threads=1 --quiet > "$out/iql_rescue_grid.log" 2>&1
  fi
  local table now
  # "| 0 | 86.37 [85.73, 87.01] | 2.26 | ..." under "### The rescue study's team": seed 0's cells.
  table=$(awk -F'|' '/^### The rescue study/ { on = 1 } on && $2 ~ /^ 0 $/ { split($3, f, " "); print f[1]; exit }' \
    "$root/docs/results/learning_checks.md")
  now=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["metrics"]["cells_explored"]["mean"])' \
    "$dir/eval.json" 2>/dev/null)
  compare "learning check iql_rescue_grid seed 0 (cells explored)" "$table" "$now" 2
}

checks=(cacc_study mpe_learning rescue_learning)
wanted=("$@")
[[ ${#wanted[@]} -eq 0 ]] && wanted=("${checks[@]}")
differ=0
echo "committed results, one cheap row each (outputs in $out):"
for c in "${wanted[@]}"; do
  if ! declare -F "check_$c" > /dev/null; then
    echo "check_results.sh: unknown check '$c' (checks: ${checks[*]})" >&2
    exit 2
  fi
  "check_$c" || differ=$((differ + 1))
done
if [[ $differ -gt 0 ]]; then
  echo "$differ committed figure(s) no longer reproduce: re-make their tables with their commands"
  exit 1
fi
echo "every checked figure reproduces"
