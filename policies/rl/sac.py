#!/usr/bin/env python3
"""SAC with automatic entropy tuning, CleanRL's sac_continuous_action in one file, on a swarmsim
experiment: every drone is one actor of a parameter-sharing batch, all drones' transitions go to
one replay buffer.

    PYTHONPATH=build/python /usr/bin/python3 policies/rl/sac.py --exp experiments/street.yaml \
        --seed 1 --out runs/rl/sac_street_s1 --budget-steps 1000000
    swarmsim eval experiments/street.yaml --policy rl:runs/rl/sac_street_s1/actor.bin --episodes 20 --seed 0

The policy is a tanh-squashed Gaussian; the drone flies v_max * tanh(u), the exported
deterministic actor v_max * tanh(mean). Twin critics read the same per-drone features and the
action (decentralised, no privileged state).
"""

import argparse
import os
import sys

import numpy as np
import torch
import torch.nn.functional as Fn
from torch import nn

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    common.add_common_args(p)
    common.add_off_policy_args(p)
    p.add_argument("--policy-lr", type=float, default=3e-4)
    p.add_argument("--q-lr", type=float, default=1e-3)
    p.add_argument("--policy-frequency", type=int, default=2)
    p.add_argument("--alpha", type=float, default=0.2, help="initial entropy coefficient")
    p.add_argument("--autotune", type=int, default=1)
    return p.parse_args(argv)


class Actor(nn.Module):
    def __init__(self, features, hidden):
        super().__init__()
        self.trunk = common.mlp([features, *hidden], "relu")
        self.mean = nn.Linear(hidden[-1], 3)
        self.logstd = nn.Linear(hidden[-1], 3)

    def forward(self, x):
        h = Fn.relu(self.trunk(x))
        log_std = torch.tanh(self.logstd(h))
        return self.mean(h), LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (log_std + 1)

    def sample(self, x):
        mean, log_std = self(x)
        dist = torch.distributions.Normal(mean, log_std.exp())
        u = dist.rsample()
        a = torch.tanh(u)
        logp = (dist.log_prob(u) - torch.log(1 - a.pow(2) + 1e-6)).sum(-1)
        return a, logp

    def deterministic(self) -> nn.Sequential:
        """trunk + relu + mean head: the network the C++ actor runs (then tanh, times v_max)."""
        return nn.Sequential(*self.trunk, nn.ReLU(), self.mean)


def main(argv=None):
    args = parse_args(argv)
    run = common.Run(args)
    rng = np.random.default_rng(args.seed)
    F = run.env.F
    actor = Actor(F, args.hidden)
    qs = [common.mlp([F + 3, *args.hidden, 1], "relu") for _ in range(2)]
    q_targets = [common.mlp([F + 3, *args.hidden, 1], "relu") for _ in range(2)]
    for q, qt in zip(qs, q_targets):
        qt.load_state_dict(q.state_dict())
    q_opt = torch.optim.Adam([p for q in qs for p in q.parameters()], lr=args.q_lr)
    a_opt = torch.optim.Adam(actor.parameters(), lr=args.policy_lr)
    target_entropy = -3.0
    log_alpha = torch.tensor(np.log(args.alpha), dtype=torch.float32, requires_grad=True)
    alpha_opt = torch.optim.Adam([log_alpha], lr=args.q_lr)
    modules = {"actor": actor, "q0": qs[0], "q1": qs[1], "q0_target": q_targets[0], "q1_target": q_targets[1],
               "q_opt": q_opt, "a_opt": a_opt, "alpha_opt": alpha_opt, "log_alpha": log_alpha}
    off = common.OffPolicyRun(args, run, modules, rng, "sac")
    obs_norm, replay, counters = off.obs_norm, off.replay, off.counters

    def update():
        o, a, r, o2, d = replay.sample(args.batch_size, rng)
        o, o2 = torch.from_numpy(obs_norm(o)), torch.from_numpy(obs_norm(o2))
        a, r, d = torch.from_numpy(a), torch.from_numpy(r * args.reward_scale), torch.from_numpy(d)
        alpha = log_alpha.exp().detach()
        with torch.no_grad():
            a2, logp2 = actor.sample(o2)
            x2 = torch.cat([o2, a2], -1)
            q_next = torch.min(q_targets[0](x2), q_targets[1](x2)).squeeze(-1) - alpha * logp2
            target = r + args.gamma * (1 - d) * q_next
        x = torch.cat([o, a], -1)
        q_loss = sum(Fn.mse_loss(q(x).squeeze(-1), target) for q in qs)
        q_opt.zero_grad()
        q_loss.backward()
        q_opt.step()
        if counters["grad_steps"] % args.policy_frequency == 0:
            for _ in range(args.policy_frequency):  # delayed, compensated (CleanRL)
                pa, logp = actor.sample(o)
                xa = torch.cat([o, pa], -1)
                a_loss = (alpha * logp - torch.min(qs[0](xa), qs[1](xa)).squeeze(-1)).mean()
                a_opt.zero_grad()
                a_loss.backward()
                a_opt.step()
                if args.autotune:
                    with torch.no_grad():
                        _, logp = actor.sample(o)
                    alpha_loss = (-log_alpha.exp() * (logp + target_entropy)).mean()
                    alpha_opt.zero_grad()
                    alpha_loss.backward()
                    alpha_opt.step()
                    alpha = log_alpha.exp().detach()
        with torch.no_grad():
            for q, qt in zip(qs, q_targets):
                for p, pt in zip(q.parameters(), qt.parameters()):
                    pt.mul_(1 - args.tau).add_(args.tau * p)

    off.loop(lambda x: actor.sample(x)[0].numpy(), update, actor_net=actor.deterministic,
             status=lambda: f"alpha {log_alpha.exp().item():.3f}  ")


if __name__ == "__main__":
    main()
