# Shared by the studies' run.sh (sourced, not run): the checks every study makes, the trimming of
# grid.txt cells, and the resumable runs of a jobs file.
#
# A study sets `out` (its output folder) and `covey` (the binary), calls check_study_tools, writes
# one line per run, "ID|CONFIG|SEED|--set ... overrides", to a jobs file, and calls
# run_grid_jobs FILE JOBS. Each run trains into $out/runs/<ID>-s<SEED> (its output in
# <ID>-s<SEED>.log): a finished run (eval.json present) is skipped, an interrupted one resumes
# from its newest checkpoint, and one interrupted before its first checkpoint starts again.
# run_grid_jobs returns non-zero when a run failed.
#
# KEEP=DIR (optional) keeps a study's results apart from its checkpoints: the files its table reads
# from each finished run (`keep_files`, which a study may set; eval.json and metrics.csv unless it
# does) are copied to DIR/<ID>-s<SEED>/, and a run that DIR holds but $out does not is restored
# from there instead of trained. Committed, DIR carries a study too long for one machine's life to
# another machine, where it goes on with the runs still missing. A kept run stands for its grid
# row as it was when it ran: delete it when the row changes.

check_study_tools() {
  [ -x "$covey" ] || { echo "run.sh: $covey not built (make build)" >&2; exit 2; }
  command -v python3 > /dev/null || { echo "run.sh: the table needs python3 (apt-get install python3)" >&2; exit 2; }
  mkdir -p "$out/runs"
}

trim() { local s=$1; s=${s#"${s%%[![:space:]]*}"}; echo "${s%"${s##*[![:space:]]}"}"; }

# keep_run DIR NAME: copies DIR's $keep_files to $keep/NAME, all of them or none.
keep_run() {
  [ -n "${keep:-}" ] || return 0
  [ -f "$keep/$2/eval.json" ] && return 0
  rm -rf "$keep/$2.partial"
  mkdir -p "$keep/$2.partial"
  local f
  for f in $keep_files; do cp "$1/$f" "$keep/$2.partial/" || { rm -rf "$keep/$2.partial"; return 1; }; done
  mv "$keep/$2.partial" "$keep/$2"
}

# restore_run DIR NAME: DIR gets $keep/NAME's files, eval.json last (it marks the run finished).
restore_run() {
  mkdir -p "$1"
  local f
  for f in $keep_files; do [ "$f" = eval.json ] || cp "$keep/$2/$f" "$1/$f" || return 1; done
  cp "$keep/$2/eval.json" "$1/eval.json.partial" && mv "$1/eval.json.partial" "$1/eval.json"
}

run_one() {
  IFS='|' read -r id config seed sets <<< "$1"
  dir="$out/runs/$id-s$seed"
  if [ ! -f "$dir/eval.json" ] && [ -n "${keep:-}" ] && [ -f "$keep/$id-s$seed/eval.json" ]; then
    restore_run "$dir" "$id-s$seed" || { echo "run.sh: could not restore $id seed $seed from $keep" >&2; return 1; }
    echo "restored: $id seed $seed"
  fi
  if [ -f "$dir/eval.json" ]; then keep_run "$dir" "$id-s$seed"; return 0; fi
  if [ -d "$dir" ] && ! compgen -G "$dir/checkpoints/*" > /dev/null; then rm -rf "$dir"; fi
  if [ -f "$dir/config.toml" ]; then
    "$covey" train --resume "$dir" > "$dir.log" 2>&1 || { echo "run.sh: $id seed $seed failed (see $dir.log)" >&2; return 1; }
  else
    # shellcheck disable=SC2086
    "$covey" train "$config" --set seed="$seed" $sets --run-dir "$dir" > "$dir.log" 2>&1 ||
      { echo "run.sh: $id seed $seed failed (see $dir.log)" >&2; return 1; }
  fi
  keep_run "$dir" "$id-s$seed" || { echo "run.sh: could not keep $id seed $seed in $keep" >&2; return 1; }
  echo "done: $id seed $seed"
}

run_grid_jobs() {
  keep=${KEEP:-}
  keep_files=${keep_files:-eval.json metrics.csv}
  export -f run_one keep_run restore_run
  export out covey keep keep_files
  xargs -P "$2" -I{} bash -c 'run_one "$@"' _ {} < "$1"
}
