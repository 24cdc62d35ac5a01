#!/usr/bin/env bash
# Part of `make sanitize`: short training runs of the covey program built with ASan + UBSan and the
# learning code (LibTorch itself is not instrumented; covey's code around it is). Together the runs
# reach every algorithm family (on-policy, value-based on replay, off-policy actor-critics,
# networked), the hand-written PPO and A2C steps, Discrete and Box actions, several groups,
# recurrent and per-agent models, observation and reward normalisation, a CACC platoon sharing
# observations over a noisy channel, checkpoints, resume, policy selection on validation seeds,
# evaluation across seeds and on listed seeds, a deployed Policy (through eval of a checkpoint
# file), replays (covey render) and the divergence stop. Any sanitizer report fails the run: UBSan
# does not recover, and ASan and LeakSanitizer (which reports at exit) end the process with exit
# code 23. No leak suppressions are needed: LibTorch 1.13's static registries stay reachable from
# globals, so LeakSanitizer reports none of them (checked on Debian 12's libtorch 1.13 with every
# run below).
#
# Usage: scripts/sanitized_training.sh BUILD_DIR   (a build configured with COVEY_SANITIZE=ON)
set -euo pipefail

build=${1:?usage: scripts/sanitized_training.sh BUILD_DIR}
covey="$build/covey"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:exitcode=23
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
short=(--set train.total_env_steps=3000 --set train.eval_every=1500 --set train.eval_episodes=4
       --set train.final_eval_episodes=4 --set train.eval_num_envs=4 --set train.torch_threads=2
       --set train.checkpoint_every=1500 --quiet)

step() { echo "sanitized: $*"; }

# checked NAME covey-arguments...: runs covey, its output in $work/NAME.log, shown if it fails.
checked() {
  local name=$1
  shift
  "$covey" "$@" >"$work/$name.log" 2>&1 || { cat "$work/$name.log" >&2; echo "sanitized: $name failed" >&2; exit 1; }
}

# name config extra-settings...: one short run into $work/name
train() {
  local name=$1 config=$2
  shift 2
  step "train $name"
  checked "$name" train "configs/$config.toml" "${short[@]}" "$@" --run-dir "$work/$name"
}

train mappo mappo_simple_spread --set model.input_norm=true --set algo_params.reward_norm=standardise
train mappo-seed1 mappo_simple_spread --set seed=1 --set model.input_norm=true --set algo_params.reward_norm=standardise
train ippo-tag ippo_simple_tag --set model.share_parameters=false
train ia2c-box ia2c_simple_spread --set env.params.continuous_actions=true --set algo_params.reward_norm=scale
train maa2c-gru maa2c_simple_reference --set model.recurrent=true
train maa2c-kernels maa2c_simple_spread --set algo_params.reward_norm=none  # A2C's hand-written steps
train mappo-gru mappo_simple_speaker_listener --set model.recurrent=true --set algo_params.chunk_length=5 --set env.threads=2
# COMA: its own critic over the others' actions, the team's sampled next actions.
train coma coma_simple_spread --set algo_params.target_update=0.05
# The value-based family on replay: n-step targets, Polyak targets, per-agent networks; QMIX's
# mixer over two groups of different spaces; a checkpointed replay resumed. (The scripted sides run
# in the sanitized simulation tests.)
replay=(--set algo_params.buffer_size=1000 --set algo_params.batch_size=32 --set algo_params.learning_starts=64)
train iql iql_simple_spread "${replay[@]}" --set algo_params.n_step=3 --set algo_params.target_update=0.05 \
  --set model.share_parameters=false
