#!/usr/bin/env bash
# experiments/grid_runs.sh, the studies' shared runner, against a stand-in for covey train that
# writes what a finished run leaves (config.toml, a checkpoint, metrics.csv, eval.json) and logs
# each call: runs are trained once, finished ones skipped, KEEP copies each finished run's files
# whole and restores them on another output folder without training, and a failed run is neither
# counted finished nor kept.
#
# usage: tests/scripts/grid_runs_test.sh SOURCE_DIR
set -uo pipefail
src=${1:?usage: grid_runs_test.sh SOURCE_DIR}
# shellcheck source=tests/scripts/checks.sh
source "$src/tests/scripts/checks.sh"

cat > "$work/covey" <<'FAKE'
#!/usr/bin/env bash
# covey train CONFIG --set seed=S ... --run-dir DIR | covey train --resume DIR
echo "$*" >> "$(dirname "$0")/calls.log"
dir="" seed=""
while [ $# -gt 0 ]; do
  case $1 in
    --run-dir|--resume) dir=$2; shift ;;
    seed=*) seed=${1#seed=} ;;
  esac
  shift
done
[ "$seed" = 9 ] && exit 1
mkdir -p "$dir/checkpoints/1000"
echo "seed = $seed" > "$dir/config.toml"
printf 'env_steps,eval_return/agent\n1000,-%s.5\n' "$seed" > "$dir/metrics.csv"
echo "{\"seed\": $seed}" > "$dir/eval.json"
FAKE
chmod +x "$work/covey"
calls() { [ -f "$work/calls.log" ] && wc -l < "$work/calls.log" || echo 0; }

# shellcheck source=experiments/grid_runs.sh
source "$src/experiments/grid_runs.sh"
covey=$work/covey
printf 'row|cfg.toml|0|\nrow|cfg.toml|1|\n' > "$work/jobs"

out=$work/a
check_study_tools
KEEP=$work/kept run_grid_jobs "$work/jobs" 2 > /dev/null
check "each run trains once" '[ "$(calls)" = 2 ]'
check "a finished run is kept with its table's files" \
  '[ -f "$work/kept/row-s0/eval.json" ] && [ -f "$work/kept/row-s0/metrics.csv" ] && [ -f "$work/kept/row-s1/eval.json" ]'
check "the checkpoints stay out of the kept results" '[ ! -e "$work/kept/row-s0/checkpoints" ]'
check "no half-copied folder is left" '! compgen -G "$work/kept/*.partial" > /dev/null'

KEEP=$work/kept run_grid_jobs "$work/jobs" 2 > /dev/null
check "a finished run is skipped" '[ "$(calls)" = 2 ]'

out=$work/b
check_study_tools
KEEP=$work/kept run_grid_jobs "$work/jobs" 1 > "$work/restore.log"
check "kept runs are restored on another output folder without training" '[ "$(calls)" = 2 ]'
check "a restored run has its files" \
  'cmp -s "$work/kept/row-s1/eval.json" "$work/b/runs/row-s1/eval.json" && cmp -s "$work/kept/row-s1/metrics.csv" "$work/b/runs/row-s1/metrics.csv"'
check "restoring says so" 'grep -q "restored: row seed 0" "$work/restore.log"'

rm -rf "$work/kept/row-s1"
out=$work/a
KEEP=$work/kept run_grid_jobs "$work/jobs" 1 > /dev/null
check "a run finished before KEEP was set is kept when the study is run again" \
  '[ -f "$work/kept/row-s1/eval.json" ] && [ "$(calls)" = 2 ]'

printf 'row|cfg.toml|9|\n' > "$work/failing"
KEEP=$work/kept run_grid_jobs "$work/failing" 1 > /dev/null 2> "$work/fail.log"
rc=$?
check "a failed run fails the grid" '[ $rc -ne 0 ] && grep -q "row seed 9 failed" "$work/fail.log"'
check "a failed run is not kept" '[ ! -e "$work/kept/row-s9" ]'

keep_files="eval.json metrics.csv episodes.csv"
printf 'row|cfg.toml|2|\n' > "$work/three"
KEEP=$work/kept run_grid_jobs "$work/three" 1 > /dev/null 2> "$work/keep_fail.log"
rc=$?
check "a run missing one of the kept files is not kept in part, and fails the grid" \
  '[ $rc -ne 0 ] && [ ! -e "$work/kept/row-s2" ] && [ ! -e "$work/kept/row-s2.partial" ] && grep -q "could not keep row seed 2" "$work/keep_fail.log"'

checks_done
