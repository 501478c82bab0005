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
import time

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
    p.add_argument("--buffer-size", type=int, default=200_000, help="transitions (agent-steps) kept")
    p.add_argument("--batch-size", type=int, default=256)
    p.add_argument("--learning-starts", type=int, default=10_000, help="agent-steps of uniform actions first")
    p.add_argument("--updates-per-step", type=int, default=2, help="gradient steps per lockstep tick (E * N agent-steps)")
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--tau", type=float, default=0.005)
    p.add_argument("--policy-lr", type=float, default=3e-4)
    p.add_argument("--q-lr", type=float, default=1e-3)
    p.add_argument("--policy-frequency", type=int, default=2)
    p.add_argument("--alpha", type=float, default=0.2, help="initial entropy coefficient")
    p.add_argument("--autotune", type=int, default=1)
    p.add_argument("--reward-scale", type=float, default=1.0, help="rewards are multiplied by this for learning")
    p.add_argument("--hidden", type=int, nargs="+", default=[256, 256])
    p.add_argument("--report-steps", type=int, default=10_000)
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
    os.makedirs(args.out, exist_ok=True)
    common.seed_everything(args.seed)
    rng = np.random.default_rng(args.seed)
    ckpt_path = os.path.join(args.out, "checkpoint.pt")
    ckpt = common.load_checkpoint(ckpt_path) if args.resume and os.path.exists(ckpt_path) else None
    env = common.SwarmEnv(args.exp, args.num_envs, args.seed, common.parse_overrides(args.set),
                          episodes_started=ckpt["episodes_started"] if ckpt else 0)
    B, F = env.B, env.F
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
    obs_norm = common.FeatureNormalizer(F)
    replay = common.Replay(args.buffer_size, F)
    steps, grad_steps = 0, 0
    if ckpt:
        actor.load_state_dict(ckpt["actor"])
        for k in range(2):
            qs[k].load_state_dict(ckpt["q"][k])
            q_targets[k].load_state_dict(ckpt["q_target"][k])
        q_opt.load_state_dict(ckpt["q_opt"])
        a_opt.load_state_dict(ckpt["a_opt"])
        alpha_opt.load_state_dict(ckpt["alpha_opt"])
        with torch.no_grad():
            log_alpha.copy_(ckpt["log_alpha"])
        obs_norm.rms.load(ckpt["obs_rms"])
        replay.load(ckpt["replay"])
        steps, grad_steps = ckpt["agent_steps"], ckpt["grad_steps"]
        common.set_rng_state(ckpt["rng"])
        rng.bit_generator.state = ckpt["np_rng"]
        print(f"resumed {ckpt_path} at {steps} agent-steps", flush=True)
    progress = common.Progress(args.out, resume_steps=steps if ckpt else None)

    def checkpoint():
        common.save_checkpoint(ckpt_path, {
            "actor": actor.state_dict(), "q": [q.state_dict() for q in qs],
            "q_target": [q.state_dict() for q in q_targets], "q_opt": q_opt.state_dict(), "a_opt": a_opt.state_dict(),
            "alpha_opt": alpha_opt.state_dict(), "log_alpha": log_alpha.detach().clone(), "obs_rms": obs_norm.rms.state(),
            "replay": replay.state(), "agent_steps": steps, "grad_steps": grad_steps, "rng": common.rng_state(),
            "np_rng": rng.bit_generator.state, "episodes_started": env.episodes_started, "args": vars(args)})
        common.export_actor(os.path.join(args.out, "actor.bin"), env, "sac", "relu", actor.deterministic(), obs_norm)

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
        if grad_steps % args.policy_frequency == 0:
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

    start, last_ckpt, next_report = time.time(), time.time(), steps + args.report_steps
    collect_s = update_s = 0.0
    n_collect = n_update = 0
    while steps < args.budget_steps:
        if args.budget_minutes and time.time() - start > 60 * args.budget_minutes:
            break
        t0 = time.time()
        obs = env.obs
        if steps < args.learning_starts:
            act = rng.uniform(-1, 1, (B, 3)).astype(np.float32)
        else:
            with torch.no_grad():
                act = actor.sample(torch.from_numpy(obs_norm(obs)))[0].numpy()
        obs_norm.rms.update(obs)
        nxt, reward, term, trunc, final, episodes = env.step(act)
        stored_next, done = common.transition_targets(nxt, final, term)
        replay.add(obs, act, reward, stored_next, done)
        progress.add(episodes)
        steps += B
        collect_s += time.time() - t0
        n_collect += B
        if steps >= args.learning_starts:
            t0 = time.time()
            for _ in range(args.updates_per_step):
                update()
                grad_steps += 1
            update_s += time.time() - t0
            n_update += args.updates_per_step * args.batch_size
        if steps >= next_report:
            next_report += args.report_steps
            progress.report(steps, f"alpha {log_alpha.exp().item():.3f}  collect {n_collect / max(collect_s, 1e-9):.0f}/s  "
                                   f"update {n_update / max(update_s, 1e-9):.0f} samples/s")
            collect_s = update_s = 0.0
            n_collect = n_update = 0
        if time.time() - last_ckpt > 60 * args.checkpoint_minutes:
            checkpoint()
            last_ckpt = time.time()
    checkpoint()
    print(f"wrote {os.path.join(args.out, 'actor.bin')}", flush=True)


if __name__ == "__main__":
    main()
