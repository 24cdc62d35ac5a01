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

from covey import _envs
from covey._core import Native, check_seed


class ParallelEnv:
    def __init__(self, name, **params):
        self._native = Native(name, 1, 1, params)
        self._core = _envs.ParallelCore(self._native.env)  # reset and step, in C++
        self.metadata = {"name": name, "render_modes": []}
        self.spec = self._native.spec
        self.possible_agents = []
        self.observation_spaces, self.action_spaces = {}, {}
        for g, group in enumerate(self._native.groups):
            for agent in group["agents"]:
                self.possible_agents.append(agent)
                self.observation_spaces[agent] = self._native.observation_spaces[g]
                self.action_spaces[agent] = self._native.action_spaces[g]
        self._state = self._native.env.env_buffer("state")
        self._final_state = self._native.env.env_buffer("final_state")
        self._root, self._resets = None, 0

    @property
    def agents(self):
        return self._core.agents

    @property
    def num_agents(self):
        return len(self._core.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    def reset(self, seed=None, options=None):
        if seed is not None:
            self._root, self._resets = check_seed(seed), 0
        elif self._root is None:
            self._root, self._resets = int.from_bytes(os.urandom(8), "little"), 0
        seed = _envs.derive_seed(self._root, self._resets)
        self._resets += 1
        return self._core.reset(seed)

    def step(self, actions):
        """actions: {agent: action} for every live agent; returns (obs, rewards, terminations,
        truncations, infos), each {agent: ...}."""
        return self._core.step(actions)

    def state(self):
        return (self._final_state if self._core.over else self._state)[0].copy()

    def render(self):
        """The frame covey render draws (covey/envs/<family>/draw.js), as a dict."""
        return json.loads(self._native.env.frame(0))

    def close(self):
        pass


def make(name, **params):
    """One env by its covey name ("mpe/simple_spread") with its parameters as keywords."""
    return ParallelEnv(name, **params)
