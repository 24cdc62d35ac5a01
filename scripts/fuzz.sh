#!/usr/bin/env bash
# `make fuzz`: runs each fuzz harness of BUILD_DIR (fuzz_<name>, fuzz/<name>_fuzz.cpp) for SECONDS
# (default 30), each from its corpus in BUILD_DIR/fuzz-corpus/<name>/: its seeds (the harness
# writes them: COVEY_FUZZ_SEEDS) and what earlier runs found, so a second call goes on from there.
# Per harness: a line with its executions, coverage and corpus size; an input that broke the
# contract is saved as BUILD_DIR/fuzz-artifacts/<name>/crash-* (reproduce: BUILD_DIR/fuzz_<name> FILE).
# Limits: 10 s an input (a hang), 2 GB resident, 1 GB in one allocation. Exit status 1 when any
# harness failed.
#
# FUZZ_JOBS harnesses run at a time (default 1; each is one process on one core), so that each
# still gets SECONDS.
#
# Usage: scripts/fuzz.sh BUILD_DIR [SECONDS] [HARNESS ...]
set -uo pipefail
build=${1:?usage: scripts/fuzz.sh BUILD_DIR [SECONDS] [HARNESS ...]}
seconds=${2:-30}
shift $(( $# >= 2 ? 2 : 1 ))
harnesses=("$@")
jobs=${FUZZ_JOBS:-1}
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: FUZZ_JOBS=$jobs must be a positive integer" >&2; exit 2; }
if [[ ${#harnesses[@]} -eq 0 ]]; then
  for f in "$build"/fuzz_*; do [[ -x $f ]] && harnesses+=("${f##*/fuzz_}"); done
fi
[[ ${#harnesses[@]} -gt 0 ]] || { echo "fuzz.sh: no fuzz_* harness in $build (make fuzz builds them)" >&2; exit 2; }

# One harness: its corpus seeded, then the run; its table line in $build/fuzz-NAME.result.
fuzz_one() {
  local name=$1 bin="$build/fuzz_$1"
  local corpus="$build/fuzz-corpus/$name" artifacts="$build/fuzz-artifacts/$name" log="$build/fuzz-$name.log"
  mkdir -p "$corpus" "$artifacts"
  COVEY_FUZZ_SEEDS="$corpus" "$bin" -runs=0 "$corpus" > /dev/null 2>&1
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" > "$log" 2>&1
  local rc=$? result=ok
  local done_line runs cov ft size
  done_line=$(grep -E '^#[0-9]+[[:space:]].* cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  runs=$(grep -E '^stat::number_of_executed_units:' "$log" | awk '{print $2}')
  cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$done_line")
  ft=$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$done_line")
  size=$(find "$corpus" -type f | wc -l)
  [[ $rc -eq 0 ]] || result="FAILED (rc $rc, see $log)"
  printf '%-16s %12s %10s %10s %8s  %s\n' "$name" "${runs:-?}" "${cov:-?}" "${ft:-?}" "$size" "$result" > "$build/fuzz-$name.result"
}

status=0
running=0
for name in "${harnesses[@]}"; do
  [[ -x "$build/fuzz_$name" ]] || { echo "fuzz.sh: $build/fuzz_$name not built" >&2; status=1; continue; }
  rm -f "$build/fuzz-$name.result"
  if (( running >= jobs )); then wait -n; running=$((running - 1)); fi
  fuzz_one "$name" &
  running=$((running + 1))
done
wait
printf '%-16s %12s %10s %10s %8s  %s\n' harness executions coverage features corpus result
for name in "${harnesses[@]}"; do
  f="$build/fuzz-$name.result"
  [[ -f $f ]] || continue
  cat "$f"
  grep -q ' ok$' "$f" || status=1
done
exit $status
