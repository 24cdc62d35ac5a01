"""What covey.make() and covey.make_vec() share: opening a native VectorEnv from Python keyword
parameters, its spec, and writing actions into its buffers with covey's checks."""
import json

import numpy as np

from covey import _envs
from covey.spaces import Box, from_spec


def envs():
    """Every registered env, as `covey envs --json` lists it: name, summary, groups (agents,
    obs_shape, action_space, has_action_mask), state_shape, episode_limit, metrics, parameters."""
    return json.loads(_envs.catalog())


def param_strings(name, params):
    """The env's keyword parameters as covey reads them: bools as true/false, numbers and words as
    written."""
    out = {}
    for key, value in params.items():
        if isinstance(value, (bool, np.bool_)):
            out[key] = "true" if value else "false"
        elif isinstance(value, (int, float, str, np.integer, np.floating)):
            out[key] = str(value)
        else:
            raise ValueError(f"env {name}: parameter {key} = {value!r} is not a bool, a number or a string")
    return out


def check_seed(seed):
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < 2**64:
        raise ValueError(f"seed = {seed!r} must be an integer in [0, 2^64)")
    return int(seed)


class Native:
    """A native VectorEnv, its spec, and per group its agents, spaces and action buffer."""

    def __init__(self, name, num_envs, threads, params):
        if name not in _envs.env_names():
            raise KeyError(f"unknown env '{name}'; valid envs: {' '.join(_envs.env_names())}")
        self.env = _envs.VectorEnv(name, param_strings(name, params), int(num_envs), int(threads), 0)
        self.spec = json.loads(self.env.spec_json)
        self.groups = self.spec["groups"]
        self.observation_spaces = [Box(-np.inf, np.inf, tuple(g["obs_shape"]), np.float32) for g in self.groups]
        self.action_spaces = [from_spec(g["action_space"]) for g in self.groups]
        self.action_views = [self.env.action_buffer(i) for i in range(len(self.groups))]

    def buffer(self, g, which):
        return self.env.group_buffer(g, which)

    def write_actions(self, g, actions):
        """Checks and copies group g's actions ([B, A] integers for a Discrete group, [B, A, ...]
        numbers for a Box one) into its buffer; step() then checks values against masks and bounds."""
        group = self.groups[g]
        view = self.action_views[g]
        a = np.asarray(actions)
        if a.shape != view.shape:
            raise ValueError(f"group {group['name']}: actions of shape {a.shape}, expected {view.shape}")
        if group["action_space"]["type"] == "Discrete":
            if a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.integer):
                raise ValueError(f"group {group['name']}: Discrete actions must be integers, got dtype {a.dtype}")
            n = group["action_space"]["n"]
            bad = np.argwhere((a < 0) | (a >= n))
            if bad.size:
                k, i = bad[0]
                raise ValueError(f"group {group['name']}: agent {group['agents'][i]} (env {k}): action {a[k, i]} "
                                 f"is outside Discrete({n})")
        elif not (np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer)) or a.dtype == np.bool_:
            raise ValueError(f"group {group['name']}: Box actions must be numbers, got dtype {a.dtype}")
        view[...] = a
