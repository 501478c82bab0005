#!/usr/bin/env python3
"""DDPG, and TD3 with --td3 1 (twin critics, target policy smoothing, delayed actor), CleanRL's
ddpg_continuous_action / td3_continuous_action in one file, on a swarmsim experiment: every drone
is one actor of a parameter-sharing batch, all drones' transitions go to one replay buffer.

    PYTHONPATH=build/python /usr/bin/python3 policies/rl/ddpg.py --exp experiments/street.yaml \
        --seed 1 --out runs/rl/ddpg_street_s1 --budget-steps 1000000
    swarmsim eval experiments/street.yaml --policy rl:runs/rl/ddpg_street_s1/actor.bin --episodes 20 --seed 0

The actor is deterministic, v_max * tanh(mu(features)); Gaussian exploration noise is added in
[-1, 1] action units while collecting. Critics read the same per-drone features and the action
(decentralised, no privileged state).
"""

import argparse
import os
import sys

import numpy as np
import torch
import torch.nn.functional as Fn

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    common.add_common_args(p)
    p.add_argument("--td3", type=int, default=0, help="1: TD3 (twin critics, smoothing, delayed actor)")
    common.add_off_policy_args(p)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--exploration-noise", type=float, default=0.1)
    p.add_argument("--policy-noise", type=float, default=0.2, help="TD3 target smoothing")
    p.add_argument("--noise-clip", type=float, default=0.5)
    p.add_argument("--policy-frequency", type=int, default=2)
    return p.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    run = common.Run(args)
    rng = np.random.default_rng(args.seed)
    F = run.env.F
    n_q = 2 if args.td3 else 1
    actor, actor_target = (common.mlp([F, *args.hidden, 3], "relu") for _ in range(2))
    qs = [common.mlp([F + 3, *args.hidden, 1], "relu") for _ in range(n_q)]
    q_targets = [common.mlp([F + 3, *args.hidden, 1], "relu") for _ in range(n_q)]
    actor_target.load_state_dict(actor.state_dict())
    for q, qt in zip(qs, q_targets):
        qt.load_state_dict(q.state_dict())
    q_opt = torch.optim.Adam([p for q in qs for p in q.parameters()], lr=args.lr)
    a_opt = torch.optim.Adam(actor.parameters(), lr=args.lr)
    modules = {"actor": actor, "actor_target": actor_target, "q_opt": q_opt, "a_opt": a_opt,
               **{f"q{k}": q for k, q in enumerate(qs)}, **{f"q{k}_target": q for k, q in enumerate(q_targets)}}
    off = common.OffPolicyRun(args, run, modules, rng, "td3" if args.td3 else "ddpg")
    obs_norm, replay, counters = off.obs_norm, off.replay, off.counters

    def update():
        o, a, r, o2, d = replay.sample(args.batch_size, rng)
        o, o2 = torch.from_numpy(obs_norm(o)), torch.from_numpy(obs_norm(o2))
        a, r, d = torch.from_numpy(a), torch.from_numpy(r * args.reward_scale), torch.from_numpy(d)
        with torch.no_grad():
            a2 = torch.tanh(actor_target(o2))
            if args.td3:
                noise = (torch.randn_like(a2) * args.policy_noise).clamp(-args.noise_clip, args.noise_clip)
                a2 = (a2 + noise).clamp(-1, 1)
            x2 = torch.cat([o2, a2], -1)
            q_next = torch.min(torch.stack([qt(x2).squeeze(-1) for qt in q_targets]), 0).values
            target = r + args.gamma * (1 - d) * q_next
        x = torch.cat([o, a], -1)
        q_loss = sum(Fn.mse_loss(q(x).squeeze(-1), target) for q in qs)
        q_opt.zero_grad()
        q_loss.backward()
        q_opt.step()
        if counters["grad_steps"] % (args.policy_frequency if args.td3 else 1) == 0:
            a_loss = -qs[0](torch.cat([o, torch.tanh(actor(o))], -1)).mean()
            a_opt.zero_grad()
            a_loss.backward()
            a_opt.step()
            with torch.no_grad():
                for net, tgt in [(actor, actor_target), *zip(qs, q_targets)]:
                    for p, pt in zip(net.parameters(), tgt.parameters()):
                        pt.mul_(1 - args.tau).add_(args.tau * p)

    def explore(x):
        act = torch.tanh(actor(x)).numpy()
        return np.clip(act + rng.normal(0, args.exploration_noise, act.shape), -1, 1).astype(np.float32)

    off.loop(explore, update, actor_net=lambda: actor, status=lambda: "")


if __name__ == "__main__":
    main()
