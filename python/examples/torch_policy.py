#!/usr/bin/env python3
"""A PyTorch policy (shared by all drones, decentralised) on the direction and the velocity.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/torch_policy.py
"""
import os

import numpy as np
import torch

import swarmsim

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
exp = swarmsim.Experiment(os.path.join(ROOT, "experiments", "street.yaml"), overrides={"sim.t_max": 30})
env = swarmsim.VecEnv(exp, num_envs=4, seed=0, observations=["state", "direction"])

torch.manual_seed(0)
actor = torch.nn.Sequential(torch.nn.Linear(6, 64), torch.nn.Tanh(), torch.nn.Linear(64, 3), torch.nn.Tanh())


def act(obs):
    # The arrays are views of the engine's buffers: from_numpy shares them, no copy.
    x = torch.cat([torch.from_numpy(obs["direction"]).float(),
                   torch.from_numpy(obs["state"]["velocity"]).float() / exp.v_max], dim=-1)
    with torch.no_grad():
        return (exp.v_max * actor(x)).double().numpy()


obs, _ = env.reset()
total = 0.0
for t in range(300):
    obs, reward, terminated, truncated, info = env.step(act(obs))
    total += reward.sum()
print(f"summed reward {total:.1f}; finished episodes: {len(env.digest())}")
