#!/usr/bin/env python3
"""Random desired velocities for every drone of 8 lockstep street episodes; prints returns.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/random_policy.py
"""
import os

import numpy as np

import swarmsim

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
exp = swarmsim.Experiment(os.path.join(ROOT, "experiments", "street.yaml"), overrides={"sim.t_max": 20})
env = swarmsim.VecEnv(exp, num_envs=8, seed=0, observations=["state", "direction"])
rng = np.random.default_rng(0)
obs, info = env.reset()
returns = np.zeros((env.num_envs, env.num_agents))
for t in range(400):
    actions = rng.uniform(-exp.v_max, exp.v_max, size=(env.num_envs, env.num_agents, 3))
    actions[..., 2] *= 0.1  # mostly level flight
    obs, reward, terminated, truncated, info = env.step(actions)
    returns += reward
    if "final_obs" in info:
        for e in np.flatnonzero(info["_final_obs"]):
            print(f"env {e}: episode ended, mean agent return {returns[e].mean():.1f}")
            returns[e] = 0
print(env.metrics()["summary"])
