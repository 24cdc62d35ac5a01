"""covey.make(): one covey env behind PettingZoo's ParallelEnv API.

Agents are named as covey names them (covey envs lists them), in the env's global order. An agent
is live from the step it becomes active until it is terminated or truncated; `agents` lists the
live ones. step() takes an action for every live agent and returns, for each of them (and for any
agent that became active in that step), its observation, reward, termination and truncation;
at the episode's end the observations are the final ones and `agents` is empty, until reset().

Seeding: reset(seed=s) starts the episode covey's seed s gives (the same start every time);
reset() without a seed starts the next episode of the last seeded sequence (a random one at first).
"""
import json
import os

import numpy as np

from covey import _envs
from covey._core import Native, check_seed


class ParallelEnv:
    def __init__(self, name, **params):
        self._native = Native(name, 1, 1, params)
        self.metadata = {"name": name, "render_modes": []}
        self.spec = self._native.spec
        self.possible_agents = []
        self._where = {}
        self.observation_spaces, self.action_spaces = {}, {}
        for g, group in enumerate(self._native.groups):
            for i, agent in enumerate(group["agents"]):
                self.possible_agents.append(agent)
                self._where[agent] = (g, i)
                self.observation_spaces[agent] = self._native.observation_spaces[g]
                self.action_spaces[agent] = self._native.action_spaces[g]
        n = len(self._native.groups)
        self._obs = [self._native.buffer(g, "obs")[0] for g in range(n)]
        self._final_obs = [self._native.buffer(g, "final_obs")[0] for g in range(n)]
        self._active = [self._native.buffer(g, "active")[0] for g in range(n)]
        self._final_active = [self._native.buffer(g, "final_active")[0] for g in range(n)]
        self._reward = [self._native.buffer(g, "reward")[0] for g in range(n)]
        self._terminated = [self._native.buffer(g, "terminated")[0] for g in range(n)]
        self._truncated = [self._native.buffer(g, "truncated")[0] for g in range(n)]
        self._mask = [self._native.buffer(g, "action_mask") for g in range(n)]
        self._ended = self._native.env.env_buffer("episode_ended")
        self._state = self._native.env.env_buffer("state")
        self._final_state = self._native.env.env_buffer("final_state")
        self.agents = []
        self._root, self._resets, self._over = None, 0, False

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    def _info(self, agent):
        g, i = self._where[agent]
        mask = self._mask[g]
        return {} if mask is None or self._over else {"action_mask": mask[0, i].astype(np.int8)}

    def reset(self, seed=None, options=None):
        if seed is not None:
            self._root, self._resets = check_seed(seed), 0
        elif self._root is None:
            self._root, self._resets = int.from_bytes(os.urandom(8), "little"), 0
        self._native.env.reset(_envs.derive_seed(self._root, self._resets))
        self._resets += 1
        self._over = False
        self.agents = [a for a in self.possible_agents if self._active[self._where[a][0]][self._where[a][1]]]
        return ({a: self._obs[self._where[a][0]][self._where[a][1]].copy() for a in self.agents},
                {a: self._info(a) for a in self.agents})

    def _fill(self, g):
        """Group g's actions for agents that have none (inactive ones, ignored by the env): a legal one."""
        space = self._native.action_spaces[g]
        agents = len(self._native.groups[g]["agents"])
        if self._native.groups[g]["action_space"]["type"] == "Discrete":
            mask = self._mask[g]
            first = np.zeros(agents, dtype=np.int64) if mask is None else np.argmax(mask[0] != 0, axis=1)
            return first.reshape(1, agents)
        return np.broadcast_to(np.clip(0.0, space.low, space.high).astype(np.float64), (1, agents) + space.shape).copy()

    def step(self, actions):
        if self._over or not self.agents:
            raise ValueError("step() after the episode ended: call reset() first")
        for agent in actions:
            if agent not in self._where:
                raise ValueError(f"action for unknown agent {agent!r}; agents: {' '.join(self.possible_agents)}")
            if agent not in self.agents:
                raise ValueError(f"action for agent {agent}, which is not live (live: {' '.join(self.agents)})")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for live agent {missing[0]}")
        batches = [self._fill(g) for g in range(len(self._native.groups))]
        for agent, action in actions.items():
            g, i = self._where[agent]
            value = np.asarray(action)
            shape = batches[g].shape[2:]
            if value.shape != shape:
                raise ValueError(f"agent {agent}: action of shape {value.shape}, expected {shape}")
            discrete = self._native.groups[g]["action_space"]["type"] == "Discrete"
            if value.dtype == np.bool_ or not np.issubdtype(value.dtype, np.integer if discrete else np.number):
                kind = "a Discrete action must be an integer" if discrete else "a Box action must be numbers"
                raise ValueError(f"agent {agent}: {kind}, got {action!r}")
            batches[g][0, i] = value
        for g, batch in enumerate(batches):
            self._native.write_actions(g, batch)
        before = set(self.agents)
        self._native.env.step()
        self._over = bool(self._ended[0])
        obs_src = self._final_obs if self._over else self._obs
        active = self._final_active if self._over else self._active
        reported = [a for a in self.possible_agents
                    if a in before or active[self._where[a][0]][self._where[a][1]]]
        obs, rewards, terminations, truncations, infos = {}, {}, {}, {}, {}
        for a in reported:
            g, i = self._where[a]
            obs[a] = obs_src[g][i].copy()
            rewards[a] = float(self._reward[g][i])
            terminations[a] = bool(self._terminated[g][i])
            truncations[a] = bool(self._truncated[g][i])
            infos[a] = self._info(a)
        self.agents = [] if self._over else [
            a for a in reported if not (terminations[a] or truncations[a]) and self._active[self._where[a][0]][self._where[a][1]]]
        return obs, rewards, terminations, truncations, infos

    def state(self):
        return (self._final_state if self._over else self._state)[0].copy()

    def render(self):
        """The frame covey render draws (covey/envs/<family>/draw.js), as a dict."""
        return json.loads(self._native.env.frame(0))

    def close(self):
        pass


def make(name, **params):
    """One env by its covey name ("mpe/simple_spread") with its parameters as keywords."""
    return ParallelEnv(name, **params)