step "train qmix-listener"
cat >"$work/qmix.toml" <<'TOML'
name = "qmix-listener"
algo = "qmix"
[env]
name = "mpe/simple_speaker_listener"
num_envs = 4
TOML
checked qmix-listener train "$work/qmix.toml" "${short[@]}" "${replay[@]}" --run-dir "$work/qmix-listener"
train vdn vdn_simple_spread "${replay[@]}" --set algo_params.updates_per_step=2
# The rescue study's learner on its board: the Bellman rate, epsilon per finished episode,
# decayed geometrically; maps over a lossy, noisy channel, neighbours in the observation; an
# episode budget and the episode log, resumed.
step "train iql-rescue"
cat >"$work/rescue.toml" <<'TOML'
name = "iql-rescue"
algo = "iql"
[env]
name = "rescue/grid"
num_envs = 4
[env.params]
observe_neighbours = true
comm_noise = "laplace"
comm_noise_scale = 0.5
comm_drop = 0.3
[algo_params]
gamma = 0.8
bellman_rate = 0.9
epsilon_unit = "episodes"
epsilon_schedule = "exponential"
epsilon_anneal_steps = 20
[train]
total_episodes = 150
episode_log = true
TOML
checked iql-rescue train "$work/rescue.toml" "${short[@]}" "${replay[@]}" --run-dir "$work/iql-rescue"
checked resume-iql-rescue train --resume "$work/iql-rescue" --set train.total_episodes=300 \
  --set train.total_env_steps=6000 --quiet
# A recurrent QMIX on whole episodes, resumed with its exploring hidden states.
train qmix-gru qmix_simple_spread "${replay[@]}" --set model.recurrent=true
checked resume-qmix-gru train --resume "$work/qmix-gru" --set train.total_env_steps=4500 --quiet
checked resume-vdn train --resume "$work/vdn" --set train.total_env_steps=4500 --quiet
# The deterministic policies: Box actions with per-agent critics, DDPG's own-observation critics,
# MATD3 on Discrete actions (Gumbel-softmax, twin critics, a delayed actor), MASAC's squashed
# Gaussians and temperature.
train maddpg maddpg_simple_spread "${replay[@]}" --set model.share_parameters=false
train ddpg maddpg_simple_spread "${replay[@]}" --set algo=ddpg
train matd3-discrete matd3_simple_spread "${replay[@]}" --set env.params.continuous_actions=false
train masac masac_simple_spread "${replay[@]}"
train mad4pg mad4pg_simple_spread "${replay[@]}"
# A team of two families: QMIX pursuers beside a MATD3 prey, each with its own replay, resumed.
train qmix-matd3-tag qmix_simple_tag "${replay[@]}" --set groups.agent.policy=learn --set groups.agent.algo=matd3
checked resume-qmix-matd3-tag train --resume "$work/qmix-matd3-tag" --set train.total_env_steps=4500 --quiet
# Agents that come and go: the drive intersection's respawning vehicles under IPPO, and a
# recurrent MAPPO on toy/arrivals, whose agents end by leaving and by their own time limit.
train ippo-drive ippo_drive_intersection --set env.params.horizon=60 --set env.params.num_agents=8 \
  --set algo_params.rollout_steps=64 --set algo_params.minibatches=4 --set model.hidden=32
step "train mappo-arrivals-gru"
cat >"$work/arrivals.toml" <<'TOML'
name = "arrivals"
algo = "mappo"
[env]
name = "toy/arrivals"
num_envs = 4
[env.params]
slots = 3
lifespan = 4
[algo_params]
rollout_steps = 20
chunk_length = 5
[model]
recurrent = true
TOML
checked mappo-arrivals-gru train "$work/arrivals.toml" "${short[@]}" --run-dir "$work/mappo-arrivals-gru"
# Reading runs back: the comparison table and the HTML report.
checked compare-spread compare "$work/mappo" "$work/mappo-seed1" --format json --out "$work/compare.json"
checked report report "$work/mappo" "$work/mappo-seed1" "$work/vdn" --out "$work/report.html"

step "train ippo-cacc-comm"
cat >"$work/cacc.toml" <<'TOML'
# A CACC platoon sharing observations over a private, delayed, lossy chain channel.
name = "cacc"
algo = "ippo"
[env]
name = "cacc/slowdown"
num_envs = 4
threads = 2
[env.params]
n_vehicle = 4
train_reward = true
comm_topology = "chain"
comm_noise = "laplace"
comm_epsilon = 1.0
comm_clip = 2.0
comm_delay = 1
comm_drop = 0.1
[train]
total_env_steps = 2400
eval_every = 1200
eval_episodes = 2
final_eval_episodes = 2
checkpoint_every = 1200
torch_threads = 2
TOML
checked cacc train "$work/cacc.toml" --run-dir "$work/cacc" --quiet
checked eval-cacc eval "$work/cacc" --param train_reward=false --param reference_seeding=true \
  --episode-seeds 2000:2040:10 --out "$work/eval-cacc.json"

