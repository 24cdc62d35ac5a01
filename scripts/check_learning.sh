#!/usr/bin/env bash
# `make check-learning`: the learning thresholds of the on-policy and off-policy families on MPE,
# of the rescue study's DQN team, of the drive scenarios and of a set encoder on another team
# size, each on 3 seeds.
#
# Each check trains configs/<check>.toml with one seed into runs/check-learning/<check>-seed<S>/,
# evaluating greedily over 1000 episodes every 100k env-steps and stopping once that evaluation
# reaches the threshold or the budget is spent; the final evaluation (the same 1000 episodes, so
# the same figure when it stopped at the threshold) is scored. A run that passed or spent its
# budget is only re-reported; any other (interrupted, or stopped short) resumes from its newest
# checkpoint. The checks against a random team (below) train their config as it is instead.
# Delete runs/check-learning/ to start over. Runs go $JOBS at a time (default: one per
# core), each on one thread; a run's output is in its directory's train.log.
#
# Usage: [JOBS=N] [SEEDS="0 1 2"] scripts/check_learning.sh BUILD_DIR [CHECK ...]   (default: every check below)
set -uo pipefail

build=${1:?usage: scripts/check_learning.sh BUILD_DIR [CHECK ...]}
shift
covey="$build/covey"
root=runs/check-learning
jobs=${JOBS:-$(nproc)}
mkdir -p "$root"

# check  required  budget  (per-agent greedy return, env-steps)
checks=(
  "mappo_simple_spread -12.0 10000000"
  "ippo_simple_spread -12.0 10000000"
  "ia2c_simple_spread -14.0 10000000"
  "maa2c_simple_spread -14.0 10000000"
  "mappo_simple_speaker_listener -12.0 5000000"
  "qmix_simple_spread -14.0 2000000"
  "vdn_simple_spread -14.0 2000000"
  "iql_simple_spread -15.0 2000000"
  "coma_simple_spread -20.0 2000000"
  "qmix_simple_speaker_listener -12.0 2000000"
  "matd3_simple_spread -14.5 2000000"
  "masac_simple_spread -14.5 2000000"
  "maddpg_simple_spread -15.5 2000000"
  "mad4pg_simple_spread -15.5 2000000"
)
# Checks against a scripted side: the learned GROUP of CHECK must beat the env's scripted GROUP
# playing against the same opponents (covey eval --env ENV --param PARAMS --policy POLICIES, 1000
# episodes): its return at least RATIO times theirs, its 95% interval above theirs, and, where
# METRIC is not '-', that episode metric's mean at least MIN. Training stops at the first
# evaluation whose return clears both return conditions with room (the interval's half-width
# above theirs) and STOP, the least return at which the metric's condition can hold ('-': none):
# on simple_tag every tag pays each adversary 10, so 2 tags need 20.
# check  group  ratio  metric  min  stop  budget  env  params  scripted policies (the baseline team)
scripted_checks=(
  "maddpg_simple_tag adversary 1.5 tags 2 20 2000000 mpe/simple_tag continuous_actions=true adversary=scripted:chase,agent=scripted:flee"
  "maddpg_simple_adversary agent 1.0 - - - 2000000 mpe/simple_adversary continuous_actions=true adversary=scripted:centroid_landmark,agent=scripted:goal"
)
# Checks against a random team: CHECK's config is trained as it is (its own budget, no stopping
# on a return), and its final greedy evaluation (1000 episodes) must reach RATIO times the mean of
# METRIC of a uniform random team on the same env (covey rollout --env ENV --param PARAMS, 1000
# episodes) and a mean of AT_LEAST_METRIC of at least MIN; GOAL_METRIC at GOAL or more is reported
# as the goal, not required.
# check  metric  ratio  at_least_metric  min  goal_metric  goal  env  params
random_checks=(
  "iql_rescue_grid cells_explored 2.0 exploration_rate 0.5 converged 0.2 rescue/grid agents=3,share_maps=true"
  "ippo_drive_intersection success_rate 2.0 success_rate 0.5 success_rate 0.72 drive/intersection"
  "ippo_drive_roundabout success_rate 2.0 success_rate 0.475 success_rate 0.69 drive/roundabout"
  "ippo_drive_bottleneck success_rate 2.0 success_rate 0.16 success_rate 0.23 drive/bottleneck"
)
# Checks on another team size: CHECK's config is trained as it is, and its final policy,
# evaluated unchanged with PARAMS (covey eval --param, 1000 episodes), must beat a uniform random
# team there (covey eval --env ENV with PARAMS): GROUP's return higher, the 95% intervals apart.
# check  group  env  params
size_checks=(
  "mappo_are_simple_spread agent mpe/simple_spread N=6"
)
seeds=(${SEEDS:-0 1 2})

