#!/usr/bin/env bash
# The networked-control learning thresholds (part of `make check-learning`): the six networked
# algorithms on cacc/catchup and cacc/slowdown, 8 vehicles, 3 seeds, 1M env-steps each, scored by
# a greedy evaluation on the reference's 50 seeds (2000, 2010, ..., 2490) with its starts and its
# evaluation reward: R_bar (mean per-step global reward) and episodes ending in a collision, each
# the mean over seeds, with the greedy actions' histogram beside every figure.
#
# Required (the issue's thresholds; the best constant action scores -78.2 and -478.1):
#   - at least one algorithm above -78.2 on catch-up with at most 2 of 50 episodes colliding;
#   - consensusnet and at least two others at -97.8 or better on catch-up and -597.6 or better on
#     slow-down, each with at most 2 of 50 episodes colliding.
# Goal (reported, not required): every algorithm above the best constant action in both.
# "Above the best constant action" also asks that the greedy policy is not a constant action
# itself (one action in 99% of its steps, mean over seeds): the issue counts that as no achievement.
#
# Runs live in runs/check-learning/<algo>_<scenario>-seed<S>/; a finished run (eval.json) is only
# re-reported, an interrupted one resumes. A config that selects its policy by validation
# (select_policy = "best_validation") is judged by the chosen policy; the last one is shown beside.
# Usage: [JOBS=N] [SEEDS="0 1 2"] [ALGOS="..."] [SCENARIOS="catchup slowdown"] scripts/check_learning_cacc.sh BUILD_DIR
# (a subset trains and reports only its runs; the thresholds then count the others as missing)
set -uo pipefail

build=${1:?usage: scripts/check_learning_cacc.sh BUILD_DIR}
covey="$build/covey"
root=runs/check-learning
jobs=${JOBS:-$(nproc)}
seeds=(${SEEDS:-0 1 2})
algos=(${ALGOS:-net_ia2c net_ia2c_fp consensusnet neurcomm commnet dial})
scenarios=(${SCENARIOS:-catchup slowdown})
mkdir -p "$root"

# A finished run counts while its config is unchanged: config.sha256 records the config it trained
# with (a run finished before the hash was kept is taken as current, and gets it now); a changed
# config retrains it.
run_one() {
  local name=$1 seed=$2 dir="$root/$1-seed$2"
  local sha
  sha=$(sha256sum "configs/$name.toml" | cut -d' ' -f1)
  if [[ -f $dir/eval.json ]]; then
    [[ -f $dir/config.sha256 ]] || echo "$sha" > "$dir/config.sha256"
    [[ $(cat "$dir/config.sha256") == "$sha" ]] && return 0
    echo "configs/$name.toml changed since $dir trained: training it again"
    rm -rf "$dir"
  fi
  if [[ -d $dir/checkpoints ]] && ls "$dir/checkpoints" | grep -q '^[0-9]'; then
    echo "resuming $dir"
    "$covey" train --resume "$dir" --quiet >>"$dir/train.log" 2>&1
  else
    echo "training $dir"
    rm -rf "$dir"
    mkdir -p "$dir"
    "$covey" train "configs/$name.toml" --run-dir "$dir" --set seed="$seed" --quiet >"$dir/train.log.tmp" 2>&1
    local rc=$?
    mv "$dir/train.log.tmp" "$dir/train.log"
    [[ $rc -eq 0 ]] && echo "$sha" > "$dir/config.sha256"
    return $rc
  fi
}

started=$(date +%s)
for algo in "${algos[@]}"; do
  for scenario in "${scenarios[@]}"; do
    for seed in "${seeds[@]}"; do
      while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n; done
      run_one "${algo}_$scenario" "$seed" &
    done
  done
done
wait

