#!/usr/bin/env python3
"""Imitation on the privileged expert: DAgger-style rounds of flying the learner, labelling every
agent-step with env.expert_actions(), and regressing a PyTorch MLP on the aggregate.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/imitation.py
"""
import os

import numpy as np
import torch

import swarmsim

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
exp = swarmsim.Experiment(os.path.join(ROOT, "experiments", "street.yaml"), overrides={"sim.t_max": 10})
env = swarmsim.VecEnv(exp, num_envs=4, seed=1000, observations=["state", "direction"])
torch.manual_seed(0)
net = torch.nn.Sequential(torch.nn.Linear(9, 128), torch.nn.ReLU(), torch.nn.Linear(128, 3))
opt = torch.optim.Adam(net.parameters(), lr=1e-3)


def features(obs):
    s = obs["state"]
    return torch.from_numpy(np.concatenate([obs["direction"], s["velocity"] / exp.v_max, s["obstacle"] / 10.0], -1)).float()


inputs, labels = [], []
for round in range(3):
    obs, _ = env.reset()
    for t in range(100):
        expert = env.expert_actions()  # the label of every agent-step
        inputs.append(features(obs).reshape(-1, 9))
        labels.append(torch.from_numpy(expert).float().reshape(-1, 3))
        with torch.no_grad():
            mine = net(features(obs)).double().numpy()
        obs, *_ = env.step(expert if round == 0 else mine)  # round 0: the expert flies
    x, y = torch.cat(inputs), torch.cat(labels)
    for epoch in range(200):
        loss = torch.nn.functional.mse_loss(net(x), y)
        opt.zero_grad()
        loss.backward()
        opt.step()
    print(f"round {round}: {len(x)} samples, loss {loss.item():.4f}")

learner = lambda obs: net(features(obs)).detach().double().numpy()
m = swarmsim.evaluate(exp, learner, episodes=4, out="/tmp/swarmsim_imitation", num_envs=4, observations=["state", "direction"])
print("learner:", m["summary"]["success_rate"], "success; metrics in /tmp/swarmsim_imitation")
