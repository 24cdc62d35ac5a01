# Shared by the studies' run.sh (sourced, not run): the checks every study makes, the trimming of
# grid.txt cells, and the resumable runs of a jobs file.
#
# A study sets `out` (its output folder) and `covey` (the binary), calls check_study_tools, writes
# one line per run, "ID|CONFIG|SEED|--set ... overrides", to a jobs file, and calls
# run_grid_jobs FILE JOBS. Each run trains into $out/runs/<ID>-s<SEED> (its output in
# <ID>-s<SEED>.log): a finished run (eval.json present) is skipped, an interrupted one resumes
# from its newest checkpoint, and one interrupted before its first checkpoint starts again.
# run_grid_jobs returns non-zero when a run failed.

check_study_tools() {
  [ -x "$covey" ] || { echo "run.sh: $covey not built (make build)" >&2; exit 2; }
  command -v python3 > /dev/null || { echo "run.sh: the table needs python3 (apt-get install python3)" >&2; exit 2; }
  mkdir -p "$out/runs"
}

trim() { local s=$1; s=${s#"${s%%[![:space:]]*}"}; echo "${s%"${s##*[![:space:]]}"}"; }

run_one() {
  IFS='|' read -r id config seed sets <<< "$1"
  dir="$out/runs/$id-s$seed"
  if [ -f "$dir/eval.json" ]; then return 0; fi
  if [ -d "$dir" ] && ! compgen -G "$dir/checkpoints/*" > /dev/null; then rm -rf "$dir"; fi
  if [ -f "$dir/config.toml" ]; then
    "$covey" train --resume "$dir" > "$dir.log" 2>&1 || { echo "run.sh: $id seed $seed failed (see $dir.log)" >&2; return 1; }
  else
    # shellcheck disable=SC2086
    "$covey" train "$config" --set seed="$seed" $sets --run-dir "$dir" > "$dir.log" 2>&1 ||
      { echo "run.sh: $id seed $seed failed (see $dir.log)" >&2; return 1; }
  fi
  echo "done: $id seed $seed"
}

run_grid_jobs() {
  export -f run_one
  export out covey
  xargs -P "$2" -I{} bash -c 'run_one "$@"' _ {} < "$1"
}
