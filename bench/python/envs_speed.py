#!/usr/bin/env python3
"""covey's envs through Python against covey's own C++ figure, in one run.

usage: PYTHONPATH=build/python /usr/bin/python3 bench/python/envs_speed.py [--covey build/covey]
       [--env mpe/simple_spread] [--steps 20000] [--num-envs 256]

Times, with random actions drawn before the clock starts: covey.make (one env, PettingZoo's
ParallelEnv API, dicts in and out), covey.make_vec (num_envs envs, one thread, numpy views), and
`covey bench env` (the same env in C++, one thread, its own default batch) run just before;
prints env-steps per second of each and the ratios."""
import argparse
import re
import subprocess
import time

import numpy as np

import covey


def single(name, steps, rng):
    env = covey.make(name)
    env.reset(seed=0)
    agents = list(env.possible_agents)
    n = env.action_space(agents[0]).n
    draws = rng.integers(n, size=(steps, len(agents)))
    plans = [{a: int(draws[t, i]) for i, a in enumerate(agents)} for t in range(steps)]
    start = time.perf_counter()
    for plan in plans:
        if not env.agents:
            env.reset()
        env.step({a: plan[a] for a in env.agents})
    return steps / (time.perf_counter() - start)


def batched(name, steps, num_envs, rng):
    vec = covey.make_vec(name, num_envs)
    vec.reset(seed=0)
    plans = []
    for _ in range(max(1, steps // num_envs)):
        plans.append({g: rng.integers(vec.action_space(g).n, size=(num_envs, len(vec.agents(g)))) for g in vec.groups})
    start = time.perf_counter()
    for plan in plans:
        vec.step(plan)
    return len(plans) * num_envs / (time.perf_counter() - start)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--covey", default="build/covey")
    p.add_argument("--env", default="mpe/simple_spread")
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--num-envs", type=int, default=256)
    a = p.parse_args()
    out = subprocess.run([a.covey, "bench", "env", "--env", a.env, "--threads", "1"], check=True,
                         capture_output=True, text=True).stdout
    cxx = float(re.search(r"threads 1: ([0-9.e+]+) env-steps/s", out).group(1))
    rng = np.random.default_rng(0)
    one = single(a.env, a.steps, rng)
    vec = batched(a.env, a.steps * 20, a.num_envs, rng)
    print(f"{a.env}, one thread:")
    print(f"  C++ (covey bench env)       {cxx:12.0f} env-steps/s")
    print(f"  covey.make_vec ({a.num_envs} envs)  {vec:12.0f} env-steps/s  {vec / cxx:.2f}x C++")
    print(f"  covey.make (one env)        {one:12.0f} env-steps/s  {one / cxx:.4f}x C++")


if __name__ == "__main__":
    main()
