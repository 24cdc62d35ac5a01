"""covey's envs from Python (docs/python.md).

    import covey
    env = covey.make("mpe/simple_spread", N=3)             # PettingZoo's ParallelEnv API
    vec = covey.make_vec("mpe/simple_spread", 256, threads=2)  # batched numpy views
    covey.envs()                                          # every env and its parameters
    policy = covey.load_policy("runs/<run>")              # a trained team, acting greedily

The env half (this package's _envs extension) does not link LibTorch; load_policy loads it (the
_policy extension) on first use.
"""
from covey._core import envs
from covey.parallel import ParallelEnv, make
from covey.policy import Policy, load_policy
from covey.spaces import Box, Discrete, Space
from covey.vector import VectorEnv, make_vec

__all__ = ["envs", "make", "make_vec", "load_policy", "ParallelEnv", "VectorEnv", "Policy", "Box", "Discrete",
           "Space"]
