"""covey.make_vec(): num_envs copies of one env stepped together on covey's threads, per group, as
numpy arrays that view covey's own buffers.

The arrays are views, not copies: the next step() or reset() overwrites them (copy=True returns
copies instead). Per group g with A agents: obs [B, A, obs...] float32, rewards [B, A] float64,
terminations, truncations [B, A] bool; actions [B, A] integers (Discrete) or [B, A, shape...]
numbers (Box). Same-step auto-reset as covey's VectorEnv: where infos["episode_ended"][k], env k's
episode ended at that step, rewards and flags are that step's, infos["final_obs"][g][k] (and
final_active, final_state, final_metrics) hold its end, and obs already holds the next episode's
start. Seeding: env k's episode e starts from covey's derive_seed(seed, k, e)."""
import json

import numpy as np

from covey._core import Native, check_seed


class VectorEnv:
    def __init__(self, name, num_envs, threads=1, copy=False, **params):
        self._native = Native(name, num_envs, threads, params)
        self.spec = self._native.spec
        self.num_envs = int(num_envs)
        self.groups = [g["name"] for g in self._native.groups]
        self._copy = bool(copy)
        env = self._native.env

        def per_group(which, flag=False):
            out = {}
            for g, name in enumerate(self.groups):
                view = self._native.buffer(g, which)
                if view is not None:
                    out[name] = view.view(np.bool_) if flag else view
            return out

        self._obs, self._final_obs = per_group("obs"), per_group("final_obs")
        self._reward = per_group("reward")
        self._terminated, self._truncated = per_group("terminated", True), per_group("truncated", True)
        self._active, self._final_active = per_group("active", True), per_group("final_active", True)
        self._mask = per_group("action_mask", True)
        self._env = {w: env.env_buffer(w) for w in ("state", "final_state", "metrics", "final_metrics")}
        self._env["episode_ended"] = env.env_buffer("episode_ended").view(np.bool_)

    def agents(self, group):
        return list(self._native.groups[self.groups.index(group)]["agents"])

    def observation_space(self, group):
        """One agent's observation space in `group`."""
        return self._native.observation_spaces[self.groups.index(group)]

    def action_space(self, group):
        """One agent's action space in `group`."""
        return self._native.action_spaces[self.groups.index(group)]

    def _out(self, x):
        if isinstance(x, dict):
            return {k: self._out(v) for k, v in x.items()}
        return np.array(x) if self._copy else x

    def _infos(self):
        return self._out({"episode_ended": self._env["episode_ended"], "active": self._active,
                          "action_mask": self._mask, "final_obs": self._final_obs, "final_active": self._final_active,
                          "state": self._env["state"], "final_state": self._env["final_state"],
                          "metrics": self._env["metrics"], "final_metrics": self._env["final_metrics"]})

    def reset(self, seed=0):
        """Every env restarts at its episode 0 under the root seed; returns (obs, infos)."""
        self._native.env.reset(check_seed(seed))
        return self._out(self._obs), self._infos()

    def step(self, actions):
        """actions: {group: array}; returns (obs, rewards, terminations, truncations, infos)."""
        for name in actions:
            if name not in self.groups:
                raise ValueError(f"actions for unknown group {name!r}; groups: {' '.join(self.groups)}")
        for g, name in enumerate(self.groups):
            if name not in actions:
                raise ValueError(f"no actions for group {name}")
            self._native.write_actions(g, actions[name])
        self._native.env.step()
        return (self._out(self._obs), self._out(self._reward), self._out(self._terminated),
                self._out(self._truncated), self._infos())

    def state(self):
        return self._out(self._env["state"])

    def save_state(self):
        """Every env's state and episode counter, as JSON text (load_state() restores it exactly)."""
        return self._native.env.save_state()

    def load_state(self, state):
        self._native.env.load_state(state)

    def render(self, env=0):
        """Env `env`'s frame, as covey render draws it."""
        return json.loads(self._native.env.frame(int(env)))

    def close(self):
        pass


def make_vec(name, num_envs, threads=1, copy=False, **params):
    """num_envs copies of one env by its covey name, stepped on `threads` threads."""
    return VectorEnv(name, num_envs, threads, copy, **params)