# metric EVAL_JSON: prints "R_BAR COLLISION_FRACTION A0 A1 A2 A3" (eval.json holds one key a line).
metric() {
  awk '
    /"r_bar": \{/ { key = "r_bar" } /"collision": \{/ { key = "collision" }
    /"mean":/ && key != "" { gsub(/[ ,]/, "", $2); v[key] = $2; key = "" }
    /"action_histogram"/ { hist = 1 } hist && /^ *[0-9.e-]+,?$/ { gsub(/[ ,]/, ""); h = h " " $0 }
    /\]/ { hist = 0 }
    END { printf "%s %s%s\n", v["r_bar"], v["collision"], h }' "$1"
}

echo
echo "networked-control checks (greedy, the reference's 50 seeds, 8 vehicles, means over seeds; trained and scored in $(( $(date +%s) - started )) s):"
declare -A r_bar collide constant
missing=0
for algo in "${algos[@]}"; do
  for scenario in "${scenarios[@]}"; do
    sum=0; coll=0; n=0; hist=(0 0 0 0); per_seed=""; last_seeds=""; last_sum=0; last_coll=0
    for seed in "${seeds[@]}"; do
      f="$root/${algo}_$scenario-seed$seed/eval.json"
      if [[ ! -f $f ]]; then missing=$((missing + 1)); per_seed+=" seed$seed:missing"; continue; fi
      read -r rb co a0 a1 a2 a3 <<<"$(metric "$f")"
      # A config with select_policy = "best_validation" scores its chosen policy in eval.json and
      # its last one in eval_last.json; the check judges the chosen one and shows both.
      if [[ -f ${f%.json}_last.json ]]; then
        read -r lrb lco _ <<<"$(metric "${f%.json}_last.json")"
        last_seeds+=$(printf " %.1f" "$lrb")
        last_sum=$(awk -v a="$last_sum" -v b="$lrb" 'BEGIN{print a+b}'); last_coll=$(awk -v a="$last_coll" -v b="$lco" 'BEGIN{print a+b*50}')
        per_seed+=$(printf " %.1f@%dk" "$rb" "$(( $(grep -m1 '"env_steps"' "$f" | tr -dc 0-9) / 1000 ))")
      else
        per_seed+=$(printf " %.1f" "$rb")
      fi
      sum=$(awk -v a="$sum" -v b="$rb" 'BEGIN{print a+b}'); coll=$(awk -v a="$coll" -v b="$co" 'BEGIN{print a+b*50}')
      hist=($(awk -v h="${hist[*]}" -v a="$a0 $a1 $a2 $a3" 'BEGIN{split(h,x," ");split(a,y," ");for(i=1;i<=4;i++)printf "%s ", x[i]+y[i]}'))
      n=$((n + 1))
    done
    if [[ $n -eq 0 ]]; then printf '  %-14s %-9s no evaluation\n' "$algo" "$scenario"; continue; fi
    r_bar[$algo,$scenario]=$(awk -v a="$sum" -v n="$n" 'BEGIN{printf "%.2f", a/n}')
    # The greedy actions' histogram, mean over seeds; one action in 99% of the steps: the policy is
    # a constant action.
    mean_hist=($(awk -v h="${hist[*]}" -v n="$n" 'BEGIN{split(h,x," ");for(i=1;i<=4;i++)printf "%.6f ", x[i]/n}'))
    constant[$algo,$scenario]=$(awk -v h="${mean_hist[*]}" \
      'BEGIN{split(h,x," "); m=0; for(i=1;i<=4;i++) if (x[i] > m) m = x[i]; print (m >= 0.99) ? 1 : 0}')
    collide[$algo,$scenario]=$(awk -v a="$coll" -v n="$n" 'BEGIN{printf "%.2f", a/n}')
    printf '  %-14s %-9s R_bar %9s  collisions %5s of 50  actions %s  (seeds:%s)\n' "$algo" "$scenario" \
      "${r_bar[$algo,$scenario]}" "${collide[$algo,$scenario]}" \
      "$(printf '%.2f/%.2f/%.2f/%.2f' "${mean_hist[@]}")" "$per_seed"
    [[ ${constant[$algo,$scenario]} == 1 ]] && printf '  %-14s %-9s   (a constant action: one action in 99%% of the greedy steps)\n' "" ""
    if [[ -n $last_seeds ]]; then
      printf '  %-14s %-9s   (@: the env-step of the policy chosen on the validation seeds; the last policies: R_bar %.2f, collisions %.2f of 50, seeds:%s)\n' \
        "" "" "$(awk -v a="$last_sum" -v n="$n" 'BEGIN{print a/n}')" "$(awk -v a="$last_coll" -v n="$n" 'BEGIN{print a/n}')" "$last_seeds"
    fi
  done
done

ok() { awk -v r="${r_bar[$1,$2]:--1e300}" -v c="${collide[$1,$2]:-99}" -v t="$3" 'BEGIN{exit !(r >= t && c <= 2)}'; }
# Beating the best constant action: above its R_bar with <= 2 collisions, by a policy that is not
# itself a constant action (the issue: collapsing to the best constant is no achievement).
beats() {
  [[ ${constant[$1,$2]:-1} == 0 ]] && ok "$1" "$2" "$3" && awk -v r="${r_bar[$1,$2]}" -v t="$3" 'BEGIN{exit !(r > t)}'
}
best=""; for algo in "${algos[@]}"; do beats "$algo" catchup -78.2 && best+=" $algo"; done
both=""; for algo in "${algos[@]}"; do ok "$algo" catchup -97.8 && ok "$algo" slowdown -597.6 && both+=" $algo"; done
goal=""; for algo in "${algos[@]}"; do beats "$algo" catchup -78.2 && beats "$algo" slowdown -478.1 || goal+=" $algo"; done
failures=0
echo
if [[ -n $best ]]; then echo "  PASS above the best constant action (-78.2) on catch-up, <= 2 collisions, not itself a constant action:$best"
else echo "  FAIL no algorithm above -78.2 on catch-up with <= 2 of 50 colliding"; failures=$((failures + 1)); fi
count=$(wc -w <<<"$both")
if [[ " $both " == *" consensusnet "* && $count -ge 3 ]]; then
  echo "  PASS -97.8 on catch-up and -597.6 on slow-down, <= 2 collisions:$both"
else
  echo "  FAIL -97.8 on catch-up and -597.6 on slow-down (needs consensusnet and two others), met by:${both:- none}"
  failures=$((failures + 1))
fi
if [[ -z $goal ]]; then echo "  goal met: every algorithm beats the best constant action in both scenarios"
else echo "  goal not met (every algorithm above the best constant action in both scenarios, not by a constant action); short:$goal"; fi
[[ $missing -gt 0 ]] && { echo "  $missing run(s) without an evaluation"; failures=$((failures + 1)); }
[[ $failures -eq 0 ]] || exit 1
