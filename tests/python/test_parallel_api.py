"""covey.make() against PettingZoo's ParallelEnv API: the checks PettingZoo's parallel_api_test
makes (written here: PettingZoo is not a Debian package), on every registered env and on envs
whose agents stop one by one."""
import numpy as np
import pytest

import covey

CASES = [(e["name"], {}) for e in covey.envs()] + [
    ("mpe/simple_spread", {"continuous_actions": True}),
    ("mpe/simple_tag", {"continuous_actions": True}),
    ("rescue/grid", {"team_ends": False, "agents": 4}),
    ("cacc/slowdown", {"n_vehicle": 4}),
]


def sample_actions(env, infos, rng):
    actions = {}
    for agent in env.agents:
        space = env.action_space(agent)
        space.seed(int(rng.integers(2**31)))
        mask = infos[agent].get("action_mask")
        actions[agent] = space.sample(mask) if isinstance(space, covey.Discrete) else space.sample()
    return actions


@pytest.mark.parametrize("name,params", CASES, ids=[f"{n} {p}" for n, p in CASES])
def test_parallel_api(name, params):
    env = covey.make(name, **params)
    assert env.possible_agents and len(set(env.possible_agents)) == len(env.possible_agents)
    assert env.max_num_agents == len(env.possible_agents)
    for agent in env.possible_agents:
        assert env.observation_space(agent) is env.observation_spaces[agent]
        assert env.action_space(agent) is env.action_spaces[agent]
    obs, infos = env.reset(seed=7)
    assert set(obs) == set(env.agents) == set(infos)
    assert set(env.agents) <= set(env.possible_agents)
    rng = np.random.default_rng(0)
    ended = False
    for _ in range(2000):
        live = list(env.agents)
        for agent, o in obs.items():
            assert o.dtype == np.float32
            assert env.observation_space(agent).contains(o), agent
        obs, rewards, terminations, truncations, infos = env.step(sample_actions(env, infos, rng))
        assert set(obs) == set(rewards) == set(terminations) == set(truncations) == set(infos)
        assert set(live) <= set(obs)
        for agent in obs:
            assert isinstance(rewards[agent], float)
            assert isinstance(terminations[agent], bool) and isinstance(truncations[agent], bool)
            if terminations[agent] or truncations[agent]:
                assert agent not in env.agents
        assert set(env.agents) <= set(obs)
        assert isinstance(env.state(), np.ndarray) and env.state().shape == tuple(env.spec["state_shape"])
        if not env.agents:
            ended = True
            break
        obs = {a: obs[a] for a in env.agents}
    assert ended, "no episode end within 2000 steps"
    with pytest.raises(ValueError, match="call reset"):
        env.step({})
    assert isinstance(env.render(), dict)


def test_agents_stop_one_by_one_and_the_rest_fly_on():
    env = covey.make("rescue/grid", team_ends=False, agents=3, width=3, height=3, objects=0, humans=0)
    env.reset(seed=1)
    # Drone 0 flies off the board (left until it leaves), the others wait on return-to-base moves.
    for _ in range(4):
        if "uav_0" not in env.agents:
            break
        actions = {a: (2 if a == "uav_0" else 5) for a in env.agents}
        _, _, terminations, _, _ = env.step(actions)
    assert "uav_0" not in env.agents
    assert terminations["uav_0"] is True
    if env.agents:
        with pytest.raises(ValueError, match="not live"):
            env.step({a: 5 for a in env.agents} | {"uav_0": 0})
