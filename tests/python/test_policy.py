"""covey.load_policy(): trained runs (made here by the covey program) acting from Python: a
feed-forward team, a recurrent one whose state must be carried to solve its task, and a networked
team; LibTorch stays out of `import covey`; bad input raises."""
import os
import subprocess
import sys

import numpy as np
import pytest

import covey


def train(covey_binary, tmp_path_factory, name, toml, *sets):
    run = tmp_path_factory.mktemp(name) / "run"
    config = run.parent / "config.toml"
    config.write_text(toml)
    args = [covey_binary, "train", str(config), "--run-dir", str(run), "--quiet"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, capture_output=True)
    return run


@pytest.fixture(scope="module")
def bandit_run(covey_binary, tmp_path_factory):
    return train(covey_binary, tmp_path_factory, "bandit", """
name = "bandit"
algo = "ippo"
[env]
name = "toy/bandit"
num_envs = 4
[env.params]
arms = 4
best_arm = 2
[algo_params]
rollout_steps = 4
[train]
total_env_steps = 2048
log_every = 512
eval_every = 0
final_eval_episodes = 16
torch_threads = 1
""")


@pytest.fixture(scope="module")
def memory_run(covey_binary, tmp_path_factory):
    return train(covey_binary, tmp_path_factory, "memory", """
algo = "mappo"
seed = 5
[env]
name = "toy/memory"
num_envs = 32
[algo_params]
rollout_steps = 4
lr = 0.003
critic_lr = 0.003
chunk_length = 2
epochs = 5
[model]
hidden = 32
recurrent = true
[train]
total_env_steps = 40000
log_every = 10000
eval_every = 0
final_eval_episodes = 200
torch_threads = 1
""")


def test_import_covey_does_not_load_libtorch():
    code = ("import covey, sys\n"
            "maps = open('/proc/self/maps').read()\n"
            "print('covey._policy' in sys.modules, 'libtorch' in maps)")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True,
                         env=dict(os.environ)).stdout.split()
    assert out == ["False", "False"]


def test_a_feed_forward_team_acts_in_every_form(bandit_run):
    policy = covey.load_policy(bandit_run)
    assert policy.env_name == "toy/bandit" and policy.groups == ["agent"] and policy.learned == ["agent"]
    env = covey.make(policy.env_name, **policy.env_params)
    obs, _ = env.reset(seed=1)
    one = np.stack([obs[a] for a in env.agents])
    actions, state = policy.act(one)
    assert state is None and actions.dtype == np.int64
    np.testing.assert_array_equal(actions, np.full(len(env.agents), 2))  # the best arm, learned
    batched, _ = policy.act({"agent": np.stack([one, one, one])})
    assert batched["agent"].shape == (3, len(env.agents))
    np.testing.assert_array_equal(batched["agent"][1], actions)
    _, rewards, *_ = env.step({a: int(actions[i]) for i, a in enumerate(env.agents)})
    assert all(r == 1.0 for r in rewards.values())


def test_draws_follow_the_policy_and_a_seed_repeats_them(bandit_run):
    policy = covey.load_policy(bandit_run)
    env = covey.make(policy.env_name, **policy.env_params)
    start, _ = env.reset(seed=0)
    one = np.stack([start[a] for a in env.agents])
    obs = np.broadcast_to(one, (500,) + one.shape).copy()
    policy.seed(4)
    first, _ = policy.act({"agent": obs}, deterministic=False)
    policy.seed(4)
    again, _ = policy.act({"agent": obs}, deterministic=False)
    np.testing.assert_array_equal(first["agent"], again["agent"])
    draws = first["agent"]
    assert draws.min() >= 0 and draws.max() < 4
    greedy, _ = policy.act({"agent": obs})
    # A trained policy draws its greedy arm most often, and not always.
    share = float(np.mean(draws == greedy["agent"]))
    assert 0.5 < share < 1.0 or np.all(draws == greedy["agent"]), share


def test_a_recurrent_team_needs_its_carried_state(memory_run):
    policy = covey.load_policy(memory_run)
    vec = covey.make_vec(policy.env_name, 200, **policy.env_params)

    def correct(carry):
        obs, infos = vec.reset(seed=3)
        state, total, episodes = None, 0.0, 0
        while episodes < 200:
            actions, new_state = policy.act(obs, state if carry else None)
            state = new_state
            assert state["agent"].shape[:2] == (200, len(vec.agents("agent")))
            obs, _, _, _, infos = vec.step(actions)
            ended = infos["episode_ended"]
            if ended.any():
                col = [m["name"] for m in vec.spec["metrics"]].index("correct")
                total += float(infos["final_metrics"][ended, col].sum())
                episodes += int(ended.sum())
                state = {"agent": np.where(ended[:, None, None], 0.0, state["agent"]).astype(np.float32)}
        return total / episodes

    assert correct(carry=True) > 0.95
    assert correct(carry=False) < 0.7


def test_a_networked_team_steps_with_its_state(covey_binary, source_dir, tmp_path_factory):
    run = train(covey_binary, tmp_path_factory, "commnet", open(os.path.join(source_dir, "configs",
                "commnet_catchup.toml")).read(), "train.total_env_steps=480", "train.final_eval_episodes=0",
                "env.num_envs=2", "train.eval_every=0", "train.select_policy=last", "train.torch_threads=1")
    policy = covey.load_policy(run)
    vec = covey.make_vec(policy.env_name, 2, **policy.env_params)
    obs, _ = vec.reset(seed=0)
    state, ended = None, None
    for _ in range(5):
        actions, state = policy.act(obs, state, ended=ended)
        assert actions["vehicle"].shape == (2, 8)
        obs, _, _, _, infos = vec.step(actions)
        ended = infos["episode_ended"]
    assert "vehicle" in state
    policy.seed(2)
    drawn, state = policy.act(obs, state, deterministic=False, ended=ended)
    assert drawn["vehicle"].shape == (2, 8) and drawn["vehicle"].min() >= 0


def test_bad_input_raises(bandit_run, tmp_path):
    with pytest.raises(ValueError):
        covey.load_policy(tmp_path / "nothing")
    policy = covey.load_policy(bandit_run)
    with pytest.raises(ValueError, match="no group 'nobody'"):
        policy.act({"nobody": np.zeros((2, 1))})
    with pytest.raises(ValueError, match="observations must be"):
        policy.act(np.zeros(3))
    with pytest.raises(ValueError):
        policy.act(np.zeros((2, 99)))  # the wrong observation size
