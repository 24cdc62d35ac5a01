"""covey's envs from Python (docs/python.md).

    import covey
    env = covey.make("mpe/simple_spread", N=3)             # PettingZoo's ParallelEnv API
    vec = covey.make_vec("mpe/simple_spread", 256, threads=2)  # batched numpy views
    covey.envs()                                          # every env and its parameters

The env half (this package's _envs extension) does not link LibTorch.
"""
from covey._core import envs
from covey.parallel import ParallelEnv, make
from covey.spaces import Box, Discrete, Space
from covey.vector import VectorEnv, make_vec

__all__ = ["envs", "make", "make_vec", "ParallelEnv", "VectorEnv", "Box", "Discrete", "Space"]
