"""covey.load_policy(): a trained team acting from Python, as covey eval acts (greedily, or by
draws from its policies with deterministic=False).

    policy = covey.load_policy("runs/mappo_simple_spread-...")   # a run or checkpoint directory
    actions, state = policy.act(obs)                # obs: {group: [agents, obs] or [envs, agents, obs]}
    actions, state = policy.act(next_obs, state)    # a recurrent or networked team carries state

The first call loads LibTorch (covey's _policy module); `import covey` alone does not.
"""
import numpy as np


class Policy:
    def __init__(self, native):
        self._native = native
        self.checkpoint = native.checkpoint
        self.env_name = native.env_name
        self.env_params = dict(native.env_params)
        self.env_steps = native.env_steps
        self.groups = list(native.groups)
        self.learned = [g for g in self.groups if native.learned(g)]

    def seed(self, seed):
        """Seeds the draws of act(deterministic=False): LibTorch's default generator in this
        process (covey's LibTorch, not a PyTorch of your own)."""
        self._native.seed(int(seed))

    def act(self, obs, state=None, deterministic=True, action_mask=None, ended=None):
        """Greedy actions (deterministic=False: draws from each policy's distribution, as
        `covey eval --stochastic` acts) for every group in `obs` ({group: array}, or one array when the policy
        has one learned group): [agents, obs_size] for one env, [envs, agents, obs_size] for several.
        Returns (actions, state): actions in the same form, int64 for a Discrete group, float32 for
        a Box one (clipped to it); state to pass to the next call (None for a team without one).
        action_mask: {group: [.., agents, n]} legal actions, where the env has masks. ended: [envs],
        true where an episode ended since the last call (its recurrent or networked state restarts).
        """
        single = not isinstance(obs, dict)
        if single:
            if len(self.learned) != 1:
                raise ValueError(f"pass observations as {{group: array}}: the policy's learned groups are "
                                 f"{', '.join(self.learned) or 'none'}")
            obs = {self.learned[0]: obs}
        state = dict(state or {})
        actions, new_state = {}, {}
        for group, o in obs.items():
            if group not in self.groups:
                raise ValueError(f"the policy has no group '{group}'; its groups: {', '.join(self.groups)}")
            if group not in self.learned:
                raise ValueError(f"group {group} did not learn: it has no network to act with")
            o = np.asarray(o, dtype=np.float32)
            if o.ndim not in (2, 3):
                raise ValueError(f"group {group}: observations must be [agents, obs_size] or "
                                 f"[envs, agents, obs_size], got shape {o.shape}")
            batched = o.ndim == 3
            b = np.ascontiguousarray(o if batched else o[None])
            done = None if ended is None else np.asarray(ended, dtype=np.uint8).reshape(-1)
            if self._native.networked(group):
                team = state.get(group) or self._native.team(group, b.shape[0])
                a = team.act(b, done, not deterministic)
                new_state[group] = team
            else:
                mask = None if action_mask is None or group not in action_mask else np.asarray(action_mask[group])
                if mask is not None and not batched:
                    mask = mask[None]
                hidden = state.get(group)
                if hidden is not None and done is not None:
                    hidden = np.where(done.astype(bool)[:, None, None], 0.0, hidden).astype(np.float32)
                a, h = self._native.act(group, b, mask, hidden, not deterministic)
                if h is not None:
                    new_state[group] = h
            actions[group] = a if batched else a[0]
        if single:
            return actions[self.learned[0]], new_state or None
        return actions, new_state or None


def load_policy(path):
    """A run directory (its chosen or newest checkpoint) or a checkpoint directory."""
    from covey import _policy  # LibTorch loads here, on first use
    return Policy(_policy.Policy(str(path)))
