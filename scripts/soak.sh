#!/usr/bin/env bash
# `make soak`: two long training runs side by side, watched for leaks. MAPPO on mpe/simple_spread
# (configs/mappo_simple_spread.toml) and NetIA2C on the CACC catch-up platoon
# (configs/net_ia2c_catchup.toml) each train for SOAK_SECONDS with their configs' evaluations, a
# checkpoint about every minute (three kept, older ones deleted) and a budget no run reaches. Every
# SAMPLE_SECONDS the script records each process's resident memory (VmRSS), its open file
# descriptors, the checkpoints written so far and the env-steps of metrics.csv's last row; at the
# end it stops both runs.
#
# A run passes when, after WARMUP_SECONDS, its resident memory never exceeds the warm-up sample's
# by more than 5% and its open file descriptors never exceed the warm-up sample's by more than 4 (a
# checkpoint being written holds a few). OUT/summary.md holds the table (memory at warm-up and at
# the end, the largest after warm-up, descriptors, checkpoints, env-steps); OUT/<run>/memory.csv
# the samples. Exit status 1 when a run fails or dies, 2 on bad arguments.
#
# Usage: scripts/soak.sh BUILD_DIR [OUT]   (default OUT: runs/soak)
#   SOAK_SECONDS=3600 SAMPLE_SECONDS=60 WARMUP_SECONDS=300   the defaults
set -uo pipefail

build=${1:?usage: scripts/soak.sh BUILD_DIR [OUT]}
out=${2:-runs/soak}
covey="$build/covey"
soak_s=${SOAK_SECONDS:-3600}
sample_s=${SAMPLE_SECONDS:-60}
warmup_s=${WARMUP_SECONDS:-300}
for v in soak_s sample_s warmup_s; do
  if ! [[ "${!v}" =~ ^[0-9]+$ ]] || [ "${!v}" -le 0 ]; then
    echo "soak: ${v%_s} seconds must be a positive whole number, got '${!v}'" >&2
    exit 2
  fi
done
if [ "$warmup_s" -ge "$soak_s" ]; then
  echo "soak: WARMUP_SECONDS ($warmup_s) must be shorter than SOAK_SECONDS ($soak_s)" >&2
  exit 2
fi
[ -x "$covey" ] || { echo "soak: no covey program at $covey (build first)" >&2; exit 2; }

# name | config | settings: a budget no run reaches, a stop no evaluation meets, and a checkpoint
# about once a minute at each run's speed on one core (MAPPO about 15k env-steps/s, NetIA2C 3k).
runs=(
  "mappo_simple_spread|configs/mappo_simple_spread.toml|--set train.checkpoint_every=1000000"
  "net_ia2c_catchup|configs/net_ia2c_catchup.toml|--set train.checkpoint_every=200000"
)
common=(--set train.total_env_steps=1000000000000 --set train.stop_at_return=1e300
        --set train.keep_checkpoints=3 --set train.torch_threads=1 --quiet)

mkdir -p "$out"
rm -f "$out/summary.md"
pids=()
for r in "${runs[@]}"; do
  IFS='|' read -r name config sets <<< "$r"
  rm -rf "${out:?}/$name"  # an earlier soak's run: each soak starts fresh
  mkdir -p "$out/$name"
  # shellcheck disable=SC2086
  "$covey" train "$config" "${common[@]}" $sets --run-dir "$out/$name/run" > "$out/$name/train.log" 2>&1 &
  pids+=($!)
  echo "seconds,rss_kib,fds,checkpoints_written,env_steps" > "$out/$name/memory.csv"
done
stop_all() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done; wait 2> /dev/null; }
trap 'stop_all; exit 1' INT TERM

# The env-steps of a run's metrics.csv's last row (0 before its first).
last_steps() { tail -n 1 "$1/metrics.csv" 2> /dev/null | awk -F, '$1 ~ /^[0-9]+$/ {n = $1} END {print n + 0}'; }

declare -A seen  # "<run>/<checkpoint>" for each checkpoint seen, so deleted ones still count
start=$(date +%s)
status=0
while :; do
  elapsed=$(( $(date +%s) - start ))
  for i in "${!runs[@]}"; do
    name=${runs[$i]%%|*}
    pid=${pids[$i]}
    run="$out/$name/run"
    if ! kill -0 "$pid" 2> /dev/null; then
      echo "soak: $name stopped after ${elapsed}s (see $out/$name/train.log)" >&2
      stop_all
      exit 1
    fi
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status")
    fds=$(ls "/proc/$pid/fd" | wc -l)
    for c in "$run"/checkpoints/*/; do
      c=$(basename "$c")
      [[ "$c" =~ ^[0-9]+$ ]] && seen["$name/$c"]=1  # digits: a whole checkpoint (not best/)
    done
    written=0
    for k in "${!seen[@]}"; do [[ "$k" == "$name/"* ]] && written=$((written + 1)); done
    echo "$elapsed,$rss,$fds,$written,$(last_steps "$run")" >> "$out/$name/memory.csv"
  done
  [ "$elapsed" -ge "$soak_s" ] && break
  sleep "$sample_s"
done
stop_all
trap - INT TERM

{
  echo "| run | minutes | RSS at warm-up (MiB, ${warmup_s} s) | RSS at the end (MiB) | largest after warm-up (MiB) | growth | open fds (warm-up / largest after) | checkpoints written | env-steps | verdict |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
} > "$out/summary.md"
for r in "${runs[@]}"; do
  name=${r%%|*}
  line=$(awk -F, -v w="$warmup_s" -v name="$name" '
    NR == 1 { next }
    { t = $1; rss = $2; fd = $3; ck = $4; st = $5 }
    !have && t >= w { have = 1; rss0 = rss; fd0 = fd }
    have { if (rss > rssmax) rssmax = rss; if (fd > fdmax) fdmax = fd }
    END {
      if (!have) { printf "| %s | %.1f | no sample after warm-up | | | | | %d | %d | fail |\n", name, t / 60, ck, st; exit 1 }
      growth = (rssmax - rss0) / rss0
      ok = growth <= 0.05 && fdmax <= fd0 + 4
      printf "| %s | %.1f | %.1f | %.1f | %.1f | %+.1f%% | %d / %d | %d | %d | %s |\n",
             name, t / 60, rss0 / 1024, rss / 1024, rssmax / 1024, 100 * growth, fd0, fdmax, ck, st, ok ? "pass" : "fail"
      exit ok ? 0 : 1
    }' "$out/$name/memory.csv") || status=1
  echo "$line" >> "$out/summary.md"
done
cat "$out/summary.md"
echo "soak: samples in $out/<run>/memory.csv, table in $out/summary.md"
exit $status
