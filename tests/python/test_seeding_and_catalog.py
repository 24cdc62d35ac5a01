"""Seeding, the env catalog, spaces, and the single-env API's bad input."""
import json
import subprocess

import numpy as np
import pytest

import covey


def rollout(env, seed, steps=30):
    obs, _ = env.reset(seed=seed)
    trace = [obs]
    for t in range(steps):
        if not env.agents:
            break
        obs, rewards, *_ = env.step({a: (t + k) % 5 for k, a in enumerate(env.agents)})
        trace.append((obs, rewards))
    return trace


def same(a, b):
    return json.dumps(a, default=lambda x: x.tolist()) == json.dumps(b, default=lambda x: x.tolist())


def test_a_seed_fixes_the_episode_and_reset_without_one_continues_its_sequence():
    env = covey.make("mpe/simple_spread")
    assert same(rollout(env, 4), rollout(env, 4))
    assert not same(rollout(env, 4), rollout(env, 5))
    env.reset(seed=9)
    second = env.reset()[0]
    other = covey.make("mpe/simple_spread")
    other.reset(seed=9)
    assert same(second, other.reset()[0])


def test_the_catalog_is_covey_envs_json(covey_binary):
    listed = json.loads(subprocess.run([covey_binary, "envs", "--json"], check=True, capture_output=True,
                                       text=True).stdout)["envs"]
    assert covey.envs() == listed


def test_spaces_behave_like_gymnasiums():
    d = covey.Discrete(4)
    d.seed(3)
    draws = [d.sample() for _ in range(50)]
    assert all(d.contains(x) for x in draws) and not d.contains(4) and not d.contains(1.0)
    assert d.sample(mask=np.array([0, 0, 1, 0], dtype=np.int8)) == 2
    b = covey.Box(-1.0, 1.0, (2,))
    b.seed(3)
    assert b.contains(b.sample()) and not b.contains(np.array([0.0, 2.0])) and not b.contains(np.array([np.nan, 0]))
    assert b.shape == (2,) and b.dtype == np.float32 and b.is_bounded()
    env = covey.make("mpe/simple_spread", continuous_actions=True)
    assert env.action_space("agent_0") == covey.Box(0.0, 1.0, (5,))
    assert env.observation_space("agent_0").shape == (18,)


def test_bad_actions_raise_and_change_nothing():
    env = covey.make("mpe/simple_spread")
    env.reset(seed=0)
    before = env.state()
    for actions, message in [({"agent_0": 0}, "no action for live agent agent_1"),
                             ({"agent_0": 0, "agent_1": 0, "agent_2": 9}, "outside Discrete"),
                             ({"agent_0": 0, "agent_1": 0, "agent_2": 1.5}, "must be an integer"),
                             ({"agent_0": 0, "agent_1": 0, "agent_2": [1]}, "shape"),
                             ({"agent_0": 0, "agent_1": 0, "agent_2": 0, "nobody": 0}, "unknown agent")]:
        with pytest.raises(ValueError, match=message):
            env.step(actions)
        np.testing.assert_array_equal(env.state(), before)
    with pytest.raises(KeyError):
        covey.make("nothing/here")
    with pytest.raises(ValueError, match="explore_reward_reading"):
        covey.make("rescue/grid", explore_reward_reading="sometimes")
