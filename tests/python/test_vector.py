"""covey.make_vec(): numpy views of covey's buffers (zero copies unless copy=True), same-step
auto-reset with final observations, thread-count independence, and PettingZoo's recorded MPE
episodes reproduced step by step through Python."""
import glob
import json
import os

import numpy as np
import pytest

import covey


def test_arrays_are_views_of_covey_buffers_overwritten_by_the_next_step():
    vec = covey.make_vec("mpe/simple_spread", 4)
    obs, _ = vec.reset(seed=3)
    first = obs["agent"].copy()
    assert obs["agent"].shape == (4, 3, 18) and obs["agent"].dtype == np.float32
    assert not obs["agent"].flags.writeable and not obs["agent"].flags.owndata
    obs2, rewards, terminations, truncations, infos = vec.step({"agent": np.zeros((4, 3), dtype=np.int64) + 1})
    assert np.shares_memory(obs["agent"], obs2["agent"])  # the same buffer, now holding the next step
    assert not np.array_equal(obs["agent"], first)
    assert rewards["agent"].dtype == np.float64 and terminations["agent"].dtype == np.bool_
    assert infos["episode_ended"].shape == (4,)
    copied = covey.make_vec("mpe/simple_spread", 4, copy=True)
    a, _ = copied.reset(seed=3)
    b, *_ = copied.step({"agent": np.ones((4, 3), dtype=np.int64)})
    assert not np.shares_memory(a["agent"], b["agent"])
    np.testing.assert_array_equal(a["agent"], first)


def test_render_gives_an_envs_frame():
    vec = covey.make_vec("rescue/grid", 2)
    vec.reset(seed=1)
    frame = vec.render(1)
    assert frame["width"] == 10 and len(frame["drones"]) == 3 and "channel" not in frame
    with pytest.raises(ValueError, match="env index 2"):
        vec.render(2)


def test_auto_reset_keeps_the_final_observation():
    vec = covey.make_vec("mpe/simple_spread", 2, max_cycles=5)
    vec.reset(seed=0)
    for t in range(5):
        obs, _, _, truncations, infos = vec.step({"agent": np.zeros((2, 3), dtype=np.int32)})
    assert infos["episode_ended"].all() and truncations["agent"].all()
    assert not np.array_equal(infos["final_obs"]["agent"], obs["agent"])  # obs is the next start


def test_threads_change_nothing():
    outs = []
    for threads in (1, 3):
        vec = covey.make_vec("mpe/simple_tag", 8, threads=threads, copy=True, continuous_actions=True)
        vec.reset(seed=11)
        rng = np.random.default_rng(5)
        trace = []
        for _ in range(60):
            actions = {g: rng.uniform(0, 1, (8, len(vec.agents(g)), 5)) for g in vec.groups}
            obs, rewards, *_ = vec.step(actions)
            trace.append((obs["adversary"], rewards["agent"]))
        outs.append(trace)
    for (o1, r1), (o3, r3) in zip(*outs):
        np.testing.assert_array_equal(o1, o3)
        np.testing.assert_array_equal(r1, r3)


def recorded_episodes(source_dir):
    for path in sorted(glob.glob(os.path.join(source_dir, "tests", "data", "mpe", "pettingzoo_1_25_*.json"))):
        for episode in json.load(open(path))["episodes"]:
            yield os.path.basename(path), episode


def test_recorded_pettingzoo_episodes_replay_exactly(source_dir):
    matched = 0
    for where, episode in recorded_episodes(source_dir):
        name = "mpe/" + episode["env"].rsplit("_v", 1)[0]
        vec = covey.make_vec(name, 1, copy=True, **episode["env_kwargs"])
        start = {"entities": [dict(e, name=e["name"].replace(" ", "_")) for e in episode["initial_state"]]}
        for hidden in ("goal", "goals", "key"):
            if hidden in episode:
                start[hidden] = episode[hidden]
        vec.load_state(json.dumps({"env": name, "envs": [start], "episode": [0], "seed": 0}))
        where = f"{where} {episode['env']} seed {episode['seed']}"
        spec = vec.spec["groups"]
        slot = {a: (g["name"], i) for g in spec for i, a in enumerate(g["agents"])}
        obs = vec._out(vec._obs)
        for agent, values in episode["initial_obs"].items():
            g, i = slot[agent]
            np.testing.assert_allclose(obs[g][0, i], values, atol=1e-6, err_msg=f"{where} t=0 {agent}")
        for step in episode["steps"]:
            actions = {}
            for g in spec:
                space = g["action_space"]
                shape = (1, len(g["agents"])) + (() if space["type"] == "Discrete" else tuple(space["shape"]))
                actions[g["name"]] = np.zeros(shape, dtype=np.int64 if space["type"] == "Discrete" else np.float64)
            for agent, action in step["actions"].items():
                g, i = slot[agent]
                actions[g][0, i] = action
            obs, rewards, terminations, truncations, infos = vec.step(actions)
            seen = infos["final_obs"] if infos["episode_ended"][0] else obs
            for agent, values in step["obs"].items():
                g, i = slot[agent]
                at = f"{where} t={step['t']} {agent}"
                np.testing.assert_allclose(seen[g][0, i], values, atol=1e-6, err_msg=at)
                assert rewards[g][0, i] == pytest.approx(step["rewards"][agent], abs=1e-9), at
                assert truncations[g][0, i] == step["truncations"][agent], at
                assert terminations[g][0, i] == step["terminations"][agent], at
        matched += 1
    assert matched >= 8


def test_bad_input_raises_with_covey_messages():
    with pytest.raises(KeyError, match="unknown env 'mpe/nowhere'"):
        covey.make_vec("mpe/nowhere", 2)
    with pytest.raises(ValueError, match="N"):
        covey.make_vec("mpe/simple_spread", 2, N=0)
    with pytest.raises(ValueError, match="not a bool, a number or a string"):
        covey.make_vec("mpe/simple_spread", 2, N=[3])
    with pytest.raises(ValueError, match="num_envs"):
        covey.make_vec("mpe/simple_spread", 0)
    vec = covey.make_vec("mpe/simple_spread", 2)
    vec.reset()
    with pytest.raises(ValueError, match="shape"):
        vec.step({"agent": np.zeros((2, 2), dtype=np.int64)})
    with pytest.raises(ValueError, match="integers"):
        vec.step({"agent": np.zeros((2, 3))})
    with pytest.raises(ValueError, match="outside Discrete"):
        vec.step({"agent": np.full((2, 3), 5)})
    with pytest.raises(ValueError, match="no actions for group"):
        vec.step({})
    with pytest.raises(ValueError, match="seed"):
        vec.reset(seed=-1)
    box = covey.make_vec("mpe/simple_spread", 2, continuous_actions=True)
    box.reset()
    nan = np.zeros((2, 3, 5))
    nan[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match="agent_2"):
        box.step({"agent": nan})
    # Out of bounds: clipped by default, refused with strict_actions.
    box.step({"agent": np.full((2, 3, 5), 7.0)})
    strict = covey.make_vec("mpe/simple_spread", 2, continuous_actions=True, strict_actions=True)
    strict.reset()
    with pytest.raises(ValueError):
        strict.step({"agent": np.full((2, 3, 5), 7.0)})
    with pytest.raises(ValueError, match="not JSON"):
        vec.load_state("{")