# The networked family over the same rough channel: messages with gradients through noise, delay
# and loss (dial), consensus through the channel, and a networked checkpoint resumed and evaluated;
# both choose their policy on validation seeds, so eval loads checkpoints/best/.
for algo in dial consensusnet; do
  step "train $algo-cacc-comm"
  checked "$algo" train "$work/cacc.toml" --set algo="$algo" --set algo_params.rollout_steps=20 \
    --set env.eval_params.train_reward=false --set train.select_policy=best_validation \
    --set train.validation_seeds_from=3000 --run-dir "$work/$algo" --quiet
done
# The departure options, on an explicit graph (the chain written out as comm_adjacency).
step "train net_ia2c-departures"
checked net-ia2c-departures train "$work/cacc.toml" --set algo=net_ia2c --set algo_params.rollout_steps=20 \
  --set env.eval_params.train_reward=false --set env.params.comm_topology=adjacency \
  --set 'env.params.comm_adjacency=1;0,2;1,3;2' --set env.params.collision_ends_episode=true \
  --set env.eval_params.collision_ends_episode=false --set model.share_parameters=true \
  --set algo_params.value_norm=true --set algo_params.normalize_advantages=true \
  --set algo_params.epochs=2 --set algo_params.clip=0.2 \
  --run-dir "$work/net-ia2c-departures" --quiet
step "train dial-departures"
checked dial-departures train "$work/cacc.toml" --set algo=dial --set algo_params.rollout_steps=20 \
  --set env.eval_params.train_reward=false --set algo_params.own_action_input=false \
  --set model.share_parameters=true --run-dir "$work/dial-departures" --quiet
step "train consensusnet-departures"
checked consensusnet-departures train "$work/cacc.toml" --set algo=consensusnet --set algo_params.rollout_steps=20 \
  --set env.eval_params.train_reward=false --set algo_params.same_initial_weights=true \
  --set algo_params.consensus_scope=all --set algo_params.consensus_rounds=3 \
  --run-dir "$work/consensusnet-departures" --quiet
checked resume-dial train --resume "$work/dial" --set train.total_env_steps=3200 --quiet
checked eval-dial eval "$work/dial" --param train_reward=false --param reference_seeding=true \
  --episode-seeds 2000:2040:10 --out "$work/eval-dial.json"

step "resume mappo"
checked resume train --resume "$work/mappo" --set train.total_env_steps=4500 --quiet

step "eval across seeds"
checked eval eval "$work/mappo" "$work/mappo-seed1" --episodes 8 --out "$work/eval.json"

step "eval a checkpoint, stochastic"
checkpoint=$(ls -d "$work"/mappo-gru/checkpoints/* | tail -n 1)
checked eval-gru eval "$checkpoint" --episodes 8 --stochastic --out "$work/eval-gru.json"

step "render a run's episodes, and a platoon without a policy"
checked render render "$work/mappo" --episodes 2 --out "$work/replay.html"
checked render-cacc render --env cacc/catchup --action 1 --out "$work/cacc.html"

step "divergence stop"
cat >"$work/diverge.toml" <<'TOML'
# Rewards past float32's range: the first update's losses are infinite.
name = "diverge"
algo = "mappo"
[env]
name = "toy/bandit"
num_envs = 4
[env.params]
reward_scale = 1e300
[algo_params]
rollout_steps = 4
[train]
total_env_steps = 64
eval_every = 0
checkpoint_every = 16
torch_threads = 1
TOML
set +e
"$covey" train "$work/diverge.toml" --run-dir "$work/diverge" --quiet >"$work/diverge.log" 2>&1
rc=$?
set -e
if [[ $rc -ne 1 ]] || ! grep -q "training diverged" "$work/diverge.log"; then
  cat "$work/diverge.log" >&2
  echo "sanitized: the diverging run should exit 1 naming the divergence (exit code $rc)" >&2
  exit 1
fi
echo "sanitized: all training runs clean"