wanted=("$@")
selected() {
  [[ ${#wanted[@]} -eq 0 ]] && return 0
  local w
  for w in "${wanted[@]}"; do [[ $w == "$1" ]] && return 0; done
  return 1
}

# score EVAL_JSON REQUIRED: prints "TEAM_RETURN PASS|FAIL ENV_STEPS". The team return is the mean
# over groups of each group's mean return (eval.json holds one key a line).
score() {
  awk -v required="$2" '
    /"return_mean":/ { gsub(/[ ,]/, "", $2); sum += $2; n += 1 }
    /"env_steps":/ { gsub(/[ ,]/, "", $2); steps = $2 }
    END { team = sum / n; printf "%.3f %s %s\n", team, (team >= required ? "PASS" : "FAIL"), steps }' "$1"
}

# run_check NAME SEED REQUIRED BUDGET [GROUP]: trains (or resumes) one run until its evaluation's
# return (GROUP's, else the team's) reaches REQUIRED or the budget is spent; output to train.log.
run_check() {
  local name=$1 seed=$2 required=$3 budget=$4 group=${5:-}
  local dir="$root/$name-seed$seed"
  local common=(--set train.total_env_steps="$budget" --set train.stop_at_return="$required"
                --set train.eval_every=100000 --set train.eval_episodes=1000
                --set train.final_eval_episodes=1000 --set train.torch_threads=1 --quiet)
  if [[ -f $dir/eval.json ]]; then
    local verdict steps
    read -r _ verdict steps <<<"$(score "$dir/eval.json" "$required")"
    if [[ -n $group ]]; then
      verdict=$(python3 -c 'import json, sys; e = json.load(open(sys.argv[1]))
print("PASS" if e["groups"][sys.argv[2]]["return_mean"] >= float(sys.argv[3]) else "FAIL")' "$dir/eval.json" "$group" "$required")
    fi
    [[ $verdict == PASS || $steps -ge $budget ]] && return 0
    rm "$dir/eval.json"
  fi
  train_run "$dir" "$name" "$seed" "${common[@]}"
}

# train_run DIR NAME SEED ARGS...: resumes DIR from its newest checkpoint, or trains
# configs/NAME.toml with SEED into it afresh; ARGS go to covey train either way.
train_run() {
  local dir=$1 name=$2 seed=$3
  shift 3
  if [[ -d $dir/checkpoints ]] && ls "$dir/checkpoints" | grep -q '^[0-9]'; then
    echo "resuming $dir"
    "$covey" train --resume "$dir" "$@" >>"$dir/train.log" 2>&1
  else
    echo "training $dir"
    rm -rf "$dir"
    mkdir -p "$dir"
    "$covey" train "configs/$name.toml" --run-dir "$dir" --set seed="$seed" "$@" >"$dir/train.log.tmp" 2>&1
    local rc=$?
    mv "$dir/train.log.tmp" "$dir/train.log"
    return $rc
  fi
}

# run_as_shipped NAME SEED: trains configs/NAME.toml as it is (one thread, a 1000-episode final
# evaluation) unless its run has its evaluation.
run_as_shipped() {
  local dir="$root/$1-seed$2"
  [[ -f $dir/eval.json ]] && return 0
  train_run "$dir" "$1" "$2" --set train.final_eval_episodes=1000 --set train.torch_threads=1 --quiet
}

# random_baseline CHECK ENV PARAMS: a uniform random team's 1000 episodes, $root/CHECK-random.json.
random_baseline() {
  local file="$root/$1-random.json" args=() p
  [[ -f $file ]] && return 0
  for p in ${3//,/ }; do args+=(--param "$p"); done
  "$covey" rollout --env "$2" "${args[@]}" --episodes 1000 --json >"$file.tmp" && mv "$file.tmp" "$file"
}

# random_score LEARNED_JSON RANDOM_JSON METRIC RATIO AT_LEAST_METRIC MIN GOAL_METRIC GOAL: prints
# "VALUE PASS|FAIL DETAIL".
random_score() {
  python3 - "$@" <<'PY'
import json, sys
learned, random, metric, ratio, at_least, least, goal_metric, goal = sys.argv[1:9]
e = json.load(open(learned))['metrics']
r = json.load(open(random))['metrics']
value, base = e[metric]['mean'], r[metric]['mean']
ok = value >= float(ratio) * base and e[at_least]['mean'] >= float(least)
g = e[goal_metric]['mean']
lo, hi = e[metric]['ci95']
print(f"{value:.3f} {'PASS' if ok else 'FAIL'} [{lo:.3f}, {hi:.3f}] vs random {base:.3f} (required {ratio}x), "
      f"{at_least} {e[at_least]['mean']:.3f} (at least {least}), goal {goal_metric} {g:.3f} "
      f"({'met' if g >= float(goal) else 'not met'}: {goal})")
PY
}

# baseline CHECK ENV PARAMS POLICIES: the scripted team's evaluation, $root/CHECK-scripted.json.
baseline() {
  local file="$root/$1-scripted.json" args=() p
  [[ -f $file ]] && return 0
  for p in ${3//,/ }; do args+=(--param "$p"); done
  for p in ${4//,/ }; do args+=(--policy "$p"); done
  "$covey" eval --env "$2" "${args[@]}" --episodes 1000 --out "$file.tmp" >/dev/null && mv "$file.tmp" "$file"
}

# scripted_score LEARNED_JSON BASELINE_JSON GROUP RATIO METRIC MIN [STOP]: prints "RETURN PASS|FAIL
# ENV_STEPS DETAIL"; with an empty LEARNED_JSON, prints the return at which training may stop.
scripted_score() {
  python3 - "$@" <<'PY'
import json, sys
learned, baseline, group, ratio, metric, least = sys.argv[1:7]
stop = sys.argv[7] if len(sys.argv) > 7 and sys.argv[7] != '-' else None
b = json.load(open(baseline))
bg = b['groups'][group]
lo, hi = bg['return_ci95']
ratio = float(ratio)
need = max(ratio * bg['return_mean'] if bg['return_mean'] > 0 else bg['return_mean'], hi + (hi - lo) / 2)
if stop is not None:
    need = max(need, float(stop))
if not learned:
    print(f'{need:.6f}')
    sys.exit()
e = json.load(open(learned))
g = e['groups'][group]
ok = g['return_mean'] >= ratio * bg['return_mean'] and g['return_ci95'][0] > hi
detail = f"[{g['return_ci95'][0]:.3f}, {g['return_ci95'][1]:.3f}] vs scripted {bg['return_mean']:.3f} [{lo:.3f}, {hi:.3f}]"
if metric != '-':
    m = e['metrics'][metric]['mean']
    ok = ok and m >= float(least)
    detail += f", {metric} {m:.2f} (at least {least})"
print(f"{g['return_mean']:.3f} {'PASS' if ok else 'FAIL'} {e['env_steps']} {detail}")
PY
}

started=$(date +%s)
for check in "${scripted_checks[@]}"; do
  read -r name group ratio metric least stop budget env params policies <<<"$check"
  selected "$name" || continue
  baseline "$name" "$env" "$params" "$policies" || { echo "check_learning.sh: the scripted baseline of $name failed" >&2; exit 1; }
  required=$(scripted_score "" "$root/$name-scripted.json" "$group" "$ratio" "$metric" "$least" "$stop")
  for seed in "${seeds[@]}"; do
    while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n; done
    run_check "$name" "$seed" "$required" "$budget" "$group" &
  done
done
for check in "${checks[@]}"; do
  read -r name required budget <<<"$check"
  selected "$name" || continue
  for seed in "${seeds[@]}"; do
    while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n; done
    run_check "$name" "$seed" "$required" "$budget" &
  done
done
for check in "${random_checks[@]}"; do
  read -r name _ _ _ _ _ _ env params <<<"$check"
  selected "$name" || continue
  random_baseline "$name" "$env" "$params" || { echo "check_learning.sh: the random baseline of $name failed" >&2; exit 1; }
  for seed in "${seeds[@]}"; do
    while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n; done
    run_as_shipped "$name" "$seed" &
  done
done
for check in "${size_checks[@]}"; do
  read -r name group env params <<<"$check"
  selected "$name" || continue
  baseline "$name-$params" "$env" "$params" "$group=random" ||
    { echo "check_learning.sh: the random baseline of $name failed" >&2; exit 1; }
  for seed in "${seeds[@]}"; do
    while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n; done
    run_as_shipped "$name" "$seed" &
  done
done
wait

# evaluated NAME SEED DIR: true when the run has its final evaluation, else prints the failure.
evaluated() {
  [[ -f $3/eval.json ]] && return 0
  printf '  %-30s seed %s  FAIL: no evaluation (see %s/train.log)\n' "$1" "$2" "$3"
  return 1
}

failures=0
echo
echo "learning checks (greedy evaluation over 1000 episodes, per-agent return; $(( $(date +%s) - started )) s):"
for check in "${checks[@]}"; do
  read -r name required budget <<<"$check"
  selected "$name" || continue
  for seed in "${seeds[@]}"; do
    dir="$root/$name-seed$seed"
    evaluated "$name" "$seed" "$dir" || { failures=$((failures + 1)); continue; }
    read -r reached verdict steps <<<"$(score "$dir/eval.json" "$required")"
    [[ $verdict == PASS ]] || failures=$((failures + 1))
    printf '  %-30s seed %s  %8s  (required %s)  %s  after %s env-steps\n' "$name" "$seed" "$reached" "$required" \
      "$verdict" "$steps"
  done
done
for check in "${scripted_checks[@]}"; do
  read -r name group ratio metric least _ budget _ <<<"$check"
  selected "$name" || continue
  for seed in "${seeds[@]}"; do
    dir="$root/$name-seed$seed"
    evaluated "$name" "$seed" "$dir" || { failures=$((failures + 1)); continue; }
    read -r reached verdict steps detail <<<"$(scripted_score "$dir/eval.json" "$root/$name-scripted.json" "$group" \
      "$ratio" "$metric" "$least")"
    [[ $verdict == PASS ]] || failures=$((failures + 1))
    printf '  %-30s seed %s  %s %8s %s  (required %sx the scripted side, intervals apart)  %s  after %s env-steps\n' \
      "$name" "$seed" "$group" "$reached" "$detail" "$ratio" "$verdict" "$steps"
  done
done
for check in "${random_checks[@]}"; do
  read -r name metric ratio at_least least goal_metric goal _ <<<"$check"
  selected "$name" || continue
  for seed in "${seeds[@]}"; do
    dir="$root/$name-seed$seed"
    evaluated "$name" "$seed" "$dir" || { failures=$((failures + 1)); continue; }
    read -r reached verdict detail <<<"$(random_score "$dir/eval.json" "$root/$name-random.json" "$metric" "$ratio" \
      "$at_least" "$least" "$goal_metric" "$goal")"
    [[ $verdict == PASS ]] || failures=$((failures + 1))
    printf '  %-30s seed %s  %s %8s %s  %s\n' "$name" "$seed" "$metric" "$reached" "$detail" "$verdict"
  done
done
for check in "${size_checks[@]}"; do
  read -r name group env params <<<"$check"
  selected "$name" || continue
  for seed in "${seeds[@]}"; do
    dir="$root/$name-seed$seed"
    evaluated "$name" "$seed" "$dir" || { failures=$((failures + 1)); continue; }
    other="$dir/eval-$params.json"
    if [[ ! -f $other ]]; then
      p_args=()
      for p in ${params//,/ }; do p_args+=(--param "$p"); done
      "$covey" eval "$dir" "${p_args[@]}" --episodes 1000 --out "$other.tmp" >/dev/null && mv "$other.tmp" "$other"
    fi
    read -r reached verdict steps detail <<<"$(scripted_score "$other" "$root/$name-$params-scripted.json" "$group" \
      1.0 - -)"
    [[ $verdict == PASS ]] || failures=$((failures + 1))
    printf '  %-30s seed %s  %s at %s %8s %s  (a random team there, intervals apart)  %s\n' \
      "$name" "$seed" "$group" "$params" "$reached" "${detail/scripted/random}" "$verdict"
  done
done
if [[ $failures -gt 0 ]]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"
